#pragma once
// What the layer's time averages are made of. Each backend integrates these exactly over its own dynamics
// (event-driven: the parabolic flights in closed form; soft: the midpoint sum over its steps), so that T_H,
// T_V, the kurtosis, P_0 and the gas energy are averages over time, not over a few fixed plate phases, which
// alias a layer that moves in step with the plate.
#include <array>
#include <cstddef>
#include <vector>

#include "core/scene.hpp"

namespace shaker {

// Integrals over time of sums over spheres, since the backend started. A new one is a field here and its
// line in `fields` (which checkpoints, differences and sums go through), then each backend's integration.
struct KineticIntegrals {
  double horizontal_square = 0;    // of vx^2 + vy^2, m^2/s
  double vertical_square = 0;      // of vz^2, m^2/s
  double horizontal_fourth = 0;    // of vx^4 + vy^4, m^4/s^3
  double with_plate_time = 0;      // of the number of spheres moving with the plate, s
  double gas_vertical_square = 0;  // of vz^2 over the spheres not moving with the plate, m^2/s

  using Field = double KineticIntegrals::*;
  static constexpr std::array<Field, 5> fields{
      &KineticIntegrals::horizontal_square, &KineticIntegrals::vertical_square,
      &KineticIntegrals::horizontal_fourth, &KineticIntegrals::with_plate_time,
      &KineticIntegrals::gas_vertical_square};

  KineticIntegrals operator-(const KineticIntegrals& o) const {
    KineticIntegrals d;
    for (Field f : fields) d.*f = this->*f - o.*f;
    return d;
  }
  KineticIntegrals& operator+=(const KineticIntegrals& o) {
    for (Field f : fields) this->*f += o.*f;
    return *this;
  }
  // In `fields` order, as checkpoints hold them.
  std::vector<double> values() const {
    std::vector<double> v;
    for (Field f : fields) v.push_back(this->*f);
    return v;
  }
  // From values(); false when the count is wrong.
  bool assign(const std::vector<double>& v) {
    if (v.size() != fields.size()) return false;
    for (std::size_t k = 0; k < fields.size(); ++k) this->*fields[k] = v[k];
    return true;
  }
};

// "Moving with the plate" (P_0 in the paper's Fig. 6): by default the centre within 0.05 R of touching and
// the vertical velocity within 5% of g T / 2 (the speed scale of a ball on the period-one orbit) of the
// plate's (the keys with_plate_gap and with_plate_speed). The event-driven backend
// counts the spheres resting on it.
struct WithPlateTest {
  double gap_limit, speed_limit;
  static WithPlateTest of(const Scene& s) {
    const double period = 1.0 / s.nu;
    return {s.with_plate_gap * s.R, s.with_plate_speed * s.g * period / 2};
  }
  // gap = z - z_p - R; relative = vz - v_p.
  bool operator()(double gap, double relative) const {
    return gap < gap_limit && (relative < speed_limit && relative > -speed_limit);
  }
};

}  // namespace shaker
