// Two-body and few-body tests of the soft-sphere backend against the analytic contact law
// and conservation laws.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/initial_state.hpp"
#include "core/spring_dashpot.hpp"
#include "helpers.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;
using shaker::test::empty_state;
using shaker::test::free_scene;

namespace {

struct Measured {
  double restitution, duration, slip_ratio, max_overlap, translational_ratio;
};

double distance(const State& s, int i, int j) {
  double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i], dz = s.z[j] - s.z[i];
  dx -= s.box * std::round(dx / s.box), dy -= s.box * std::round(dy / s.box);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Two spheres approaching along x at relative speed v (plus a tangential relative speed vt along y), starting
// `gap` apart; stepped one time step at a time until they separate.
Measured collide(Scene s, double v, double vt, double gap, double x0 = -1) {
  State st = empty_state(s);
  double c = x0 < 0 ? 0.5 * st.box : x0;
  st.x[0] = wrap_periodic(c - s.R - 0.5 * gap, st.box), st.x[1] = wrap_periodic(c + s.R + 0.5 * gap, st.box);
  st.y[0] = st.y[1] = 0.5 * st.box;
  st.z[0] = st.z[1] = 10 * s.R;
  st.vx[0] = 0.5 * v, st.vx[1] = -0.5 * v;
  st.vy[0] = 0.5 * vt, st.vy[1] = -0.5 * vt;
  SoftSphereBackend b(s, st);
  const double h = b.time_step();
  double prev_d = distance(b.state(), 0, 1), t_in = -1, t_out = -1, max_overlap = 0;
  for (long k = 1; k < 10'000'000; ++k) {
    b.advance_to(k * h);
    const State& now = b.state();
    double d = distance(now, 0, 1);
    max_overlap = std::max(max_overlap, 2 * s.R - d);
    if (t_in < 0 && d < 2 * s.R) t_in = (k - 1) * h + h * (prev_d - 2 * s.R) / (prev_d - d);
    if (t_in >= 0 && d >= 2 * s.R) {
      t_out = (k - 1) * h + h * (2 * s.R - prev_d) / (d - prev_d);
      double vn = now.vx[0] - now.vx[1];
      // Slip of the contact point of sphere 0 relative to 1, along y, with n = +x: u = v_rel + R (w0 + w1) x
      // n, whose y component is + R (w0z + w1z).
      double slip = (now.vy[0] - now.vy[1]) + s.R * (now.wz[0] + now.wz[1]);
      double vt_after = now.vy[0] - now.vy[1];
      return {-vn / v, t_out - t_in, vt != 0 ? slip / vt : 0.0, max_overlap, vt != 0 ? vt_after / vt : 0.0};
    }
    prev_d = d;
  }
  FAIL("spheres never separated");
  return {};
}

Scene pair_scene(double dt_fraction) {
  Scene s = free_scene(2);
  s.gamma_s = 0;
  s.dt_fraction = dt_fraction;
  return s;
}

}  // namespace

TEST_CASE("head-on pair: restitution and contact duration at the default step", "[soft][law]") {
  // One onset phase; the worst phase is 0.54% off at t_c/50 (see the next test and docs/BENCHMARKS.md).
  for (bool clipped : {false, true}) {
    Scene s = pair_scene(50);
    s.clip_normal_force = clipped;
    Measured m = collide(s, 0.1, 0, 1e-5);
    INFO("clipped " << clipped);
    CHECK(m.restitution == Approx(restitution(s, ContactGeometry::pair)).epsilon(0.005));
    CHECK(m.duration == Approx(contact_duration(s, ContactGeometry::pair)).epsilon(0.02));
  }
}

TEST_CASE("sphere dropped on a still plate: wall restitution", "[soft][law]") {
  for (bool clipped : {false, true}) {
    Scene s = free_scene(1);
    s.plate = true;
    s.gamma_s = 0;
    s.clip_normal_force = clipped;
    State st = empty_state(s);
    st.x[0] = st.y[0] = 0.5 * st.box;
    st.z[0] = s.R + 3e-6;
    st.vz[0] = -0.1;
    SoftSphereBackend b(s, st);
    const double h = b.time_step();
    double v_after = 0;
    for (long k = 1; k < 100000; ++k) {
      b.advance_to(k * h);
      if (b.state().z[0] > s.R + 1e-6 && b.state().vz[0] > 0) {
        v_after = b.state().vz[0];
        break;
      }
    }
    INFO("clipped " << clipped);
    CHECK(v_after / 0.1 == Approx(restitution(s, ContactGeometry::wall)).epsilon(0.005));
  }
}

