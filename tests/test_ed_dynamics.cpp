// Event-driven backend end to end: conservation, coming to rest, the single ball's exact orbits, hard cases.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/spring_dashpot.hpp"
#include "eventdriven/ed_backend.hpp"
#include "helpers.hpp"

using namespace shaker;
using shaker::test::empty_state;
using shaker::test::free_scene;

namespace {
double mechanical_energy(const State& s, double g) {
  return (0.5 * (s.vx.square() + s.vy.square() + s.vz.square()) + g * s.z).sum();
}

Scene ball_scene(double gamma) {
  Scene s = free_scene(1);
  s.plate = true;
  s.g = 9.8;
  s.nu = 70;
  s.Gamma = gamma;
  s.e_wall = 0.95;
  return s;
}
}  // namespace

TEST_CASE("elastic limit: kinetic plus potential energy conserved to 1e-10 over 1e6 events", "[ed]") {
  Scene s = free_scene(200, 0.3);
  s.plate = true;
  s.g = 9.8;
  s.Gamma = 0;  // still plate
  s.e = 1, s.e_wall = 1;
  s.rest_speed = 1e-12;
  s.initial_speed = 0.1;
  State st = initial_state(s);
  EventDrivenBackend b(s, st);
  double e0 = mechanical_energy(b.state(), s.g);
  double t = 0;
  while (b.counters()["events"] < 1e6) {
    t += 0.05;
    b.advance_to(t);
  }
  CHECK(b.counters()["pair_collisions"] > 1e5);
  CHECK(b.counters()["plate_collisions"] > 1e4);
  CHECK(std::abs(mechanical_energy(b.state(), s.g) - e0) < 1e-10 * e0);
  CHECK(b.check_consistency(1e-9) == "");
}

TEST_CASE("a ball dropped on a still plate comes to rest in finite time and finitely many events", "[ed]") {
  Scene s = ball_scene(0);
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = s.R + 0.01;  // dropped from 1 cm
  EventDrivenBackend b(s, st);
  // Zeno time of the bouncing series: fall time plus sum of flights 2 e^k v / g.
  double v = std::sqrt(2 * s.g * 0.01), zeno = std::sqrt(2 * 0.01 / s.g) + 2 * 0.95 * v / (s.g * (1 - 0.95));
  b.advance_to(zeno);
  const State& q = b.state();
  CHECK(b.counters()["remedy_rest_on_plate"] == 1);
  CHECK(q.z[0] == s.R);
  CHECK(q.vz[0] == 0);
  // Bounces until the rebound speed falls below g t_c,wall / 2 = 4.9 mm/s: ln(4.9e-3 / (0.95 v)) / ln
  // 0.95 of them.
  const double rest = 0.5 * s.g * contact_duration(s, ContactGeometry::wall);  // the documented default
  double expected = std::log(rest / (0.95 * v)) / std::log(0.95) + 1;
  CHECK(b.counters()["plate_collisions"] == Approx(expected).margin(1.5));
}

TEST_CASE("single ball on the period-one orbit: <vz^2>/2 = E_1 = (1/6)(pi g / omega)^2 to 1e-6",
          "[ed][paper]") {
  Scene s = ball_scene(0.9);
  const double w = s.omega(), T = 2 * std::numbers::pi / w, e = s.e_wall, A = s.amplitude();
  // Flight of exactly one period: take-off speed g T / 2 (absolute); the plate's velocity at impact must then
  // be g T (1 - e) / (2 (1 + e)). Of the two impact phases the one with the plate decelerating is stable.
  double vp = s.g * T * (1 - e) / (2 * (1 + e));
  double phase = 2 * std::numbers::pi + std::asin(-vp / (A * w));  // sin = -vp/(A w), cos > 0: decelerating
  double t_star = phase / w;
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  // Start just after the impact at t_star, a hair above the plate, with the orbit's take-off speed.
  st.time = t_star;
  Drive d(s);
  st.z[0] = d.plate_height(t_star) + s.R;
  st.vz[0] = s.g * T / 2;
  REQUIRE(std::abs(d.plate_velocity(t_star) - vp) < 1e-12);
  EventDrivenBackend b(s, st);
  b.advance_to(t_star + 50.5 * T);  // settle, then average over whole periods from mid-flight
  double i0 = b.kinetic_integrals().vertical_square;
  b.advance_to(t_star + 250.5 * T);
  double i1 = b.kinetic_integrals().vertical_square;
  double E1 = std::pow(std::numbers::pi * s.g / w, 2) / 6;
  CHECK(E1 == Approx(8.16e-4).epsilon(1e-3));  // the paper's 8.16 cm^2/s^2
  CHECK(0.5 * (i1 - i0) / (200 * T) == Approx(E1).epsilon(1e-6));
  CHECK(b.counters()["plate_collisions"] == Approx(250).margin(1));
}

