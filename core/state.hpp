#pragma once
// Particle state as structure-of-arrays: each component contiguous, allocated once.
#include <Eigen/Core>

namespace shaker {

struct State {
  Eigen::ArrayXd x, y, z;     // m; x, y in [0, box)
  Eigen::ArrayXd vx, vy, vz;  // m/s
  Eigen::ArrayXd wx, wy, wz;  // rad/s
  double time = 0;            // s
  double box = 0;             // m, periodic side L of the square cell
  double radius = 0;          // m

  int size() const { return static_cast<int>(x.size()); }
  void resize(int n) {
    for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz}) a->setZero(n);
  }
  bool operator==(const State& o) const {
    return time == o.time && box == o.box && radius == o.radius && (x == o.x).all() && (y == o.y).all() &&
           (z == o.z).all() && (vx == o.vx).all() && (vy == o.vy).all() && (vz == o.vz).all() &&
           (wx == o.wx).all() && (wy == o.wy).all() && (wz == o.wz).all();
  }
};

}  // namespace shaker
