// The soft backend's contact evaluators, called directly and integrated through whole collisions with a fine
// fourth-order Runge-Kutta (no integrator of the backend involved), against the closed forms of
// core/spring_dashpot: normal restitution and contact time for pair and plate, clipped and not, and the
// tangential restitution of the slip with and without spin.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "core/spring_dashpot.hpp"
#include "softsphere/linear_spring_dashpot.hpp"

using namespace shaker;

namespace {

struct Outcome {
  double normal_ratio;      // normal velocity after / before (minus the restitution)
  double tangential_ratio;  // contact-point (or translational) slip after / before
  double duration;          // time until the overlap ends
};

template <int N, class Rhs, class Touching>
Outcome integrate_contact(Eigen::Matrix<double, N, 1> y, const Rhs& rhs, const Touching& overlap, double h,
                          const std::function<Eigen::Vector2d(const Eigen::Matrix<double, N, 1>&)>& speeds) {
  using V = Eigen::Matrix<double, N, 1>;
  const Eigen::Vector2d before = speeds(y);
  double t = 0;
  auto rk4 = [&](const V& q, double step) {
    V k1 = rhs(q), k2 = rhs(V(q + 0.5 * step * k1)), k3 = rhs(V(q + 0.5 * step * k2)),
      k4 = rhs(V(q + step * k3));
    return V(q + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4));
  };
  for (int k = 0; k < 100000000; ++k) {
    V next = rk4(y, h);
    if (k > 0 && overlap(next) <= 0) {
      // The overlap ends inside this step, where the force jumps: bisect for the step that ends on it.
      double lo = 0, hi = h;
      for (int b = 0; b < 60; ++b) {
        double mid = 0.5 * (lo + hi);
        (overlap(rk4(y, mid)) > 0 ? lo : hi) = mid;
      }
      Eigen::Vector2d after = speeds(rk4(y, hi));
      return {after[0] / before[0], after[1] / before[1], t + hi};
    }
    y = next, t += h;
  }
  FAIL("contact never ended");
  return {};
}

Scene law_scene(bool clip, TangentialVelocity slip) {
  Scene s;
  s.clip_normal_force = clip;
  s.tangential_velocity = slip;
  s.lever_arm = LeverArm::radius;  // the closed forms take the lever as R
  return s;
}

// Two spheres, i at the origin and j touching it along x; i approaches at 0.07 m/s with a slip along y, and
// both spin about z.
template <bool kClip, bool kSpin>
Outcome pair_collision(const Scene& s) {
  using V = Eigen::Matrix<double, 18, 1>;  // xi, xj, vi, vj, wi, wj
  const auto law = PairContactLaw<true, kClip, kSpin>::pointwise(SpringDashpotParameters::of(s));
  V y = V::Zero();
  y.segment<3>(3) << 2 * s.R, 0, 0;
  y.segment<3>(6) << 0.07, 2e-5, 0;
  y.segment<3>(12) << 0, 0, 0.01;
  y.segment<3>(15) << 0, 0, 0.02;
  auto rhs = [&](const V& q) {
    V d = V::Zero();
    // The centres move along n only, the closed forms' geometry: a tangential drift would turn n and feed the
    // normal speed into the slip (by about v_n v_t t_c / 2R, a few per cent of the slip here).
    d[0] = q[6], d[3] = q[9];
    Eigen::Vector3d r = q.segment<3>(3) - q.segment<3>(0), u = q.segment<3>(6) - q.segment<3>(9);
    Eigen::Vector3d o = q.segment<3>(12) + q.segment<3>(15);
    double d2 = r.squaredNorm();
    if (law.may_touch(d2)) {
      PairContactForce f = law(r.x(), r.y(), r.z(), d2, u.x(), u.y(), u.z(), o.x(), o.y(), o.z());
      d.segment<3>(6) << f.fx, f.fy, f.fz;
      d.segment<3>(9) << -f.fx, -f.fy, -f.fz;
      d.segment<3>(12) << f.tx, f.ty, f.tz;
      d.segment<3>(15) << f.tx, f.ty, f.tz;
    }
    return d;
  };
  auto overlap = [&](const V& q) { return 2 * s.R - (q.segment<3>(3) - q.segment<3>(0)).norm(); };
  std::function<Eigen::Vector2d(const V&)> speeds = [&](const V& q) {
    Eigen::Vector3d n = (q.segment<3>(3) - q.segment<3>(0)).normalized();
    Eigen::Vector3d u = q.segment<3>(6) - q.segment<3>(9);
    Eigen::Vector3d slip = u - u.dot(n) * n;
    if (kSpin) slip += s.R * (q.segment<3>(12) + q.segment<3>(15)).cross(n);
    return Eigen::Vector2d(u.dot(n), slip.y());
  };
  // Start a hair inside the contact so that the first step already feels it.
  y.segment<3>(0) << 1e-15, 0, 0;
  return integrate_contact<18>(y, rhs, overlap, contact_duration(s, ContactGeometry::pair) / 40000, speeds);
}

