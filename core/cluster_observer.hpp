#pragma once
// The paper's immobile clusters, from displacements rather than speeds (docs/MODEL.md argues the numbers):
//  - immobile: over a window of `immobile_window_cycles` cycles, a sphere's horizontal displacement
//    (periodic images unwrapped) never exceeds `immobile_displacement` R from where the window found it;
//  - a cluster: immobile spheres joined by horizontal centre distances below (1 + 5%) 2R, found by
//    union-find over a cell grid (O(N) a window), counted from kMinClusterSize spheres (one sphere and
//    its hexagonal shell);
//  - persistence: of the spheres immobile over one window, the fraction immobile over the next; a
//    sphere's immobility then lasts W / (1 - persistence) on average, if its windows are independent;
//  - the share of the layer immobile and moving with the plate at the window's end (against P_0: whether
//    the immobile spheres ride the plate or bounce);
//  - the local order of the cluster members against the other spheres: |psi_6| over the horizontal
//    neighbours within 2.5 R (as the layer's hexagonal fraction counts them), and the members' local area
//    fraction, pi / (2 sqrt 3) (2R / d)^2 with d their mean bond length (exact on a hexagonal lattice);
//  - the horizontal mean squared displacement from the averaging window's first sample, once a cycle.
// Every state sample of the averaging window goes to sample(), in time order.
#include <cmath>
#include <vector>

#include "core/archive.hpp"
#include "core/cell_grid.hpp"
#include "core/observers.hpp"
#include "core/scene.hpp"
#include "core/state.hpp"

namespace shaker {

inline constexpr int kMinClusterSize = 7;
inline constexpr double kClusterContactTolerance = 0.05;

struct MsdPoint {
  double lag_s = 0, msd_m2 = 0, error_m2 = 0;  // error: the spread over spheres / sqrt(N)
};

class ClusterObserver {
 public:
  explicit ClusterObserver(const Scene& scene);
  // on_plate: each sphere moving with the plate at this sample (core/time_averages.hpp's test).
  void sample(const State& state, bool cycle_start, const std::vector<unsigned char>& on_plate);

  Estimate immobile_fraction() const { return block_average(immobile_, 10); }
  Estimate largest_cluster_fraction() const { return block_average(largest_, 10); }
  Estimate cluster_fraction() const { return block_average(in_clusters_, 10); }  // in clusters
  Estimate cluster_count() const { return block_average(clusters_, 10); }
  // NaN (null in summary.json) when no window had an immobile sphere to persist.
  // Immobile over the window and with the plate at its end: the cross of immobility and P_0.
  Estimate immobile_with_plate_fraction() const { return block_average(immobile_with_plate_, 10); }
  Estimate persistence() const {
    return persistence_.empty() ? Estimate{NAN, NAN} : block_average(persistence_, 10);
  }
  // Over the windows that had a cluster (NaN without one): mean |psi_6| of members and of the others, and
  // the members' local area fraction (against the layer's rho).
  Estimate cluster_psi6() const { return over_windows(psi6_in_); }
  Estimate outside_psi6() const { return over_windows(psi6_out_); }
  Estimate cluster_area_fraction() const { return over_windows(area_in_); }
  int windows() const { return static_cast<int>(immobile_.size()); }
  const std::vector<MsdPoint>& msd() const { return msd_; }
  // Clusters of each size (index = spheres) summed over the windows; sizes below kMinClusterSize are 0.
  const std::vector<double>& size_counts() const { return size_counts_; }
  // The last window's cluster sizes, largest first.
  const std::vector<int>& last_cluster_sizes() const { return last_sizes_; }
  // The last window's verdict on each sphere (empty before a window closed); not checkpointed.
  enum Membership : unsigned char { kMobile = 0, kImmobile = 1, kInCluster = 2 };
  const std::vector<unsigned char>& last_membership() const { return membership_; }

  void save(ArchiveWriter& a) const;
  void load(ArchiveReader& a);

 private:
  void close_window(const State& s, const std::vector<unsigned char>& on_plate);
  void local_order(const State& s);  // of the window's clusters, after count_ holds their sizes
  static Estimate over_windows(const std::vector<double>& v) {
    return v.empty() ? Estimate{NAN, NAN} : block_average(v, 10);
  }
  int root(int i);
  double R_, box_, reach2_, limit2_;
  int samples_per_window_;
  CellGrid grid_;
  int in_window_ = 0;
  double origin_time_ = 0;
  // Unwrapped positions (the wrapped ones are the state's), where the window and the run started, m.
  std::vector<double> ux_, uy_, ref_x_, ref_y_, origin_x_, origin_y_;
  std::vector<float> max_d2_;                // m^2, the window's largest squared displacement
  std::vector<unsigned char> was_immobile_;  // the previous window's verdicts; empty before it
  std::vector<unsigned char> is_immobile_;   // this window's (scratch)
  std::vector<int> parent_, count_, last_sizes_;
  std::vector<unsigned char> membership_;
  std::vector<double> immobile_, largest_, in_clusters_, clusters_, persistence_, size_counts_;
  std::vector<double> immobile_with_plate_, psi6_in_, psi6_out_, area_in_;
  std::vector<MsdPoint> msd_;
};

}  // namespace shaker
