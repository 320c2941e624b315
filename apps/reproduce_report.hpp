#pragma once
// RESULTS.md's measured sections inside shaker reproduce: Gamma_c by four markers with their statistical and
// systematic errors, the quantities near and below Gamma_c with their spreads over seeds and over protocols,
// the paper's comparisons at a matched distance from the transition, and the robustness table.
#include <cmath>
#include <string>
#include <vector>

#include "core/observers.hpp"
#include "core/sweep.hpp"

namespace shaker {

// One variant's sweeps over seeds, seed 1 first (failed sweeps left out).
using SeedSweeps = std::vector<const SweepResult*>;

// A number over seeds: the mean, the larger of the standard error over seeds and the seeds' own errors
// combined (as combine_fits), and the standard deviation over seeds (NaN with one seed).
struct OverSeeds {
  double mean = NAN, error = NAN, seed_sd = NAN;
  int seeds = 0;
};
OverSeeds over_seeds(const std::vector<Estimate>& per_seed);  // entries with a NaN value are left out

// y at Gamma by linear interpolation between the bracketing points of `r` (errors interpolated alike); NaN
// outside the sweep.
Estimate interpolate(const SweepResult& r, double gamma, Estimate (*field)(const RunSummary&));

// A backend's linear Gamma_c and collapse point over its seeds, which the matched comparisons scale.
struct BackendTransition {
  OverSeeds linear, collapse;
};
BackendTransition backend_transition(const SeedSweeps& seeds);
inline constexpr double kMatchedDistance = 1.05;  // the paper's 0.8 / 0.763

struct ProtocolSweep {
  std::string label;  // "tau = 100 s, seed 1"
  const SweepResult* result = nullptr;
};

struct BackendSweeps {
  SeedSweeps seeds;
  std::vector<ProtocolSweep> ramps;
};

// "## Gamma_c, four ways" and "## Near and below Gamma_c: seeds and protocols".
std::string transition_sections(const BackendSweeps& soft, const BackendSweeps& ed);

struct RobustnessRow {
  std::string title, reference_title;
  SeedSweeps seeds, reference;  // reference empty for the rows the others are held against
};
std::string robustness_section(const std::vector<RobustnessRow>& rows);

// "## Soft spheres against hard spheres with their restitutions": the near-and-below quantities of the soft
// law beside those of the hard spheres matched to it (empty without matched sweeps).
std::string matched_hard_section(const SeedSweeps& soft, const SeedSweeps& matched);

// What --quick should give at its own lengths, and whether this run's seed 1 does: a section for the quick
// report. `paper_layer` false (a --set changed the scene) says so instead of comparing.
std::string quick_expectations_section(const BackendSweeps& soft, const BackendSweeps& ed, bool paper_layer);

}  // namespace shaker
