#include "core/spring_dashpot.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "core/hertz_law.hpp"

namespace shaker {

double NormalLaw::damped_freq() const {
  double wd2 = natural_freq * natural_freq - damping * damping;
  if (!(wd2 > 0)) {
    std::ostringstream msg;
    msg << "contact law is overdamped (damping " << damping << " s^-1 >= natural frequency " << natural_freq
        << " rad/s): lower gamma_n or raise Y";
    throw InputError(msg.str());
  }
  return std::sqrt(wd2);
}

double NormalLaw::force_zero_time() const {
  double wd = damped_freq();
  if (!clipped) return std::numbers::pi / wd;
  double w02 = natural_freq * natural_freq;
  return (std::numbers::pi - std::atan2(2 * damping * wd, w02 - 2 * damping * damping)) / wd;
}

double NormalLaw::restitution() const {
  double wd = damped_freq();
  double t = force_zero_time();
  if (!clipped) return std::exp(-damping * t);
  // e = -delta'(t_f) / v0 with delta'(t)/v0 = exp(-b t) (cos wd t - b/wd sin wd t).
  return -std::exp(-damping * t) * (std::cos(wd * t) - damping / wd * std::sin(wd * t));
}

double NormalLaw::contact_duration() const {
  double wd = damped_freq();
  double t = force_zero_time();
  if (!clipped) return t;
  // delta(t)/v0 = exp(-b t) sin(wd t)/wd; after t_f the spheres coast apart at speed e v0.
  double overlap = std::exp(-damping * t) * std::sin(wd * t) / wd;
  return t + overlap / restitution();
}

double NormalLaw::max_overlap_per_speed() const {
  double wd = damped_freq();
  double t_peak = std::atan2(wd, damping) / wd;  // delta' = 0
  return std::exp(-damping * t_peak) * std::sin(wd * t_peak) / wd;
}

NormalLaw normal_law(const Scene& s, ContactGeometry geometry) {
  if (geometry == ContactGeometry::pair) return {s.gamma_n, std::sqrt(2 * s.Y), s.clip_normal_force};
  return {0.5 * s.gamma_n, std::sqrt(s.Y), s.clip_normal_force};
}

double restitution(const Scene& s, ContactGeometry geometry) {
  return normal_law(s, geometry).restitution();
}

double contact_duration(const Scene& s, ContactGeometry geometry) {
  return normal_law(s, geometry).contact_duration();
}

double tangential_restitution(const Scene& s, ContactGeometry geometry) {
  return slip_restitution(s, geometry, contact_duration(s, geometry));
}

double slip_restitution(const Scene& s, ContactGeometry geometry, double contact_time) {
  bool spin = s.tangential_velocity == TangentialVelocity::contact_point;
  double rate = geometry == ContactGeometry::pair ? (spin ? 7.0 : 2.0) : (spin ? 3.5 : 1.0);
  return -std::exp(-rate * s.gamma_s * contact_time);
}

double gamma_n_for_restitution(const Scene& s, double target) {
  if (!(target > 0 && target <= 1)) {
    std::ostringstream msg;
    msg << "restitution_target = " << target << " is outside the allowed range (0, 1]";
    throw InputError(msg.str());
  }
  Scene trial = s;
  double lo = 0, hi = std::sqrt(2 * s.Y) * 0.999;  // e falls monotonically from 1 to ~0 on [0, w0)
  for (int it = 0; it < 200; ++it) {
    double mid = 0.5 * (lo + hi);
    trial.gamma_n = mid;
    (restitution(trial, ContactGeometry::pair) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double stable_time_step_limit(const Scene& s) {
  return 2.0 / std::sqrt(14.0 * (s.law == ContactLawKind::hertz ? hertz_stiffest_rate(s) : s.Y));
}

double law_contact_duration(const Scene& s, ContactGeometry geometry) {
  if (s.law == ContactLawKind::hertz) return hertz_law(s, geometry).at(s.hertz_speed).contact_duration;
  return contact_duration(s, geometry);
}

double time_step(const Scene& s) {
  return s.dt > 0 ? s.dt : law_contact_duration(s, ContactGeometry::pair) / s.dt_fraction;
}

}  // namespace shaker
