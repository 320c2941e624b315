#pragma once
// A Gamma sweep through the transition, down from strong driving or up from the clusters, for any backend.
//  - quasi-static: each Gamma of the schedule starts from the final state of the previous one, equilibrates
//    `equilibrate_cycles`, then averages `average_cycles` (the paper averages over 100). Points change at
//    a quarter cycle, where z_p = A cos(omega t) is zero for every A, so the plate never jumps.
//  - ramp: the paper's protocol, A/A0 = 1 - t/tau after `equilibrate_cycles` at A0, one backend throughout;
//    each window of `average_cycles` gives a point at its mid-window Gamma.
//  - up_ramp: its mirror, Gamma rising from `gamma_min` to the scene's Gamma at the rate Gamma/tau after
//    `equilibrate_cycles` at gamma_min; with the final state of a ramp as its start, the pair is a loop.
// A quasi-static schedule is sequential within one seed: parallelism comes from seeds and scene variants.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/fit.hpp"
#include "core/run.hpp"
#include "core/scene.hpp"
#include "core/transition_markers.hpp"

namespace shaker {

using BackendFactory = std::function<std::unique_ptr<Backend>(const Scene&, const State&)>;

enum class SweepMode { quasistatic, ramp, up_ramp };

struct SweepOptions {
  SweepMode mode = SweepMode::quasistatic;
  std::vector<double> gammas;        // quasi-static schedule, descending
  double gamma_min = 0.5;            // ramp: stop below this; up_ramp: start from it
  std::vector<double> trace_gammas;  // points that also write positions.csv (Fig. 1)
  std::string out_dir;               // empty: write nothing
  bool quiet = true;
  std::string backend;  // its name, for the sweep's checkpoint (resume builds it again by name)
};

struct SweepPoint {
  double gamma;
  RunSummary run;
};

struct SweepResult {
  std::vector<SweepPoint> points;
  CriticalFit fit;            // the linear law in the default window (core/fit)
  TransitionMarkers markers;  // its window systematic, the free exponent, the collapse point
  double wall_seconds = 0;
};

// The default schedule: dense near the paper's Gamma_c = 0.763.
std::vector<double> default_sweep_gammas();
std::vector<double> quick_sweep_gammas();

// The point whose Gamma is nearest `gamma`; null for an empty sweep.
const SweepPoint* nearest_point(const SweepResult& r, double gamma);

// The fit and the markers of `points` (the sweep computes them at its end; a reader of packed points again).
void analyse_sweep(SweepResult& result);

// With out_dir, the sweep keeps out_dir/sweep_checkpoint.bin (the schedule, the finished points, the state
// the next point starts from) from its start until it ends; a signal stops the current point with its own
// checkpoint, and resume_sweep continues from there.
SweepResult run_sweep(const BackendFactory& make, const Scene& scene, const State& initial,
                      const SweepOptions& options);

inline constexpr const char* kSweepCheckpointFile = "sweep_checkpoint.bin";
// What resume_sweep needs before it can build a backend: the backend's name and the sweep's base scene.
struct SweepCheckpointHeader {
  std::string backend;
  Scene scene;
  SweepOptions options;  // out_dir is the directory read
};
SweepCheckpointHeader read_sweep_checkpoint_header(const std::string& dir);
// Continues the sweep in dir (a sweep's seed directory) from its checkpoint to the result, bit for bit, that
// the uninterrupted sweep gives: finished points as they were, the interrupted point from its checkpoint,
// the rest as the sweep would have run them.
SweepResult resume_sweep(const BackendFactory& make, const std::string& dir);
// sweep.csv (one row per point) and fit.json into dir.
void write_sweep(const std::string& dir, const std::string& backend, const Scene& scene,
                 const SweepResult& r);

}  // namespace shaker
