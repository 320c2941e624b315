// How the scene's collision parameters reach the event-driven backend, read off whole collisions through it:
// e and e_wall, beta and beta_wall each on its own contact, match = soft taking all four from the soft law's
// closed forms, the TC window's semantics (a repeat collision inside it is elastic, one outside is not) and
// the minimum-rebound kick shared equally. Expected values are hand-computed from the collision rules.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/archive.hpp"
#include "core/spring_dashpot.hpp"
#include "eventdriven/ed_backend.hpp"
#include "helpers.hpp"

using namespace shaker;
using shaker::test::empty_state;
using shaker::test::free_scene;

namespace {
// Spheres 0 and 1 touching along x around the box centre, closing at `v`, slipping along y at `slip` (contact
// point, with spin), colliding almost at once.
State pair_state(const Scene& s, double v, double slip) {
  State st = empty_state(s);
  const double c = 0.5 * st.box, gap = 1e-12;  // the slip barely turns the line of centres
  st.x[0] = c - s.R - gap, st.x[1] = c + s.R + gap;
  st.y[0] = st.y[1] = c, st.z[0] = st.z[1] = 10 * s.R;
  st.vx[0] = 0.5 * v, st.vx[1] = -0.5 * v;
  st.vy[0] = 0.25 * slip, st.vy[1] = -0.25 * slip;  // half the slip from translation
  st.wz[0] = st.wz[1] = 0.25 * slip / s.R;          // half from spin: u_y = dv_y + R (w0z + w1z)
  return st;
}

struct PairOutcome {
  double normal_ratio, slip_ratio;
};

PairOutcome collide_pair_through_backend(const Scene& s) {
  const double v = 0.1, slip = 0.04;
  EventDrivenBackend b(s, pair_state(s, v, slip));
  b.advance_to(1e-6);
  REQUIRE(b.counters()["pair_collisions"] == 1);
  const State& q = b.state();
  return {(q.vx[1] - q.vx[0]) / v, ((q.vy[0] - q.vy[1]) + s.R * (q.wz[0] + q.wz[1])) / slip};
}

// One sphere a hair above the still plate, falling at 0.5 m/s and slipping along x at 0.1
// m/s (half from spin).
PairOutcome bounce_on_plate_through_backend(Scene s) {
  s.plate = true, s.g = 9.8, s.Gamma = 0;
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = s.R + 1e-9, st.vz[0] = -0.5;
  st.vx[0] = 0.05, st.wy[0] = -0.05 / s.R;  // u_x = v_x - R w_y = 0.1
  EventDrivenBackend b(s, st);
  const double t = 1e-6;
  b.advance_to(t);
  REQUIRE(b.counters()["plate_collisions"] == 1);
  const State& q = b.state();
  return {(q.vz[0] + s.g * t) / 0.5, (q.vx[0] - s.R * q.wy[0]) / 0.1};
}

Scene ed_scene(int n) {
  Scene s = free_scene(n);
  s.e = 0.8, s.e_wall = 0.6, s.beta = 0.3, s.beta_wall = 0.5;
  return s;
}
}  // namespace

TEST_CASE("e and beta act on pair collisions, e_wall and beta_wall on the plate, each its own",
          "[ed][parameters]") {
  const Scene s = ed_scene(2);
  const PairOutcome pair = collide_pair_through_backend(s);
  CHECK(pair.normal_ratio == Approx(0.8).epsilon(1e-8));
  CHECK(pair.slip_ratio == Approx(-0.3).epsilon(1e-8));
  const PairOutcome plate = bounce_on_plate_through_backend(ed_scene(1));
  // The flight after the bounce lasts under 1 us: g t is removed exactly, the impact time only to 1e-9 s.
  CHECK(plate.normal_ratio == Approx(0.6).epsilon(1e-6));
  CHECK(plate.slip_ratio == Approx(-0.5).epsilon(1e-9));
}

TEST_CASE("match = soft takes e, e_wall, beta and beta_wall from the soft law's closed forms",
          "[ed][parameters]") {
  Scene s = ed_scene(2);
  s.match = EdMatch::soft;
  const PairOutcome pair = collide_pair_through_backend(s);
  Scene one = ed_scene(1);
  one.match = EdMatch::soft;
  const PairOutcome plate = bounce_on_plate_through_backend(one);
  CHECK(pair.normal_ratio == Approx(restitution(s, ContactGeometry::pair)).epsilon(1e-8));
  CHECK(pair.slip_ratio ==
        Approx(-tangential_restitution(s, ContactGeometry::pair)).epsilon(1e-8));  // u_t -> -beta u_t
  CHECK(plate.normal_ratio == Approx(restitution(one, ContactGeometry::wall)).epsilon(1e-6));
  CHECK(plate.slip_ratio == Approx(-tangential_restitution(one, ContactGeometry::wall)).epsilon(1e-9));
  // The four are distinct for the paper's law, so a swap cannot pass.
  CHECK(std::abs(restitution(s, ContactGeometry::pair) - restitution(s, ContactGeometry::wall)) > 0.01);
  CHECK(std::abs(tangential_restitution(s, ContactGeometry::pair) -
                 tangential_restitution(s, ContactGeometry::wall)) > 0.01);
}

