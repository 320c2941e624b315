// Event-driven collision rules and contact prediction, against conservation laws and brute force.
#include <gsl/gsl_rng.h>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "core/drive.hpp"
#include "eventdriven/collision_rules.hpp"
#include "eventdriven/first_root.hpp"
#include "eventdriven/pair_prediction.hpp"
#include "eventdriven/plate_prediction.hpp"
#include "helpers.hpp"

using namespace shaker;
using shaker::test::Rng;

namespace {
constexpr double R = 0.595e-3, q = 0.4;
}  // namespace

TEST_CASE("smooth pair collision: momentum, reversed normal velocity, energy loss (1-e^2) m vn^2 / 4",
          "[ed][rules]") {
  Rng rng;
  for (int k = 0; k < 1000; ++k) {
    double e = rng.uniform(0, 1);
    Eigen::Vector3d n = rng.vector(1).normalized();
    SphereVelocity a{rng.vector(0.1), rng.vector(50)}, b{rng.vector(0.1), rng.vector(50)};
    SphereVelocity a0 = a, b0 = b;
    collide_pair(a, b, n, R, e, -1);
    CHECK((a.v + b.v - a0.v - b0.v).norm() < 1e-15);
    double vn0 = (a0.v - b0.v).dot(n), vn1 = (a.v - b.v).dot(n);
    CHECK(vn1 == Approx(-e * vn0).margin(1e-15));
    double loss = 0.5 * (a0.v.squaredNorm() + b0.v.squaredNorm() - a.v.squaredNorm() - b.v.squaredNorm());
    CHECK(loss == Approx((1 - e * e) * vn0 * vn0 / 4).margin(1e-16));
    CHECK((a.w - a0.w).norm() == 0);  // smooth: no torque
  }
}

TEST_CASE("rough pair collision: slip scaled by -beta, angular momentum about the contact point conserved",
          "[ed][rules]") {
  Rng rng;
  for (int k = 0; k < 1000; ++k) {
    double e = rng.uniform(0, 1), beta = rng.uniform(-1, 1);
    Eigen::Vector3d n = rng.vector(1).normalized();
    Eigen::Vector3d ra(0, 0, 0), rb = 2 * R * n, contact = R * n;
    SphereVelocity a{rng.vector(0.1), rng.vector(50)}, b{rng.vector(0.1), rng.vector(50)};
    auto slip = [&](const SphereVelocity& p, const SphereVelocity& s) {
      return Eigen::Vector3d(p.v - s.v + R * (p.w + s.w).cross(n));
    };
    auto L = [&](const SphereVelocity& p, const SphereVelocity& s) {
      return Eigen::Vector3d((ra - contact).cross(p.v) + (rb - contact).cross(s.v) + q * R * R * (p.w + s.w));
    };
    Eigen::Vector3d u0 = slip(a, b), L0 = L(a, b), P0 = a.v + b.v;
    collide_pair(a, b, n, R, e, beta);
    Eigen::Vector3d u1 = slip(a, b);
    Eigen::Vector3d ut0 = u0 - u0.dot(n) * n, ut1 = u1 - u1.dot(n) * n;
    CHECK((ut1 + beta * ut0).norm() < 1e-12 * (1 + ut0.norm()));
    CHECK(u1.dot(n) == Approx(-e * u0.dot(n)).margin(1e-14));
    CHECK((L(a, b) - L0).norm() < 1e-15);
    CHECK((a.v + b.v - P0).norm() < 1e-15);
  }
}

TEST_CASE("plate collision acts in the plate's frame", "[ed][rules]") {
  Rng rng;
  for (int k = 0; k < 1000; ++k) {
    double e = rng.uniform(0, 1), beta = rng.uniform(-1, 1), vp = rng.uniform(-0.2, 0.2);
    SphereVelocity s{rng.vector(0.1), rng.vector(50)};
    Eigen::Vector3d contact(0, 0, -R);
    auto slip = [&](const SphereVelocity& p) {
      return Eigen::Vector3d(p.v - Eigen::Vector3d(0, 0, vp) + p.w.cross(contact));
    };
    // Angular momentum about the contact point: the plate's impulse acts there.
    auto L = [&](const SphereVelocity& p) {
      return Eigen::Vector3d((-contact).cross(p.v) + q * R * R * p.w);
    };
    Eigen::Vector3d u0 = slip(s), L0 = L(s);
    collide_plate(s, vp, R, e, beta);
    Eigen::Vector3d u1 = slip(s);
    CHECK(u1.z() == Approx(-e * u0.z()).margin(1e-15));
    CHECK(u1.x() == Approx(-beta * u0.x()).margin(1e-14));
    CHECK(u1.y() == Approx(-beta * u0.y()).margin(1e-14));
    CHECK((L(s) - L0).norm() < 1e-15);
  }
}

