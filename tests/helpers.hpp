#pragma once
// Small builders shared by the tests: scenes set up in code (so that limits such as g = 0 are reachable,
// which scene files refuse) and hand-placed states.
#include <gsl/gsl_rng.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/cell_grid.hpp"
#include "core/scene.hpp"
#include "core/state.hpp"

namespace shaker::test {

// The sanitizer build runs 5-10 times slower: there a few long cases run shorter versions of themselves,
// with the same assertions (tests/CMakeLists.txt defines SHAKER_TEST_SANITIZED).
#ifdef SHAKER_TEST_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// GSL's Mersenne twister with its default seed: random cases that are the same on every run.
struct Rng {
  gsl_rng* r = gsl_rng_alloc(gsl_rng_mt19937);
  Rng() = default;
  Rng(const Rng&) = delete;
  Rng& operator=(const Rng&) = delete;
  ~Rng() { gsl_rng_free(r); }
  double uniform(double a, double b) { return a + (b - a) * gsl_rng_uniform(r); }
  Eigen::Vector3d vector(double scale) {
    return {uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale)};
  }
};

// A large periodic box with n spheres and no plate or gravity unless asked.
inline Scene free_scene(int n, double rho = 0.01) {
  Scene s;
  s.N = n;
  s.rho = rho;
  s.g = 0;
  s.plate = false;
  s.Gamma = 0;
  s.samples_per_cycle = 1;  // the step is fitted to the sample interval; keep it long
  s.nu = 10;
  return s;
}

inline State empty_state(const Scene& s) {
  State st;
  st.resize(s.N);
  st.box = s.box_side();
  st.radius = s.R;
  return st;
}

// Closest centre distance over all pairs, by brute force (an independent check of any neighbour search).
inline double min_pair_distance(const State& s) {
  double best = 1e300;
  for (int i = 0; i < s.size(); ++i)
    for (int j = i + 1; j < s.size(); ++j) {
      double dx = minimum_image(s.x[j] - s.x[i], s.box), dy = minimum_image(s.y[j] - s.y[i], s.box);
      best = std::min(best, std::sqrt(dx * dx + dy * dy + std::pow(s.z[j] - s.z[i], 2)));
    }
  return best;
}

// Two spheres 0.2 R apart on the x axis, high above the plate, closing head on at relative speed v.
inline State head_on(const Scene& s, double v) {
  State st = empty_state(s);
  st.x[0] = 0.5 * st.box - 1.1 * s.R, st.x[1] = 0.5 * st.box + 1.1 * s.R;
  st.y[0] = st.y[1] = 0.5 * st.box;
  st.z[0] = st.z[1] = 5 * s.R;
  st.vx[0] = 0.5 * v, st.vx[1] = -0.5 * v;
  return st;
}

}  // namespace shaker::test