TEST_CASE("TC: a repeat collision inside the window is elastic, one just outside it is not",
          "[ed][remedies]") {
  // Sphere 0 hits 1 at rest; 1 then hits 2 after a delay set by the gap between them.
  auto second_collision = [](double delay) {
    Scene s = free_scene(3);
    s.e = 0.8, s.tc_model = 1e-4;
    State st = empty_state(s);
    const double c = 0.5 * st.box, v = 0.1, v1 = 0.5 * (1 + s.e) * v;  // 1's speed after the first collision
    st.x[1] = c, st.x[0] = c - 2 * s.R - 1e-9, st.x[2] = c + 2 * s.R + v1 * delay;
    for (int i = 0; i < 3; ++i) st.y[i] = c, st.z[i] = 10 * s.R;
    st.vx[0] = v;
    EventDrivenBackend b(s, st);
    b.advance_to(delay + 1e-5);
    REQUIRE(b.counters()["pair_collisions"] == 2);
    return std::pair{b.state().vx[2] / v1, b.counters()["remedy_tc_elastic"]};
  };
  auto [inside, elastic_inside] = second_collision(0.5e-4);
  CHECK(inside == Approx(1.0).epsilon(1e-6));  // elastic: the whole velocity passes on
  CHECK(elastic_inside == 1);
  auto [outside, elastic_outside] = second_collision(1.5e-4);
  CHECK(outside == Approx(0.9).epsilon(1e-6));  // (1 + e) / 2
  CHECK(elastic_outside == 0);
}

TEST_CASE("minimum rebound: a tilted gentle contact parts at rest_speed, the kick shared equally",
          "[ed][remedies]") {
  Scene s = free_scene(2);
  s.e = 0.5, s.rest_speed = 0.01;
  State st = empty_state(s);
  const double c = 0.5 * st.box, tilt = 0.6;  // n = (0.8, 0, 0.6)
  st.x[0] = c, st.z[0] = 10 * s.R;
  st.x[1] = c + 0.8 * (2 * s.R + 1e-9), st.z[1] = 10 * s.R + tilt * (2 * s.R + 1e-9);
  st.y[0] = st.y[1] = c;
  const double approach = 0.004;  // e * approach = 0.002 < rest_speed
  st.vx[0] = 0.8 * approach, st.vz[0] = tilt * approach;
  EventDrivenBackend b(s, st);
  b.advance_to(1e-6);
  REQUIRE(b.counters()["pair_collisions"] == 1);
  CHECK(b.counters()["remedy_min_rebound"] == 1);
  const State& q = b.state();
  const double parting = (q.vx[1] - q.vx[0]) * 0.8 + (q.vz[1] - q.vz[0]) * tilt;
  CHECK(parting == Approx(s.rest_speed).epsilon(1e-9));
  CHECK(q.vx[0] + q.vx[1] == Approx(0.8 * approach).epsilon(1e-9));  // momentum kept
  CHECK(q.vz[0] + q.vz[1] == Approx(tilt * approach).epsilon(1e-9));
}

TEST_CASE("the sample state carries the spins a collision leaves, and a loaded checkpoint's",
          "[ed][parameters]") {
  // The state is synced once before the collision, so a sync that kept its earlier spins would show here.
  const double v = 0.1, slip = 0.04;
  for (double beta : {0.3, -1.0}) {
    Scene s = ed_scene(2);
    s.beta = s.beta_wall = beta;
    const State before = pair_state(s, v, slip);
    EventDrivenBackend b(s, before);
    CHECK(b.state().wz[0] == before.wz[0]);
    b.advance_to(1e-6);
    REQUIRE(b.counters()["pair_collisions"] == 1);
    const State& q = b.state();
    // Rough: u_t -> -beta u_t, shared between spin and translation. Smooth: spins untouched.
    const double slip_after = (q.vy[0] - q.vy[1]) + s.R * (q.wz[0] + q.wz[1]);
    CHECK(slip_after == Approx(-beta * slip).epsilon(1e-8));
    if (beta == -1.0)
      CHECK(q.wz[0] == before.wz[0]);
    else
      CHECK(std::abs(q.wz[0] - before.wz[0]) > 1e-3 * before.wz[0]);

    // Into a backend built from another state (spins zero), synced before the load.
    ArchiveWriter writer;
    b.save(writer);
    State other = before;
    other.wx.setZero(), other.wy.setZero(), other.wz.setZero();
    EventDrivenBackend resumed(s, other);
    CHECK(resumed.state().wz[0] == 0.0);
    ArchiveReader reader(writer.bytes(), "in memory");
    resumed.load(reader);
    CHECK(resumed.state().wz[0] == q.wz[0]);
    CHECK(resumed.state().wz[1] == q.wz[1]);
  }
}
