#include "core/layer_observer.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace shaker {

LayerObserver::LayerObserver(const Scene& s, int expected_samples)
    : R_(s.R), with_plate_test_(WithPlateTest::of(s)), grid_(s.box_side(), 2.5 * s.R) {
  const double omega = s.omega();
  e1_ = std::pow(std::numbers::pi * s.g / omega, 2) / 6;
  immobile_speed_ = 0.05 * std::sqrt(2 * e1_);
  for (auto* v : {&with_plate_, &immobile_, &hexagonal_, &gas_energy_, &gas_time_})
    v->reserve(expected_samples);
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
  double gas_energy = 0;
  int gas = 0;
  for (int i = 0; i < n; ++i) {
    bool on_plate = with_plate_test_(s.z[i] - R_ - zp, s.vz[i] - vp);
    if (on_plate)
      out.with_plate += 1;
    else
      gas_energy += 0.5 * s.vz[i] * s.vz[i], ++gas;
    if (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] < immobile_speed_ * immobile_speed_) out.immobile += 1;
  }
  if (with_order) {
    grid_.bin(s.x.data(), s.y.data(), n);
    const double reach2 = 6.25 * R_ * R_;
    for (int i = 0; i < n; ++i) {
      std::complex<double> psi = 0;
      int bonds = 0;
      grid_.for_each_in_block(grid_.cell_of_particle()[i], [&](int j) {
        if (j == i) return;
        double dx = minimum_image(s.x[j] - s.x[i], s.box), dy = minimum_image(s.y[j] - s.y[i], s.box);
        if (dx * dx + dy * dy < reach2) psi += std::polar(1.0, 6 * std::atan2(dy, dx)), ++bonds;
      });
      if (bonds >= 4 && std::abs(psi) / bonds > 0.7) out.hexagonal += 1;
    }
  }
  out.with_plate /= n, out.immobile /= n, out.hexagonal /= n;
  out.gas_vertical_energy = gas > 0 ? gas_energy / gas : 0;
  immobile_.push_back(out.immobile);
  if (with_order) hexagonal_.push_back(out.hexagonal);
  return out;
}

}  // namespace shaker
