#pragma once
// A Gamma sweep from strong driving down through the transition, for any backend.
//  - quasi-static: each Gamma of the schedule starts from the final state of the previous one, equilibrates
//    `equilibrate_cycles`, then averages `average_cycles` (the paper averages over 100). Points change at a
//    quarter cycle, where the plate height z_p = A cos(omega t) is zero for every A, so the plate never
//    jumps.
//  - ramp: the paper's protocol, A/A0 = 1 - t/tau after `equilibrate_cycles` at A0, one backend throughout;
//    each window of `average_cycles` gives a point at its mid-window Gamma.
// A quasi-static schedule is sequential within one seed: parallelism comes from seeds and scene variants.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/fit.hpp"
#include "core/run.hpp"
#include "core/scene.hpp"

namespace shaker {

using BackendFactory = std::function<std::unique_ptr<Backend>(const Scene&, const State&)>;

enum class SweepMode { quasistatic, ramp };

struct SweepOptions {
  SweepMode mode = SweepMode::quasistatic;
  std::vector<double> gammas;        // quasi-static schedule, descending
  double gamma_min = 0.5;            // ramp: stop below this
  std::vector<double> trace_gammas;  // points that also write positions.csv (Fig. 1)
  std::string out_dir;               // empty: write nothing
  bool quiet = true;
};

struct SweepPoint {
  double gamma;
  RunSummary run;
};

struct SweepResult {
  std::vector<SweepPoint> points;
  CriticalFit fit;
  double wall_seconds = 0;
};

// The default schedule: dense near the paper's Gamma_c = 0.763.
std::vector<double> default_sweep_gammas();
std::vector<double> quick_sweep_gammas();

SweepResult run_sweep(const BackendFactory& make, const Scene& scene, const State& initial,
                      const SweepOptions& options);
// sweep.csv (one row per point) and fit.json into dir.
void write_sweep(const std::string& dir, const std::string& backend, const Scene& scene,
                 const SweepResult& r);
// The fit and wall time back from a fit.json that write_sweep wrote (points are not stored there); throws
// InputError naming the file when it is not one.
SweepResult read_fit_json(const std::string& path);

}  // namespace shaker
