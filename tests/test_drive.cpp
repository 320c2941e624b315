#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/drive.hpp"
#include "core/scene.hpp"

using namespace shaker;

namespace {
// Central differences of the plate height (independent of the analytic derivatives).
void check_derivatives(const Drive& d, double t0, double t1) {
  const double h = 1e-7;
  for (int k = 0; k <= 200; ++k) {
    double t = t0 + (t1 - t0) * k / 200.0;
    double v_fd = (d.plate_height(t + h) - d.plate_height(t - h)) / (2 * h);
    double a_fd = (d.plate_height(t + h) - 2 * d.plate_height(t) + d.plate_height(t - h)) / (h * h);
    double scale_v = d.amplitude(t) * d.omega() + 1e-12,
           scale_a = d.amplitude(t) * d.omega() * d.omega() + 1e-9;
    INFO("t = " << t);
    CHECK(std::abs(d.plate_velocity(t) - v_fd) < 1e-6 * scale_v);
    CHECK(std::abs(d.plate_acceleration(t) - a_fd) < 2e-3 * scale_a);
  }
}
}  // namespace

TEST_CASE("constant drive: z_p = A cos(omega t) and its derivatives", "[drive]") {
  Scene s;
  s.Gamma = 2;
  Drive d(s);
  CHECK(d.gamma(0.3) == Approx(2));
  CHECK(d.plate_height(0) == Approx(s.amplitude()));
  CHECK(d.plate_acceleration(0) == Approx(-2 * s.g));  // Gamma g at the top
  check_derivatives(d, 0.001, 0.05);
}

TEST_CASE("linear ramp: A/A0 = 1 - (t - t_hold)/tau, derivatives include dA/dt", "[drive]") {
  Scene s;
  s.Gamma = 3;
  s.protocol = "ramp";
  s.tau = 0.05;  // short, so dA/dt matters
  s.ramp_hold_cycles = 2;
  Drive d(s);
  double t_hold = 2 / s.nu;
  CHECK(d.amplitude(0.5 * t_hold) == Approx(s.amplitude()));
  CHECK(d.amplitude(t_hold + 0.025) == Approx(0.5 * s.amplitude()));
  CHECK(d.amplitude(t_hold + 0.06) == 0);
  CHECK(d.gamma(t_hold + 0.025) == Approx(1.5));
  check_derivatives(d, t_hold + 1e-4, t_hold + 0.04);
  CHECK(std::abs(d.plate_acceleration(t_hold + 0.01)) <= d.max_plate_acceleration());
}

TEST_CASE("up-ramp: Gamma rises from ramp_from_Gamma at Gamma/tau after the hold, then stays at Gamma",
          "[drive]") {
  Scene s =
      default_scene({"protocol=up_ramp", "Gamma=3", "ramp_from_Gamma=0.6", "tau=0.05", "ramp_hold_cycles=2"});
  Drive d(s);
  const double t_hold = 2 / s.nu, A0 = s.amplitude(), rise = 0.05 * (1 - 0.6 / 3);  // 0.04 s
  CHECK(d.gamma(0.5 * t_hold) == Approx(0.6));
  CHECK(d.gamma(t_hold + 0.01) == Approx(0.6 + 3 * 0.01 / 0.05));  // dGamma/dt = Gamma/tau
  CHECK(d.amplitude_rate(t_hold + 0.01) == Approx(A0 / 0.05));
  CHECK(d.gamma(t_hold + rise + 1e-3) == Approx(3));
  CHECK(d.amplitude_rate(t_hold + rise + 1e-3) == 0);
  CHECK(std::abs(d.amplitude(t_hold + rise * (1 - 1e-12)) - A0) < 1e-9 * A0);  // continuous at the top
  REQUIRE(d.change_times().size() == 2);
  CHECK(d.change_times()[0] == Approx(t_hold));
  CHECK(d.change_times()[1] == Approx(t_hold + rise));
  CHECK(d.protocol_end() == Approx(t_hold + rise));
  CHECK(d.max_amplitude() == Approx(A0));
  check_derivatives(d, t_hold + 1e-4, t_hold + rise - 1e-4);
  for (double t : {0.001, t_hold + 0.003, t_hold + 0.039, t_hold + 0.2})
    CHECK(std::abs(d.plate_acceleration(t)) <= d.max_plate_acceleration());
}

TEST_CASE("Gamma schedule changes A where cos(omega t) = 0: plate height continuous", "[drive]") {
  Scene s;
  s.protocol = "schedule";
  s.schedule = {{4, 3}, {1, 2}, {0.5, 5}};
  s.Gamma = 4;
  Drive d(s);
  REQUIRE(d.change_times().size() == 2);
  double t1 = d.change_times()[0];
  CHECK(t1 == Approx(3.25 / s.nu));
  CHECK(d.gamma(t1 - 1e-9) == Approx(4));
  CHECK(d.gamma(t1 + 1e-9) == Approx(1));
  CHECK(std::abs(d.plate_height(t1 - 1e-12) - d.plate_height(t1 + 1e-12)) < 1e-12);
  CHECK(d.protocol_end() == Approx(10.25 / s.nu));
  check_derivatives(d, 0.001, t1 - 1e-4);
  check_derivatives(d, t1 + 1e-4, d.change_times()[1] - 1e-4);
}

