#pragma once
// What a run directory holds besides its checkpoint: observables.csv (grown cycle by cycle while the run
// goes, written whole at its end), histograms.csv, phase_resolved.csv, final.xyz and, last, summary.json; and
// the multi-frame snapshot file. The run loop (core/run.cpp) decides when; this room decides what.
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/drive.hpp"
#include "core/observers.hpp"
#include "core/phase_profile.hpp"
#include "core/run.hpp"
#include "core/scene.hpp"

namespace shaker {

// One row of observables.csv.
struct CycleRow {
  double cycle, time, gamma, t_h, t_v, kurtosis, with_plate, z_max;
  bool averaging;
};
void write_observables_header(std::ostream& out);
void write_observables_row(std::ostream& out, const CycleRow& row);

// A snapshot's cycle (from the scene's start) and the plate's height, for viewers and readers.
std::string frame_comment(const Drive& drive, double nu, double t);

// The multi-frame snapshot file, holding exactly its first `frames` frames of n spheres (a resumed run drops
// those written after its checkpoint, which it writes again), open for appending.
std::ofstream open_trajectory(const std::string& path, long frames, int n);

// A finished run's files; summary.json last, since its presence marks a complete run directory.
void write_outputs(const std::string& dir, Backend& backend, const Scene& scene, const RunSummary& r,
                   const VelocityObserver& obs, const PhaseProfile& phases, const std::vector<CycleRow>& rows,
                   const RunOptions& options);

}  // namespace shaker
