// The run's energies are time averages, not averages over K fixed plate phases (which alias a ball bouncing
// in step with the plate). A single ball on the period-one orbit with the default sampling (K = 20): the hard
// ball's <vz^2>/2 is E_1 exactly, and the soft ball's equals a converged GSL integration of the same law.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/drive.hpp"
#include "core/run.hpp"
#include "eventdriven/ed_backend.hpp"
#include "helpers.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;
using shaker::test::empty_state;
using shaker::test::free_scene;

namespace {
// The protocol: one sphere at the plate's top moving up at 0.07 m/s, 600 cycles
// to settle, 240 averaged.
Scene ball_scene(double gamma) {
  Scene s = free_scene(1);
  s.plate = true, s.g = 9.8, s.nu = 70, s.Gamma = gamma, s.e_wall = 0.95;
  s.samples_per_cycle = 20;
  s.equilibrate_cycles = 600, s.average_cycles = 240;
  s.dt_fraction = 50, s.dt = 0;
  return s;
}

State ball_start(const Scene& s) {
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  st.z[0] = Drive(s).plate_height(0) + s.R;
  st.vz[0] = 0.07;
  return st;
}

RunSummary run_quietly(Backend& b, const Scene& s) {
  RunOptions quiet;
  quiet.quiet = true;
  return run_scene(b, s, quiet);
}

// <vz^2>/2 of the soft law for one sphere on the plate (no spin: the 1D problem), over the run's
// averaging window, integrated by GSL rk8pd with contact onset and end bisected on the smooth
// continuation of each phase.
struct BallOde {
  const Scene* s;
  Drive drive;
  bool touching = false;
};

int ball_rhs(double t, const double* y, double* f, void* p) {
  const BallOde& ode = *static_cast<const BallOde*>(p);
  const Scene& s = *ode.s;
  double zp, vp;
  ode.drive.plate_motion(t, zp, vp);
  double a = -s.g;
  if (ode.touching) {
    double fn = s.Y * (s.R - (y[0] - zp)) + s.gamma_n * (vp - y[1]);
    a += s.clip_normal_force ? std::max(fn, 0.0) : fn;
  }
  f[0] = y[1], f[1] = a, f[2] = y[1] * y[1];
  return GSL_SUCCESS;
}

double converged_soft_energy(const Scene& s) {
  BallOde ode{&s, Drive(s)};
  gsl_odeiv2_system sys{ball_rhs, nullptr, 3, &ode};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-8, 1e-14, 1e-11);
  auto run = [&](double t0, double t1, double* y) {
    gsl_odeiv2_driver_reset(d);
    double t = t0;
    if (gsl_odeiv2_driver_apply(d, &t, t1, y) != GSL_SUCCESS) FAIL("GSL integration failed");
  };
  const State st = ball_start(s);
  double y[3] = {st.z[0], st.vz[0], 0.0}, t = 0;
  const double period = 1 / s.nu, chunk = period / 100;
  const double window_start = s.equilibrate_cycles * period,
               window_end = (s.equilibrate_cycles + s.average_cycles) * period;
  double integral_at_start = 0;
  auto gap = [&](double time, const double* q) { return q[0] - ode.drive.plate_height(time) - s.R; };
  while (t < window_end) {
    double next = std::min(t + chunk, window_end);
    if (t < window_start && next > window_start) next = window_start;
    double trial[3] = {y[0], y[1], y[2]};
    run(t, next, trial);
    const bool crossed = ode.touching ? gap(next, trial) >= 0 : gap(next, trial) < 0;
    if (!crossed) {
      std::copy(trial, trial + 3, y), t = next;
      if (t == window_start) integral_at_start = y[2];
      continue;
    }
    double lo = t, hi = next;
    for (int k = 0; k < 48; ++k) {
      const double mid = 0.5 * (lo + hi);
      double q[3] = {y[0], y[1], y[2]};
      run(t, mid, q);
      ((ode.touching ? gap(mid, q) >= 0 : gap(mid, q) < 0) ? hi : lo) = mid;
    }
    run(t, hi, y), t = hi;
    ode.touching = !ode.touching;
  }
  gsl_odeiv2_driver_free(d);
  return 0.5 * (y[2] - integral_at_start) / (window_end - window_start);
}
}  // namespace

