// The event-driven backend's energy ledger (eventdriven/ed_energy.cpp) against hand-computed losses of single
// collisions, the exact period-one orbit of a ball on the plate, and the balance of a layer:
//   E(t) - E(0) = plate work - losses + remedies
// to 1e-9 of the injected energy (every term is exact; only rounding remains).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/initial_state.hpp"
#include "core/scene.hpp"
#include "eventdriven/collision_rules.hpp"
#include "eventdriven/ed_backend.hpp"
#include "helpers.hpp"

using namespace shaker;
using shaker::test::empty_state;
using shaker::test::free_scene;

namespace {
constexpr double q = kInertiaFactor;

double diagnostic(const EventDrivenBackend& b, const char* name) {
  return b.diagnostics().at(name);
}
}  // namespace

TEST_CASE("energy ledger: a pair collision loses what e and beta say, nothing else moves", "[ed][energy]") {
  for (auto [e, beta] : {std::pair{0.8, -1.0}, std::pair{0.8, 0.3}, std::pair{1.0, -1.0}}) {
    INFO("e = " << e << ", beta = " << beta);
    Scene s = free_scene(2);
    s.m = 2, s.e = e, s.beta = beta;
    State st = empty_state(s);
    const double c = 0.5 * st.box, v = 0.1, slip = 0.04;
    st.x[0] = c - s.R - 1e-12, st.x[1] = c + s.R + 1e-12, st.y[0] = st.y[1] = c, st.z[0] = st.z[1] = 10 * s.R;
    // The slip from spin alone, so that the line of centres stays on x: R (w_0 + w_1) x n along y.
    st.vx[0] = 0.5 * v, st.vx[1] = -0.5 * v, st.wz[0] = st.wz[1] = 0.5 * slip / s.R;
    EventDrivenBackend b(s, st);
    b.advance_to(1e-6);
    REQUIRE(b.counters()["pair_collisions"] == 1);
    // Reduced mass m/2; the tangential part acts on the effective mass (m/2) q/(1+q) of a rolling contact.
    const double expected = 0.5 * (0.5 * s.m) * (1 - e * e) * v * v +
                            0.5 * (0.5 * s.m) * q / (1 + q) * (1 - beta * beta) * slip * slip;
    CHECK(diagnostic(b, "energy_dissipated_pair_J") == Approx(expected).epsilon(1e-12).margin(1e-18));
    CHECK(diagnostic(b, "energy_injected_J") == 0);
    CHECK(diagnostic(b, "energy_change_J") == Approx(-expected).epsilon(1e-9).margin(1e-15));
  }
}

TEST_CASE("energy ledger: an impact on a still plate loses what e_wall and beta_wall say", "[ed][energy]") {
  Scene s = free_scene(1);
  s.plate = true, s.g = 9.8, s.Gamma = 0, s.m = 3, s.e_wall = 0.7, s.beta_wall = 0.2;
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  const double drop = 1e-9, v0 = 0.5, slip = 0.1;
  st.z[0] = s.R + drop, st.vz[0] = -v0, st.vx[0] = slip;
  EventDrivenBackend b(s, st);
  b.advance_to(1e-6);
  REQUIRE(b.counters()["plate_collisions"] == 1);
  const double vn2 = v0 * v0 + 2 * s.g * drop;  // the impact speed squared
  const double expected = 0.5 * s.m * (1 - s.e_wall * s.e_wall) * vn2 +
                          0.5 * s.m * q / (1 + q) * (1 - s.beta_wall * s.beta_wall) * slip * slip;
  CHECK(diagnostic(b, "energy_dissipated_plate_J") == Approx(expected).epsilon(1e-9));
  CHECK(std::abs(diagnostic(b, "energy_injected_J")) < 1e-15);  // a plate at rest does no work
  CHECK(std::abs(diagnostic(b, "energy_balance_error_J")) < 1e-12 * expected);
}

TEST_CASE("energy ledger: a ball on its period-one orbit loses per cycle what the exact map says",
          "[ed][energy]") {
  // The orbit: take-off and landing at the same plate phase, one cycle T apart, so the ball leaves at gT/2
  // and lands at -gT/2 relative to the ground; the plate speed u at impact follows from
  // gT/2 - u = -e (-gT/2 - u), and the loss is m (1 - e^2) (gT/2 + u)^2 / 2 per impact, one impact a cycle.
  // At Gamma = 0.7 this drop settles on the period-one orbit; at 0.9 the same drop settles on an orbit of
  // three unequal bounces in three cycles (measured), where the map below does not apply.
  Scene s = default_scene({"N=1", "rho=0.001", "Gamma=0.7", "initial_speed=0", "m=1.5"});
  const double T = 1 / s.nu, e = s.e_wall;
  State start = initial_state(s);
  start.z[0] = s.R + s.g * T * T / 8;  // dropped from the orbit's apex; at Gamma < 1 a resting ball stays
  EventDrivenBackend b(s, start);
  b.advance_to(500 * T);
  const double lost0 = diagnostic(b, "energy_dissipated_plate_J"), in0 = diagnostic(b, "energy_injected_J");
  const double impacts0 = b.counters()["plate_collisions"];
  b.advance_to(600 * T);
  REQUIRE(b.counters()["plate_collisions"] - impacts0 == 100);
  const double u = 0.5 * s.g * T * (1 - e) / (1 + e), w = 0.5 * s.g * T + u;
  const double per_cycle = 0.5 * s.m * (1 - e * e) * w * w;
  CHECK((diagnostic(b, "energy_dissipated_plate_J") - lost0) / 100 == Approx(per_cycle).epsilon(1e-6));
  CHECK((diagnostic(b, "energy_injected_J") - in0) / 100 == Approx(per_cycle).epsilon(1e-6));
  CHECK(diagnostic(b, "energy_remedies_J") == 0);
}

TEST_CASE("energy ledger: a layer's books balance to 1e-9 of the injected energy, gas and clusters",
          "[ed][energy]") {
  for (const char* gamma : {"Gamma=2", "Gamma=0.7"}) {
    INFO(gamma);
    Scene s = default_scene({"N=300", gamma});
    EventDrivenBackend b(s, initial_state(s));
    b.advance_to(shaker::test::kSanitized ? 20 / s.nu : 100 / s.nu);
    const double injected = diagnostic(b, "energy_injected_J");
    const double lost =
        diagnostic(b, "energy_dissipated_pair_J") + diagnostic(b, "energy_dissipated_plate_J");
    REQUIRE(b.counters()["pair_collisions"] > 1000);
    CHECK(injected > 0);
    CHECK(diagnostic(b, "energy_dissipated_pair_J") > 0);
    CHECK(diagnostic(b, "energy_dissipated_plate_J") > 0);
    // The change is what went in less what was lost, with the remedies' share named apart.
    CHECK(std::abs(diagnostic(b, "energy_balance_error_J")) < 1e-9 * injected);
    CHECK(std::abs(diagnostic(b, "energy_change_J") -
                   (injected - lost + diagnostic(b, "energy_remedies_J"))) < 1e-9 * injected);
    // Against the state itself: the change is the state's energy now less the initial state's.
    const State& now = b.state();
    const State first = initial_state(s);
    auto energy = [&](const State& x) {
      return s.m *
             (0.5 * (x.vx.square() + x.vy.square() + x.vz.square()).sum() +
              0.5 * q * s.R * s.R * (x.wx.square() + x.wy.square() + x.wz.square()).sum() + s.g * x.z.sum());
    };
    CHECK(diagnostic(b, "energy_change_J") == Approx(energy(now) - energy(first)).epsilon(1e-9));
  }
}
