#include "eventdriven/collision_rules.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace shaker {

double coulomb_restitution(double beta, double e, double mu, double normal_speed, double slip_speed) {
  // |J_t| = (1 + beta) q/(1+q) |u_t| (per unit mass, halved for a pair like J_n = (1 + e) |u_n|).
  if (!(mu < kNoCoulombLimit) || !(slip_speed > 0)) return beta;
  const double q = kInertiaFactor;
  return std::min(beta, -1 + mu * (1 + e) * (1 + q) / q * normal_speed / slip_speed);
}

void collide_pair(SphereVelocity& a, SphereVelocity& b, const Eigen::Vector3d& n, double R, double e,
                  double beta, double mu) {
  const double q = kInertiaFactor;
  Eigen::Vector3d u = a.v - b.v + R * (a.w + b.w).cross(n);
  double un = u.dot(n);
  Eigen::Vector3d ut = u - un * n;
  beta = coulomb_restitution(beta, e, mu, std::abs(un), ut.norm());
  // Impulse on a per unit mass: the normal part reverses u_n by (1+e), the tangential part scales u_t by
  // -beta given the spin it also drives (both spheres turn the same way, hence the 1/(1+q) share).
  Eigen::Vector3d J = -0.5 * (1 + e) * un * n - 0.5 * (1 + beta) * q / (1 + q) * ut;
  a.v += J;
  b.v -= J;
  if (beta != -1) {
    Eigen::Vector3d dw = n.cross(J) / (q * R);  // R n x (m J) / (q m R^2)
    a.w += dw;
    b.w += dw;
  }
}

void collide_plate(SphereVelocity& s, double plate_velocity, double R, double e, double beta, double mu) {
  const double q = kInertiaFactor;
  const Eigen::Vector3d n(0, 0, -1);  // from the sphere to the plate
  Eigen::Vector3d u = s.v - Eigen::Vector3d(0, 0, plate_velocity) + R * s.w.cross(n);
  double un = u.dot(n);
  Eigen::Vector3d ut = u - un * n;
  beta = coulomb_restitution(beta, e, mu, std::abs(un), ut.norm());
  Eigen::Vector3d J = -(1 + e) * un * n - (1 + beta) * q / (1 + q) * ut;
  s.v += J;
  if (beta != -1) s.w += n.cross(J) / (q * R);
}

}  // namespace shaker
