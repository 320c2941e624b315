// Coulomb friction (scene key mu): the soft law's cap |F_t| <= mu |F_n| and the event-driven Walton rule,
// against the closed forms of a sliding and of a sticking contact.
#include <gsl/gsl_rng.h>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "core/spring_dashpot.hpp"
#include "eventdriven/collision_rules.hpp"
#include "helpers.hpp"
#include "softsphere/linear_spring_dashpot.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;
using shaker::test::empty_state;
using shaker::test::free_scene;
using shaker::test::Rng;

namespace {
constexpr double R = 0.595e-3, q = 0.4;

Eigen::Vector3d tangential(const Eigen::Vector3d& v, const Eigen::Vector3d& n) {
  return v - v.dot(n) * n;
}
}  // namespace

TEST_CASE("Walton plate rule: a sliding impact gets |J_t| = mu |J_n| against the slip, a sticking one beta",
          "[ed][rules][friction]") {
  Rng rng;
  int sliding = 0, sticking = 0;
  const Eigen::Vector3d n(0, 0, -1), contact(0, 0, -R);
  for (int k = 0; k < 2000; ++k) {
    const double e = rng.uniform(0, 1), beta = rng.uniform(-0.9, 1), mu = rng.uniform(0, 1), vp = 0.01;
    SphereVelocity s{rng.vector(0.1), rng.vector(100)};
    s.v.z() = vp - rng.uniform(1e-3, 0.1);  // approaching the plate
    const SphereVelocity before = s;
    const Eigen::Vector3d u0 = s.v - Eigen::Vector3d(0, 0, vp) + s.w.cross(contact);
    const double un = std::abs(u0.z()), ut = tangential(u0, n).norm();
    // Inside the cone the rule's own impulse (1 + beta) q/(1+q) |u_t| is at most mu (1 + e) |u_n|.
    const bool slides = (1 + beta) * q / (1 + q) * ut > mu * (1 + e) * un;
    collide_plate(s, vp, R, e, beta, mu);
    const Eigen::Vector3d dv = s.v - before.v, u1 = s.v - Eigen::Vector3d(0, 0, vp) + s.w.cross(contact);
    INFO("e " << e << " beta " << beta << " mu " << mu << " u_t/u_n " << ut / un);
    CHECK(dv.z() == Approx((1 + e) * un).epsilon(1e-12));
    if (slides) {
      ++sliding;
      CHECK(tangential(dv, n).norm() == Approx(mu * dv.z()).epsilon(1e-10).margin(1e-15));
      CHECK(tangential(dv, n).dot(tangential(u0, n)) <= 0);
    } else {
      ++sticking;
      CHECK((tangential(u1, n) + beta * tangential(u0, n)).norm() < 1e-12 * (1 + ut));
    }
    // The impulse acts at the contact point, so angular momentum about it is kept either way.
    auto L = [&](const SphereVelocity& p) {
      return Eigen::Vector3d((-contact).cross(p.v) + q * R * R * p.w);
    };
    CHECK((L(s) - L(before)).norm() < 1e-15);
    // In the plate's frame the collision cannot gain energy.
    const Eigen::Vector3d plate(0, 0, vp);
    CHECK((s.v - plate).squaredNorm() + q * R * R * s.w.squaredNorm() <=
          (before.v - plate).squaredNorm() + q * R * R * before.w.squaredNorm() + 1e-15);
  }
  CHECK(sliding > 200);
  CHECK(sticking > 200);
}

TEST_CASE("Walton pair rule: momentum and contact-point angular momentum kept, |J_t| = mu |J_n| when sliding",
          "[ed][rules][friction]") {
  Rng rng;
  int sliding = 0;
  for (int k = 0; k < 2000; ++k) {
    const double e = rng.uniform(0, 1), beta = rng.uniform(-0.9, 1), mu = rng.uniform(0, 1);
    const Eigen::Vector3d n = rng.vector(1).normalized(), rb = 2 * R * n, contact = R * n;
    SphereVelocity a{rng.vector(0.1), rng.vector(100)}, b{rng.vector(0.1), rng.vector(100)};
    if ((a.v - b.v).dot(n) <= 0) std::swap(a.v, b.v);  // approaching
    const SphereVelocity a0 = a, b0 = b;
    const Eigen::Vector3d u0 = a.v - b.v + R * (a.w + b.w).cross(n);
    const double un = std::abs(u0.dot(n)), ut = tangential(u0, n).norm();
    const bool slides = (1 + beta) * q / (1 + q) * ut > mu * (1 + e) * un;
    collide_pair(a, b, n, R, e, beta, mu);
    const Eigen::Vector3d J = a.v - a0.v;  // impulse on a per unit mass
    INFO("e " << e << " beta " << beta << " mu " << mu << " u_t/u_n " << ut / un);
    CHECK((a.v + b.v - a0.v - b0.v).norm() < 1e-15);
    auto L = [&](const SphereVelocity& p, const SphereVelocity& s) {
      return Eigen::Vector3d((-contact).cross(p.v) + (rb - contact).cross(s.v) + q * R * R * (p.w + s.w));
    };
    CHECK((L(a, b) - L(a0, b0)).norm() < 1e-15);
    CHECK(std::abs(J.dot(n)) == Approx(0.5 * (1 + e) * un).epsilon(1e-12));
    if (slides) {
      ++sliding;
      CHECK(tangential(J, n).norm() == Approx(mu * std::abs(J.dot(n))).epsilon(1e-10).margin(1e-15));
    } else {
      const Eigen::Vector3d u1 = a.v - b.v + R * (a.w + b.w).cross(n);
      CHECK((tangential(u1, n) + beta * tangential(u0, n)).norm() < 1e-12 * (1 + ut));
    }
  }
  CHECK(sliding > 200);
}

