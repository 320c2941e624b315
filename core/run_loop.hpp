#pragma once
// The loop of a run, with everything it accumulates, so that a checkpoint can carry it. Internal to core/:
// core/run.hpp is the interface. The loop is in core/run.cpp, its checkpoint format in
// core/run_checkpoint.cpp, the sample watchdog in core/sample_watchdog.cpp, the files of a run directory in
// core/run_outputs.cpp.
#include <chrono>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "core/archive.hpp"
#include "core/backend.hpp"
#include "core/drive.hpp"
#include "core/layer_observer.hpp"
#include "core/live_file.hpp"
#include "core/observers.hpp"
#include "core/phase_profile.hpp"
#include "core/progress.hpp"
#include "core/run.hpp"
#include "core/run_outputs.hpp"
#include "core/scene.hpp"

namespace shaker {

// The files a run grows while it goes: the position trace, observables.csv's rows, the snapshot file.
struct RunFiles {
  LiveFile trace, live_rows;
  std::string trace_path;
  std::ofstream trajectory;
  long snapshot_every = 0;  // cycles between snapshots, 0 for none
};

struct RunLoop {
  const Scene& scene;
  Backend& backend;
  const RunOptions& options;
  Drive drive;
  int K;
  double period, t0;
  long eq_cycles, avg_cycles, total_cycles, next_cycle = 0;
  double wall_before = 0;
  VelocityObserver obs;
  LayerObserver layer;
  PhaseProfile phases;
  KineticIntegrals integrals_before;  // at the end of the last interval taken
  // The rate counters (work_rates) of a backend that had run before this run started: its rates are its own.
  Counters work_before;
  std::vector<CycleRow> rows;
  // A stop inside a cycle: the slot to go on from and what the cycle had gathered by then (a long cycle, as
  // at N = 10^6, takes many seconds: a signal is honoured at the next slot, not at the cycle's end).
  int next_slot = 0;
  // A stop inside slot next_slot (long slots, as at N = 10^7, take minutes): 1 before its state sample, 2
  // after it; 0 at the slot's start. The backend stands where it stopped, on its step grid.
  int slot_stage = 0;
  // Slots of more than 1e7 sphere-steps (about 0.1 s of soft work; N = 2000 holds 1e5) are advanced in
  // pieces that watch for a stop; shorter ones whole, which keeps their bits what they always were.
  bool long_slots = false;
  KineticIntegrals partial_cycle;
  double partial_zmax = -1e300;
  double initial_speed_bound = 0;
  std::chrono::steady_clock::time_point wall_start;
  // The run's progress line while run() goes, told after every slot and every long slot's piece (it prints
  // at its own pace): at N = 10^7 a cycle takes minutes.
  ProgressLine* progress = nullptr;
  double t_end = 0;

  RunLoop(Backend& b, const Scene& s, const RunOptions& o);
  RunSummary run();

  // core/run_checkpoint.cpp
  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);
  void checkpoint(const std::string& name = kCheckpointFile) const;
  // The finished run's state for resume --more-cycles, with the whole run's wall time, so that an
  // extension's rate counts every step it reports.
  void save_for_extension(double wall_seconds);

 private:
  void open_files(RunFiles& files) const;
  // One slot of cycle c from `stage` (slot_stage): its state sample, then the backend's exact integrals over
  // it, added to `cycle`. False when a stop came inside it (slot_stage says where).
  bool run_slot(long c, int k, int stage, KineticIntegrals& cycle, double& zmax, RunFiles& files);
  // The backend to `target`, for long slots in sixteenths of a slot (on its step grid) with the stop flag
  // checked between them; false when a stop came first.
  bool advance_watching(double slot_start, double target);
  // The end of cycle c: its row, its snapshot, a periodic checkpoint; false when a stop was requested.
  bool end_cycle(long c, const KineticIntegrals& cycle, double zmax, RunFiles& files);
  RunSummary summarize(RunFiles& files);
  std::string interrupted_message() const;
  // A stop between two slots of a cycle: checkpoint there (next_slot and the partial cycle set) and leave.
  [[noreturn]] void stop_here();
  void add_wall_time();
  void report_progress() const;
};

}  // namespace shaker
