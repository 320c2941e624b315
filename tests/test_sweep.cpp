// Sweep, fit and report: the fit against synthetic data with a known Gamma_c, and a tiny layer end to end.
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "apps/backend_registry.hpp"
#include "apps/sweep_jobs.hpp"
#include "core/drive.hpp"
#include "core/fit.hpp"
#include "core/initial_state.hpp"
#include "core/json_records.hpp"
#include "core/sweep.hpp"

using namespace shaker;

namespace {
// T_H = B (Gamma - Gamma_c) with B = 1e-3 m^2/s^2, collapsed (1e-8) below Gamma_c = 0.763; Gaussian noise of
// noise_factor times the quoted error bars.
const double kGammaC = 0.763;
const std::vector<double> kGammas = {6,   4,    2,   1.4,  1.2,  1.1, 1.0, 0.95,
                                     0.9, 0.85, 0.8, 0.78, 0.74, 0.7, 0.6, 0.5};
CriticalFit fit_synthetic_transition(gsl_rng* rng, double noise_factor) {
  const double B = 1e-3;
  std::vector<double> th, err;
  for (double g : kGammas) {
    double clean = g > kGammaC ? B * (g - kGammaC) : 1e-8;
    double sigma = 0.03 * clean + 2e-6;
    th.push_back(clean + gsl_ran_gaussian(rng, noise_factor * sigma));
    err.push_back(sigma);
  }
  return fit_critical_point(kGammas, th, err);
}
}  // namespace

TEST_CASE("the Gamma_c fit recovers a known transition from noisy synthetic T_H, with calibrated errors",
          "[fit]") {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  const double gamma_c = kGammaC;
  double sum_pull = 0, sum_pull2 = 0;
  const int reps = 400;
  for (int r = 0; r < reps; ++r) {
    CriticalFit fit = fit_synthetic_transition(rng, 1);
    REQUIRE(fit.ok);
    CHECK(fit.gamma_hi <= 1.2);
    CHECK(fit.gamma_lo > gamma_c);
    double pull = (fit.gamma_c - gamma_c) / fit.gamma_c_err;
    sum_pull += pull, sum_pull2 += pull * pull;
  }
  double mean = sum_pull / reps, sd = std::sqrt(sum_pull2 / reps - mean * mean);
  CHECK(std::abs(mean) < 0.2);
  CHECK(sd == Approx(1).margin(0.2));  // the quoted error is the real scatter
  gsl_rng_free(rng);
}

TEST_CASE("the Gamma_c fit scales its errors by the reduced chi^2 when the points scatter beyond their bars",
          "[fit]") {
  // The same transition with error bars three times too small: chi^2 / dof ~ 9, and only the scaled error
  // describes the scatter of Gamma_c over data sets (unscaled, the pulls would spread three times wider).
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 7);
  const double gamma_c = kGammaC;
  double sum_pull2 = 0, sum_chi2 = 0;
  const int reps = 400;
  for (int r = 0; r < reps; ++r) {
    CriticalFit fit = fit_synthetic_transition(rng, 3);
    REQUIRE(fit.ok);
    const double pull = (fit.gamma_c - gamma_c) / fit.gamma_c_err;
    sum_pull2 += pull * pull, sum_chi2 += fit.reduced_chi2;
  }
  CHECK(sum_chi2 / reps == Approx(9).epsilon(0.25));
  CHECK(std::sqrt(sum_pull2 / reps) == Approx(1).margin(0.25));
  gsl_rng_free(rng);
}