TEST_CASE("the integral of v_p^2 over any interval equals a fine quadrature of the plate velocity",
          "[drive]") {
  // Over parts of a period (where the oscillating term does not cancel), constant and ramped; on the ramp
  // also across its start and its end, and over the whole protocol.
  for (const char* protocol : {"constant", "ramp", "up_ramp"}) {
    INFO(protocol);
    const std::string name = protocol;
    Scene s = default_scene({"tau=0.5", "Gamma=2", "ramp_hold_cycles=7", "protocol=" + name});
    if (name == "up_ramp") s = with_keys(s, {"ramp_from_Gamma=0.5"});
    Drive d(s);
    const double T = d.period(), start = 7 * T, end = start + 0.5;
    std::vector<std::pair<double, double>> intervals = {
        {0.0, T / 8}, {0.3 * T, 0.75 * T}, {2.1 * T, 5.6 * T}};
    if (name != "constant")
      intervals.insert(intervals.end(), {{start - 0.3 * T, start + 0.45 * T},
                                         {start + 3.2 * T, start + 3.2 * T + 1e-6},
                                         {end - 1.7 * T, end + 0.6 * T},
                                         {0.2 * T, end + 2 * T}});
    for (auto [a, b] : intervals) {
      INFO("[" << a / T << ", " << b / T << "] periods");
      // GSL's adaptive Gauss-Kronrod rule on each piece between the drive's change times, where v_p jumps
      // (its nodes never touch the ends, so the jump's side does not matter).
      std::vector<double> edges = {a};
      for (double t : d.change_times())
        if (t > a && t < b) edges.push_back(t);
      edges.push_back(b);
      gsl_integration_workspace* work = gsl_integration_workspace_alloc(1000);
      gsl_function f{[](double t, void* drive) {
                       const double v = static_cast<const Drive*>(drive)->plate_velocity(t);
                       return v * v;
                     },
                     &d};
      double integral = 0;
      for (std::size_t p = 0; p + 1 < edges.size(); ++p) {
        double piece, error;
        REQUIRE(gsl_integration_qag(&f, edges[p], edges[p + 1], 0, 1e-13, 1000, GSL_INTEG_GAUSS61, work,
                                    &piece, &error) == GSL_SUCCESS);
        integral += piece;
      }
      gsl_integration_workspace_free(work);
      CHECK(d.plate_speed_square_integral(a, b) == Approx(integral).epsilon(1e-11));
    }
  }
}

TEST_CASE("a sphere resting on the plate leaves when the plate first falls faster than g, on every protocol",
          "[drive]") {
  // Brute force: walk from t in steps of T/20000 to the first time where Gamma > 1 and the plate's
  // acceleration is below -g. The ramps are fast (tau of a few cycles), so that dA/dt shifts the window by up
  // to 0.03 rad; the second crosses Gamma = 1 on the way down, the last on the way up.
  for (std::vector<std::string> keys :
       {std::vector<std::string>{"Gamma=1.05"},
        {"Gamma=2"},
        {"Gamma=6"},
        {"protocol=ramp", "Gamma=2", "tau=0.3", "ramp_hold_cycles=2"},
        {"protocol=ramp", "Gamma=1.2", "tau=0.15", "ramp_hold_cycles=2"},
        {"protocol=up_ramp", "Gamma=2", "ramp_from_Gamma=1.1", "tau=0.3", "ramp_hold_cycles=2"},
        {"protocol=up_ramp", "Gamma=1.6", "ramp_from_Gamma=0.7", "tau=0.15", "ramp_hold_cycles=2"}}) {
    INFO(keys.back());
    Scene s = default_scene(keys);
    Drive d(s);
    const double T = d.period(), step = T / 20000;
    auto departs = [&](double t) { return d.gamma(t) > 1 && d.plate_acceleration(t) <= -s.g; };
    int found = 0, none = 0;
    for (int k = 0; k < 240; ++k) {
      const double t = 0.5 * T + k * T / 31.7;
      const double leave = d.next_departure(t);
      double walk = t;
      // Up to the prediction and past it (an up-ramp from below Gamma = 1 can be cycles away), else 1.5 T.
      const double horizon = std::isfinite(leave) ? leave + 2 * step : t + 1.5 * T;
      while (!departs(walk) && walk < horizon) walk += step;
      if (!std::isfinite(leave)) {
        CHECK(!departs(walk));  // none within a period and a half
        ++none;
        continue;
      }
      ++found;
      REQUIRE(leave >= t);
      // The event-driven backend releases the sphere there (its test), and the walk finds no earlier time.
      CHECK(d.plate_acceleration(leave) <= -s.g * (1 - 1e-9));
      CHECK(walk >= leave - step);
      CHECK(walk <= leave + step);
      // An edge to 1e-11 s, unless already inside at t.
      if (leave > t) CHECK(d.plate_acceleration(leave - 1e-11) > -s.g * (1 - 1e-9));
    }
    CHECK(found > 0);
    if (keys.back() == "ramp_hold_cycles=2" && keys[1] == "Gamma=1.2") CHECK(none > 0);
  }
}

TEST_CASE("the departure window ends where the plate's acceleration comes back to -g", "[drive]") {
  // Brute force: walk the acceleration forward in small steps from t and find where it first reaches -g.
  for (double gamma : {1.05, 2.0, 6.0}) {
    Scene s = default_scene({"Gamma=" + std::to_string(gamma)});
    Drive d(s);
    const double T = d.period(), step = T * 1e-6;
    int inside = 0;
    for (int k = 0; k < 400; ++k) {
      const double t = 3 * T + k * T / 400;
      const double end = d.departure_window_end(t);
      if (d.plate_acceleration(t) >= -s.g) {
        CHECK(end == t);  // outside the window
        continue;
      }
      ++inside;
      double walk = t;
      while (d.plate_acceleration(walk) < -s.g) walk += step;
      CHECK(end == Approx(walk).margin(2 * step));
      CHECK(d.plate_acceleration(end - 4 * step) < -s.g);
    }
    CHECK(inside > 0);
  }
  Drive below(default_scene({"Gamma=0.8"}));
  CHECK(below.departure_window_end(0.01) == 0.01);  // never leaves the plate
}
