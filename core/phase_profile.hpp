#pragma once
// The layer against plate phase: for each of the K sample slots of a cycle, T_H, T_V and P_0 averaged over
// the slot (from the backend's exact integrals), and T_H, T_V of the state at the slot's first phase (the
// stroboscopic value the run's averages used before they became time averages). Below Gamma_c the gas bounces
// in step with the plate, and T_V against phase shows it. Written as phase_resolved.csv.
#include <ostream>
#include <vector>

#include "core/archive.hpp"
#include "core/state.hpp"
#include "core/time_averages.hpp"

namespace shaker {

class PhaseProfile {
 public:
  explicit PhaseProfile(int slots);
  void add_interval(int slot, const KineticIntegrals& interval, double duration, int n);
  // The state at the start of slot `slot`.
  void add_strobe(int slot, const State& state);
  void write_csv(std::ostream& out) const;
  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);

 private:
  int slots_;
  // Per slot: sphere-seconds and the integrals; stroboscopic sums and sphere counts.
  std::vector<double> sphere_seconds_, horizontal_, vertical_, with_plate_;
  std::vector<double> strobe_count_, strobe_horizontal_, strobe_vertical_;
};

}  // namespace shaker
