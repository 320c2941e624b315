#pragma once
// What the soft engine asks of a contact law, and the physics a scene switches on, as types.
//
// A law is a type L (linear_spring_dashpot.hpp is the example) with
//   L::Parameters                       its constants, from a scene: L::Parameters::of(scene);
//                                       parameters.tangential(): whether it has a tangential force
//   L::Pair<Model>                      the pair force: Pair::in_cell(parameters, half_step, reach),
//                                       may_touch(d2), operator() -> PairContactForce
//   L::Plate<Model>                     the plate's force: Plate{parameters, half_step}, operator() ->
//                                       PlateContactForce
//   L::applies(scene)                   whether the scene asks for this law
// and registers in contact_laws.hpp. Its closed forms (restitution, contact time) and the test that
// integrates the evaluators through a collision against them come with it.
//
// Every force is per unit mass of one sphere and is the average over the integrator's cell [t - h/2, t + h/2]
// (half_step = h/2; 0 gives the pointwise law), so that contact onset and end stay second order.
#include <cmath>

namespace shaker {

// The engine's instance: the law and the physics the scene uses, chosen once at construction, so that the
// hot loops carry no branch for what is switched off.
template <class Law, bool kRotation, bool kPlate, bool kClip, bool kSpinSlip, bool kCoulomb>
struct SoftModel {
  using law = Law;
  static constexpr bool rotation = kRotation;   // a tangential force, hence spins
  static constexpr bool plate = kPlate;         // the vibrated plate
  static constexpr bool clip = kClip;           // the normal force never attractive
  static constexpr bool spin_slip = kSpinSlip;  // the spins in the contact point's slip
  static constexpr bool coulomb = kCoulomb;     // the tangential force capped at mu |F_n|
  using Pair = typename Law::template Pair<SoftModel>;
  using Plate = typename Law::template Plate<SoftModel>;
};

// Force on sphere i per unit mass (on j it is the opposite) and the angular acceleration both spheres get;
// overlap = 2R - distance.
struct PairContactForce {
  double fx, fy, fz, tx, ty, tz, overlap;
};

// The plate's force on a sphere per unit mass, zero when apart; gravity is the caller's.
struct PlateContactForce {
  double fx, fy, fz, bx, by;
  double overlap;  // R - height; positive when touching
  bool touching;   // overlap > 0
};

// The factor that brings a tangential force of squared size ft2 onto the Coulomb cone mu |fn|: 1 inside.
// Branch-free for the vectorised plate loop (the division is discarded where the select keeps 1).
inline double coulomb_scale(double ft2, double fn, double mu) {
  const double cap = mu * std::abs(fn);
  return ft2 > cap * cap ? cap / std::sqrt(ft2) : 1.0;
}

}  // namespace shaker
