// The soft-sphere integrator's energy balance (softsphere/energy_audit.hpp): injected by the plate, lost in
// the contacts, stored, against the state's energy. Every term of the audit is second order in dt, so the
// residual must fall as dt^2: for one pair collision, for a sphere dropped on the moving plate, and for a
// small driven layer. The dissipation itself is checked against the law's closed-form restitution.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "core/initial_state.hpp"
#include "core/scene.hpp"
#include "core/spring_dashpot.hpp"
#include "softsphere/collision_probe.hpp"
#include "softsphere/energy_audit.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;

namespace {
// The worst residual over contact onsets spread across a step, for a staged collision at t_c / fraction.
double collision_residual(bool pair, double fraction, double* dissipated = nullptr) {
  const Scene base = default_scene({});
  const double tc = contact_duration(base, ContactGeometry::pair);
  double worst = 0;
  for (double phase : {0.0, 0.3, 0.6, 0.9}) {
    Collision c = pair ? stage_pair(base, 0.3, 0.1, tc / fraction, phase)
                       : stage_drop(base, 0.3, 0.1, tc / fraction, phase, 1.0);
    SoftSphereBackend b(c.scene, c.start);
    SoftEnergyAudit audit(c.scene, b);
    audit.advance_to(c.start.time + 3 * tc);
    worst = std::max(worst, std::abs(audit.account().residual()));
    if (dissipated) *dissipated = audit.account().dissipated;
  }
  return worst;
}

double order(double coarse, double fine) {  // from residuals at dt and dt/2
  return std::log2(coarse / fine);
}
}  // namespace

TEST_CASE("soft energy audit: a pair collision dissipates what the restitution says", "[soft][energy]") {
  double lost = 0;
  collision_residual(true, 200, &lost);
  // Reduced mass m/2; the slip of 0.1 m/s (no spin) is damped with the tangential restitution on the
  // effective mass (m/2) q/(1+q) of the rolling contact.
  const Scene s = default_scene({});
  const double e = restitution(s, ContactGeometry::pair),
               beta = tangential_restitution(s, ContactGeometry::pair);
  const double q = 0.4;
  const double expected = 0.5 * (0.5 * s.m) * ((1 - e * e) * 0.09 + q / (1 + q) * (1 - beta * beta) * 0.01);
  CHECK(lost == Approx(expected).epsilon(2e-3));
}

TEST_CASE("soft energy audit: the residual of one collision falls as dt^2, pair and plate",
          "[soft][energy]") {
  for (bool pair : {true, false}) {
    INFO((pair ? "pair" : "sphere dropped on the moving plate"));
    const double r25 = collision_residual(pair, 25), r50 = collision_residual(pair, 50),
                 r100 = collision_residual(pair, 100), r200 = collision_residual(pair, 200);
    INFO("residuals " << r25 << " " << r50 << " " << r100 << " " << r200);
    for (double p : {order(r25, r50), order(r50, r100), order(r100, r200)}) {
      CHECK(p > 1.6);
      CHECK(p < 2.5);
    }
  }
}

TEST_CASE("soft energy audit: a driven layer's residual falls as dt^2", "[soft][energy]") {
  auto residual = [](double fraction) {
    Scene s = default_scene({"N=40", "Gamma=2", "dt_fraction=" + exact_value(fraction)});
    SoftSphereBackend b(s, initial_state(s));
    SoftEnergyAudit audit(s, b);
    audit.advance_to(10 / s.nu);
    REQUIRE(audit.account().plate_work > 0);
    REQUIRE(audit.account().dissipated > 0);
    return audit.account().residual() / audit.account().plate_work;
  };
  const double r50 = residual(50), r200 = residual(200);
  INFO("residual / injected: t_c/50 " << r50 << ", t_c/200 " << r200);
  // Four halvings' worth of dt apart: 16 for second order. The layers' trajectories part (the gas is
  // chaotic), so the ratio is of two runs' statistics, not of one trajectory's.
  CHECK(order(std::abs(r50), std::abs(r200)) / 2 > 1.6);
  CHECK(order(std::abs(r50), std::abs(r200)) / 2 < 2.5);
}
