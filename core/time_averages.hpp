#pragma once
// What the layer's time averages are made of. Each backend integrates these exactly over its own dynamics
// (event-driven: the parabolic flights in closed form; soft: the midpoint sum over its steps), so that T_H,
// T_V, the kurtosis, P_0 and the gas energy are averages over time, not over a few fixed plate phases, which
// alias a layer that moves in step with the plate.
#include "core/scene.hpp"

namespace shaker {

// Integrals over time of sums over spheres, since the backend started.
struct KineticIntegrals {
  double horizontal_square = 0;    // of vx^2 + vy^2, m^2/s
  double vertical_square = 0;      // of vz^2, m^2/s
  double horizontal_fourth = 0;    // of vx^4 + vy^4, m^4/s^3
  double with_plate_time = 0;      // of the number of spheres moving with the plate, s
  double gas_vertical_square = 0;  // of vz^2 over the spheres not moving with the plate, m^2/s

  KineticIntegrals operator-(const KineticIntegrals& o) const {
    return {horizontal_square - o.horizontal_square, vertical_square - o.vertical_square,
            horizontal_fourth - o.horizontal_fourth, with_plate_time - o.with_plate_time,
            gas_vertical_square - o.gas_vertical_square};
  }
};

// "Moving with the plate" (P_0 in the paper's Fig. 6): by default the centre within 0.05 R of touching and
// the vertical velocity within 5% of g T / 2 (the speed scale of a ball on the period-one orbit) of the
// plate's (the keys with_plate_gap and with_plate_speed). The event-driven backend counts its resting spheres.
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
