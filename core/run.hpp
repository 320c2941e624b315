#pragma once
// The run driver: equilibrate, then sample at fixed plate phases, then write the run directory.
#include <string>

#include "core/backend.hpp"
#include "core/observers.hpp"
#include "core/scene.hpp"

namespace shaker {

struct RunOptions {
  std::string out_dir;            // empty: write nothing
  bool quiet = false;             // no progress line
  double snapshot_every_cycles = 0;  // 0: only final.xyz
  std::string command_line;
};

struct RunSummary {
  Estimate T_H, T_V, kurtosis;
  double gamma = 0;        // Gamma during the averaging window (at its start)
  double max_height = 0;   // m, highest sphere centre seen in any sample
  double wall_seconds = 0;
  double simulated_seconds = 0;
  Counters counters;
  int samples = 0;
};

RunSummary run_scene(Backend& backend, const Scene& scene, const RunOptions& options);

}  // namespace shaker