TEST_CASE("single ball resting on the plate below Gamma = 1: <vz^2>/2 = A^2 omega^2 / 4", "[ed][paper]") {
  Scene s = ball_scene(0.5);
  State st = empty_state(s);
  Drive d(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = d.plate_height(0) + s.R, st.vz[0] = d.plate_velocity(0);
  EventDrivenBackend b(s, st);
  const double T = 2 * std::numbers::pi / s.omega();
  b.advance_to(100 * T);
  double avg = 0.5 * b.kinetic_integrals().vertical_square / (100 * T);
  double A = s.amplitude();
  CHECK(avg == Approx(A * A * s.omega() * s.omega() / 4).epsilon(1e-9));
  CHECK(b.counters()["events"] == 0);
}

TEST_CASE("above Gamma = 1 a resting ball leaves the plate when it accelerates down faster than g", "[ed]") {
  Scene s = ball_scene(1.5);
  State st = empty_state(s);
  Drive d(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  double t0 = 0.5 / s.nu;  // plate at the bottom, accelerating up: the ball rests
  st.time = t0;
  st.z[0] = d.plate_height(t0) + s.R, st.vz[0] = d.plate_velocity(t0);
  EventDrivenBackend b(s, st);
  b.advance_to(t0 + 0.3 / s.nu);
  CHECK(b.counters()["plate_departures"] == 0);
  // cos(omega t) = 1/Gamma first after t0 at phase 2 pi - acos(1/Gamma).
  double t_leave = (2 * std::numbers::pi - std::acos(1 / 1.5)) / s.omega();
  b.advance_to(t_leave - 1e-9);
  CHECK(b.counters()["plate_departures"] == 0);
  b.advance_to(t_leave + 1e-4);
  CHECK(b.counters()["plate_departures"] == 1);
  CHECK(b.state().z[0] - s.R > d.plate_height(b.time()));
}

TEST_CASE("dense hexagonal cluster resting on the plate, hit by a fast sphere: finishes, no overlap",
          "[ed][hard]") {
  Scene s = free_scene(101, 0.7);
  s.plate = true;
  s.g = 9.8;
  s.nu = 70;
  s.Gamma = 0.8;
  s.layout = InitialLayout::lattice;
  s.N = 100;
  State lattice = initial_state(s);
  s.N = 101;
  State st = empty_state(s);
  Drive d(s);
  for (int i = 0; i < 100; ++i) {
    st.x[i] = lattice.x[i] * st.box / lattice.box, st.y[i] = lattice.y[i] * st.box / lattice.box;
    st.z[i] = d.plate_height(0) + s.R, st.vz[i] = d.plate_velocity(0);
  }
  st.x[100] = st.x[50], st.y[100] = st.y[50] + 0.3 * s.R, st.z[100] = 6 * s.R, st.vz[100] = -0.5;
  EventDrivenBackend b(s, st);
  for (int k = 1; k <= 40; ++k) {
    b.advance_to(k * 0.5 / s.nu);
    INFO("t = " << b.time());
    REQUIRE(b.check_consistency(1e-9) == "");
  }
  CHECK(b.counters()["pair_collisions"] > 10);
}

TEST_CASE("a stack that collapses without remedies finishes with them", "[ed][hard]") {
  // A sphere dropped on a sphere resting on a still plate (e = 0.5): hard spheres would collide infinitely
  // often in finite time as the stack settles, since hard spheres cannot rest on one another.
  auto stack = [](double tc_model, double rest_speed) {
    Scene s = free_scene(2);
    s.plate = true, s.g = 9.8, s.Gamma = 0, s.e = 0.5;
    s.tc_model = tc_model, s.rest_speed = rest_speed;
    State st = empty_state(s);
    st.x[0] = st.x[1] = st.y[0] = st.y[1] = 0.5 * st.box;
    st.z[0] = s.R, st.z[1] = 3 * s.R + 0.002;
    return std::pair{s, st};
  };
  auto [s, st] = stack(0, 0);
  EventDrivenBackend b(s, st);
  for (int k = 1; k <= 20; ++k) {
    b.advance_to(k * 0.05);
    REQUIRE(b.check_consistency(1e-9) == "");
  }
  CHECK(b.counters()["events"] < 2e4);  // about 5e3 per second once settled
  CHECK(b.counters()["remedy_min_rebound"] > 0);
  CHECK(b.state().z[1] ==
        Approx(3 * s.R).epsilon(1e-3));  // the top sphere sits (bouncing by microns) on the other
  // Without the remedies the run stops with a diagnostic instead of stalling.
  auto [s2, st2] = stack(1e-300, 1e-300);
  EventDrivenBackend collapsing(s2, st2);
  CHECK_THROWS_AS(collapsing.advance_to(1.0), IntegrityError);
}

TEST_CASE("event-driven: same seed gives bit-identical results", "[ed]") {
  Scene s = default_scene({"N=300", "Gamma=1.5"});
  auto once = [&] {
    EventDrivenBackend b(s, initial_state(s));
    b.advance_to(10 / s.nu);
    return b.state();
  };
  State a = once(), c = once();
  CHECK(a == c);
}

TEST_CASE("the paper's layer through the event-driven backend keeps its books at every Gamma and protocol",
          "[ed]") {
  // No overlap, nobody under the plate, calendar in order, checked twice per cycle; includes a ramp and a
  // schedule, whose drive changes force global re-prediction.
  for (auto overrides :
       std::vector<std::vector<std::string>>{{"Gamma=2"},
                                             {"Gamma=1"},
                                             {"Gamma=0.7"},
                                             {"Gamma=0.5"},
                                             {"Gamma=1.5", "protocol=ramp", "tau=0.5", "ramp_hold_cycles=10"},
                                             {"protocol=schedule", "schedule=3:10, 1:10, 0.6:20"}}) {
    overrides.push_back("N=500");
    Scene s = default_scene(overrides);
    EventDrivenBackend b(s, initial_state(s));
    INFO(overrides.front());
    for (int k = 1; k <= 80; ++k) {
      b.advance_to(0.5 * k / s.nu);
      INFO("t = " << b.time());
      REQUIRE(b.check_consistency(1e-9) == "");
    }
    CHECK(b.counters()["pair_collisions"] > 1000);
  }
}

namespace {
// Closest approach over every pair and every periodic image within two boxes (not the nearest image alone):
// in a small box a sphere can meet an image of its neighbour that is not the nearest one.
double min_distance_all_images(const State& s) {
  double best = 1e300;
  for (int i = 0; i < s.size(); ++i)
    for (int j = i + 1; j < s.size(); ++j)
      for (int a = -2; a <= 2; ++a)
        for (int b = -2; b <= 2; ++b) {
          double dx = s.x[j] - s.x[i] + a * s.box, dy = s.y[j] - s.y[i] + b * s.box, dz = s.z[j] - s.z[i];
          best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz));
        }
  return best;
}
}  // namespace

