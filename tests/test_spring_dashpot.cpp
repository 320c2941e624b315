// The analytic contact-law functions against an independent high-accuracy ODE integration (GSL rk8pd).
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "core/scene.hpp"
#include "core/spring_dashpot.hpp"

using namespace shaker;

namespace {
struct Contact {
  double restitution, duration, force_zero;
};

// delta'' = -(w0^2 delta + 2 beta delta') (clipped at zero if asked), from delta = 0, delta' = 1.
Contact integrate(double beta, double w0, bool clipped) {
  struct P {
    double beta, w0;
    bool clipped;
  } p{beta, w0, clipped};
  auto rhs = [](double, const double y[], double f[], void* params) -> int {
    auto* q = static_cast<P*>(params);
    double force = q->w0 * q->w0 * y[0] + 2 * q->beta * y[1];
    if (q->clipped && force < 0) force = 0;
    f[0] = y[1];
    f[1] = -force;
    return GSL_SUCCESS;
  };
  gsl_odeiv2_system sys{rhs, nullptr, 2, &p};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-9 / w0, 1e-13, 1e-13);
  double t = 0, y[2] = {0, 1}, h = 1e-4 / w0;
  double force_zero = -1;
  // Step to the first crossing of delta = 0, then bisect the crossing.
  for (int k = 1;; ++k) {
    double t_prev = t, y_prev[2] = {y[0], y[1]};
    gsl_odeiv2_driver_apply(d, &t, k * h, y);
    double force = w0 * w0 * y[0] + 2 * beta * y[1];
    if (force_zero < 0 && force < 0) force_zero = t;
    if (y[0] < 0 && k > 10) {
      double lo = t_prev, hi = t, ylo[2] = {y_prev[0], y_prev[1]};
      for (int it = 0; it < 60; ++it) {
        double mid = 0.5 * (lo + hi), ym[2] = {ylo[0], ylo[1]}, tm = lo;
        gsl_odeiv2_driver_reset(d);
        gsl_odeiv2_driver_apply(d, &tm, mid, ym);
        if (ym[0] < 0)
          hi = mid;
        else
          lo = mid, ylo[0] = ym[0], ylo[1] = ym[1];
      }
      gsl_odeiv2_driver_free(d);
      return {-ylo[1], lo, force_zero};
    }
  }
}
}  // namespace

TEST_CASE("pair and wall restitution and contact duration match the ODE", "[law]") {
  for (bool clipped : {false, true})
    for (double gamma_n : {0.0, 50.0, 200.0, 800.0}) {
      Scene s;
      s.gamma_n = gamma_n;
      s.clip_normal_force = clipped;
      for (auto geometry : {ContactGeometry::pair, ContactGeometry::wall}) {
        NormalLaw law = normal_law(s, geometry);
        Contact c = integrate(law.damping, law.natural_freq, clipped);
        INFO("gamma_n " << gamma_n << " clipped " << clipped << " wall "
                        << (geometry == ContactGeometry::wall));
        CHECK(law.restitution() == Approx(c.restitution).epsilon(1e-7));
        CHECK(law.contact_duration() == Approx(c.duration).epsilon(1e-6));
        if (clipped && gamma_n > 0) CHECK(law.force_zero_time() == Approx(c.force_zero).epsilon(1e-3));
      }
    }
}

TEST_CASE("stiffness_scale s keeps every restitution and divides contact times and dt by s", "[law]") {
  // Y s^2, gamma_n s, gamma_s s: the ODE in units of t s is the same, so the integrated contact restitutes as
  // at s = 1 and lasts 1/s as long; pair and wall, clipped or not.
  for (bool clipped : {false, true}) {
    const Scene one = default_scene({clipped ? "clip_normal_force=true" : "clip_normal_force=false"});
    for (double scale : {2.0, 4.0, 16.0}) {
      Scene s = with_keys(one, {"stiffness_scale=" + std::to_string(scale)});
      CHECK(s.Y == Approx(one.Y * scale * scale).epsilon(1e-15));
      for (auto geometry : {ContactGeometry::pair, ContactGeometry::wall}) {
        INFO("s = " << scale << " clipped " << clipped << " wall " << (geometry == ContactGeometry::wall));
        const NormalLaw a = normal_law(one, geometry), b = normal_law(s, geometry);
        const Contact ca = integrate(a.damping, a.natural_freq, clipped),
                      cb = integrate(b.damping, b.natural_freq, clipped);
        CHECK(cb.restitution == Approx(ca.restitution).epsilon(1e-7));
        CHECK(cb.duration * scale == Approx(ca.duration).epsilon(1e-6));
        CHECK(tangential_restitution(s, geometry) ==
              Approx(tangential_restitution(one, geometry)).epsilon(1e-12));
      }
      CHECK(time_step(s) * scale == Approx(time_step(one)).epsilon(1e-12));  // dt = t_c / dt_fraction
    }
  }
}

TEST_CASE("the paper's parameters do not give its stated r = 0.95", "[law]") {
  Scene s;  // Y = 1e7 s^-2, gamma_n = 200 s^-1
  // Closed forms: pair beta = 200, w0^2 = 2e7; wall beta = 100, w0^2 = 1e7.
  double e_pair = std::exp(-200 * M_PI / std::sqrt(2e7 - 200.0 * 200));
  double e_wall = std::exp(-100 * M_PI / std::sqrt(1e7 - 100.0 * 100));
  CHECK(restitution(s, ContactGeometry::pair) == Approx(e_pair).epsilon(1e-14));
  CHECK(restitution(s, ContactGeometry::wall) == Approx(e_wall).epsilon(1e-14));
  CHECK(restitution(s, ContactGeometry::pair) < 0.87);
  CHECK(restitution(s, ContactGeometry::wall) < 0.91);
  // gamma_n for 0.95: beta pi / wd = -ln 0.95 with beta = gamma_n, w0^2 = 2 Y.
  double k = -std::log(0.95) / M_PI, expected = k * std::sqrt(2e7) / std::sqrt(1 + k * k);
  CHECK(gamma_n_for_restitution(s, 0.95) == Approx(expected).epsilon(1e-9));
}

TEST_CASE("tangential restitution: exponential decay of the slip over the contact", "[law]") {
  Scene s;
  double tc_pair = contact_duration(s, ContactGeometry::pair),
         tc_wall = contact_duration(s, ContactGeometry::wall);
  CHECK(tangential_restitution(s, ContactGeometry::pair) == Approx(-std::exp(-7 * 100 * tc_pair)));
  CHECK(tangential_restitution(s, ContactGeometry::wall) == Approx(-std::exp(-3.5 * 100 * tc_wall)));
  s.gamma_s = 0;
  CHECK(tangential_restitution(s, ContactGeometry::pair) == -1);  // smooth
}

TEST_CASE("stability limit refuses steps beyond 2/w_max", "[law]") {
  Scene s;
  CHECK(stable_time_step_limit(s) == Approx(2 / std::sqrt(14e7)));
  CHECK(time_step(s) < stable_time_step_limit(s));
}