TEST_CASE("sphere left on a still plate settles at the static overlap m g / (Y m)", "[soft][law]") {
  Scene s = free_scene(1);
  s.plate = true;
  s.g = 9.8;
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = s.R;
  SoftSphereBackend b(s, st);
  b.advance_to(0.3);  // thirty damping times 2/gamma_n
  CHECK(s.R - b.state().z[0] == Approx(s.g / s.Y).epsilon(1e-6));
  CHECK(std::abs(b.state().vz[0]) < 1e-9);
}

TEST_CASE("oblique pair: tangential restitution with rotation", "[soft][law]") {
  Scene s = free_scene(2);
  s.dt_fraction = 200;
  // Slow normal approach: the line of centres turns by ~ u_t t_c / 2R during the contact, which tilts
  // the normal impulse into the tangential direction by a fraction ~ v_n t_c / 2R of it; at v_n = 2 mm/s
  // that is 0.1%.
  for (auto reading : {TangentialVelocity::contact_point, TangentialVelocity::translational}) {
    s.tangential_velocity = reading;
    Measured m = collide(s, 0.002, 0.001, 1e-7);
    // The friction relaxes the slip it sees as exp(-k gamma_s t): k = 7 for the contact point (spin
    // included), k = 2 for the translational velocities alone; the ratio is -beta_t.
    bool spin = reading == TangentialVelocity::contact_point;
    INFO("contact-point reading " << spin);
    CHECK((spin ? m.slip_ratio : m.translational_ratio) ==
          Approx(-tangential_restitution(s, ContactGeometry::pair)).epsilon(0.005));
  }
}

TEST_CASE("oblique impact on a still plate: tangential restitution against the plate", "[soft][law]") {
  Scene s = free_scene(1);
  s.plate = true;
  s.dt_fraction = 200;
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = s.R + 1e-7;
  st.vz[0] = -0.05, st.vx[0] = 0.02;
  SoftSphereBackend b(s, st);
  b.advance_to(0.01);
  const State& q = b.state();
  // Slip of the contact point on the plate: vx - R wy (contact point at -R z).
  double slip = q.vx[0] - s.R * q.wy[0];
  CHECK(slip / 0.02 == Approx(-tangential_restitution(s, ContactGeometry::wall)).epsilon(0.005));
  CHECK(q.vz[0] / 0.05 == Approx(restitution(s, ContactGeometry::wall)).epsilon(0.005));
}

TEST_CASE("oblique pair conserves momentum and angular momentum about the contact point", "[soft]") {
  Scene s = free_scene(2);
  State st = empty_state(s);
  double c = 0.5 * st.box;
  st.x[0] = c - 1.01 * s.R, st.x[1] = c + 1.01 * s.R;
  st.y[0] = c - 0.3 * s.R, st.y[1] = c + 0.3 * s.R;
  st.z[0] = st.z[1] = 10 * s.R;
  st.z[1] += 0.2 * s.R;
  st.vx[0] = 0.05, st.vx[1] = -0.04, st.vy[1] = -0.01, st.vz[0] = 0.003;
  st.wx[0] = 3, st.wz[1] = -7;
  const double I = 0.4 * s.m * s.R * s.R;
  auto angular_momentum = [&](const State& q, double px, double py, double pz) {
    Eigen::Vector3d L(0, 0, 0);
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector3d r(q.x[i] - px, q.y[i] - py, q.z[i] - pz), v(q.vx[i], q.vy[i], q.vz[i]);
      L += s.m * r.cross(v) + I * Eigen::Vector3d(q.wx[i], q.wy[i], q.wz[i]);
    }
    return L;
  };
  auto momentum = [&](const State& q) -> Eigen::Vector3d {
    return Eigen::Vector3d(q.vx.sum(), q.vy.sum(), q.vz.sum()) * s.m;
  };
  double px = c, py = c, pz = 10.1 * s.R;  // the (future) contact point, fixed in space
  Eigen::Vector3d L0 = angular_momentum(st, px, py, pz), P0 = momentum(st);
  SoftSphereBackend b(s, st);
  b.advance_to(0.05);
  CHECK(b.counters()["pair_contact_steps"] > 10);
  // The state does not cross the periodic edge here, so the unwrapped positions are the wrapped ones.
  Eigen::Vector3d L1 = angular_momentum(b.state(), px, py, pz), P1 = momentum(b.state());
  INFO("L0 " << L0.transpose() << "  dL " << (L1 - L0).transpose() << "  dP " << (P1 - P0).transpose());
  // Rounding leaves ~1e-11 of L0; a lever arm of R instead of d/2 would break it by ~1e-3 of L0.
  CHECK((L1 - L0).norm() < 1e-9 * L0.norm());
  CHECK((P1 - P0).norm() < 1e-12 * P0.norm());
}

