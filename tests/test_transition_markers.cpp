// Gamma_c as a measurement: the window family's systematic, the free-exponent fit and the collapse point,
// each against synthetic sweeps with a known transition, exponent and half-point.
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/sweep.hpp"
#include "core/transition_markers.hpp"

using namespace shaker;

namespace {
// The default sweep's grid, 25 points from 6 to 0.5.
const std::vector<double> kGammas = default_sweep_gammas();

struct Sweep {
  std::vector<double> t_h, err;
};
// T_H = B (Gamma - Gamma_c)^b above Gamma_c, collapsed (1e-8) below; errors 3% of the value plus a floor,
// Gaussian noise of that size.
Sweep synthetic_sweep(gsl_rng* rng, double gamma_c, double b) {
  const double B = 1e-3;
  Sweep s;
  for (double g : kGammas) {
    const double clean = g > gamma_c ? B * std::pow(g - gamma_c, b) : 1e-8;
    const double sigma = 0.03 * clean + 2e-7;
    s.t_h.push_back(clean + gsl_ran_gaussian(rng, sigma));
    s.err.push_back(sigma);
  }
  return s;
}

struct Rng {
  gsl_rng* r = gsl_rng_alloc(gsl_rng_mt19937);
  ~Rng() { gsl_rng_free(r); }
};
}  // namespace

TEST_CASE("window family: on a linear law its systematic and the fit's error cover the true Gamma_c",
          "[fit][transition]") {
  Rng rng;
  int covered = 0;
  for (int draw = 0; draw < 200; ++draw) {
    const Sweep s = synthetic_sweep(rng.r, 0.9, 1.0);
    const WindowSystematic w = window_systematic(kGammas, s.t_h, s.err);
    REQUIRE(w.ok);
    CHECK(w.windows == 25);
    CHECK(w.low <= w.central.gamma_c);
    CHECK(w.high >= w.central.gamma_c);
    covered += std::abs(w.central.gamma_c - 0.9) <= std::hypot(w.central.gamma_c_err, w.systematic);
  }
  INFO("covered in " << covered << " of 200 draws");
  CHECK(covered >= 180);
}

TEST_CASE("window family: on a curved law every window errs the same way, the free exponent does not",
          "[fit][transition]") {
  // T_H = B (Gamma - Gamma_c)^b with b = 0.8 (steepening towards Gamma_c, as the soft ramp's T_H does) and
  // 1.25: the linear fits of all 25 windows miss Gamma_c on one side, so their spread is no error bar there.
  // The free-exponent fit recovers Gamma_c and b with errors that describe their scatter.
  for (double b : {0.8, 1.25}) {
    Rng rng;
    int family_covers = 0, power_covers = 0;
    double pull_sum = 0, pull2_sum = 0;
    const int draws = 200;
    for (int draw = 0; draw < draws; ++draw) {
      const Sweep s = synthetic_sweep(rng.r, 0.9, b);
      const WindowSystematic w = window_systematic(kGammas, s.t_h, s.err);
      REQUIRE(w.ok);
      family_covers += 0.9 >= w.low - w.central.gamma_c_err && 0.9 <= w.high + w.central.gamma_c_err;
      const PowerLawFit p = fit_power_law(kGammas, s.t_h, s.err);
      REQUIRE(p.ok);
      power_covers += std::abs(p.gamma_c - 0.9) <= p.gamma_c_err;
      const double pull = (p.exponent - b) / p.exponent_err;
      pull_sum += pull, pull2_sum += pull * pull;
    }
    const double mean = pull_sum / draws, rms = std::sqrt(pull2_sum / draws);
    INFO("b = " << b << ": the family's range (with the fit's error) holds Gamma_c in " << family_covers
                << " draws, the free exponent's 1-sigma interval in " << power_covers << "; pulls of b: mean "
                << mean << ", rms " << rms);
    CHECK(family_covers < draws / 10);
    // 68% expected at one sigma; 200 draws scatter by 3.3%.
    CHECK(power_covers >= 0.58 * draws);
    CHECK(power_covers <= 0.78 * draws);
    CHECK(std::abs(mean) < 0.25);
    CHECK(rms == Approx(1).margin(0.15));
  }
}