// A sphere falling at 0.07 m/s onto a still plate at z = 0 (gravity left out: the closed forms have none),
// sliding along x and spinning about y.
template <bool kClip, bool kSpin>
Outcome plate_impact(const Scene& s) {
  using V = Eigen::Matrix<double, 6, 1>;  // z, vz, x velocity, y velocity, spin x, spin y
  const PlateContactLaw<true, kClip, kSpin> law{SpringDashpotParameters::of(s)};
  V y;
  y << s.R - 1e-15, -0.07, 2e-5, 0, 0, 0.01;
  auto rhs = [&](const V& q) {
    V d = V::Zero();
    d[0] = q[1];
    PlateContactForce f = law(q[0], -q[1], q[2], q[3], q[4], q[5]);
    d[1] = f.fz, d[2] = f.fx, d[3] = f.fy, d[4] = f.bx, d[5] = f.by;
    return d;
  };
  auto overlap = [&](const V& q) { return s.R - q[0]; };
  std::function<Eigen::Vector2d(const V&)> speeds = [&](const V& q) {
    double slip = q[2] - (kSpin ? s.R * q[5] : 0.0);
    return Eigen::Vector2d(q[1], slip);
  };
  return integrate_contact<6>(y, rhs, overlap, contact_duration(s, ContactGeometry::wall) / 40000, speeds);
}

template <bool kClip, bool kSpin>
void check_against_closed_forms() {
  const Scene s =
      law_scene(kClip, kSpin ? TangentialVelocity::contact_point : TangentialVelocity::translational);
  INFO("clipped " << kClip << ", spin in the slip " << kSpin);
  Outcome pair = pair_collision<kClip, kSpin>(s);
  CHECK(-pair.normal_ratio == Approx(restitution(s, ContactGeometry::pair)).epsilon(1e-7));
  CHECK(pair.duration == Approx(contact_duration(s, ContactGeometry::pair)).epsilon(1e-6));
  CHECK(-pair.tangential_ratio == Approx(tangential_restitution(s, ContactGeometry::pair)).epsilon(1e-5));
  Outcome plate = plate_impact<kClip, kSpin>(s);
  CHECK(-plate.normal_ratio == Approx(restitution(s, ContactGeometry::wall)).epsilon(1e-7));
  CHECK(plate.duration == Approx(contact_duration(s, ContactGeometry::wall)).epsilon(1e-6));
  CHECK(-plate.tangential_ratio == Approx(tangential_restitution(s, ContactGeometry::wall)).epsilon(1e-5));
}

}  // namespace

TEST_CASE("contact evaluators integrated through a collision give spring_dashpot's closed forms",
          "[contact][laws]") {
  check_against_closed_forms<false, true>();
  check_against_closed_forms<true, true>();
  check_against_closed_forms<false, false>();
  check_against_closed_forms<true, false>();
}

