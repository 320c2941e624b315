#pragma once
// Analytic facts of the viscoelastic Hertz law (Kuwabara and Kono; Brilliantov, Spahn, Hertzsch and Poeschel
// 1996), for a pair and for a sphere on the plate. Per unit mass of one sphere, as the linear law:
//     F/m = K (delta^{3/2} + (3/2) A delta^{1/2} d(delta)/dt),   K in s^-2 m^-1/2, A in s,
// so that the overlap obeys delta'' = -kappa (delta^{3/2} + (3/2) A delta^{1/2} delta') with kappa = 2K for
// a pair (reduced mass m/2) and kappa = K on the plate.
//
// Scaling delta by (v^2/kappa)^{2/5} and t by tau = kappa^{-2/5} v^{-1/5} leaves one number, a = A / tau:
//     x'' = -(x^{3/2} + (3/2) a x^{1/2} x'),  x(0) = 0, x'(0) = 1.
// The restitution is a function of a alone and the contact duration is tau times one, so e -> 1 as v -> 0
// (where clusters form) while the linear law's e is the same at every speed. Two closed forms:
//     elastic (a = 0): t_c = 2 (5/4)^{2/5} sqrt(pi) Gamma(7/5) / Gamma(9/10) tau = 3.21807 tau,
//                      delta_max = (5/4)^{2/5} (v^2/kappa)^{2/5};
//     first order in a: 1 - e = C1 a, C1 = 3 (5/4)^{3/5} (2/5) B(3/5, 3/2) = 1.73017 (the elastic collision's
//                      dissipation; Schwager and Poeschel's 1.15344 for their damping written as A not 3A/2).
// Clipped (the force never attractive) the contact ends where x + (3/2) a x' = 0, after which the spheres
// coast apart while still overlapping; unclipped it ends at x = 0.
#include "core/spring_dashpot.hpp"

namespace shaker {

// One collision of the scaled law, by a tight GSL integration (rk8pd, tolerance 1e-13, the end bisected).
struct HertzCollision {
  double restitution;       // e = outgoing / incoming normal speed
  double contact_duration;  // until the overlap ends, in tau
  double force_zero_time;   // until the force vanishes (== contact_duration unclipped), in tau
  double max_overlap;       // in (v^2/kappa)^{2/5}
};
HertzCollision scaled_hertz_collision(double a, bool clipped);

// The closed forms above.
constexpr double kHertzElasticDuration = 3.218065459719045;     // t_c / tau at a = 0
constexpr double kHertzElasticMaxOverlap = 1.0933620739432781;  // (5/4)^{2/5}
constexpr double kHertzFirstOrderLoss = 1.7301732871429327;     // (1 - e) / a as a -> 0

struct HertzLaw {
  double kappa;  // 2K (pair) or K (plate), s^-2 m^-1/2
  double A;      // damping time, s
  bool clipped;

  double time_scale(double v) const;     // tau at impact speed v, s
  double overlap_scale(double v) const;  // (v^2/kappa)^{2/5}, m
  // The collision at impact speed v (m/s), in SI units: e, t_c and t_f in s, max overlap in m.
  HertzCollision at(double v) const;
};

HertzLaw hertz_law(double stiffness, double damping, bool clipped, ContactGeometry geometry);
// The scene's (hertz_K, hertz_A, clip_normal_force).
HertzLaw hertz_law(const Scene& scene, ContactGeometry geometry);
// The law's stiffness per unit mass d(F/m)/d(delta) = (3/2) hertz_K delta^{1/2} at the deepest overlap
// expected: a sphere meeting the plate at hertz_speed. The step's stability limit takes it for the linear
// law's Y.
double hertz_stiffest_rate(const Scene& scene);

// The stiffness K and damping A that give restitution e and contact duration t_c (s) at impact speed v (m/s)
// in the geometry: a from e by bisection (e falls monotonically with a), then tau = t_c / (t_c / tau)(a).
struct HertzConstants {
  double stiffness, damping;
};
HertzConstants hertz_matching(double e, double t_c, double v, bool clipped, ContactGeometry geometry);

}  // namespace shaker