namespace {
// Earliest root of f on a fine grid, refined by bisection; +inf when none.
template <class F>
double brute_force_root(const F& f, double t0, double t1, int samples) {
  double prev = f(t0);
  if (prev <= 0) return t0;
  for (int k = 1; k <= samples; ++k) {
    double t = t0 + (t1 - t0) * k / samples, v = f(t);
    if (v <= 0) {
      double lo = t0 + (t1 - t0) * (k - 1) / samples, hi = t;
      for (int it = 0; it < 100; ++it) {
        double mid = 0.5 * (lo + hi);
        (f(mid) > 0 ? lo : hi) = mid;
      }
      return hi;
    }
    prev = v;
  }
  return INFINITY;
}
}  // namespace

TEST_CASE("pair contact time equals brute force over 1e5 random and grazing cases", "[ed][prediction]") {
  Rng rng;
  int hits = 0, grazing = 0;
  for (int k = 0; k < 100000; ++k) {
    Eigen::Vector3d dr = rng.vector(4 * R), dv = rng.vector(0.1);
    if (k % 4 == 0) {
      // Grazing: aim so the closest approach is 2R within one part in 1e9 (either side).
      Eigen::Vector3d dir = dv.normalized(), side = dr - dr.dot(dir) * dir;
      if (side.norm() == 0) continue;
      double b = 2 * R * (1 + rng.uniform(-1e-9, 1e-9));
      dr = -3 * R * dir + b * side.normalized();
      ++grazing;
    }
    if (dr.norm() < 2 * R) continue;
    double s = linear_contact_time(dr.squaredNorm(), dr.dot(dv), dv.squaredNorm(), 4 * R * R);
    auto f = [&](double t) { return (dr + dv * t).squaredNorm() - 4 * R * R; };
    double horizon = 0.2;
    double brute = brute_force_root(f, 0, horizon, 2000);
    INFO("case " << k);
    if (std::isinf(brute)) {
      // No sign change on the grid: either no contact, or a graze the grid cannot see.
      if (!std::isinf(s) && s < horizon) CHECK(std::abs(f(s)) < 1e-6 * 4 * R * R);
    } else {
      ++hits;
      REQUIRE(std::isfinite(s));
      CHECK(s == Approx(brute).margin(1e-12));
    }
  }
  CHECK(hits > 5000);
  CHECK(grazing > 20000);
}

TEST_CASE("horizontal contact window holds every time of horizontal reach, by brute force over 1e5 cases",
          "[ed][prediction]") {
  // The screen for a resting and a flying sphere: outside [s_in, s_out] they cannot touch, since touching
  // needs the horizontal distance within 2R. Scanned on a fine grid, every instant of horizontal reach must
  // lie inside the window (and no window means no such instant); the window must also be tight.
  Rng rng;
  const double c2 = 4 * R * R, horizon = 0.05;
  int inside_now = 0, ahead = 0, none = 0, grazing = 0;
  for (int k = 0; k < 100000; ++k) {
    double dx = rng.uniform(-6 * R, 6 * R), dy = rng.uniform(-6 * R, 6 * R);
    double ux = rng.uniform(-0.3, 0.3), uy = rng.uniform(-0.3, 0.3);
    if (k % 4 == 0) {  // grazing: closest approach at 2R within one part in 1e9, either side
      const double u = std::hypot(ux, uy), b = 2 * R * (1 + rng.uniform(-1e-9, 1e-9));
      dx = -3 * R * ux / u - b * uy / u, dy = -3 * R * uy / u + b * ux / u;
      ++grazing;
    }
    double s_in = NAN, s_out = NAN;
    const bool window = horizontal_contact_window(dx, dy, ux, uy, c2, s_in, s_out);
    INFO("case " << k << " dx " << dx << " dy " << dy << " ux " << ux << " uy " << uy);
    const int steps = 4000;
    bool reached = false;
    int outside = 0;  // instants of reach outside the window
    for (int s = 0; s <= steps; ++s) {
      const double t = horizon * s / steps, hx = dx + ux * t, hy = dy + uy * t;
      if (hx * hx + hy * hy > c2) continue;
      reached = true;
      outside += !window || t < s_in * (1 - 1e-12) || t > s_out * (1 + 1e-12);
    }
    CHECK(outside == 0);
    if (!window) {
      ++none;
      continue;
    }
    (s_in == 0 ? inside_now : ahead) += 1;
    CHECK(s_in >= 0);
    CHECK(s_out >= s_in);
    if (reached || s_out < horizon) {  // tight: the window's middle is within reach (widened by 1e-6)
      const double t = 0.5 * (s_in + s_out), hx = dx + ux * t, hy = dy + uy * t;
      CHECK(hx * hx + hy * hy <= c2 * (1 + 3e-6));
    }
  }
  CHECK(inside_now > 1000);
  CHECK(ahead > 10000);
  CHECK(none > 10000);
  CHECK(grazing > 20000);
  // At rest relative to each other: within reach for ever, or never.
  double s_in, s_out;
  CHECK(horizontal_contact_window(R, 0, 0, 0, c2, s_in, s_out));
  CHECK(std::isinf(s_out));
  CHECK_FALSE(horizontal_contact_window(3 * R, 0, 0, 0, c2, s_in, s_out));
}

