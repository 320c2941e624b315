#pragma once
// The JSON documents shaker writes and reads, in one room: summary.json, the one-line run summary of
// `shaker run --json`, and a sweep's fit.json. nlohmann/json is instantiated here and in no other library
// file (it is the largest share of a build at -O3 and under the sanitizers).
#include <string>
#include <vector>

#include "core/observers.hpp"
#include "core/run.hpp"
#include "core/scene.hpp"
#include "core/sweep.hpp"

namespace shaker {

// summary.json of a finished run, without the final newline.
std::string summary_json(const std::string& backend, const Scene& scene, const RunSummary& r,
                         const Histogram& vx_over_vrms, const Histogram& vz, const std::string& command_line);
// The summary `shaker run --json` prints (and the Python module returns).
std::string run_summary_json(const RunSummary& r, const std::string& backend);

// fit.json of a finished sweep, without the final newline.
std::string fit_json(const std::string& backend, const Scene& scene, const SweepResult& r);
// The fit and wall time back from a fit.json that write_sweep wrote (points are not stored there); throws
// InputError naming the file when it is not one.
SweepResult read_fit_json(const std::string& path);
// The backend and the scene keys a fit.json's sweep ran with ("KEY=VALUE"). Throws InputError.
struct FitOrigin {
  std::string backend;
  std::vector<std::string> scene_keys;
};
FitOrigin read_fit_origin(const std::string& path);

// A finished sweep back from its directory: every point_* directory's summary.json, in order, its fit and
// markers recomputed from them (analyse_sweep). JSON keeps every double to the bit, so the result equals the
// sweep that wrote them. A point's Gamma is its scene's (quasi-static) or the one its window ran at (ramps).
// Throws InputError naming the file that is missing or not shaker's.
SweepResult read_finished_sweep(const std::string& dir, SweepMode mode);

}  // namespace shaker
