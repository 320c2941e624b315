// The event-driven collapse remedies: each rule's logic at its boundaries, the defaults as documented, and
// how much of the Gamma = 2 gas they touch (at most 1% of the collisions each rule could touch).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/initial_state.hpp"
#include "core/scene.hpp"
#include "core/spring_dashpot.hpp"
#include "eventdriven/collapse_remedies.hpp"
#include "eventdriven/ed_backend.hpp"

using namespace shaker;

TEST_CASE("TC window: a thousandth of the soft pair contact by default, the whole contact or a given time",
          "[ed][remedies]") {
  const double contact = contact_duration(default_scene(), ContactGeometry::pair);
  CHECK(tc_window(default_scene()) == Approx(1e-3 * contact).epsilon(1e-12));
  CHECK(tc_window(default_scene({"tc_model=contact"})) == Approx(contact).epsilon(1e-12));
  CHECK(tc_window(default_scene({"tc_model=2e-5"})) == 2e-5);
  // Strictly inside the window of either sphere's previous collision.
  CHECK(tc_elastic(1.0, 1.0 - 0.5e-6, -1, 1e-6));
  CHECK(tc_elastic(1.0, -1, 1.0 - 0.5e-6, 1e-6));
  CHECK_FALSE(tc_elastic(1.0, 1.0 - 2e-6, 1.0 - 3e-6, 1e-6));
}

TEST_CASE("rest on the plate: touching, slow relative to it, and the plate not falling faster than g",
          "[ed][remedies]") {
  const double R = 0.595e-3, g = 9.8, v = 4e-3;
  CHECK(rests_on_plate(0, R, 0.5 * v, 0, g, v));
  CHECK(rests_on_plate(0, R, -0.5 * v, -g, g, v));             // approaching slowly, plate at exactly -g
  CHECK_FALSE(rests_on_plate(2e-9 * R, R, 0.5 * v, 0, g, v));  // a hair above the plate
  CHECK_FALSE(rests_on_plate(0, R, 1.5 * v, 0, g, v));         // too fast
  CHECK_FALSE(rests_on_plate(0, R, -1.5 * v, 0, g, v));
  CHECK_FALSE(rests_on_plate(0, R, 0.5 * v, -1.01 * g, g, v));  // the plate falls away
  // The default rest speed: a flight no longer than a soft contact with the plate.
  Scene s = default_scene();
  CHECK(rest_speed(s) == Approx(0.5 * s.g * contact_duration(s, ContactGeometry::wall)).epsilon(1e-12));
  CHECK(rest_speed(default_scene({"rest_speed=0.01"})) == 0.01);
}

TEST_CASE("minimum rebound: a tilted gentle contact parts at rest_speed, horizontal and fast ones untouched",
          "[ed][remedies]") {
  const double v = 5e-3, nz = 1e-6;
  CHECK(min_rebound_boost(0.3, 1e-3, v, nz) == Approx(v - 1e-3).epsilon(1e-14));
  CHECK(min_rebound_boost(-0.3, -2e-3, v, nz) == Approx(v + 2e-3).epsilon(1e-14));  // still approaching
  CHECK(min_rebound_boost(0.5e-6, 1e-3, v, nz) == 0);                               // horizontal enough
  CHECK(min_rebound_boost(0.3, 2 * v, v, nz) == 0);                                 // parts fast enough
  CHECK(min_rebound_boost(0.5e-6, 1e-3, v, 1e-7) > 0);                              // the threshold is a key
}

TEST_CASE("in the Gamma = 2 gas every remedy touches at most 1% of the collisions it could",
          "[ed][remedies]") {
  Scene s = default_scene({"N=500", "Gamma=2"});
  EventDrivenBackend b(s, initial_state(s));
  b.advance_to(150 / s.nu);
  Counters c = b.counters();
  Measures share = b.diagnostics();
  INFO("pair collisions " << c["pair_collisions"] << ", plate collisions " << c["plate_collisions"]);
  REQUIRE(c["pair_collisions"] > 1e4);
  for (const char* remedy :
       {"remedy_tc_elastic", "remedy_min_rebound", "remedy_horizontal_parting", "remedy_rest_on_plate"}) {
    INFO(remedy);
    const double fraction = share.at(std::string(remedy) + "_fraction");
    const double could =
        double(std::string(remedy) == "remedy_rest_on_plate" ? c["plate_collisions"] : c["pair_collisions"]);
    CHECK(fraction == Approx(double(c.at(remedy)) / could).epsilon(1e-12));
    CHECK(fraction <= 0.01);
  }
  // The old default, the whole soft contact as the TC window, touched 16% of the gas's pair collisions.
  Scene wide = default_scene({"N=500", "Gamma=2", "tc_model=contact"});
  EventDrivenBackend w(wide, initial_state(wide));
  w.advance_to(150 / wide.nu);
  CHECK(w.diagnostics().at("remedy_tc_elastic_fraction") > 0.05);
}
