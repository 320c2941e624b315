#include "core/layer_summary.hpp"

#include <cmath>

namespace shaker {

Estimate with_plate_susceptibility(const std::vector<CycleRow>& rows, int n) {
  std::vector<double> p;
  for (const CycleRow& row : rows)
    if (row.averaging) p.push_back(row.with_plate);
  auto chi = [&](size_t from, size_t to) {
    double mean = 0, var = 0;
    for (size_t k = from; k < to; ++k) mean += p[k];
    mean /= static_cast<double>(to - from);
    for (size_t k = from; k < to; ++k) var += (p[k] - mean) * (p[k] - mean);
    return n * var / static_cast<double>(to - from - 1);
  };
  if (p.size() < 10) return {p.size() > 1 ? chi(0, p.size()) : NAN, NAN};
  std::vector<double> blocks;
  const size_t len = p.size() / 5;
  for (size_t b = 0; b < 5; ++b) blocks.push_back(chi(b * len, (b + 1) * len));
  return {chi(0, p.size()), mean_and_standard_error(blocks).error};
}

void read_layer(const LayerObserver& layer, const std::vector<CycleRow>& rows, int n, RunSummary& r) {
  r.with_plate_susceptibility = with_plate_susceptibility(rows, n);
  r.with_plate = layer.with_plate_fraction();
  r.slow = layer.slow_fraction();
  r.hexagonal = layer.hexagonal_fraction();
  r.gas_vertical_energy = layer.gas_vertical_energy();
  r.single_ball_energy = layer.single_ball_energy();
  const ClusterObserver& c = layer.clusters();
  r.immobile = c.immobile_fraction();
  r.largest_cluster = c.largest_cluster_fraction();
  r.in_clusters = c.cluster_fraction();
  r.clusters = c.cluster_count();
  r.immobile_persistence = c.persistence();
  r.immobile_with_plate = c.immobile_with_plate_fraction();
  r.cluster_psi6 = c.cluster_psi6(), r.outside_psi6 = c.outside_psi6();
  r.cluster_area_fraction = c.cluster_area_fraction();
  r.cluster_windows = c.windows();
  r.msd = c.msd();
  r.cluster_sizes = c.size_counts();
}

}  // namespace shaker
