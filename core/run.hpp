#pragma once
// The run driver: equilibrate, then sample at fixed plate phases, then write the run directory.
#include <string>

#include "core/backend.hpp"
#include "core/layer_observer.hpp"
#include "core/observers.hpp"
#include "core/scene.hpp"

namespace shaker {

struct RunOptions {
  std::string out_dir;            // empty: write nothing
  bool quiet = false;             // no progress line
  double snapshot_every_cycles = 0;  // 0: only final.xyz
  bool trace_positions = false;      // positions.csv: x, y of every sphere once per averaged cycle (Fig. 1)
  std::string command_line;
};

struct RunSummary {
  Estimate T_H, T_V, kurtosis;
  Estimate with_plate, immobile, hexagonal, gas_vertical_energy;  // see layer_observer.hpp
  double single_ball_energy = 0;  // E_1, m^2/s^2
  Histogram vx_histogram, vz_histogram;
  double gamma = 0;        // Gamma at the middle of the averaging window
  double max_height = 0;   // m, highest sphere centre seen in any sample
  double wall_seconds = 0;
  double simulated_seconds = 0;
  Counters counters;
  int samples = 0;
};

RunSummary run_scene(Backend& backend, const Scene& scene, const RunOptions& options);

}  // namespace shaker