TEST_CASE("lever_arm = radius (LAMMPS' reading) spins a pair R / (d/2) times faster and breaks L", "[soft]") {
  // Two spheres overlapping to d = 1.9 R, sliding past each other, no spin: over the first steps the slip is
  // the same for both readings, so the spin gained scales with the lever.
  auto spin_after = [](const std::string& lever, int steps, double& dL) {
    Scene s = free_scene(2);
    s.lever_arm = lever == "radius" ? LeverArm::radius : LeverArm::contact;
    State st = empty_state(s);
    const double c = 0.5 * st.box;
    st.x[0] = c - 0.95 * s.R, st.x[1] = c + 0.95 * s.R, st.y[0] = st.y[1] = c, st.z[0] = st.z[1] = 10 * s.R;
    st.vy[0] = 0.05, st.vy[1] = -0.05;
    SoftSphereBackend b(s, st);
    b.advance_to(b.time() + steps * b.time_step());
    const State& q = b.state();
    const double I = 0.4 * s.m * s.R * s.R;
    auto Lz = [&](const State& z) {
      double L = 0;
      for (int i = 0; i < 2; ++i) L += s.m * ((z.x[i] - c) * z.vy[i] - (z.y[i] - c) * z.vx[i]) + I * z.wz[i];
      return L;
    };
    dL = std::abs(Lz(q) - Lz(st)) / std::abs(Lz(st));
    return q.wz[0];
  };
  double dL_contact, dL_radius;
  const double w_contact = spin_after("contact", 2, dL_contact),
               w_radius = spin_after("radius", 2, dL_radius);
  REQUIRE(w_contact != 0);
  CHECK(w_radius / w_contact == Approx(1 / 0.95).epsilon(1e-3));
  CHECK(dL_contact < 1e-12);
  CHECK(dL_radius > 1e-6);  // the torque's lever is not the force's: angular momentum drifts
}

TEST_CASE("on the plate the contact lever is the height z - z_p, lever_arm = radius takes R", "[soft]") {
  // A sphere pressed 0.05 R into a still plate, sliding along x without spin: over the first steps the slip
  // is the same for both readings, so the spin gained scales with the lever, 0.95 R against R.
  auto spin_after = [](LeverArm lever) {
    Scene s = free_scene(1);
    s.plate = true, s.lever_arm = lever;
    State st = empty_state(s);
    st.x[0] = st.y[0] = 0.5 * st.box, st.z[0] = 0.95 * s.R, st.vx[0] = 0.05;
    SoftSphereBackend b(s, st);
    b.advance_to(2 * b.time_step());
    return b.state().wy[0];
  };
  const double contact = spin_after(LeverArm::contact), radius = spin_after(LeverArm::radius);
  REQUIRE(contact != 0);
  CHECK(contact > 0);  // friction against +x slip spins the sphere about +y (rolling forward)
  CHECK(radius / contact == Approx(1 / 0.95).epsilon(2e-3));
}

TEST_CASE("a collision across the periodic edge equals the same collision in the middle", "[soft]") {
  Scene s = free_scene(2);
  s.gamma_s = 100;
  Measured middle = collide(s, 0.1, 0.01, 2e-6);
  Measured edge = collide(s, 0.1, 0.01, 2e-6, 0.0);
  CHECK(edge.restitution == Approx(middle.restitution).epsilon(1e-9));
  CHECK(edge.slip_ratio == Approx(middle.slip_ratio).epsilon(1e-9));
  CHECK(edge.duration == Approx(middle.duration).epsilon(1e-6));
}

TEST_CASE("elastic limit: a dense periodic gas conserves momentum and, as dt shrinks, energy", "[soft]") {
  auto run = [](double fraction) {
    Scene s = free_scene(400, 0.4);
    s.gamma_n = 0, s.gamma_s = 0;
    s.initial_speed = 0.1;
    s.dt_fraction = fraction;
    State st = initial_state(s);
    st.vz.setZero();  // planar gas: every contact stays in the plane
    SoftSphereBackend b(s, st);
    auto energy = [&](const State& q) {
      double kinetic = 0.5 * s.m * (q.vx.square() + q.vy.square() + q.vz.square()).sum(), elastic = 0;
      for (int i = 0; i < q.size(); ++i)
        for (int j = i + 1; j < q.size(); ++j) {
          double d = distance(q, i, j);
          if (d < 2 * s.R) elastic += 0.5 * s.Y * s.m * (2 * s.R - d) * (2 * s.R - d);
        }
      return kinetic + elastic;
    };
    double e0 = energy(b.state()), p0x = b.state().vx.sum(), worst = 0;
    for (int k = 1; k <= 40; ++k) {
      b.advance_to(k * 0.0025);
      worst = std::max(worst, std::abs(energy(b.state()) - e0) / e0);
    }
    double contacts = b.counters()["pair_contact_steps"];
    double dp = std::abs(b.state().vx.sum() - p0x);
    return std::tuple{worst, dp, contacts};
  };
  auto [err50, dp50, contacts50] = run(50);
  auto [err200, dp200, contacts200] = run(200);
  CHECK(contacts50 > 1000);  // many collisions happened
  CHECK(dp50 < 1e-13);
  CHECK(dp200 < 1e-13);
  CHECK(err50 < 0.01);
  CHECK(err200 < err50 / 8);  // second order: 16x for a fourfold smaller step
}