TEST_CASE("pair evaluator: the paper's normal law term by term, and no force beyond contact", "[contact]") {
  Scene s;
  const SpringDashpotParameters p = SpringDashpotParameters::of(s);
  const auto law = PairContactLaw<false, false, false>::pointwise(p);
  CHECK_FALSE(law.may_touch(4 * s.R * s.R));
  CHECK(law.may_touch(4 * s.R * s.R * (1 - 1e-12)));
  // Overlap 1 um along a tilted normal, approaching at 0.05 m/s along it.
  Eigen::Vector3d n = Eigen::Vector3d(1, 2, 2) / 3;
  double d = 2 * s.R - 1e-6;
  Eigen::Vector3d r = d * n, u = 0.05 * n;
  PairContactForce f = law(r.x(), r.y(), r.z(), r.squaredNorm(), u.x(), u.y(), u.z(), 0, 0, 0);
  const double fn = s.Y * 1e-6 + s.gamma_n * 0.05;  // Y delta + gamma_n v_n, per unit mass, pushing i back
  CHECK(f.overlap == Approx(1e-6).epsilon(1e-9));
  CHECK(f.fx == Approx(-fn * n.x()).epsilon(1e-9));
  CHECK(f.fy == Approx(-fn * n.y()).epsilon(1e-9));
  CHECK(f.fz == Approx(-fn * n.z()).epsilon(1e-9));
  // Parting fast enough, the unclipped law pulls and the clipped one does not.
  Eigen::Vector3d away = -1.0 * n;
  PairContactForce pull = law(r.x(), r.y(), r.z(), r.squaredNorm(), away.x(), away.y(), away.z(), 0, 0, 0);
  CHECK(pull.fx > 0);
  const auto clipped = PairContactLaw<false, true, false>::pointwise(p);
  PairContactForce none =
      clipped(r.x(), r.y(), r.z(), r.squaredNorm(), away.x(), away.y(), away.z(), 0, 0, 0);
  CHECK(none.fx == 0);
  CHECK(none.fy == 0);
  CHECK(none.fz == 0);
}

TEST_CASE("plate evaluator: rest at the overlap g / Y, no force above the plate", "[contact]") {
  Scene s;
  const PlateContactLaw<true, false, true> law{SpringDashpotParameters::of(s)};
  PlateContactForce rest = law(s.R - s.g / s.Y, 0, 0, 0, 0, 0);
  CHECK(rest.touching);
  CHECK(rest.fz == Approx(s.g).epsilon(1e-12));
  PlateContactForce above = law(s.R * (1 + 1e-9), -1, 0.1, 0.1, 50, 50);
  CHECK_FALSE(above.touching);
  CHECK(above.fz == 0);
  CHECK(above.fx == 0);
  CHECK(above.bx == 0);
  CHECK(above.by == 0);
}

TEST_CASE("the clipped law is never attractive, pointwise or averaged over a step's cell", "[contact]") {
  Scene s;
  s.clip_normal_force = true;
  const SpringDashpotParameters p = SpringDashpotParameters::of(s);
  const double h = 1.4e-5;  // the paper's step
  for (double half : {0.0, 0.5 * h})
    for (int k = 0; k < 2000; ++k) {
      // Overlaps from a little apart to deep, approach and parting speeds to 1 m/s.
      const double overlap = (k % 40 - 5) * 2e-7, rate = ((k / 40) % 50 - 25) * 0.04;
      const auto pair = PairContactLaw<false, true, false>::in_cell(p, half, 1e-4);
      const double d = 2 * s.R - overlap;
      PairContactForce f = pair(d, 0, 0, d * d, rate, 0, 0, 0, 0, 0);  // j along +x, i approaching at rate
      INFO("overlap " << overlap << ", rate " << rate << ", half step " << half);
      CHECK(f.fx <= 0);  // pushes i away from j, or nothing
      const PlateContactLaw<false, true, false> plate{p, half};
      CHECK(plate(s.R - overlap, rate, 0, 0, 0, 0).fz >= 0);
    }
}