TEST_CASE("small periodic boxes: refused below 8 R, exact from there (brute force over all images)", "[ed]") {
  // Before, N = 2 at rho = 0.5 (L = 3.5 R) reached a closest approach of 0.454 R, and N = 7-9 at the
  // paper's density 1.26-1.52 R, with exit 0.
  for (auto [n, rho] : {std::pair{2, 0.5}, std::pair{9, 0.463}}) {
    Scene s = default_scene({"N=" + std::to_string(n), "rho=" + std::to_string(rho)});
    CHECK_THROWS_AS(EventDrivenBackend(s, initial_state(s)), InputError);
  }
  // The smallest allowed boxes, at the paper's density and denser, gas and near the transition.
  int samples = 0;
  for (int n : {11, 12, 16, 24})
    for (const char* gamma : {"Gamma=2", "Gamma=0.8"}) {
      Scene s = default_scene({"N=" + std::to_string(n), "rho=0.5", gamma, "seed=" + std::to_string(n)});
      INFO("N = " << n << " " << gamma << ", L = " << s.box_side() / s.R << " R");
      EventDrivenBackend b(s, initial_state(s));
      for (int k = 1; k <= 400; ++k) {
        b.advance_to(k * 0.05 / s.nu);
        REQUIRE(min_distance_all_images(b.state()) >= 2 * s.R * (1 - 1e-9));
        ++samples;
      }
    }
  CHECK(samples == 3200);
}

TEST_CASE("a new event-driven backend's counters start at zero and count what happens", "[ed]") {
  // One ball on a still plate, dropped from 1 cm: no pair, no cell crossing in the middle of a wide box.
  Scene s = ball_scene(0);
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = s.R + 0.01;
  EventDrivenBackend b(s, st);
  for (const auto& [name, count] : b.counters()) {
    INFO(name);
    CHECK(count == 0);
  }
  b.advance_to(std::sqrt(2 * 0.01 / s.g) + 1e-6);  // just past the first impact
  CHECK(b.counters()["plate_collisions"] == 1);
  CHECK(b.counters()["pair_collisions"] == 0);
}
