#pragma once
// What happens at an event: instantaneous collisions of equal rough spheres (mass m, I = q m R^2, q = 2/5)
// with normal restitution e and tangential restitution beta (beta = -1 smooth, +1 perfectly rough), and of a
// sphere with the infinitely heavy, non-rotating plate. Both conserve linear momentum (pair) and angular
// momentum about the contact point; the slip u of the contact point becomes
//     u_n' = -e u_n,   u_t' = -beta u_t.
// With a Coulomb coefficient mu (Walton's rule) the tangential impulse is at most mu times the normal one:
// a contact inside the cone sticks (u_t' = -beta u_t), one outside slides with |J_t| = mu |J_n|.
#include <Eigen/Core>
#include <limits>

namespace shaker {

struct SphereVelocity {
  Eigen::Vector3d v, w;
};

constexpr double kInertiaFactor = 0.4;  // I / (m R^2) of a solid sphere

// Kinetic energy per unit mass, translation and spin: (v^2 + q R^2 w^2) / 2.
inline double kinetic_energy(const SphereVelocity& s, double R) {
  return 0.5 * (s.v.squaredNorm() + kInertiaFactor * R * R * s.w.squaredNorm());
}

constexpr double kNoCoulombLimit = std::numeric_limits<double>::infinity();

// The tangential restitution a collision gets under Walton's rule: beta inside the Coulomb cone, else the
// largest that keeps |J_t| <= mu |J_n|. normal_speed = |u_n|, slip_speed = |u_t| before the collision. The
// same for a pair and the plate: both share the impulse between slip and spin in the ratio 1 : 1/q.
double coulomb_restitution(double beta, double e, double mu, double normal_speed, double slip_speed);

// n points from sphere a to sphere b, |n| = 1.
void collide_pair(SphereVelocity& a, SphereVelocity& b, const Eigen::Vector3d& n, double R, double e,
                  double beta, double mu = kNoCoulombLimit);
// The plate below the sphere moves vertically at plate_velocity.
void collide_plate(SphereVelocity& s, double plate_velocity, double R, double e, double beta,
                   double mu = kNoCoulombLimit);

}  // namespace shaker
