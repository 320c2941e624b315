#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "core/observers.hpp"
#include "helpers.hpp"

using namespace shaker;
using shaker::test::Rng;

namespace {

State synthetic(int n) {
  State s;
  s.resize(n);
  s.box = 1;
  s.radius = 1e-3;
  return s;
}
// The integrals of a state held for `duration` seconds: what a backend would report over an interval in which
// no sphere changes velocity.
KineticIntegrals held(const State& s, double duration) {
  KineticIntegrals k;
  for (int i = 0; i < s.size(); ++i) {
    const double a = s.vx[i] * s.vx[i], b = s.vy[i] * s.vy[i];
    k.horizontal_square += a + b, k.horizontal_fourth += a * a + b * b,
        k.vertical_square += s.vz[i] * s.vz[i];
  }
  k.horizontal_square *= duration, k.horizontal_fourth *= duration, k.vertical_square *= duration;
  k.gas_vertical_square = k.vertical_square;
  return k;
}
}  // namespace

TEST_CASE("Gaussian velocity components: kurtosis 3 and the known temperatures", "[observers]") {
  Rng rng;
  const double sh = 0.02, sv = 0.05;
  VelocityObserver obs(400);
  State s = synthetic(2000);
  for (int k = 0; k < 400; ++k) {
    for (int i = 0; i < s.size(); ++i) {
      s.vx[i] = gsl_ran_gaussian(rng.r, sh);
      s.vy[i] = gsl_ran_gaussian(rng.r, sh);
      s.vz[i] = gsl_ran_gaussian(rng.r, sv);
    }
    obs.sample(s, 0.0);
    obs.add_interval(held(s, 1e-3 * (1 + k % 3)), 1e-3 * (1 + k % 3), s.size());
  }
  // T_H = <vx^2 + vy^2> = 2 sh^2, T_V = 2 <vz^2> = 2 sv^2; 8e5 samples each.
  CHECK(obs.horizontal_temperature().value == Approx(2 * sh * sh).epsilon(0.01));
  CHECK(obs.vertical_temperature().value == Approx(2 * sv * sv).epsilon(0.01));
  CHECK(obs.kurtosis().value == Approx(3).epsilon(0.02));
  // Histogram of vx/v_rms matches the unit Gaussian density at the origin: 1/sqrt(2 pi).
  Histogram h = obs.vx_histogram();
  // (The densities are normalised over the histogram's range, so their area is 1
  // by construction: not checked.)
  double at_zero = 0;
  for (size_t k = 0; k < h.centres.size(); ++k)
    if (std::abs(h.centres[k]) < 0.5 * (h.centres[1] - h.centres[0])) at_zero = h.density[k];
  CHECK(at_zero == Approx(1 / std::sqrt(2 * M_PI)).epsilon(0.03));
  // Bin by bin against the Gaussian's average over each bin, within 5 counting errors: a histogram shifted by
  // a bin (or by half a bin) misses by ~50 of them near |v| = v_rms.
  auto check_bins = [](const Histogram& hist, double sigma, double total) {
    const double width = hist.centres[1] - hist.centres[0];
    int compared = 0;
    for (size_t k = 0; k < hist.centres.size(); ++k) {
      const double a = hist.centres[k] - 0.5 * width, b = hist.centres[k] + 0.5 * width;
      if (std::abs(hist.centres[k]) > 3 * sigma) continue;
      const double p = gsl_cdf_gaussian_P(b, sigma) - gsl_cdf_gaussian_P(a, sigma);
      const double expected = p / width, counting = std::sqrt(p * (1 - p) / total) / width;
      INFO("bin centre " << hist.centres[k] << ": density " << hist.density[k] << ", Gaussian " << expected);
      CHECK(std::abs(hist.density[k] - expected) < 5 * counting);
      ++compared;
    }
    CHECK(compared > 20);
  };
  // v_x in units of v_rms (unit variance); v_z in m/s.
  check_bins(h, 1.0, 2.0 * 400 * s.size());
  check_bins(obs.vz_histogram(), sv, 400.0 * s.size());
}

