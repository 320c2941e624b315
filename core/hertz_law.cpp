#include "core/hertz_law.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace shaker {

namespace {
struct Scaled {
  double a;
};

int scaled_rhs(double, const double y[], double dydt[], void* params) {
  const double a = static_cast<Scaled*>(params)->a, x = std::max(y[0], 0.0);
  dydt[0] = y[1];
  dydt[1] = -std::sqrt(x) * (x + 1.5 * a * y[1]);
  return GSL_SUCCESS;
}

// The sign that ends the contact: the overlap (unclipped) or the force's bracket (clipped).
double ending(const double y[], double a, bool clipped) {
  return clipped ? y[0] + 1.5 * a * y[1] : y[0];
}
}  // namespace

HertzCollision scaled_hertz_collision(double a, bool clipped) {
  if (!(a >= 0 && a <= 10)) {
    std::ostringstream msg;
    msg << "Hertz law: scaled damping " << a << " outside [0, 10]";
    throw InputError(msg.str());
  }
  Scaled p{a};
  gsl_odeiv2_system sys{scaled_rhs, nullptr, 2, &p};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-6, 1e-13, 1e-13);
  // March in steps of 1/256 of the elastic duration; bisect the steps in which the overlap peaks and the
  // contact ends, from the state at the step's start.
  const double step = kHertzElasticDuration / 256;
  double t = 0, y[2] = {0, 1}, max_overlap = 0;
  auto bisect = [&](auto&& crossed, double y_out[2]) {  // the first time in the step where crossed(state)
    double lo = t, hi = t + step;
    for (int b = 0; b < 60 && hi - lo > 1e-15 * hi; ++b) {
      const double mid = 0.5 * (lo + hi);
      double s = t, ys[2] = {y[0], y[1]};
      gsl_odeiv2_driver_reset(d);
      gsl_odeiv2_driver_apply(d, &s, mid, ys);
      (crossed(ys) ? hi : lo) = mid;
    }
    double s = t;
    y_out[0] = y[0], y_out[1] = y[1];
    gsl_odeiv2_driver_reset(d);
    gsl_odeiv2_driver_apply(d, &s, hi, y_out);
    return hi;
  };
  const auto ended = [&](const double* ys) { return ending(ys, a, clipped) <= 0; };
  for (int k = 0; k < 1 << 20; ++k) {
    double s = t, y_next[2] = {y[0], y[1]};
    gsl_odeiv2_driver_reset(d);
    gsl_odeiv2_driver_apply(d, &s, t + step, y_next);
    if (y[1] > 0 && y_next[1] <= 0) {
      double peak[2];
      bisect([](const double* ys) { return ys[1] <= 0; }, peak);
      max_overlap = peak[0];
    }
    if (k > 0 && ended(y_next)) {
      double end[2];
      const double t_end = bisect(ended, end);
      gsl_odeiv2_driver_free(d);
      const double e = -end[1];
      // Clipped, the spheres coast apart through the overlap that remains.
      const double coast = clipped && e > 0 ? std::max(end[0], 0.0) / e : 0.0;
      return {e, t_end + coast, t_end, max_overlap};
    }
    t += step, y[0] = y_next[0], y[1] = y_next[1];
  }
  gsl_odeiv2_driver_free(d);
  throw std::logic_error("Hertz collision did not end");
}

double HertzLaw::overlap_scale(double v) const {
  return std::pow(v * v / kappa, 0.4);
}

double HertzLaw::time_scale(double v) const {
  return overlap_scale(v) / v;
}

HertzCollision HertzLaw::at(double v) const {
  const double tau = time_scale(v);
  HertzCollision c = scaled_hertz_collision(A / tau, clipped);
  c.contact_duration *= tau, c.force_zero_time *= tau, c.max_overlap *= overlap_scale(v);
  return c;
}

HertzLaw hertz_law(double stiffness, double damping, bool clipped, ContactGeometry geometry) {
  return {geometry == ContactGeometry::pair ? 2 * stiffness : stiffness, damping, clipped};
}

HertzLaw hertz_law(const Scene& s, ContactGeometry geometry) {
  return hertz_law(s.hertz_K, s.hertz_A, s.clip_normal_force, geometry);
}

double hertz_stiffest_rate(const Scene& s) {
  const HertzLaw wall = hertz_law(s, ContactGeometry::wall);
  return 1.5 * s.hertz_K * std::sqrt(kHertzElasticMaxOverlap * wall.overlap_scale(s.hertz_speed));
}

HertzConstants hertz_matching(double e, double t_c, double v, bool clipped, ContactGeometry geometry) {
  if (!(e > 0 && e < 1) || !(t_c > 0) || !(v > 0)) {
    std::ostringstream msg;
    msg << "Hertz matching: restitution " << e << " must be in (0, 1), contact time " << t_c
        << " s and speed " << v << " m/s positive";
    throw InputError(msg.str());
  }
  double lo = 0, hi = 10;
  if (scaled_hertz_collision(hi, clipped).restitution > e) throw InputError("Hertz matching: e too low");
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (scaled_hertz_collision(mid, clipped).restitution > e ? lo : hi) = mid;
  }
  const double a = 0.5 * (lo + hi);
  const double tau = t_c / scaled_hertz_collision(a, clipped).contact_duration;
  // tau = kappa^{-2/5} v^{-1/5}, so kappa = (tau v^{1/5})^{-5/2}.
  const double kappa = std::pow(tau * std::pow(v, 0.2), -2.5);
  return {geometry == ContactGeometry::pair ? 0.5 * kappa : kappa, a * tau};
}

}  // namespace shaker
