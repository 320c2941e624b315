#pragma once
// Small builders shared by the tests: scenes set up in code (so that limits such as g = 0 are reachable, which
// scene files refuse) and hand-placed states.
#include <cmath>
#include <numbers>

#include "core/scene.hpp"
#include "core/state.hpp"

namespace shaker::test {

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

}  // namespace shaker::test
