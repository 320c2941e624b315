#include "core/transition_markers.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace shaker {

namespace {
constexpr double kCollapseLowest = 1e-3;
}  // namespace

WindowSystematic window_systematic(const std::vector<double>& gamma, const std::vector<double>& t_h,
                                   const std::vector<double>& t_h_err, const WindowFamily& family) {
  WindowSystematic s;
  s.central = fit_critical_point(gamma, t_h, t_h_err);
  s.ok = s.central.ok;
  if (!s.ok) return s;
  s.low = s.high = s.central.gamma_c;
  for (double gamma_max : family.gamma_max)
    for (double floor : family.floor_fraction) {
      ++s.windows;
      const CriticalFit f = fit_critical_point(gamma, t_h, t_h_err, gamma_max, floor);
      if (!f.ok) continue;
      ++s.fits;
      s.low = std::min(s.low, f.gamma_c), s.high = std::max(s.high, f.gamma_c);
    }
  s.systematic = 0.5 * (s.high - s.low);
  return s;
}

namespace {

struct PowerLawData {
  const double *x, *y, *sigma;
};

// Parameters (B, Gamma_c, b); residuals (B (x - Gamma_c)^b - y) / sigma. Below Gamma_c the model is zero.
int power_law_residuals(const gsl_vector* p, void* data, gsl_vector* f) {
  const auto& d = *static_cast<const PowerLawData*>(data);
  const double B = gsl_vector_get(p, 0), gc = gsl_vector_get(p, 1), b = gsl_vector_get(p, 2);
  for (size_t k = 0; k < f->size; ++k) {
    const double u = d.x[k] - gc;
    gsl_vector_set(f, k, ((u > 0 ? B * std::pow(u, b) : 0.0) - d.y[k]) / d.sigma[k]);
  }
  return GSL_SUCCESS;
}

int power_law_jacobian(const gsl_vector* p, void* data, gsl_matrix* J) {
  const auto& d = *static_cast<const PowerLawData*>(data);
  const double B = gsl_vector_get(p, 0), gc = gsl_vector_get(p, 1), b = gsl_vector_get(p, 2);
  for (size_t k = 0; k < J->size1; ++k) {
    const double u = d.x[k] - gc;
    const double ub = u > 0 ? std::pow(u, b) : 0.0;
    gsl_matrix_set(J, k, 0, ub / d.sigma[k]);
    gsl_matrix_set(J, k, 1, u > 0 ? -B * b * ub / u / d.sigma[k] : 0.0);
    gsl_matrix_set(J, k, 2, u > 0 ? B * ub * std::log(u) / d.sigma[k] : 0.0);
  }
  return GSL_SUCCESS;
}

}  // namespace

PowerLawFit fit_power_law(const std::vector<double>& gamma, const std::vector<double>& t_h,
                          const std::vector<double>& t_h_err, double gamma_max, double floor_fraction) {
  PowerLawFit fit;
  const CriticalFit start = fit_critical_point(gamma, t_h, t_h_err, gamma_max, floor_fraction);
  const std::vector<size_t> window = critical_window(gamma, t_h, gamma_max, floor_fraction);
  if (!start.ok || window.size() < 4) return fit;
  std::vector<double> x, y, sigma;
  for (size_t k : window) {
    x.push_back(gamma[k]), y.push_back(t_h[k]);
    sigma.push_back(std::max(t_h_err[k], 0.01 * std::abs(t_h[k])));  // floored as core/fit floors them
  }
  const size_t n = x.size(), p = 3;
  PowerLawData data{x.data(), y.data(), sigma.data()};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = power_law_residuals;
  fdf.df = power_law_jacobian;
  fdf.fvv = nullptr;
  fdf.n = n, fdf.p = p, fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p);
  // From the linear fit, with Gamma_c a little below it so that every window point starts above it.
  const double lowest = *std::min_element(x.begin(), x.end());
  const double gc0 = std::min(start.gamma_c, lowest - 1e-3 * std::abs(lowest));
  double p0[3] = {start.slope, gc0, 1.0};
  gsl_vector_view start_view = gsl_vector_view_array(p0, p);
  gsl_multifit_nlinear_init(&start_view.vector, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-10, nullptr, nullptr, &info, w);
  if (status == GSL_SUCCESS) {
    gsl_matrix* J = gsl_multifit_nlinear_jac(w);
    gsl_matrix* cov = gsl_matrix_alloc(p, p);
    gsl_multifit_nlinear_covar(J, 0.0, cov);
    double chi2 = 0;
    gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &chi2);
    const double dof = double(n) - double(p);
    fit.reduced_chi2 = dof > 0 ? chi2 / dof : 0;
    const double scale = std::max(1.0, fit.reduced_chi2);
    const gsl_vector* best = gsl_multifit_nlinear_position(w);
    fit.amplitude = gsl_vector_get(best, 0);
    fit.gamma_c = gsl_vector_get(best, 1);
    fit.exponent = gsl_vector_get(best, 2);
    fit.gamma_c_err = std::sqrt(scale * gsl_matrix_get(cov, 1, 1));
    fit.exponent_err = std::sqrt(scale * gsl_matrix_get(cov, 2, 2));
    fit.points = static_cast<int>(n);
    // Every window point above Gamma_c (else the model's zero part fitted something) and finite errors.
    fit.ok = fit.amplitude > 0 && fit.exponent > 0 && fit.gamma_c < lowest &&
             std::isfinite(fit.gamma_c_err) && std::isfinite(fit.exponent_err);
    gsl_matrix_free(cov);
  }
  gsl_multifit_nlinear_free(w);
  return fit;
}

