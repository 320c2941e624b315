#pragma once
// Analytic facts of the linear spring-dashpot contact law (the paper's), for a pair and for a sphere on the
// plate. Lives in core/ because both backends use it: softsphere integrates the law, eventdriven's
// `match = soft` takes its restitution from here.
//
// Overlap delta of a pair (reduced mass m/2, forces Y m delta and gamma_n m d(delta)/dt on each sphere):
//     delta'' + 2 b delta' + w0^2 delta = 0,  pair: b = gamma_n,   w0^2 = 2 Y
//                                               wall: b = gamma_n/2, w0^2 = Y
// Unclipped (the paper's law as written) the contact ends when delta returns to 0:
//     t_c = pi / wd,  wd = sqrt(w0^2 - b^2),  e = exp(-b t_c).
// Clipped (normal force never attractive) the force vanishes first at
//     wd t_f = pi - atan2(2 b wd, w0^2 - 2 b^2),
//     e = exp(-b t_f) (cos wd t_f - b/wd sin wd t_f)
// after which the spheres separate at constant speed while still overlapping.
// Tangential viscous force F = -gamma_s m u on the contact-point slip u (spin included):
//     pair: du/dt = -7 gamma_s u,  wall: du/dt = -(7/2) gamma_s u   (I = 2/5 m R^2)
// so the slip after the contact is exp(-k gamma_s t_c) of the slip before, tangential restitution
// beta_t = -exp(-k gamma_s t_c) in the event-driven convention (u' = -beta_t u, beta_t = -1 smooth).
// With the translational reading (spin not in u) k = 2 for a pair and 1 for the wall.
#include "core/scene.hpp"

namespace shaker {

enum class ContactGeometry { pair, wall };

struct NormalLaw {
  double damping;       // b, s^-1
  double natural_freq;  // w0, rad/s
  bool clipped;
  double damped_freq() const;            // wd, rad/s; throws InputError when overdamped
  double restitution() const;            // e
  double force_zero_time() const;        // time at which the force reaches zero (== contact time unclipped)
  double contact_duration() const;       // until the overlap ends
  double max_overlap_per_speed() const;  // max delta / impact speed, s
};

NormalLaw normal_law(const Scene& s, ContactGeometry geometry);
double restitution(const Scene& s, ContactGeometry geometry);
double contact_duration(const Scene& s, ContactGeometry geometry);
double tangential_restitution(const Scene& s, ContactGeometry geometry);
// The same for a contact of any law lasting contact_time (s): the viscous slip decays for that long.
double slip_restitution(const Scene& s, ContactGeometry geometry, double contact_time);
// gamma_n that gives pair restitution `target` (bisection on the monotone e(gamma_n)), s^-1.
double gamma_n_for_restitution(const Scene& s, double target);
// Largest stable velocity-Verlet step: 2 / w_max with w_max^2 = 14 Y, the Gershgorin bound of a sphere with
// six in-plane neighbours and the plate all in contact (the stiffest state of a monolayer); for the Hertz law
// Y is its stiffness at the deepest overlap expected (core/hertz_law.hpp).
double stable_time_step_limit(const Scene& s);
// The contact duration of the scene's law: the linear law's, or the Hertz law's at hertz_speed (its
// shortest in the scene). What the step and the event-driven remedies' thresholds are set from.
double law_contact_duration(const Scene& s, ContactGeometry geometry);
// The integration step the scene asks for (dt, or t_c pair / dt_fraction; for the Hertz law t_c at
// hertz_speed).
double time_step(const Scene& s);

}  // namespace shaker