TEST_CASE("collapse point: exact on a piecewise-linear P_0, and its error describes its scatter",
          "[transition]") {
  // P_0 = 0.8 below 0.7, 0 above 1.1 and linear between: half of 0.8 is reached at 0.9, between the grid
  // points 0.97 and 0.88. Interpolation is exact on a linear stretch, so only the noise moves the marker.
  const std::vector<double> gammas = {2, 1.5, 1.2, 1.05, 0.97, 0.88, 0.8, 0.7, 0.6, 0.5};
  auto p0 = [](double g) { return g <= 0.7 ? 0.8 : g >= 1.1 ? 0.0 : 0.8 * (1.1 - g) / 0.4; };
  std::vector<double> clean, err;
  for (double g : gammas) clean.push_back(p0(g)), err.push_back(0.01);
  const CollapsePoint exact = collapse_point(gammas, clean, err);
  REQUIRE(exact.ok);
  CHECK(exact.low_value == Approx(0.8).epsilon(1e-12));
  CHECK(exact.gamma == Approx(0.9).epsilon(1e-12));
  CHECK(exact.gamma_err > 0);
  Rng rng;
  double pull_sum = 0, pull2_sum = 0;
  const int draws = 400;
  for (int draw = 0; draw < draws; ++draw) {
    std::vector<double> noisy;
    for (double v : clean) noisy.push_back(v + gsl_ran_gaussian(rng.r, 0.01));
    const CollapsePoint c = collapse_point(gammas, noisy, err);
    REQUIRE(c.ok);
    const double pull = (c.gamma - 0.9) / c.gamma_err;
    pull_sum += pull, pull2_sum += pull * pull;
  }
  const double mean = pull_sum / draws, rms = std::sqrt(pull2_sum / draws);
  INFO("pulls: mean " << mean << ", rms " << rms);
  CHECK(std::abs(mean) < 0.15);
  CHECK(rms == Approx(1).margin(0.1));
}

TEST_CASE("collapse point: none when the quantity never reaches half its low-Gamma value", "[transition]") {
  const std::vector<double> gammas = {2, 1, 0.8, 0.6}, flat = {0.3, 0.31, 0.3, 0.32},
                            err = {0.01, 0.01, 0.01, 0.01};
  CHECK_FALSE(collapse_point(gammas, flat, err).ok);
  const std::vector<double> zero = {0, 0, 0, 0};
  CHECK_FALSE(collapse_point(gammas, zero, err).ok);
}

TEST_CASE("fluctuation peak: recovers a known peak within the grid's resolution, and refuses an edge",
          "[transition]") {
  // chi = 100 / (1 + ((Gamma - 0.83) / 0.05)^2) on the quick schedule's Gamma values near the transition.
  const std::vector<double> gamma = {1.1, 1.0, 0.9, 0.85, 0.8, 0.76, 0.72, 0.65, 0.6};
  std::vector<double> chi, err;
  for (double g : gamma) chi.push_back(100 / (1 + std::pow((g - 0.83) / 0.05, 2))), err.push_back(1);
  FluctuationPeak f = fluctuation_peak(gamma, chi, err);
  REQUIRE(f.ok);
  CHECK(std::abs(f.gamma - 0.83) <= f.gamma_err);  // the vertex, within half the spacing
  CHECK(f.gamma_err == Approx(0.025));             // half of 0.85 - 0.80
  CHECK(f.height == Approx(chi[3]));
  // Rising to the lowest Gamma: no peak is bracketed.
  std::vector<double> rising;
  for (double g : gamma) rising.push_back(1 / g);
  CHECK_FALSE(fluctuation_peak(gamma, rising, err).ok);
  // A "peak" within two errors of zero is noise.
  CHECK_FALSE(fluctuation_peak(gamma, chi, std::vector<double>(gamma.size(), 60)).ok);
}