CollapsePoint collapse_point(const std::vector<double>& gamma, const std::vector<double>& y,
                             const std::vector<double>& y_err, int low_points) {
  CollapsePoint c;
  const size_t n = gamma.size();
  if (n < 3 || low_points < 1 || static_cast<size_t>(low_points) >= n) return c;
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return gamma[a] < gamma[b]; });
  double sum_w = 0, sum_wy = 0;
  for (int k = 0; k < low_points; ++k) {
    const size_t i = order[k];
    const double w = 1 / std::max(y_err[i] * y_err[i], 1e-300);
    sum_w += w, sum_wy += w * y[i];
  }
  c.low_value = sum_wy / sum_w;
  c.low_value_err = std::sqrt(1 / sum_w);
  // No collapse to mark unless the low-Gamma value stands clear of zero: of its error, and of a
  // thousandth (a layer of 1000 spheres with one at rest).
  if (!(c.low_value > std::max(3 * c.low_value_err, kCollapseLowest))) return c;
  const double half = 0.5 * c.low_value, half_err = 0.5 * c.low_value_err;
  // From the gas (highest Gamma) down: the first pair with y below half above and at or over half below.
  for (size_t k = n - 1; k > 0; --k) {
    const size_t a = order[k], b = order[k - 1];  // gamma[a] > gamma[b]
    if (!(y[a] < half && y[b] >= half)) continue;
    const double dy = y[b] - y[a], dg = gamma[b] - gamma[a];
    const double t = (half - y[a]) / dy;
    c.gamma = gamma[a] + t * dg;
    // d gamma / d(half, y_a, y_b) = dg (1, (half - y_b), -(half - y_a)) / dy (second and third over dy^2).
    const double d_half = dg / dy, d_a = dg * (half - y[b]) / (dy * dy),
                 d_b = -dg * (half - y[a]) / (dy * dy);
    c.gamma_err = std::sqrt(d_half * d_half * half_err * half_err + d_a * d_a * y_err[a] * y_err[a] +
                            d_b * d_b * y_err[b] * y_err[b]);
    c.ok = true;
    return c;
  }
  return c;
}

TransitionMarkers transition_markers(const std::vector<double>& gamma, const std::vector<double>& t_h,
                                     const std::vector<double>& t_h_err, const std::vector<double>& p0,
                                     const std::vector<double>& p0_err, const std::vector<double>& chi,
                                     const std::vector<double>& chi_err) {
  TransitionMarkers m;
  m.window = window_systematic(gamma, t_h, t_h_err);
  m.power_law = fit_power_law(gamma, t_h, t_h_err);
  m.collapse = collapse_point(gamma, p0, p0_err);
  m.susceptibility_peak = fluctuation_peak(gamma, chi, chi_err);
  return m;
}

FluctuationPeak fluctuation_peak(const std::vector<double>& gamma, const std::vector<double>& y,
                                 const std::vector<double>& y_err) {
  FluctuationPeak f;
  std::vector<size_t> order;
  for (size_t i = 0; i < gamma.size(); ++i)
    if (std::isfinite(y[i])) order.push_back(i);
  if (order.size() < 3) return f;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return gamma[a] < gamma[b]; });
  size_t k = 0;
  for (size_t j = 1; j < order.size(); ++j)
    if (y[order[j]] > y[order[k]]) k = j;
  const size_t top = order[k];
  f.height = y[top];
  if (k == 0 || k + 1 == order.size() || !(y[top] > 2 * (std::isfinite(y_err[top]) ? y_err[top] : 0.0)))
    return f;
  const double g0 = gamma[order[k - 1]], g1 = gamma[top], g2 = gamma[order[k + 1]];
  const double y0 = y[order[k - 1]], y1 = y[top], y2 = y[order[k + 1]];
  // The vertex of the parabola through the three points (divided differences).
  const double d01 = (y1 - y0) / (g1 - g0), d12 = (y2 - y1) / (g2 - g1), curvature = (d12 - d01) / (g2 - g0);
  double vertex = g1;
  if (curvature < 0) vertex = 0.5 * (g0 + g1) - d01 / (2 * curvature);
  f.gamma = std::clamp(vertex, g0, g2);
  f.gamma_err = 0.5 * std::min(g1 - g0, g2 - g1);
  f.ok = true;
  return f;
}

}  // namespace shaker
