#include "core/fit.hpp"

#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/observers.hpp"

namespace shaker {

std::vector<size_t> critical_window(const std::vector<double>& gamma, const std::vector<double>& t_h,
                                    double gamma_max, double floor_fraction) {
  const size_t n = gamma.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return gamma[a] < gamma[b]; });
  double t_max = 0;
  for (size_t k : order)
    if (gamma[k] <= gamma_max) t_max = std::max(t_max, t_h[k]);
  std::vector<size_t> window;
  for (size_t k : order)
    if (gamma[k] <= gamma_max && t_h[k] >= floor_fraction * t_max) window.push_back(k);
  for (size_t k : order)  // widen upwards to at least 3 points
    if (window.size() < 3 && gamma[k] > gamma_max) window.push_back(k);
  return window;
}

CriticalFit fit_critical_point(const std::vector<double>& gamma, const std::vector<double>& t_h,
                               const std::vector<double>& t_h_err, double gamma_max, double floor_fraction) {
  CriticalFit fit;
  const std::vector<size_t> window = critical_window(gamma, t_h, gamma_max, floor_fraction);
  if (window.size() < 3) return fit;
  std::vector<double> x, y, w;
  for (size_t k : window) {
    double err = std::max(t_h_err[k], 0.01 * std::abs(t_h[k]));
    x.push_back(gamma[k]), y.push_back(t_h[k]), w.push_back(1 / (err * err));
  }
  double c0, c1, cov00, cov01, cov11, chi2;
  gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &chi2);
  if (!(c1 > 0)) return fit;
  double dof = double(x.size()) - 2;
  fit.reduced_chi2 = dof > 0 ? chi2 / dof : 0;
  double scale = std::max(1.0, fit.reduced_chi2);
  cov00 *= scale, cov01 *= scale, cov11 *= scale;
  fit.slope = c1;
  fit.slope_err = std::sqrt(cov11);
  fit.gamma_c = -c0 / c1;
  // Gamma_c = -c0/c1: propagate the covariance of (c0, c1).
  double d0 = -1 / c1, d1 = c0 / (c1 * c1);
  fit.gamma_c_err = std::sqrt(std::max(0.0, d0 * d0 * cov00 + d1 * d1 * cov11 + 2 * d0 * d1 * cov01));
  fit.gamma_lo = *std::min_element(x.begin(), x.end());
  fit.gamma_hi = *std::max_element(x.begin(), x.end());
  fit.points = static_cast<int>(x.size());
  fit.ok = true;
  return fit;
}

CombinedFit combine_fits(const std::vector<CriticalFit>& fits) {
  std::vector<double> v, e;
  for (const auto& f : fits)
    if (f.ok) v.push_back(f.gamma_c), e.push_back(f.gamma_c_err);
  if (v.empty()) return {NAN, NAN, 0};
  const double n = static_cast<double>(v.size());
  double own = 0;
  for (double s : e) own += s * s;
  const Estimate over_seeds = mean_and_standard_error(v);
  return {over_seeds.value, std::max(over_seeds.error, std::sqrt(own) / n), static_cast<int>(v.size())};
}

}  // namespace shaker
