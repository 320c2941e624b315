// The event-driven backend under law = hertz: its speed-dependent restitution (eventdriven/speed_restitution)
// against the law's own integration and the soft backend's collisions, and a ball bouncing on a still plate
// through the exact map v' = e(v) v.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/drive.hpp"
#include "core/hertz_law.hpp"
#include "core/spring_dashpot.hpp"
#include "eventdriven/ed_backend.hpp"
#include "eventdriven/speed_restitution.hpp"
#include "helpers.hpp"
#include "softsphere/collision_probe.hpp"

using namespace shaker;

TEST_CASE("the event-driven Hertz restitution table equals the law's integration at every speed",
          "[hertz][ed]") {
  for (const char* clip : {"false", "true"}) {
    const Scene s = default_scene({"law=hertz", std::string("clip_normal_force=") + clip});
    for (auto geometry : {ContactGeometry::pair, ContactGeometry::wall}) {
      const SpeedRestitution table(s, geometry);
      const HertzLaw law = hertz_law(s, geometry);
      // Seven decades, and between the tabulated values of a (a = A / tau ~ v^{1/5}).
      for (double v : {1e-6, 3.7e-5, 1e-3, 0.0213, 0.5, 1.0, 2.7}) {
        const HertzCollision exact = law.at(v);
        INFO("clip " << clip << " v = " << v);
        CHECK(table.normal(v) == Approx(exact.restitution).epsilon(1e-8));
        CHECK(table.contact_duration(v) == Approx(exact.contact_duration).epsilon(1e-8));
        CHECK(table.tangential(v) ==
              Approx(slip_restitution(s, geometry, exact.contact_duration)).epsilon(1e-8));
        double e, beta;  // the pair a collision takes from one look-up
        table.at(v, e, beta);
        CHECK(e == Approx(exact.restitution).epsilon(1e-8));
        CHECK(beta == Approx(slip_restitution(s, geometry, exact.contact_duration)).epsilon(1e-8));
      }
      CHECK(table.normal(0) == 1);
    }
  }
}

TEST_CASE("the event-driven Hertz restitution is the soft Hertz law's collisions", "[hertz][ed][soft]") {
  const Scene s = default_scene({"law=hertz", "gamma_s=0"});
  const SpeedRestitution pair(s, ContactGeometry::pair), wall(s, ContactGeometry::wall);
  for (double v : {1e-3, 1e-2, 1e-1, 0.5}) {
    INFO("v = " << v);
    // At t_c/400 the soft integration's error is below 1e-5 (second order from 2.5e-4 at t_c/50).
    const double tc_pair = pair.contact_duration(v), tc_wall = wall.contact_duration(v);
    CHECK(probe_pair(s, v, 0, tc_pair / 400, 0.3).restitution == Approx(pair.normal(v)).margin(2e-5));
    CHECK(probe_wall(s, v, 0, tc_wall / 400, 0.3).restitution == Approx(wall.normal(v)).margin(2e-5));
  }
}

TEST_CASE("an event-driven Hertz ball on a still plate bounces by the map v' = e(v) v", "[hertz][ed]") {
  Scene s = test::free_scene(1);
  s.plate = true, s.g = 9.8, s.Gamma = 0, s.law = ContactLawKind::hertz;
  s.hertz_K = 7.357e8, s.hertz_A = 1.772e-5;  // the paper's law matched at 1 m/s (docs/MODEL.md)
  s.rest_speed = 1e-9;
  State st = test::empty_state(s);
  const double h0 = 0.01;  // dropped from rest 1 cm above contact
  st.x[0] = st.y[0] = 0.5 * st.box, st.z[0] = s.R + h0;
  EventDrivenBackend b(s, st);
  // The map from the law's own integration, not from the backend's table.
  const HertzLaw law = hertz_law(s, ContactGeometry::wall);
  double v = std::sqrt(2 * s.g * h0), t = std::sqrt(2 * h0 / s.g), previous_e = 0;
  for (int bounce = 0; bounce < 4; ++bounce) {
    const double e = law.at(v).restitution, after = e * v;
    CHECK(e > previous_e);  // slower impacts are more elastic
    previous_e = e;
    b.advance_to(t + 1e-6);  // just after the impact: vz = v' - g 1e-6 exactly on the parabola
    INFO("bounce " << bounce << " at " << v << " m/s");
    CHECK(b.state().vz[0] + s.g * 1e-6 == Approx(after).epsilon(1e-7));
    t += 2 * after / s.g, v = after;
  }
  CHECK(b.counters()["plate_collisions"] == 4);
}

TEST_CASE("an event-driven Hertz ball keeps the period-one orbit of its speed-dependent restitution",
          "[hertz][ed]") {
  // Take-off at V = g T / 2 (a flight of one period), landing at -V: the plate's velocity at impact is
  // V (1 - e) / (1 + e) with e = e(w) at the closing speed w = 2 V / (1 + e(w)), a fixed point solved here
  // with the law's own integration (not the backend's table).
  Scene s = test::free_scene(1);
  s.plate = true, s.g = 9.8, s.nu = 70, s.Gamma = 0.9, s.law = ContactLawKind::hertz;
  s.hertz_K = 7.357e8, s.hertz_A = 1.772e-5, s.rest_speed = 1e-9;
  const double w = s.omega(), T = 2 * std::numbers::pi / w, A = s.amplitude(), V = s.g * T / 2;
  const HertzLaw law = hertz_law(s, ContactGeometry::wall);
  double closing = V;
  for (int k = 0; k < 60; ++k) closing = 2 * V / (1 + law.at(closing).restitution);
  const double e = law.at(closing).restitution, vp = V * (1 - e) / (1 + e);
  // With the law's restitution at 1 m/s held constant the plate would meet the ball twice as fast.
  const double e_fast = law.at(1.0).restitution;
  CHECK(V * (1 - e_fast) / (1 + e_fast) > 1.5 * vp);
  const double t_star = (2 * std::numbers::pi + std::asin(-vp / (A * w))) / w;  // the plate decelerating
  State st = test::empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box, st.time = t_star;
  Drive d(s);
  st.z[0] = d.plate_height(t_star) + s.R, st.vz[0] = V;
  EventDrivenBackend b(s, st);
  const double later = t_star + 200 * T;
  b.advance_to(later + 1e-6);  // just after the 200th impact
  CHECK(b.counters()["plate_collisions"] == 200);
  CHECK(b.state().vz[0] + s.g * 1e-6 == Approx(V).epsilon(1e-6));
  CHECK(b.state().z[0] - s.R - d.plate_height(later) == Approx(V * 1e-6).epsilon(1e-3));
}