TEST_CASE("a tiny layer through the sweep: T_H falls with Gamma, soft spheres settle, files complete",
          "[sweep]") {
  auto dir = (std::filesystem::temp_directory_path() / ("shaker_sweep_" + std::to_string(getpid()))).string();
  std::filesystem::remove_all(dir);
  for (const char* backend : {"soft", "ed"}) {
    Scene s = default_scene({"N=64", "equilibrate_cycles=20", "average_cycles=10"});
    SweepOptions o;
    o.gammas = {3, 1.5, 1.0, 0.6};
    o.trace_gammas = {1.0};
    o.out_dir = dir + "/" + backend;
    SweepResult r = run_sweep(backend_factory(backend), s, initial_state(s), o);
    write_sweep(o.out_dir, backend, s, r);
    REQUIRE(r.points.size() == 4);
    INFO(backend);
    CHECK(r.points[0].run.T_H.value > r.points[3].run.T_H.value);
    CHECK(r.points[0].run.T_H.value > r.points[2].run.T_H.value);
    // Soft spheres: below their Gamma_c (about 0.9) far more of the layer rides the plate at 0.6 than in the
    // gas at 3 (0.42 against 0.001, as `shaker sweep` prints for this scene). Hard spheres still fly at 0.6
    // (0.003; their Gamma_c is about 0.5).
    INFO("P_0 at Gamma = 3: " << r.points[0].run.with_plate.value
                              << ", at 0.6: " << r.points[3].run.with_plate.value);
    if (std::string(backend) == "soft")
      CHECK(r.points[3].run.with_plate.value > r.points[0].run.with_plate.value + 0.1);
    for (const auto& p : r.points) CHECK(p.gamma == Approx(p.run.gamma));
    CHECK(std::filesystem::exists(o.out_dir + "/sweep.csv"));
    std::ifstream in(o.out_dir + "/fit.json");
    nlohmann::json j = nlohmann::json::parse(in);
    CHECK(j.contains("gamma_c"));
    CHECK(std::filesystem::exists(o.out_dir + "/point_02_Gamma_1.000/positions.csv"));
    CHECK(std::filesystem::exists(o.out_dir + "/point_03_Gamma_0.600/summary.json"));
  }
}

TEST_CASE("the ramp protocol gives points at falling Gamma from one continuous run", "[sweep]") {
  Scene s = default_scene({"N=64", "equilibrate_cycles=2", "average_cycles=5", "Gamma=2", "tau=0.5"});
  SweepOptions o;
  o.mode = SweepMode::ramp;
  o.gamma_min = 1.0;
  SweepResult r = run_sweep(backend_factory("soft"), s, initial_state(s), o);
  REQUIRE(r.points.size() >= 3);
  for (size_t k = 1; k < r.points.size(); ++k) CHECK(r.points[k].gamma < r.points[k - 1].gamma);
  // A/A0 = 1 - t/tau: each 5-cycle window lowers Gamma by 2 * (5/70)/0.5.
  CHECK(r.points[0].gamma - r.points[1].gamma == Approx(2 * 5 / 70.0 / 0.5).epsilon(1e-6));
}

TEST_CASE("the up-ramp gives points at rising Gamma, from gamma_min to the scene's Gamma, on both backends",
          "[sweep]") {
  // It starts where another run ended (a state at t = 0.3 s, moved to the quarter cycle 21.25), holds at
  // gamma_min, then rises at Gamma/tau. As on the down-ramp, the hold ends at the three-quarter cycle before
  // the first window's equilibration does (22.75 cycles), and the last window is the one that starts
  // below the top.
  Scene s = default_scene({"N=64", "equilibrate_cycles=2", "average_cycles=5", "Gamma=2", "tau=0.5"});
  State start = initial_state(s);
  start.time = 0.3;
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    SweepOptions o;
    o.mode = SweepMode::up_ramp;
    o.gamma_min = 1.0;
    SweepResult r = run_sweep(backend_factory(backend), s, start, o);
    REQUIRE(r.points.size() >= 3);
    for (size_t k = 1; k < r.points.size(); ++k) CHECK(r.points[k].gamma > r.points[k - 1].gamma);
    // The first window's middle (25.75 cycles) is 3 cycles up the ramp; each 5-cycle window raises Gamma by
    // 2 * (5/70)/0.5. The rise from 1 to 2 takes 0.25 s = 17.5 cycles, to 40.25: windows start at 23.25,
    // 28.25, 33.25 and 38.25, and the last one's middle is past the top.
    CHECK(r.points[0].gamma == Approx(1 + 2 * 3.0 / 70 / 0.5).epsilon(1e-9));
    CHECK(r.points[1].gamma - r.points[0].gamma == Approx(2 * 5 / 70.0 / 0.5).epsilon(1e-6));
    CHECK(r.points.size() == 4);
    CHECK(r.points.back().gamma == Approx(2).epsilon(1e-12));
    for (const auto& p : r.points) CHECK(p.gamma == Approx(p.run.gamma));
  }
}

