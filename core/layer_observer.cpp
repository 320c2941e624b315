#include "core/layer_observer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/bond_order.hpp"

namespace shaker {

LayerObserver::LayerObserver(const Scene& s, int expected_samples)
    : R_(s.R), with_plate_test_(WithPlateTest::of(s)), grid_(s.box_side(), 2.5 * s.R), clusters_(s) {
  const double omega = s.omega();
  e1_ = std::pow(std::numbers::pi * s.g / omega, 2) / 6;
  slow_speed_ = 0.05 * std::sqrt(2 * e1_);
  for (auto* v : {&with_plate_, &slow_, &hexagonal_, &gas_energy_, &gas_time_}) v->reserve(expected_samples);
}

void LayerObserver::add_interval(const KineticIntegrals& d, double duration, int n) {
  const double sphere_seconds = n * duration;
  with_plate_.push_back(std::min(1.0, d.with_plate_time / sphere_seconds));  // sums of segments round
  gas_energy_.push_back(0.5 * d.gas_vertical_square);
  // Rounding of the difference is no gas.
  const double gas_time = sphere_seconds - d.with_plate_time;
  gas_time_.push_back(gas_time > 1e-9 * sphere_seconds ? gas_time : 0.0);
}

LayerSample LayerObserver::sample(const State& s, double zp, double vp, bool with_order) {
  const int n = s.size();
  LayerSample out;
  // Without branches (at Gamma = 2 whether a sphere moves with the plate is a coin toss for the predictor);
  // a sphere on the plate adds +0.0 to the gas energy, which leaves the in-order sum unchanged.
  double gas_energy = 0, with_plate = 0, slow = 0;
  int gas = 0;
  const double slow2 = slow_speed_ * slow_speed_;
  const double *z = s.z.data(), *vx = s.vx.data(), *vy = s.vy.data(), *vz = s.vz.data();
  on_plate_.resize(n);
  for (int i = 0; i < n; ++i) {
    const bool on_plate = with_plate_test_(z[i] - R_ - zp, vz[i] - vp);
    on_plate_[i] = on_plate;
    with_plate += on_plate ? 1.0 : 0.0;
    gas_energy += on_plate ? 0.0 : 0.5 * vz[i] * vz[i];
    gas += !on_plate;
    slow += vx[i] * vx[i] + vy[i] * vy[i] < slow2 ? 1.0 : 0.0;
  }
  out.with_plate = with_plate, out.slow = slow;
  if (with_order) {
    // Cell by cell: the 3x3 block's positions are gathered once into a contiguous buffer, in the order
    // for_each_in_block visits them, and every sphere of the cell walks it. Each sphere's bonds are summed in
    // the same order as a walk per sphere would, so psi_6 is the same number.
    grid_.bin(s.x.data(), s.y.data(), n);
    const double reach2 = 6.25 * R_ * R_, half = 0.5 * s.box;
    const std::vector<int>& order = grid_.order();
    for (int c = 0; c < grid_.cell_count(); ++c) {
      if (grid_.start(c) == grid_.start(c + 1)) continue;
      block_x_.clear(), block_y_.clear(), block_id_.clear();
      grid_.for_each_in_block(
          c, [&](int j) { block_x_.push_back(s.x[j]), block_y_.push_back(s.y[j]), block_id_.push_back(j); });
      const int m = static_cast<int>(block_id_.size());
      for (int p = grid_.start(c); p < grid_.start(c + 1); ++p) {
        const int i = order[p];
        const double xi = s.x[i], yi = s.y[i];
        double psi_re = 0, psi_im = 0;
        int bonds = 0;
        for (int k = 0; k < m; ++k) {
          if (block_id_[k] == i) continue;
          // minimum_image only where it can change something (its division and rounding cost).
          double dx = block_x_[k] - xi, dy = block_y_[k] - yi;
          if (std::abs(dx) > half) dx = minimum_image(dx, s.box);
          if (std::abs(dy) > half) dy = minimum_image(dy, s.box);
          const double r2 = dx * dx + dy * dy;
          if (r2 >= reach2) continue;
          ++bonds;
          add_psi6_bond(dx, dy, r2, psi_re, psi_im);
        }
        if (bonds >= 4 && std::hypot(psi_re, psi_im) / bonds > 0.7) out.hexagonal += 1;
      }
    }
  }
  out.with_plate /= n, out.slow /= n, out.hexagonal /= n;
  out.gas_vertical_energy = gas > 0 ? gas_energy / gas : 0;
  slow_.push_back(out.slow);
  clusters_.sample(s, with_order, on_plate_);
  if (with_order) hexagonal_.push_back(out.hexagonal);
  return out;
}

}  // namespace shaker
