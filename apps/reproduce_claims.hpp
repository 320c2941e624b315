#pragma once
// The paper's protocol and its two claims inside shaker reproduce: the ramp A/A0 = 1 - t/tau at three rates
// for both backends, Gamma_c mapped over each backend's normal and tangential dissipation with the cluster
// stability below it, and which readings of the paper's parameters give its Gamma_c = 0.763.
#include <string>
#include <vector>

#include "apps/reproduce_report.hpp"
#include "apps/sweep_jobs.hpp"
#include "core/fit.hpp"

namespace shaker {

struct ClaimSweep {
  enum class Kind { ramp, map } kind;
  std::string backend;           // soft | ed
  double tau = 0;                // ramp: the paper's tau from Gamma = 6, i.e. the rate dGamma/dt = 6 / tau
  double first = 0, second = 0;  // map: the two axes' values
  long long seed = 1;
  SweepJob job;
};

struct ClaimsPlan {
  bool quick = false;
  std::vector<ClaimSweep> sweeps;
  double ramp_start = 2, ramp_end = 0.5;  // Gamma_0 of every ramp, and where it stops
  double hold_cycles = 1000, window_cycles = 100;
  std::vector<double> map_gammas;
  double map_equilibrate = 50, map_average = 100;
};

// user: the --set overrides of reproduce. Job directories: out/ramp_BACKEND_tauTAU/seed_K,
// out/map_BACKEND_KEY1_V1_KEY2_V2/seed_1.
ClaimsPlan plan_claims(const std::vector<std::string>& user, bool quick, const std::string& out);

// The main quasi-static sweeps over seeds, which the ramps are compared with.
struct QuasiStatic {
  CombinedFit soft, ed;
  OverSeeds soft_collapse, ed_collapse;      // the collapse point (core/transition_markers.hpp)
  std::string soft_sweep_csv, ed_sweep_csv;  // seed 1's table, drawn beside the ramps
  double cycles_per_point = 0;               // equilibrated and averaged, for the figure's legend
};

// Writes the maps' and ramps' data under data/, appends their gnuplot commands (figures into figures/) to
// `script`, and returns RESULTS.md's sections on them. outcomes[k] belongs to plan.sweeps[k].
std::string claims_report(const ClaimsPlan& plan, const std::vector<SweepOutcome>& outcomes,
                          const QuasiStatic& quasi, const std::string& data, const std::string& figures,
                          std::string& script);

}  // namespace shaker