TEST_CASE("a sweep's transition markers are its points' markers, and fit.json gives them back exactly",
          "[sweep][transition]") {
  Scene s = default_scene({"N=64", "equilibrate_cycles=2", "average_cycles=3"});
  SweepOptions o;
  o.gammas = {2, 1.5, 1.2, 1, 0.9, 0.8, 0.7, 0.6};
  SweepResult r = run_sweep(backend_factory("soft"), s, initial_state(s), o);
  std::vector<double> g, th, err, p0, p0_err, chi, chi_err;
  for (const auto& p : r.points) {
    g.push_back(p.gamma), th.push_back(p.run.T_H.value), err.push_back(p.run.T_H.error);
    p0.push_back(p.run.with_plate.value), p0_err.push_back(p.run.with_plate.error);
    chi.push_back(p.run.with_plate_susceptibility.value),
        chi_err.push_back(p.run.with_plate_susceptibility.error);
  }
  const WindowSystematic w = window_systematic(g, th, err);
  const PowerLawFit power = fit_power_law(g, th, err);
  const CollapsePoint c = collapse_point(g, p0, p0_err);
  const FluctuationPeak peak = fluctuation_peak(g, chi, chi_err);
  REQUIRE(r.markers.window.ok == w.ok);
  CHECK(r.markers.window.systematic == w.systematic);
  CHECK(r.markers.power_law.gamma_c == power.gamma_c);
  CHECK(r.markers.collapse.gamma == c.gamma);
  CHECK(r.markers.susceptibility_peak.ok == peak.ok);
  CHECK(r.markers.susceptibility_peak.gamma == peak.gamma);
  REQUIRE(c.ok);  // the layer collapses on this schedule: P_0 rises past half its low-Gamma value
  const std::string dir = (std::filesystem::temp_directory_path() / "shaker_markers_fit").string();
  write_sweep(dir, "soft", s, r);
  const SweepResult back = read_fit_json(dir + "/fit.json");
  std::filesystem::remove_all(dir);
  CHECK(back.markers.window.ok == w.ok);
  CHECK(back.markers.window.systematic == w.systematic);
  CHECK(back.markers.window.low == w.low);
  CHECK(back.markers.window.fits == w.fits);
  CHECK(back.markers.power_law.ok == power.ok);
  if (power.ok) CHECK(back.markers.power_law.exponent_err == power.exponent_err);
  CHECK(back.markers.collapse.ok);
  CHECK(back.markers.collapse.gamma == c.gamma);
  CHECK(back.markers.collapse.low_value_err == c.low_value_err);
  CHECK(back.markers.susceptibility_peak.ok == peak.ok);
  if (peak.ok) CHECK(back.markers.susceptibility_peak.gamma == peak.gamma);
}

TEST_CASE("parallel sweeps give each seed exactly its serial numbers", "[sweep]") {
  Scene s = default_scene({"N=64", "equilibrate_cycles=3", "average_cycles=4"});
  SweepOptions o;
  o.gammas = {2, 1, 0.7};
  for (const char* backend : {"soft", "ed"}) {
    SweepReport serial = sweep_seeds(backend, s, {1, 2, 3}, o, "", 1);
    SweepReport parallel = sweep_seeds(backend, s, {1, 2, 3}, o, "", 2);
    REQUIRE(serial.failures.empty());
    REQUIRE(parallel.failures.empty());
    for (size_t k = 0; k < 3; ++k)
      for (size_t p = 0; p < o.gammas.size(); ++p) {
        INFO(backend << " seed " << k + 1 << " point " << p);
        CHECK(serial.results[k].points[p].run.T_H.value == parallel.results[k].points[p].run.T_H.value);
        CHECK(serial.results[k].points[p].run.T_V.value == parallel.results[k].points[p].run.T_V.value);
      }
    CHECK(serial.results[0].points[0].run.T_H.value != serial.results[1].points[0].run.T_H.value);
  }
}

