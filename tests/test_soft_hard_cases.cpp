// Hard cases: fast impacts, dense clusters on the plate, grazing contacts, resting spheres,
// broken time steps.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/run.hpp"
#include "core/spring_dashpot.hpp"
#include "helpers.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;
using shaker::test::empty_state;
using shaker::test::free_scene;
using shaker::test::head_on;

namespace {
bool finite(const State& s) {
  return (s.x.isFinite() && s.y.isFinite() && s.z.isFinite() && s.vx.isFinite() && s.vy.isFinite() &&
          s.vz.isFinite())
      .all();
}
}  // namespace

TEST_CASE("head-on impact at 100 times the typical speed keeps the law and the spheres apart",
          "[soft][hard]") {
  Scene s = free_scene(2);
  s.gamma_s = 0;
  // Typical impact speeds in the paper's layer are ~1 cm/s; 1 m/s overlaps by 0.38 R at the peak.
  SoftSphereBackend b(s, head_on(s, 1.0));
  b.advance_to(0.01);
  const State& st = b.state();
  REQUIRE(finite(st));
  CHECK((st.vx[1] - st.vx[0]) / 1.0 == Approx(restitution(s, ContactGeometry::pair)).epsilon(0.005));
  CHECK(b.diagnostics()["deepest_overlap_over_R"] < 0.45);
  CHECK(b.diagnostics()["deepest_overlap_over_R"] ==
        Approx(normal_law(s, ContactGeometry::pair).max_overlap_per_speed() * 1.0 / s.R).epsilon(0.01));
}

TEST_CASE("an impact too fast for the stiffness stops the run with a diagnostic, not garbage",
          "[soft][hard]") {
  Scene s = free_scene(2);
  s.gamma_s = 0;
  SoftSphereBackend b(s, head_on(s, 3.0));  // peak overlap ~1.1 R: the spheres would pass through
  CHECK_THROWS_WITH(b.advance_to(0.01), Catch::Contains("overlap") && Catch::Contains("sphere 0"));
}

TEST_CASE("the overlap watchdog fires just past half a radius, pair and plate, and not just below",
          "[soft][hard]") {
  // Its threshold is 0.5 R (soft_engine.cpp). Speeds from the closed form's peak overlap per unit speed put
  // the peak at 0.47 R and 0.53 R: a threshold moved to R, or to 0.4 R, fails one side.
  Scene s = free_scene(2);
  s.gamma_s = 0;
  const double pair_per_speed = normal_law(s, ContactGeometry::pair).max_overlap_per_speed();
  for (double peak : {0.47, 0.53}) {
    INFO("pair, peak overlap " << peak << " R");
    SoftSphereBackend b(s, head_on(s, peak * s.R / pair_per_speed));
    if (peak < 0.5) {
      REQUIRE_NOTHROW(b.advance_to(0.01));
      CHECK(b.diagnostics()["deepest_overlap_over_R"] == Approx(peak).epsilon(0.01));
    } else {
      CHECK_THROWS_WITH(b.advance_to(0.01), Catch::Contains("overlap"));
    }
  }
  // A sphere driven into a still plate (Gamma = 0, no gravity), centre one R and a hair above it.
  Scene p = free_scene(1);
  p.gamma_s = 0;
  p.plate = true;
  const double wall_per_speed = normal_law(p, ContactGeometry::wall).max_overlap_per_speed();
  for (double peak : {0.47, 0.53}) {
    INFO("plate, peak overlap " << peak << " R");
    State st = empty_state(p);
    st.x[0] = st.y[0] = 0.5 * st.box;
    st.z[0] = 1.01 * p.R;
    st.vz[0] = -peak * p.R / wall_per_speed;
    SoftSphereBackend b(p, st);
    if (peak < 0.5) {
      REQUIRE_NOTHROW(b.advance_to(0.01));
      CHECK(b.state().vz[0] > 0);  // through the contact's deepest point and back out
    } else {
      CHECK_THROWS_WITH(b.advance_to(0.01), Catch::Contains("overlap"));
    }
  }
}

TEST_CASE("the step actually used never exceeds the one requested, and fits the sample interval whole",
          "[soft]") {
  // fitted_time_step shrinks the step so that a whole number fits a sample interval; a rounding the other way
  // would lengthen it past the stability analysis. Over frequencies, sample counts and requested steps:
  int checked = 0;
  for (double nu : {7.0, 30.0, 70.0, 333.0, 1000.0})
    for (int k : {1, 3, 20, 97})
      for (double fraction : {10.0, 33.0, 50.0, 200.0}) {
        Scene s;
        s.nu = nu, s.samples_per_cycle = k, s.dt_fraction = fraction;
        const double requested = time_step(s), used = SoftSphereBackend::fitted_time_step(s);
        const double interval = 1.0 / (nu * k), steps = interval / used;
        INFO("nu " << nu << " K " << k << " t_c/" << fraction);
        CHECK(used <= requested);
        CHECK(std::abs(steps - std::round(steps)) < 1e-9 * steps);
        // The fewest whole steps that keep it at or below the request: one fewer would be too long.
        const double m = std::round(steps);
        CHECK((m == 1 || interval / (m - 1) > requested));
        ++checked;
      }
  CHECK(checked == 80);
}

