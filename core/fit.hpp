#pragma once
// Gamma_c from the linear law T_H = B (Gamma - Gamma_c) near the transition, by weighted least squares (GSL).
//
// Window, chosen automatically: the points with Gamma <= gamma_max (default 1.2, the near-critical range of
// the paper's Fig. 3) whose T_H is at least `floor_fraction` (default 5%) of the largest T_H in that range,
// i.e. the gas side of the transition without the collapsed cluster-phase points; widened to the next higher
// Gamma points until it holds at least 3. Weights are 1/err^2 (errors floored at 1% of the value); when the
// scatter exceeds the errors (reduced chi^2 > 1) the covariance is scaled by it.
#include <cstddef>
#include <vector>

namespace shaker {

struct CriticalFit {
  double gamma_c = 0, gamma_c_err = 0;
  double slope = 0, slope_err = 0;  // B, m^2/s^2
  double reduced_chi2 = 0;
  double gamma_lo = 0, gamma_hi = 0;  // window
  int points = 0;
  bool ok = false;
};

// The indices of the window's points (as above), by increasing Gamma; fewer than 3 when there is no window.
std::vector<size_t> critical_window(const std::vector<double>& gamma, const std::vector<double>& t_h,
                                    double gamma_max = 1.2, double floor_fraction = 0.05);

CriticalFit fit_critical_point(const std::vector<double>& gamma, const std::vector<double>& t_h,
                               const std::vector<double>& t_h_err, double gamma_max = 1.2,
                               double floor_fraction = 0.05);

// Gamma_c over seeds: the mean of the successful fits, with the larger of the standard error over the seeds
// and the fits' own errors combined (sqrt(sum sigma_k^2) / n) - with two or three seeds the scatter alone can
// be small by accident. Returns {NaN, NaN} when no fit succeeded; with one fit, that fit.
struct CombinedFit {
  double gamma_c, gamma_c_err;
  int fits;
};
CombinedFit combine_fits(const std::vector<CriticalFit>& fits);

}  // namespace shaker