TEST_CASE("hard ball on the period-one orbit: <vz^2>/2 from a run with K = 20 is E_1 to 1e-5",
          "[ed][average]") {
  for (double gamma : {0.6, 0.7, 0.8}) {
    INFO("Gamma = " << gamma);
    Scene s = ball_scene(gamma);
    EventDrivenBackend b(s, ball_start(s));
    const double E1 = std::pow(std::numbers::pi * s.g / s.omega(), 2) / 6;
    const RunSummary r = run_quietly(b, s);
    CHECK(std::abs(r.T_V.value / 4 / E1 - 1) <= 1e-5);  // T_V = 2 <vz^2>
    // Never resting: all of it is gas.
    CHECK(r.with_plate.value == 0);
    CHECK(std::abs(r.gas_vertical_energy.value / E1 - 1) <= 1e-5);
    CHECK(b.counters()["plate_collisions"] == Approx(840).margin(60));  // one impact a cycle, settled
  }
}

TEST_CASE("soft ball on the period-one orbit: <vz^2>/2 from a run with K = 20 is the converged law's to 1e-3",
          "[soft][average]") {
  for (double gamma : {0.6, 0.7, 0.8}) {
    INFO("Gamma = " << gamma);
    Scene s = ball_scene(gamma);
    s.gamma_s = 0;
    SoftSphereBackend b(s, ball_start(s));
    const double soft = run_quietly(b, s).T_V.value / 4, converged = converged_soft_energy(s);
    INFO("soft " << soft << ", converged " << converged);
    CHECK(std::abs(soft / converged - 1) <= 1e-3);
  }
}

TEST_CASE("a sphere resting on the plate below Gamma = 1 moves with it all the time: P_0 = 1, no gas",
          "[soft][ed][average]") {
  Scene s = ball_scene(0.5);
  s.equilibrate_cycles = 20, s.average_cycles = 20;
  State st = empty_state(s);
  st.x[0] = st.y[0] = 0.5 * st.box;
  const Drive d(s);
  st.z[0] = d.plate_height(0) + s.R - s.g / s.Y;  // at the static overlap, moving with the plate
  st.vz[0] = d.plate_velocity(0);
  const double A = s.amplitude(), w = s.omega();
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    SoftSphereBackend soft(s, st);
    State on_plate = st;
    on_plate.z[0] = d.plate_height(0) + s.R;  // hard spheres rest exactly at contact
    EventDrivenBackend hard(s, on_plate);
    Backend& b = std::string(backend) == "soft" ? static_cast<Backend&>(soft) : hard;
    const RunSummary r = run_quietly(b, s);
    CHECK(r.with_plate.value == Approx(1).epsilon(1e-9));
    CHECK(r.gas_vertical_energy.value == 0);
    // <vz^2>/2 of the plate; the soft sphere rides its contact spring, compressed by g + a_p, so it moves
    // (1 + omega^2 / Y) times the plate's amplitude (1.9% here).
    const double compliance = std::string(backend) == "soft" ? 1 + w * w / s.Y : 1.0;
    CHECK(r.T_V.value / 4 == Approx(A * A * w * w * compliance * compliance / 4).epsilon(1e-3));
  }
}

