// The soft integrator is second order through contact onset and end: worst over onset phases within a step,
// against the exact collision (GSL, the full 3D law: collision_reference), for a pair and for a spinning
// sphere falling under gravity onto the vibrating plate. The reference itself is first checked against the
// closed forms of core/spring_dashpot.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "core/spring_dashpot.hpp"
#include "softsphere/collision_probe.hpp"
#include "softsphere/collision_reference.hpp"

using namespace shaker;

namespace {
struct Worst {
  double restitution = 0, duration = 0, tangential = 0;
};

// The worst errors over `phases` onsets spread over one step of t_c / fraction.
Worst worst_over_phases(const std::function<Collision(double dt, double phase)>& stage, double fraction,
                        int phases) {
  const double tc = contact_duration(default_scene(), ContactGeometry::pair);
  Worst w;
  for (int k = 0; k < phases; ++k) {
    const Collision c = stage(tc / fraction, (k + 0.5) / phases);
    const ProbeResult r = probe(c), exact = reference_collision(c, r.measured_at);
    w.restitution = std::max(w.restitution, std::abs(r.restitution - exact.restitution));
    w.duration = std::max(w.duration, std::abs(r.contact_duration / exact.contact_duration - 1));
    w.tangential = std::max(w.tangential, std::abs(r.tangential_restitution - exact.tangential_restitution));
  }
  return w;
}

void check_second_order(const std::function<Collision(double dt, double phase)>& stage, bool tangential) {
  const Worst at50 = worst_over_phases(stage, 50, 24), at100 = worst_over_phases(stage, 100, 24);
  INFO("t_c/50: restitution " << at50.restitution << ", duration " << at50.duration << ", tangential "
                              << at50.tangential);
  INFO("t_c/100: restitution " << at100.restitution << ", duration " << at100.duration << ", tangential "
                               << at100.tangential);
  CHECK(at50.restitution <= 3e-4);
  CHECK(at50.duration <= 3e-4);
  CHECK(at50.restitution / at100.restitution >= 3);
  CHECK(at50.duration / at100.duration >= 3);
  if (tangential) {
    CHECK(at50.tangential <= 3e-4);
    CHECK(at50.tangential / at100.tangential >= 3);
  }
}
}  // namespace

TEST_CASE("the exact collision reference reproduces the closed forms", "[soft][law][order]") {
  for (bool clip : {false, true}) {
    Scene s = default_scene();
    s.clip_normal_force = clip;
    s.lever_arm = LeverArm::radius;  // the closed forms take the lever as R
    const Collision head_on = stage_pair(s, 0.1, 0.0, 1e-6, 0.5);
    const ProbeResult r = reference_collision(head_on, 0.01);
    CHECK(r.restitution == Approx(restitution(s, ContactGeometry::pair)).epsilon(1e-9));
    CHECK(r.contact_duration == Approx(contact_duration(s, ContactGeometry::pair)).epsilon(1e-9));
    // A slow slide barely turns the line of centres: the 1D tangential closed form holds to ~v_t t_c / R.
    const ProbeResult wall = reference_collision(stage_wall(s, 0.05, 0.02, 1e-6, 0.5), 0.01);
    CHECK(wall.restitution == Approx(restitution(s, ContactGeometry::wall)).epsilon(1e-9));
    CHECK(wall.contact_duration == Approx(contact_duration(s, ContactGeometry::wall)).epsilon(1e-9));
    CHECK(-wall.tangential_restitution ==
          Approx(-tangential_restitution(s, ContactGeometry::wall)).epsilon(1e-6));
  }
}

TEST_CASE("pair contacts are second order in dt over every onset phase", "[soft][law][order]") {
  const Scene s = default_scene();
  SECTION("head-on") {
    check_second_order([&](double dt, double f) { return stage_pair(s, 0.1, 0.0, dt, f); }, false);
  }
  SECTION("oblique, with rotation") {
    check_second_order([&](double dt, double f) { return stage_pair(s, 0.05, 0.03, dt, f); }, true);
  }
  SECTION("clipped normal force") {
    Scene clipped = s;
    clipped.clip_normal_force = true;
    check_second_order([&](double dt, double f) { return stage_pair(clipped, 0.1, 0.02, dt, f); }, true);
  }
}

TEST_CASE("plate contacts are second order in dt, with gravity and the plate moving", "[soft][law][order]") {
  Scene s = default_scene();  // Gamma = 2, 70 Hz
  for (double plate_phase : {0.0, 2.0, 5.236}) {
    INFO("plate phase " << plate_phase);
    check_second_order([&](double dt, double f) { return stage_drop(s, 0.07, 0.02, dt, f, plate_phase); },
                       true);
  }
  check_second_order([&](double dt, double f) { return stage_wall(s, 0.05, 0.02, dt, f); }, true);
}

TEST_CASE("the clipped law and the paper's differ by the closed forms' difference, pair and plate",
          "[soft][law][order]") {
  // 0.8723 against 0.8688 for a pair: 3.5e-3 apart, fifteen times the integrator's worst error at t_c/50.
  Scene paper = default_scene(), clipped = default_scene({"clip_normal_force=true"});
  const double dt = contact_duration(paper, ContactGeometry::pair) / 50;
  for (auto geometry : {ContactGeometry::pair, ContactGeometry::wall}) {
    auto measured = [&](const Scene& s) {
      return geometry == ContactGeometry::pair ? probe_pair(s, 0.1, 0.0, dt, 0.3).restitution
                                               : probe_wall(s, 0.05, 0.0, dt, 0.3).restitution;
    };
    const double e_paper = measured(paper), e_clipped = measured(clipped);
    CHECK(e_paper == Approx(restitution(paper, geometry)).margin(3e-4));
    CHECK(e_clipped == Approx(restitution(clipped, geometry)).margin(3e-4));
    CHECK(e_clipped - e_paper ==
          Approx(restitution(clipped, geometry) - restitution(paper, geometry)).margin(2e-4));
  }
  CHECK(restitution(clipped, ContactGeometry::pair) == Approx(0.8723).margin(1e-4));
  CHECK(restitution(paper, ContactGeometry::pair) == Approx(0.8688).margin(1e-4));
}