TEST_CASE("Laplace velocity components: kurtosis 6", "[observers]") {
  Rng rng;
  VelocityObserver obs(400);
  State s = synthetic(4000);
  for (int k = 0; k < 400; ++k) {
    for (int i = 0; i < s.size(); ++i) {
      s.vx[i] = gsl_ran_laplace(rng.r, 0.01);
      s.vy[i] = gsl_ran_laplace(rng.r, 0.01);
      s.vz[i] = gsl_ran_laplace(rng.r, 0.01);
    }
    obs.sample(s, 0.0);
    obs.add_interval(held(s, 1e-3 * (1 + k % 3)), 1e-3 * (1 + k % 3), s.size());
  }
  CHECK(obs.kurtosis().value == Approx(6).epsilon(0.05));
  // Laplace with scale b: <v^2> = 2 b^2, so T_H = 4 b^2 and T_H/T_V = 1.
  CHECK(obs.horizontal_temperature().value == Approx(4e-4).epsilon(0.02));
  CHECK(obs.horizontal_temperature().value / obs.vertical_temperature().value == Approx(1).epsilon(0.03));
}

TEST_CASE("block averaging of independent samples gives the standard error of the mean", "[observers]") {
  Rng rng;
  // Many repetitions: the reported error must match the observed scatter of the means.
  double sum_err = 0, sum_sq_dev = 0;
  const int reps = 400, n = 1000;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> series(n);
    for (double& v : series) v = 1 + gsl_ran_gaussian(rng.r, 2.0);
    Estimate e = block_average(series, 10);
    sum_err += e.error;
    sum_sq_dev += (e.value - 1) * (e.value - 1);
  }
  double true_se = 2.0 / std::sqrt(double(n));
  CHECK(std::sqrt(sum_sq_dev / reps) == Approx(true_se).epsilon(0.1));
  CHECK(sum_err / reps == Approx(true_se).epsilon(0.1));
}

TEST_CASE("block errors of AR(1) series equal the exact error of the mean, to 4%",
          "[observers][statistics]") {
  // x_t = phi x_{t-1} + eps: the variance of the mean of n values is (s^2 / n) [(1 + phi) / (1 - phi)
  // - 2 phi (1 - phi^n) / (n (1 - phi)^2)], s^2 = 1 / (1 - phi^2). Ten blocks of 2000 are ~100 correlation
  // times long (their own bias is under 1%); over 2000 series the mean squared error is known to ~1%, so the
  // n against n - 1 divisor (11% in the variance) is told apart.
  Rng rng;
  const double phi = 0.9;
  const int n = 20000, reps = 2000;
  std::vector<double> series(n);
  double sum_err2 = 0;
  for (int r = 0; r < reps; ++r) {
    double x = gsl_ran_gaussian(rng.r, 1.0 / std::sqrt(1 - phi * phi));  // start in the stationary state
    for (double& v : series) v = x = phi * x + gsl_ran_gaussian(rng.r, 1.0);
    const Estimate e = block_average(series, 10);
    sum_err2 += e.error * e.error;
  }
  const double s2 = 1 / (1 - phi * phi);
  const double exact =
      s2 / n * ((1 + phi) / (1 - phi) - 2 * phi * (1 - std::pow(phi, n)) / (n * (1 - phi) * (1 - phi)));
  CHECK(sum_err2 / reps == Approx(exact).epsilon(0.04));
}

TEST_CASE("block averaging sees correlation that a naive error misses", "[observers]") {
  Rng rng;
  // AR(1) series with correlation time ~ 20 samples: blocks of 100 capture it.
  std::vector<double> series(20000);
  double x = 0, phi = 0.95;
  for (double& v : series) v = x = phi * x + gsl_ran_gaussian(rng.r, 1.0);
  Estimate e = block_average(series, 20);
  double var = 1 / (1 - phi * phi), naive = std::sqrt(var / series.size());
  double true_se = std::sqrt(var * (1 + phi) / (1 - phi) / series.size());
  CHECK(e.error > 3 * naive);
  CHECK(e.error == Approx(true_se).epsilon(0.45));
}
