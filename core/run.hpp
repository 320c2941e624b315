#pragma once
// The run driver: equilibrate, then sample at fixed plate phases, then write the run directory.
#include <stdexcept>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/cluster_observer.hpp"
#include "core/layer_observer.hpp"
#include "core/observers.hpp"
#include "core/scene.hpp"

namespace shaker {

struct RunOptions {
  std::string out_dir;                 // empty: write nothing
  bool quiet = false;                  // no progress line
  double progress_every_seconds = 30;  // off a terminal: a plain progress line this often (0: none)
  bool extendable = false;             // leave kExtendFile at the end (single runs; not sweep points)
  double snapshot_every_cycles = 0;    // 0: only final.xyz
  bool trajectory = false;             // snapshots as frames of one multi-frame DIR/trajectory.xyz
  bool trace_positions = false;        // positions.csv: x, y of every sphere once per averaged cycle (Fig. 1)
  double checkpoint_every_cycles = 0;  // 0: checkpoint only when stopped by a signal
  std::string command_line;
};

struct RunSummary {
  Estimate T_H, T_V, kurtosis;
  Estimate with_plate, slow, hexagonal, gas_vertical_energy;  // see layer_observer.hpp
  Estimate with_plate_susceptibility;                         // N var(P_0 a cycle) over the averaged cycles
  // From displacements over windows (cluster_observer.hpp): immobile, the largest cluster's share, the share
  // in clusters, clusters per window, and the persistence of immobility from one window to the next.
  Estimate immobile, largest_cluster, in_clusters, clusters, immobile_persistence, immobile_with_plate;
  Estimate cluster_psi6, outside_psi6, cluster_area_fraction;  // local order inside clusters and out
  int cluster_windows = 0;
  std::vector<MsdPoint> msd;          // horizontal, from the averaging window's start, once a cycle
  std::vector<double> cluster_sizes;  // clusters of each size summed over the windows
  double single_ball_energy = 0;      // E_1, m^2/s^2
  Histogram vx_histogram, vz_histogram;
  double gamma = 0;       // Gamma at the middle of the averaging window
  double max_height = 0;  // m, highest sphere centre seen in any sample
  double wall_seconds = 0;
  double simulated_seconds = 0;
  Counters counters;
  Measures diagnostics, law;  // the backend's, at the end (core/backend.hpp)
  int samples = 0;
};

// Runs to the end; with out_dir, writes the run directory (summary.json last) and, every
// checkpoint_every_cycles and when a stop was requested, out_dir/checkpoint.bin (removed at the end).
// A requested stop ends the run with RunInterrupted after the checkpoint is written.
RunSummary run_scene(Backend& backend, const Scene& scene, const RunOptions& options);

// In a run directory: the checkpoint of an unfinished run, and the final state of a finished one (every
// accumulator too), from which `shaker resume DIR --more-cycles C` extends it as if it had been asked for C
// more averaged cycles from the start. Written by `run` and `resume` (RunOptions::extendable), not by the
// points of sweeps, where it would multiply the disk a sweep needs, nor by runs that trace positions.
inline constexpr const char* kCheckpointFile = "checkpoint.bin";
inline constexpr const char* kExtendFile = "extend.bin";

class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// Called from a signal handler: the run stops at the end of the current sample slot, after a checkpoint.
void request_stop(int signal_number);
int stop_signal();

struct CheckpointHeader {
  std::string backend, command_line;
  RunOptions options;                        // out_dir and quiet are the resumer's
  std::vector<std::string> scene_overrides;  // the scene's keys as KEY=VALUE
  double start_time = 0;                     // the initial state's time, s (the backend is built at it)
};
// Reads and checks the header of a checkpoint (format and revision); the rest goes to resume_scene.
CheckpointHeader read_checkpoint_header(ArchiveReader& archive);
// Continues a checkpointed run: `backend` freshly built for `scene`, then overwritten from the archive.
RunSummary resume_scene(Backend& backend, const Scene& scene, const RunOptions& options, ArchiveReader& rest);

}  // namespace shaker