TEST_CASE("Walton rule limits: mu = none is the rough rule bit for bit, mu = 0 is smooth",
          "[ed][rules][friction]") {
  Rng rng;
  for (int k = 0; k < 200; ++k) {
    const double e = rng.uniform(0, 1), beta = rng.uniform(-1, 1);
    const Eigen::Vector3d n = rng.vector(1).normalized();
    SphereVelocity a{rng.vector(0.1), rng.vector(100)}, b{rng.vector(0.1), rng.vector(100)};
    SphereVelocity a1 = a, b1 = b, a2 = a, b2 = b, a3 = a, b3 = b;
    collide_pair(a1, b1, n, R, e, beta);
    collide_pair(a2, b2, n, R, e, beta, kNoCoulombLimit);
    CHECK(a1.v == a2.v);
    CHECK(a1.w == a2.w);
    CHECK(b1.v == b2.v);
    collide_pair(a3, b3, n, R, e, beta, 0.0);
    CHECK(a3.w == a.w);
    CHECK(tangential(a3.v - a.v, n).norm() < 1e-15);
  }
}

namespace {
// One sphere at the static overlap on a still plate, sliding at v0 along x without spin.
struct SlidingSphere {
  Scene s = free_scene(1);
  double lever = 0, k = 0;  // contact lever z - z_p, and the slip's response 1 + (5/2) lever^2 / R^2
  explicit SlidingSphere(double mu) {
    s.plate = true;
    s.g = 9.8;
    s.mu = mu;
    lever = s.R - s.g / s.Y;
    k = 1 + 2.5 * lever * lever / (s.R * s.R);
  }
  State start(double v0) const {
    State st = empty_state(s);
    st.x[0] = st.y[0] = 0.5 * st.box;
    st.z[0] = lever;
    st.vx[0] = v0;
    return st;
  }
};
}  // namespace

TEST_CASE("soft cap: a sphere sliding on the plate decelerates at mu g, then rolls off viscously to 5/7 v0",
          "[soft][law][friction]") {
  const double mu = 0.3, v0 = 0.2;
  SlidingSphere setup(mu);
  const Scene& s = setup.s;
  const double k = setup.k, g = s.g, gs = s.gamma_s;
  // Sliding while gamma_s |u| > mu g: u falls linearly at k mu g, v at mu g. Then the viscous law alone:
  // u decays as exp(-k gamma_s t) and v by the matching amount, towards rolling at v0 (1 - 1/k).
  const double u1 = mu * g / gs, t1 = (v0 - u1) / (k * mu * g), v1 = v0 - mu * g * t1;
  auto v_exact = [&](double t) {
    if (t <= t1) return v0 - mu * g * t;
    return v1 - u1 / k * (1 - std::exp(-k * gs * (t - t1)));
  };
  SoftSphereBackend b(s, setup.start(v0));
  const double h = b.time_step();
  for (double t : {0.25 * t1, 0.9 * t1, t1 + 1e-3, t1 + 5e-3, t1 + 0.05}) {
    b.advance_to(std::round(t / h) * h);
    const State& st = b.state();
    INFO("t = " << st.time << " s, sliding until " << t1 << " s");
    CHECK(st.vx[0] == Approx(v_exact(st.time)).margin(1e-5 * v0));
    CHECK(st.z[0] == Approx(setup.lever).epsilon(1e-9));  // the normal force stays m g
  }
  CHECK(b.state().vx[0] == Approx(v0 * (1 - 1 / k)).margin(1e-5 * v0));
}

