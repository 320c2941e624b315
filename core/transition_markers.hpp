#pragma once
// Gamma_c as a measurement that survives a change of method: the linear fit of core/fit over a documented
// family of windows (whose spread is its systematic error), a fit with a free exponent, and the collapse
// point, a marker that needs no fit window.
#include <vector>

#include "core/fit.hpp"

namespace shaker {

// The windows of the systematic: every upper bound with every floor (core/fit.hpp's two window parameters).
// The default window (gamma_max 1.2, floor 5%) is one of them.
struct WindowFamily {
  std::vector<double> gamma_max = {1.05, 1.1, 1.2, 1.3, 1.4};
  std::vector<double> floor_fraction = {0.02, 0.05, 0.1, 0.2, 0.3};
};

struct WindowSystematic {
  CriticalFit central;        // the default window's fit: the value quoted
  double low = 0, high = 0;   // the smallest and largest Gamma_c over the family's fits
  double systematic = 0;      // (high - low) / 2
  int fits = 0, windows = 0;  // windows that gave a fit, of those tried
  bool ok = false;            // the central fit succeeded
};
WindowSystematic window_systematic(const std::vector<double>& gamma, const std::vector<double>& t_h,
                                   const std::vector<double>& t_h_err, const WindowFamily& family = {});

// T_H = B (Gamma - Gamma_c)^b over the default window's points, by weighted nonlinear least squares (GSL
// multifit_nlinear, trust region), started from the linear fit. Errors from the covariance, scaled by the
// reduced chi^2 when it exceeds 1, as in core/fit. Needs at least 4 points.
struct PowerLawFit {
  double gamma_c = 0, gamma_c_err = 0;
  double exponent = 0, exponent_err = 0;  // b
  double amplitude = 0;                   // B, m^2/s^2 at Gamma - Gamma_c = 1
  double reduced_chi2 = 0;
  int points = 0;
  bool ok = false;
};
PowerLawFit fit_power_law(const std::vector<double>& gamma, const std::vector<double>& t_h,
                          const std::vector<double>& t_h_err, double gamma_max = 1.2,
                          double floor_fraction = 0.05);

// Where y, a quantity that rises as Gamma falls through the transition (the with-plate fraction P_0), first
// reaches half of its low-Gamma value, coming down from the gas: linear interpolation between the two
// bracketing points. The low-Gamma value is the weighted mean of the `low_points` lowest-Gamma points. The
// error propagates the bracketing points' and the low value's errors (taken as independent); the
// interpolation's own error, which falls with the grid spacing squared, is not in it. No point is marked
// when the low-Gamma value is within 3 errors of zero or below 1e-3 (nothing collapsed).
struct CollapsePoint {
  double gamma = 0, gamma_err = 0;
  double low_value = 0, low_value_err = 0;
  bool ok = false;
};
CollapsePoint collapse_point(const std::vector<double>& gamma, const std::vector<double>& y,
                             const std::vector<double>& y_err, int low_points = 2);

// Where a fluctuation (P_0's susceptibility N var(P_0) across cycles, core/run.cpp) peaks: the vertex of the
// parabola through the largest point and its two neighbours in Gamma, kept between those neighbours. Its
// error is the grid's resolution there, half the spacing to the nearer neighbour. No peak is marked at either
// end of the schedule (not bracketed) or when the largest value is within 2 errors of zero.
struct FluctuationPeak {
  double gamma = 0, gamma_err = 0;
  double height = 0;  // the largest value
  bool ok = false;
};
FluctuationPeak fluctuation_peak(const std::vector<double>& gamma, const std::vector<double>& y,
                                 const std::vector<double>& y_err);

// All of the above for one sweep, as fit.json, sweeps.csv and the console report them: T_H for the fits,
// the with-plate fraction P_0 for the collapse point, its susceptibility chi for the peak.
struct TransitionMarkers {
  WindowSystematic window;
  PowerLawFit power_law;
  CollapsePoint collapse;
  FluctuationPeak susceptibility_peak;
};
TransitionMarkers transition_markers(const std::vector<double>& gamma, const std::vector<double>& t_h,
                                     const std::vector<double>& t_h_err, const std::vector<double>& p0,
                                     const std::vector<double>& p0_err, const std::vector<double>& chi,
                                     const std::vector<double>& chi_err);

}  // namespace shaker
