// The soft backend's Hertz law (softsphere/viscoelastic_hertz.hpp) as integrated: two-body collisions, pair
// and plate, over three decades of impact speed against the tight GSL integration of the law
// (core/hertz_law), and second order in dt, worst over onset phases within a step.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/hertz_law.hpp"
#include "core/spring_dashpot.hpp"
#include "softsphere/collision_probe.hpp"

using namespace shaker;

namespace {
struct Errors {
  double restitution = 0, duration = 0;
};

// Worst errors over 12 onset phases at speed v and step dt.
Errors worst(const Scene& s, bool pair, double v, double dt) {
  const HertzCollision exact = hertz_law(s, pair ? ContactGeometry::pair : ContactGeometry::wall).at(v);
  Errors e;
  for (int k = 0; k < 12; ++k) {
    const ProbeResult r =
        pair ? probe_pair(s, v, 0, dt, (k + 0.5) / 12) : probe_wall(s, v, 0, dt, (k + 0.5) / 12);
    e.restitution = std::max(e.restitution, std::abs(r.restitution - exact.restitution));
    e.duration = std::max(e.duration, std::abs(r.contact_duration / exact.contact_duration - 1));
  }
  return e;
}
}  // namespace

TEST_CASE("soft Hertz collisions match the law's integration over three decades of speed", "[hertz][soft]") {
  for (const char* clip : {"false", "true"}) {
    // Matched to the paper's linear law at 1 m/s; without gamma_s, so that the collisions are normal.
    const Scene s = default_scene({"law=hertz", "gamma_s=0", std::string("clip_normal_force=") + clip});
    for (bool pair : {true, false})
      for (double v : {5e-4, 5e-3, 5e-2, 0.5}) {  // 0.5 m/s: 0.42 R deep on the plate
        const double tc =
            hertz_law(s, pair ? ContactGeometry::pair : ContactGeometry::wall).at(v).contact_duration;
        const Errors at50 = worst(s, pair, v, tc / 50), at100 = worst(s, pair, v, tc / 100);
        INFO("clip " << clip << (pair ? " pair" : " plate") << " v = " << v << ": t_c/50 errors e "
                     << at50.restitution << " t_c " << at50.duration << "; t_c/100 " << at100.restitution
                     << " " << at100.duration);
        CHECK(at50.restitution < 2e-3);
        CHECK(at50.duration < 2e-3);
        // Second order: halving the step divides the worst error by about 4 (at least 3).
        CHECK(at100.restitution < at50.restitution / 3);
        CHECK(at100.duration < at50.duration / 3);
      }
  }
}

TEST_CASE("the Hertz law matched at a speed gives the linear law's pair restitution and contact time there",
          "[hertz][soft]") {
  const Scene linear = default_scene();
  for (double speed : {0.1, 1.0}) {
    const Scene s = default_scene({"law=hertz", "gamma_s=0", "hertz_speed=" + std::to_string(speed)});
    const HertzCollision at = hertz_law(s, ContactGeometry::pair).at(speed);
    CHECK(at.restitution == Approx(restitution(linear, ContactGeometry::pair)).epsilon(1e-9));
    CHECK(at.contact_duration == Approx(contact_duration(linear, ContactGeometry::pair)).epsilon(1e-9));
    // Through the backend: within the integration error of the default step.
    const ProbeResult r = probe_pair(s, speed, 0, time_step(s), 0.3);
    CHECK(r.restitution == Approx(at.restitution).margin(2e-3));
  }
  // The step is the pair contact time at hertz_speed over dt_fraction.
  const Scene s = default_scene({"law=hertz"});
  CHECK(time_step(s) ==
        Approx(hertz_law(s, ContactGeometry::pair).at(1.0).contact_duration / 50).epsilon(1e-12));
}