TEST_CASE("an unstable time step is refused, and a blown-up integration is caught", "[soft][hard]") {
  // The scene loader refuses dt beyond the limit (test_scene). A backend given one anyway must not hand back
  // garbage: a layer resting on the plate with a step 8x the limit (omega dt = 4.3 for the plate contact,
  // beyond velocity Verlet's bound of 2) oscillates with growing amplitude, and the watchdog stops it.
  Scene s = free_scene(100, 0.7);
  s.layout = InitialLayout::lattice;
  s.plate = true;
  s.g = 9.8;
  s.dt = 8 * stable_time_step_limit(s);
  s.dt_fraction = 1;
  s.initial_speed = 0.02;
  State st = initial_state(s);
  for (int i = 0; i < st.size(); ++i) st.z[i] = s.R - s.g / s.Y, st.vz[i] = 1e-4;
  auto run = [&] {
    SoftSphereBackend b(s, st);
    b.advance_to(0.5);
  };
  CHECK_THROWS_WITH(run(), Catch::Contains("watchdog"));
}

TEST_CASE("dense hexagonal cluster resting on the plate at Gamma just below 1", "[soft][hard]") {
  Scene s = load_scene(std::string(SHAKER_SOURCE_DIR) + "/scenes/cluster.ini");
  State st = initial_state(s);
  SoftSphereBackend b(s, st);
  Drive drive(s);
  double lowest_gap = 1e300, closest = 1e300;
  for (int k = 1; k <= 100; ++k) {
    b.advance_to(k * 0.2 / s.nu);
    const State& q = b.state();
    REQUIRE(finite(q));
    double zp = drive.plate_height(q.time);
    lowest_gap = std::min(lowest_gap, (q.z - s.R).minCoeff() - zp);
    closest = std::min(closest, shaker::test::min_pair_distance(q));
  }
  CHECK(lowest_gap > -0.01 * s.R);  // nobody sinks into the plate
  CHECK(closest > 2 * s.R * 0.99);  // nobody passes through a neighbour
  CHECK(b.counters()["pair_contact_steps"] > 0);
}

TEST_CASE("grazing collision: tiny overlap, no spurious energy", "[soft][hard]") {
  Scene s = free_scene(2);
  State st = empty_state(s);
  st.x[0] = 0.5 * st.box - 3 * s.R, st.x[1] = 0.5 * st.box + 3 * s.R;
  st.y[0] = 0.5 * st.box, st.y[1] = 0.5 * st.box + 2 * s.R * (1 - 1e-7);  // impact parameter just under 2R
  st.z[0] = st.z[1] = 5 * s.R;
  st.vx[0] = 0.05, st.vx[1] = -0.05;
  double e0 = 0.5 * (st.vx.square().sum());
  SoftSphereBackend b(s, st);
  b.advance_to(0.02);
  const State& q = b.state();
  REQUIRE(finite(q));
  double e1 = 0.5 * (q.vx.square() + q.vy.square() + q.vz.square()).sum() +
              0.5 * 0.4 * s.R * s.R * (q.wx.square() + q.wy.square() + q.wz.square()).sum();
  CHECK(e1 <= e0 * (1 + 1e-12));
  CHECK(b.diagnostics()["deepest_overlap_over_R"] < 1e-6);
}

TEST_CASE("a sphere resting on the plate at Gamma = 0.95 moves with it", "[soft][hard]") {
  Scene s = free_scene(1);
  s.plate = true;
  s.g = 9.8;
  s.nu = 70;
  s.Gamma = 0.95;
  s.samples_per_cycle = 20;
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = s.amplitude() + s.R - s.g / s.Y;
  SoftSphereBackend b(s, st);
  Drive drive(s);
  double worst_gap = 0, worst_dv = 0;
  for (int k = 1; k <= 2000; ++k) {
    b.advance_to(k / (20.0 * s.nu));
    const State& q = b.state();
    double gap = q.z[0] - s.R - drive.plate_height(q.time);
    if (k > 200)
      worst_gap = std::max(worst_gap, std::abs(gap)),
      worst_dv = std::max(worst_dv, std::abs(q.vz[0] - drive.plate_velocity(q.time)));
  }
  // The plate's acceleration never exceeds g, so the sphere never leaves it; far below the contact frequency
  // (omega << sqrt(Y)) it follows quasi-statically with overlap (g + z_p'')/Y, so the gap stays within
  // (1 + Gamma) g / Y and the velocity lags by the derivative, amplitude A omega^3 / Y.
  CHECK(worst_gap < (1 + s.Gamma) * s.g / s.Y * 1.03);
  double lag = s.amplitude() * std::pow(s.omega(), 3) / s.Y;
  CHECK(worst_dv == Approx(lag).epsilon(0.05));
}

TEST_CASE("paper scene at Gamma = 2 is a steady gas", "[soft][physics]") {
  // The initial layer (0.05 m/s) needs ~40 cycles to relax; after 15, T_V was still drifting by 4 sigma.
  Scene s = default_scene({"N=500", "Gamma=2", "equilibrate_cycles=50", "average_cycles=20"});
  SoftSphereBackend b(s, initial_state(s));
  RunOptions options;
  options.quiet = true;
  RunSummary r = run_scene(b, s, options);
  REQUIRE(std::isfinite(r.T_H.value));
  CHECK(r.T_H.value > 0);
  CHECK(r.T_V.value > r.T_H.value);  // vertical driving: T_H/T_V below 1 (paper: ~0.5)
  CHECK(r.kurtosis.value == Approx(3).margin(0.5));
  CHECK(r.T_H.error < 0.1 * r.T_H.value);
  CHECK(r.T_V.error < 0.1 * r.T_V.value);
  // Steady: a second window of the same length, continuing the run, agrees within the combined errors.
  Scene next = s;
  next.equilibrate_cycles = 0;
  RunSummary later = run_scene(b, next, options);
  CHECK(std::abs(later.T_H.value - r.T_H.value) < 4 * std::hypot(later.T_H.error, r.T_H.error));
  CHECK(std::abs(later.T_V.value - r.T_V.value) < 4 * std::hypot(later.T_V.error, r.T_V.error));
}