TEST_CASE("the gas energy counts only the spheres not moving with the plate", "[soft][ed][average]") {
  // A sphere resting on the plate beside one on the period-one orbit (far apart, never touching): the gas
  // energy is the bouncing sphere's alone, as in a run of that sphere by itself, and P_0 averages the two.
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    auto run_with = [&](bool resting_neighbour) {
      Scene s = ball_scene(0.7);
      s.N = resting_neighbour ? 2 : 1;
      s.gamma_s = 0;
      State st = empty_state(s);
      const Drive d(s);
      const State ball = ball_start(ball_scene(0.7));
      st.x[0] = ball.x[0], st.y[0] = ball.y[0], st.z[0] = ball.z[0], st.vz[0] = ball.vz[0];
      if (resting_neighbour) {
        st.x[1] = st.x[0] + 0.5 * st.box, st.y[1] = st.y[0];
        st.z[1] = d.plate_height(0) + s.R - (std::string(backend) == "soft" ? s.g / s.Y : 0.0);
        st.vz[1] = d.plate_velocity(0);
      }
      std::unique_ptr<Backend> b;
      if (std::string(backend) == "soft")
        b = std::make_unique<SoftSphereBackend>(s, st);
      else
        b = std::make_unique<EventDrivenBackend>(s, st);
      return run_quietly(*b, s);
    };
    const RunSummary alone = run_with(false), beside = run_with(true);
    CHECK(beside.gas_vertical_energy.value == Approx(alone.gas_vertical_energy.value).epsilon(1e-6));
    CHECK(beside.with_plate.value == Approx(0.5 * (1 + alone.with_plate.value)).epsilon(1e-3));
  }
}

TEST_CASE("event-driven gas energy of a sphere that rests and leaves every cycle equals its sampled value",
          "[ed][average]") {
  // At Gamma = 1.1 with e_wall = 0.3 the ball comes to rest on the plate, leaves it when the plate falls
  // faster than g, lands and rests again: every cycle closes a rest and a flight. The exact integral of vz^2
  // over the flights (resting excluded) must be what samples of the state at many irregular times give,
  // counting vz^2 only when the ball is off the plate.
  Scene s = ball_scene(1.1);
  s.e_wall = 0.3;
  EventDrivenBackend b(s, ball_start(s));
  const Drive d(s);
  const double period = 1 / s.nu;
  b.advance_to(20 * period);
  const KineticIntegrals start = b.kinetic_integrals();
  const double t0 = b.time(), departures0 = b.counters()["plate_departures"];
  // Samples at irregular times (a step incommensurate with the period), in blocks for the standard error.
  constexpr int kBlocks = 20, kPerBlock = 1000;
  const double step = 200 * period / (kBlocks * kPerBlock) * (1 + 1 / std::numbers::pi / 50);
  std::vector<double> block_means;
  double t = t0, resting_samples = 0;
  for (int block = 0; block < kBlocks; ++block) {
    double sum = 0;
    for (int k = 0; k < kPerBlock; ++k) {
      t += step;
      b.advance_to(t);
      const State& st = b.state();
      const bool on_plate = std::abs(st.z[0] - d.plate_height(t) - s.R) < 1e-12 * s.R &&
                            std::abs(st.vz[0] - d.plate_velocity(t)) < 1e-9;
      resting_samples += on_plate;
      sum += on_plate ? 0.0 : st.vz[0] * st.vz[0];
    }
    block_means.push_back(sum / kPerBlock);
  }
  const KineticIntegrals window = b.kinetic_integrals() - start;
  const double exact = window.gas_vertical_square / (t - t0);
  double mean = 0, var = 0;
  for (double m : block_means) mean += m / kBlocks;
  for (double m : block_means) var += (m - mean) * (m - mean) / (kBlocks - 1);
  const double standard_error = std::sqrt(var / kBlocks);
  INFO("exact " << exact << ", sampled " << mean << " +- " << standard_error);
  CHECK(b.counters()["plate_departures"] - departures0 > 150);  // rests were closed, about one a cycle
  CHECK(resting_samples > 0.3 * kBlocks * kPerBlock);           // and they take a good part of the time
  CHECK(std::abs(exact - mean) < 4 * standard_error);
  CHECK(standard_error < 0.02 * mean);  // the check resolves a few per cent
  // The with-plate time agrees with the samples' share as well.
  CHECK(window.with_plate_time / (t - t0) ==
        Approx(resting_samples / (kBlocks * kPerBlock)).margin(4 / std::sqrt(kBlocks * kPerBlock)));
}
