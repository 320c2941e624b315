#pragma once
// What happens at an event: instantaneous collisions of equal rough spheres (mass m, I = q m R^2, q = 2/5)
// with normal restitution e and tangential restitution beta (beta = -1 smooth, +1 perfectly rough), and of a
// sphere with the infinitely heavy, non-rotating plate. Both conserve linear momentum (pair) and angular
// momentum about the contact point; the slip u of the contact point becomes
//     u_n' = -e u_n,   u_t' = -beta u_t.
#include <Eigen/Core>

namespace shaker {

struct SphereVelocity {
  Eigen::Vector3d v, w;
};

constexpr double kInertiaFactor = 0.4;  // I / (m R^2) of a solid sphere

// n points from sphere a to sphere b, |n| = 1.
void collide_pair(SphereVelocity& a, SphereVelocity& b, const Eigen::Vector3d& n, double R, double e,
                  double beta);
// The plate below the sphere moves vertically at plate_velocity.
void collide_plate(SphereVelocity& s, double plate_velocity, double R, double e, double beta);

}  // namespace shaker