TEST_CASE("every overlapping pair is in the neighbour list at every step of a hot dense gas", "[soft]") {
  // The backend counts the overlapping pairs it evaluates; a brute-force search over all pairs of the state
  // must find the same number at every step. A list rebuilt too late misses pairs that closed in unseen.
  Scene s = free_scene(150, 0.55);
  s.layout = InitialLayout::lattice;
  s.initial_speed = 0.15;  // hot: spheres cross the skin in tens of steps
  s.gamma_s = 0;
  SoftSphereBackend b(s, initial_state(s));
  const double h = b.time_step();
  double counted_before = b.counters()["pair_contact_steps"];
  int mismatches = 0, contacts_seen = 0;
  for (int k = 1; k <= 3000; ++k) {
    b.advance_to(k * h);
    const double counted = b.counters()["pair_contact_steps"];
    const State& q = b.state();
    int brute = 0;
    for (int i = 0; i < q.size(); ++i)
      for (int j = i + 1; j < q.size(); ++j) brute += distance(q, i, j) < 2 * s.R;
    mismatches += brute != static_cast<int>(counted - counted_before);
    contacts_seen += brute;
    counted_before = counted;
  }
  CHECK(contacts_seen > 1000);
  CHECK(b.counters()["neighbour_rebuilds"] > 50);
  CHECK(mismatches == 0);
}

namespace {
// Steps `b` one step at a time and counts, at every step, the overlapping pairs a brute-force search of the
// state finds against the pairs the backend evaluated in contact: returns the steps where they differ.
int list_misses(SoftSphereBackend& b, double radius, int steps, int& contacts_seen) {
  const double h = b.time_step();
  const double t0 = b.time();
  double counted_before = b.counters()["pair_contact_steps"];
  int mismatches = 0;
  for (int k = 1; k <= steps; ++k) {
    b.advance_to(t0 + k * h);
    const double counted = b.counters()["pair_contact_steps"];
    const State& q = b.state();
    int brute = 0;
    for (int i = 0; i < q.size(); ++i)
      for (int j = i + 1; j < q.size(); ++j) brute += distance(q, i, j) < 2 * radius;
    mismatches += brute != static_cast<int>(counted - counted_before);
    contacts_seen += brute;
    counted_before = counted;
  }
  return mismatches;
}
}  // namespace

TEST_CASE("the neighbour list keeps up with fast vertical motion and with one sphere moving alone",
          "[soft]") {
  // Vertical: 64 pairs, each a sphere 4 R above another and 0.6 R aside, closing at up to 1.5 m/s along z
  // and bouncing apart the same way: the pairs meet through dz alone (a displacement test that forgot dz
  // would not rebuild the list in time).
  Scene v = free_scene(128, 0.05);
  v.gamma_s = 0;
  State bob = empty_state(v);
  const double cell = bob.box / 8;
  for (int k = 0; k < 64; ++k) {
    const double x = (k % 8 + 0.5) * cell, y = (k / 8 + 0.5) * cell, speed = 0.5 + k / 64.0;
    bob.x[2 * k] = x, bob.y[2 * k] = y, bob.z[2 * k] = 10 * v.R, bob.vz[2 * k] = 0.5 * speed;
    bob.x[2 * k + 1] = x + 0.6 * v.R, bob.y[2 * k + 1] = y, bob.z[2 * k + 1] = 14 * v.R;
    bob.vz[2 * k + 1] = -0.5 * speed;
  }
  {
    SoftSphereBackend b(v, bob);
    int contacts = 0;
    CHECK(list_misses(b, v.R, 2000, contacts) == 0);
    CHECK(contacts > 300);
    CHECK(b.counters()["neighbour_rebuilds"] > 10);
  }
  Scene s = free_scene(150, 0.55);
  s.layout = InitialLayout::lattice;
  s.gamma_s = 0;
  // Alone: a still lattice and one sphere shot through it at 1 m/s; it alone crosses the skin (a rebuild
  // waiting for many spheres, or for the mean displacement, would let it pass through its neighbours).
  State lone = initial_state(s);
  for (int i = 0; i < lone.size(); ++i) lone.vx[i] = lone.vy[i] = lone.vz[i] = 0;
  lone.vx[0] = 0.8, lone.vy[0] = 0.6;
  {
    SoftSphereBackend b(s, lone);
    int contacts = 0;
    CHECK(list_misses(b, s.R, 2000, contacts) == 0);
    CHECK(contacts > 20);
    CHECK(b.counters()["neighbour_rebuilds"] > 5);
  }
}
