#pragma once
// What the paper reads off the layer below Gamma_c:
//  - moving with the plate (core/time_averages.hpp, WithPlateTest): its fraction is P_0 in the sense of the
//    paper's Fig. 6 caption; 1 - P_0 is the gas fraction of the paper's text. A time average, from the
//    backend's integrals over each sample interval.
//  - the gas spheres' mean vertical kinetic energy per unit mass <vz^2>/2, to compare with E_1: the time
//    integral of vz^2 over the spheres not moving with the plate over the time they spend so. Exact too.
//  - slow: horizontal speed below 5% of sqrt(2 E_1), E_1 = (1/6)(pi g / omega)^2; per state sample. A cold
//    gas is slow too: immobility and clusters are core/cluster_observer's, from displacements.
//  - hexagonal: bond order |psi_6| > 0.7 over at least 4 horizontal neighbours within 2.5 R; per sample.
// sample() also returns the with-plate fraction and the gas energy of that one state (tests use them).
#include <vector>

#include "core/cell_grid.hpp"
#include "core/cluster_observer.hpp"
#include "core/observers.hpp"
#include "core/scene.hpp"
#include "core/state.hpp"
#include "core/time_averages.hpp"

namespace shaker {

struct LayerSample {
  double with_plate = 0, slow = 0, hexagonal = 0, gas_vertical_energy = 0;
};

class LayerObserver {
 public:
  explicit LayerObserver(const Scene& scene, int expected_samples = 0);
  // with_order: also compute the bond order (a neighbour search; the run driver asks once per cycle, at the
  // cycle's first sample, where the clusters' mean squared displacement is taken too).
  LayerSample sample(const State& state, double plate_height, double plate_velocity, bool with_order = true);
  // The integrals of n spheres over one sample interval of `duration` seconds.
  void add_interval(const KineticIntegrals& interval, double duration, int n);
  Estimate with_plate_fraction() const { return block_average(with_plate_, 10); }
  Estimate slow_fraction() const { return block_average(slow_, 10); }
  Estimate hexagonal_fraction() const { return block_average(hexagonal_, 10); }  // over ordered samples
  // Over the time spheres spent in the gas.
  Estimate gas_vertical_energy() const { return ratio_average(gas_energy_, gas_time_, 10); }
  // The first-excited-state energy of a single ball, E_1 = (1/6)(pi g / omega)^2, m^2/s^2.
  double single_ball_energy() const { return e1_; }
  // The horizontal speed below which a sphere counts as slow, m/s.
  double slow_speed() const { return slow_speed_; }
  const ClusterObserver& clusters() const { return clusters_; }
  void save(ArchiveWriter& a) const {
    a.put("layer.with_plate", with_plate_), a.put("layer.slow", slow_);
    a.put("layer.hexagonal", hexagonal_), a.put("layer.gas_energy", gas_energy_);
    a.put("layer.gas_time", gas_time_);
    clusters_.save(a);
  }
  void load(ArchiveReader& a) {
    a.get("layer.with_plate", with_plate_), a.get("layer.slow", slow_);
    a.get("layer.hexagonal", hexagonal_), a.get("layer.gas_energy", gas_energy_);
    a.get("layer.gas_time", gas_time_);
    if (gas_time_.size() != gas_energy_.size() || with_plate_.size() != gas_time_.size())
      a.fail("layer observer fields disagree");
    clusters_.load(a);
  }

 private:
  double R_, slow_speed_, e1_;
  WithPlateTest with_plate_test_;
  CellGrid grid_;
  std::vector<double> block_x_, block_y_;  // the bond order's scratch: one 3x3 block of cells
  std::vector<int> block_id_;
  std::vector<double> with_plate_, slow_, hexagonal_;
  std::vector<unsigned char> on_plate_;  // this sample's verdicts (scratch)
  ClusterObserver clusters_;
  std::vector<double> gas_energy_, gas_time_;  // per interval: the integral of vz^2 / 2, sphere-seconds
};

}  // namespace shaker
