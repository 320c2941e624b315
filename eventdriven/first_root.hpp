#pragma once
// The earliest root of a gap function f(t) > 0 on [t0, t_end], never missed.
//
// With |f''| <= M on the interval, f(t + s) >= f(t) + f'(t) s - M s^2 / 2, which stays positive for
//     s < s* = (f' + sqrt(f'^2 + 2 M f)) / M,
// so stepping by s* can never jump over a root. From the left the steps converge on the first root like
// Newton's method on that lower bound (quadratically where f' < 0); we stop once f <= tolerance, which is the
// contact within tolerance / |f'| in time. A tangent touch (f' -> 0 at f -> 0) ends the same way, as a
// contact with zero normal speed; `max_steps` bounds the work near such touches.
#include <cmath>

namespace shaker {

struct RootSearch {
  double time;  // root, or t_end when none
  bool found;
  int steps;
};

// The search from t0, where the caller has already evaluated the gap (f0, df0): callers that test the
// start themselves (touching, approaching) do not evaluate it twice.
template <class Gap>  // Gap: void(double t, double& f, double& df)
RootSearch first_root_from(const Gap& gap, double t0, double f0, double df0, double t_end,
                           double bound_second_derivative, double tolerance, int max_steps = 10000) {
  double t = t0, f = f0, df = df0;
  for (int k = 0; k < max_steps; ++k) {
    if (f <= tolerance) return {t, true, k};
    double M = bound_second_derivative;
    double s = M > 0 ? (df + std::sqrt(df * df + 2 * M * f)) / M : (df < 0 ? f / -df : INFINITY);
    if (!(s > 0)) s = 0;
    // The bound holds exactly at s; back off by a hair so rounding cannot carry us past the root.
    t += s * (1 - 1e-12);
    if (t >= t_end) return {t_end, false, k};
    if (s < 1e-18 * (1 + std::abs(t))) return {t, true, k};  // converged on a touch
    gap(t, f, df);
  }
  return {t, true, max_steps};
}

template <class Gap>  // Gap: void(double t, double& f, double& df)
RootSearch first_root(const Gap& gap, double t0, double t_end, double bound_second_derivative,
                      double tolerance, int max_steps = 10000) {
  double f, df;
  gap(t0, f, df);
  return first_root_from(gap, t0, f, df, t_end, bound_second_derivative, tolerance, max_steps);
}

}  // namespace shaker