TEST_CASE("Gamma_c over seeds: the scatter or the fits' own errors, whichever is larger", "[sweep][fit]") {
  auto fit = [](double g, double e, bool ok = true) {
    CriticalFit f;
    f.gamma_c = g, f.gamma_c_err = e, f.ok = ok;
    return f;
  };
  // Two seeds that agree by accident: the fits' errors, sqrt(0.01^2 + 0.01^2) / 2.
  CombinedFit same = combine_fits({fit(0.9, 0.01), fit(0.9, 0.01)});
  CHECK(same.gamma_c == Approx(0.9));
  CHECK(same.gamma_c_err == Approx(std::sqrt(2e-4) / 2));
  // Seeds far apart: the standard error of the mean, |a - b| / 2 for two.
  CombinedFit apart = combine_fits({fit(0.8, 0.001), fit(1.0, 0.001)});
  CHECK(apart.gamma_c == Approx(0.9));
  CHECK(apart.gamma_c_err == Approx(0.1));
  // Failed fits do not count; none at all gives NaN.
  CombinedFit one = combine_fits({fit(0.7, 0.02), fit(5, 1, false)});
  CHECK(one.fits == 1);
  CHECK(one.gamma_c == 0.7);
  CHECK(one.gamma_c_err == 0.02);
  CHECK(std::isnan(combine_fits({fit(1, 1, false)}).gamma_c));
}

namespace {
// A layer whose horizontal temperature is a known function of the drive: T_H = B (Gamma(t) - Gamma_c) above
// Gamma_c and 0 below, integrated over time by Simpson's rule on the scene's own drive envelope (fine enough
// that its error is far below what the test resolves). No dynamics: the positions stay the initial ones.
class ScriptedTemperatureBackend final : public Backend {
 public:
  static constexpr double B = 0.01, gamma_c = 0.8;
  ScriptedTemperatureBackend(const Scene& s, const State& initial)
      : drive_(s), n_(initial.size()), state_(initial) {}
  std::string name() const override { return "scripted"; }
  void advance_to(double t) override {
    const int pieces = 256;
    const double h = (t - state_.time) / pieces;
    for (int k = 0; k < pieces; ++k) {
      const double a = state_.time + k * h;
      const double f0 = temperature(a), f1 = temperature(a + 0.5 * h), f2 = temperature(a + h);
      integral_ += h / 6 * (f0 + 4 * f1 + f2);
      square_ += h / 6 * (f0 * f0 + 4 * f1 * f1 + f2 * f2);
    }
    state_.time = t;
  }
  double time() const override { return state_.time; }
  const State& state() override { return state_; }
  KineticIntegrals kinetic_integrals() const override {
    KineticIntegrals k;
    k.horizontal_square = n_ * integral_;  // T_H = horizontal_square / sphere-seconds
    k.vertical_square = k.gas_vertical_square = n_ * integral_;
    k.horizontal_fourth = n_ * square_;
    return k;
  }
  Counters counters() const override { return {{"steps", 0}}; }
  std::string work_unit() const override { return "steps"; }
  void save(ArchiveWriter&) const override {}
  void load(ArchiveReader&) override {}

 private:
  double temperature(double t) const {
    const double g = drive_.gamma(t);
    return g > gamma_c ? B * (g - gamma_c) : 0.0;
  }
  Drive drive_;
  int n_;
  State state_;
  double integral_ = 0, square_ = 0;
};
}  // namespace

TEST_CASE("a ramp's Gamma_c on a layer whose T_H is a known function of Gamma(t) is that function's",
          "[sweep]") {
  // The Gamma a window's average belongs to is the one at its middle, which for a linear ramp is the window's
  // time average: the fit then returns Gamma_c exactly. Assigning the window's end instead shifts it by half
  // a window's fall, 2/10 x (5/70)/2 = 0.0071 here, seventy times the tolerance.
  Scene s = default_scene({"N=50", "equilibrate_cycles=10", "average_cycles=5", "Gamma=2", "tau=10"});
  SweepOptions o;
  o.mode = SweepMode::ramp;
  o.gamma_min = 0.5;
  const BackendFactory scripted = [](const Scene& scene, const State& initial) -> std::unique_ptr<Backend> {
    return std::make_unique<ScriptedTemperatureBackend>(scene, initial);
  };
  SweepResult r = run_sweep(scripted, s, initial_state(s), o);
  REQUIRE(r.points.size() > 80);
  for (const auto& p : r.points) {
    INFO("Gamma " << p.gamma);
    const double expected = std::max(0.0, ScriptedTemperatureBackend::B * (p.gamma - 0.8));
    if (p.gamma > 0.82) CHECK(p.run.T_H.value == Approx(expected).epsilon(1e-6));
  }
  REQUIRE(r.fit.ok);
  CHECK(r.fit.gamma_c == Approx(ScriptedTemperatureBackend::gamma_c).margin(1e-4));
}