TEST_CASE("touching pairs: collide now when approaching, no event when separating", "[ed][prediction]") {
  double c2 = 4 * R * R;
  CHECK(linear_contact_time(c2 * (1 - 1e-15), -1e-6, 1e-2, c2) == 0);
  CHECK(std::isinf(linear_contact_time(c2 * (1 - 1e-15), 1e-6, 1e-2, c2)));
  CHECK(std::isinf(linear_contact_time(c2, 0.0, 1e-2, c2)));
}

TEST_CASE(
    "plate contact time equals brute force over 1e5 random phases, speeds, Gamma up to 10, ramps up, down, "
    "off",
    "[ed][prediction]") {
  Rng rng;
  int hits = 0;
  for (int k = 0; k < 100000; ++k) {
    Scene s;
    s.Gamma = rng.uniform(0, 10);
    if (k % 2) {  // half of them down the ramp, half up it
      s.protocol = k % 4 == 1 ? "ramp" : "up_ramp";
      s.tau = rng.uniform(0.05, 2);
      s.ramp_hold_cycles = rng.uniform(0, 3);
      s.ramp_from_Gamma = rng.uniform(0, s.Gamma);
    }
    Drive d(s);
    double t0 = rng.uniform(0, 0.1), zp0 = d.plate_height(t0);
    double h0 = k % 7 == 0 ? rng.uniform(0, 1e-8) : rng.uniform(0, 5e-3);  // some start touching the plate
    double z0 = zp0 + R + h0, v0 = rng.uniform(-0.3, 0.3);
    if (k % 11 == 0)
      v0 = d.plate_velocity(t0) + rng.uniform(-1e-6, 1e-6);  // overtaken by the plate from below
    // The backend's gap function is searched; the brute force uses an independent transcription of it.
    const FlightPlateGap gap{d, z0, v0, t0, s.g, R};
    auto f = [&](double t) {
      double u = t - t0;
      return z0 + v0 * u - 0.5 * s.g * u * u - R - d.plate_height(t);
    };
    // The backend limits each search to the next drive change (a kink of the ramp), where it predicts anew.
    double horizon = t0 + 1 / s.nu, tol = 1e-9 * R;
    for (double c : d.change_times())
      if (c > t0) horizon = std::min(horizon, c);
    double M = s.g + d.max_plate_acceleration();
    RootSearch r = first_root(gap, t0, horizon, M, tol);
    // First time the gap is within tolerance, and first time it closes: the prediction must lie between.
    double brute_tol = brute_force_root([&](double t) { return f(t) - tol; }, t0, horizon, 1000);
    double brute_zero = brute_force_root(f, t0, horizon, 1000);
    INFO("case " << k << " Gamma " << s.Gamma);
    // The backend's search skips ahead by a lower bound first (the band above the plate, the first safe
    // step after a bounce): the bound never passes a contact, and the impact found is one the brute force
    // sees. Touching and separating at t0 is no impact (the bounce itself), so the brute force starts past
    // the contact it is in.
    const double bound = plate_band_entry(gap, t0, -INFINITY, M),
                 impact = next_plate_impact(gap, t0, -INFINITY, horizon, M);
    double df0, f0;
    gap(t0, f0, df0);
    const double from = f0 <= tol && df0 > 0 ? t0 + df0 / M : t0;
    // The bound never passes the gap's zero; the impact lies where first_root's would (within tolerance,
    // not past the zero).
    const double within_tol = brute_force_root([&](double t) { return f(t) - tol; }, from, horizon, 1000);
    const double zero = brute_force_root(f, from, horizon, 1000);
    if (std::isfinite(zero)) CHECK(bound <= zero + 1e-12);
    if (std::isfinite(within_tol)) {
      REQUIRE(std::isfinite(impact));
      CHECK(impact >= within_tol - 1e-12);
      if (std::isfinite(zero)) CHECK(impact <= zero + 1e-12);
    }
    if (std::isfinite(impact)) CHECK(f(impact) <= tol);
    if (std::isinf(brute_tol)) {
      if (r.found) CHECK(f(r.time) <= tol);  // a dip the grid missed: must still be a real contact
    } else {
      ++hits;
      REQUIRE(r.found);
      CHECK(r.time >= brute_tol - 1e-12);
      if (std::isfinite(brute_zero)) CHECK(r.time <= brute_zero + 1e-12);
      CHECK(f(r.time) <= tol);
      CHECK(f(r.time) >= -1e-3 * tol);
    }
  }
  CHECK(hits > 30000);
}