TEST_CASE("soft cap: inside the cone the contact sticks to the viscous law, bit for bit with mu = none",
          "[soft][law][friction]") {
  const double v0 = 0.02;  // gamma_s v0 = 2 m/s^2 < mu g = 2.94 m/s^2 from the start
  SlidingSphere capped(0.3), uncapped(kNoCoulombLimit);
  SoftSphereBackend a(capped.s, capped.start(v0)), b(uncapped.s, uncapped.start(v0));
  const double h = a.time_step(), k = capped.k, gs = capped.s.gamma_s;
  for (double t : {1e-3, 4e-3, 2e-2}) {
    a.advance_to(std::round(t / h) * h);
    b.advance_to(std::round(t / h) * h);
    const State &p = a.state(), &r = b.state();
    CHECK(p.vx[0] == r.vx[0]);
    CHECK(p.wy[0] == r.wy[0]);
    CHECK(p.vx[0] == Approx(v0 - v0 / k * (1 - std::exp(-k * gs * p.time))).margin(1e-5 * v0));
  }
}

TEST_CASE("soft cap: an oblique impact that slides throughout turns mu of its normal impulse tangential",
          "[soft][law][friction]") {
  // No gravity, the clipped law (so |F_n| = F_n and its integral is the normal impulse): gamma_s |u_t| stays
  // above mu F_n at the force's peak, so every step is on the cone and the two impulses sum alike.
  for (double mu : {0.05, 0.1}) {
    Scene s = free_scene(1);
    s.plate = true;
    s.clip_normal_force = true;
    s.mu = mu;
    State st = empty_state(s);
    st.x[0] = st.y[0] = 0.5 * st.box;
    st.z[0] = s.R + 1e-7;
    st.vz[0] = -0.05, st.vx[0] = 0.5;
    SoftSphereBackend b(s, st);
    b.advance_to(0.01);
    const State& q1 = b.state();
    INFO("mu " << mu);
    REQUIRE(q1.z[0] > s.R);
    CHECK((0.5 - q1.vx[0]) / (q1.vz[0] + 0.05) == Approx(mu).epsilon(1e-9));
    CHECK(q1.vz[0] / 0.05 == Approx(restitution(s, ContactGeometry::wall)).epsilon(0.005));
  }
}

TEST_CASE("soft cap in the pair law: on the cone |F_t| = mu |F_n|, torque scaled alike, inside it unchanged",
          "[soft][law][friction]") {
  Scene s;
  s.mu = 0.2;
  const SpringDashpotParameters p = SpringDashpotParameters::of(s);
  const auto capped = PairContactLaw<true, false, true, true>::pointwise(p);
  const auto free = PairContactLaw<true, false, true, false>::pointwise(p);
  Rng rng;
  int on_cone = 0, inside = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d n = rng.vector(1).normalized(), r = (2 * s.R - rng.uniform(0, 1e-6)) * n;
    const Eigen::Vector3d u = rng.vector(k % 2 ? 0.05 : 0.005), o = rng.vector(k % 2 ? 50 : 5);
    const PairContactForce c =
        capped(r.x(), r.y(), r.z(), r.squaredNorm(), u.x(), u.y(), u.z(), o.x(), o.y(), o.z());
    const PairContactForce f =
        free(r.x(), r.y(), r.z(), r.squaredNorm(), u.x(), u.y(), u.z(), o.x(), o.y(), o.z());
    const Eigen::Vector3d Fc(c.fx, c.fy, c.fz), Ff(f.fx, f.fy, f.fz), nn = r.normalized();
    const double normal = std::abs(Ff.dot(nn)), free_t = tangential(Ff, nn).norm();
    CHECK(Fc.dot(nn) == Approx(Ff.dot(nn)).epsilon(1e-12));
    if (free_t > s.mu * normal) {
      ++on_cone;
      const double ratio = tangential(Fc, nn).norm() / free_t;
      CHECK(tangential(Fc, nn).norm() == Approx(s.mu * normal).epsilon(1e-9));
      CHECK(tangential(Fc, nn).dot(tangential(Ff, nn)) > 0);
      CHECK(Eigen::Vector3d(c.tx, c.ty, c.tz).norm() ==
            Approx(ratio * Eigen::Vector3d(f.tx, f.ty, f.tz).norm()).epsilon(1e-9));
    } else {
      ++inside;
      CHECK(Fc == Ff);
      CHECK(c.tx == f.tx);
      CHECK(c.ty == f.ty);
      CHECK(c.tz == f.tz);
    }
  }
  CHECK(on_cone > 200);
  CHECK(inside > 200);
}
