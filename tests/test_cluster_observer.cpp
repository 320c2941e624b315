// Immobility from displacement, clusters and the MSD (core/cluster_observer), each on hand-made motion whose
// answer is known: a still hexagonal patch inside a ballistic gas, straight lines across the periodic
// boundary, and membership sequences built window by window.
#include <gsl/gsl_rng.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/cluster_observer.hpp"
#include "helpers.hpp"

using namespace shaker;

namespace {
// Spheres at x0 + v t (wrapped), sampled K times a cycle; `moving_from[i]` is the time sphere i starts moving
// (0: from the start).
struct Motion {
  std::vector<double> x0, y0, vx, vy, moving_from;
};

// on_plate: each sphere's with-the-plate verdict at every sample (none with the plate when empty).
void feed(ClusterObserver& obs, const Scene& s, const Motion& m, int samples,
          std::vector<unsigned char> on_plate = {}) {
  const int n = static_cast<int>(m.x0.size());
  if (on_plate.empty()) on_plate.assign(n, 0);
  State st = test::empty_state(s);
  st.resize(n);
  st.box = s.box_side();
  const double dt = 1 / (s.nu * s.samples_per_cycle);
  for (int k = 0; k < samples; ++k) {
    const double t = k * dt;
    st.time = t;
    for (int i = 0; i < n; ++i) {
      const double moved = std::max(0.0, t - m.moving_from[i]);
      st.x[i] = wrap_periodic(m.x0[i] + m.vx[i] * moved, st.box);
      st.y[i] = wrap_periodic(m.y0[i] + m.vy[i] * moved, st.box);
    }
    obs.sample(st, k % s.samples_per_cycle == 0, on_plate);
  }
}
// A still hexagonal patch: three rings around a centre (1 + 6 + 12 + 18) at `spacing`, in the box's middle.
void add_still_patch(Motion& m, double L, double spacing) {
  for (int a = -3; a <= 3; ++a)
    for (int b = -3; b <= 3; ++b) {
      if (std::abs(a + b) > 3) continue;
      m.x0.push_back(0.5 * L + spacing * (a + 0.5 * b)),
          m.y0.push_back(0.5 * L + spacing * b * std::sqrt(3) / 2);
      m.vx.push_back(0), m.vy.push_back(0), m.moving_from.push_back(0);
    }
}
}  // namespace

TEST_CASE(
    "a still hexagonal patch of 37 inside a ballistic gas of 200 is one cluster of 37, and nothing else",
    "[observers][clusters]") {
  Scene s = default_scene({"N=237", "samples_per_cycle=5", "immobile_window_cycles=4"});
  const double L = s.box_side(), R = s.R, spacing = 2 * R * 1.02;  // within the 5% contact tolerance
  Motion m;
  add_still_patch(m, L, spacing);
  REQUIRE(m.x0.size() == 37);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 7);
  for (int i = 0; i < 200; ++i) {
    // Speeds 2-10 cm/s, random directions: over a 4-cycle window (57 ms) at least 1.1 mm = 1.9 R.
    const double speed = 0.02 + 0.08 * gsl_rng_uniform(rng),
                 angle = 2 * std::numbers::pi * gsl_rng_uniform(rng);
    m.x0.push_back(L * gsl_rng_uniform(rng)), m.y0.push_back(L * gsl_rng_uniform(rng));
    m.vx.push_back(speed * std::cos(angle)), m.vy.push_back(speed * std::sin(angle));
    m.moving_from.push_back(0);
  }
  gsl_rng_free(rng);
  ClusterObserver obs(s);
  // The patch rides the plate, and so do 20 of the gas spheres (hopping ones at the sample): only the
  // patch is immobile with the plate.
  std::vector<unsigned char> on_plate(237, 0);
  for (int i = 0; i < 57; ++i) on_plate[i] = 1;
  feed(obs, s, m, 3 * 4 * 5 + 1, on_plate);  // three whole windows
  REQUIRE(obs.windows() == 3);
  REQUIRE(obs.last_cluster_sizes().size() == 1);
  CHECK(obs.last_cluster_sizes()[0] == 37);
  CHECK(obs.immobile_fraction().value == Approx(37.0 / 237).epsilon(1e-12));
  CHECK(obs.largest_cluster_fraction().value == Approx(37.0 / 237).epsilon(1e-12));
  CHECK(obs.cluster_fraction().value == Approx(37.0 / 237).epsilon(1e-12));
  CHECK(obs.cluster_count().value == 1);
  CHECK(obs.persistence().value == 1);
  CHECK(obs.size_counts()[37] == 3);  // one cluster of 37 in each window
  CHECK(obs.immobile_with_plate_fraction().value == Approx(37.0 / 237).epsilon(1e-12));
}

TEST_CASE(
    "inside a still hexagonal patch psi_6 is 1 and the area fraction the lattice's, and outside L-shaped "
    "trios give 2/3",
    "[observers][clusters]") {
  // The box of 400 spheres at the paper's rho, holding 61.
  Scene s = default_scene({"N=400", "samples_per_cycle=5", "immobile_window_cycles=4"});
  const double L = s.box_side(), R = s.R, spacing = 2 * R * 1.02;
  Motion m;
  add_still_patch(m, L, spacing);
  // Eight rigid L-shaped trios far from the patch, gliding together along x: the corner's two bonds at 0
  // and 90 degrees give |psi_6| = |1 + e^{i 3 pi}| / 2 = 0, each end's single bond 1 (the ends are 2.2 R
  // sqrt 2 > 2.5 R apart).
  for (int k = 0; k < 8; ++k) {
    const double x = k * L / 8, y = 0.08 * L, d = 2.2 * R;
    for (auto [dx, dy] : {std::pair{0.0, 0.0}, std::pair{d, 0.0}, std::pair{0.0, d}}) {
      m.x0.push_back(x + dx), m.y0.push_back(y + dy);
      m.vx.push_back(0.05), m.vy.push_back(0), m.moving_from.push_back(0);
    }
  }
  // And one still sphere alone, far from both: immobile, in no cluster, with no neighbour for psi_6.
  m.x0.push_back(0.5 * L), m.y0.push_back(0.9 * L), m.vx.push_back(0), m.vy.push_back(0),
      m.moving_from.push_back(0);
  REQUIRE(m.x0.size() == 62);
  REQUIRE(0.5 * L - 7 * spacing > 0.08 * L + 2.2 * R + 2.5 * R);  // the bands never meet the patch
  ClusterObserver obs(s);
  feed(obs, s, m, 2 * 4 * 5 + 1);
  REQUIRE(obs.last_cluster_sizes() == std::vector<int>{37});
  for (int i = 0; i < 62; ++i)
    CHECK(obs.last_membership()[i] == (i < 37   ? ClusterObserver::kInCluster
                                       : i < 61 ? ClusterObserver::kMobile
                                                : ClusterObserver::kImmobile));
  CHECK(obs.cluster_psi6().value == Approx(1).epsilon(1e-12));
  CHECK(obs.cluster_area_fraction().value ==
        Approx(std::numbers::pi / (2 * std::sqrt(3.0)) / (1.02 * 1.02)).epsilon(1e-12));
  CHECK(obs.outside_psi6().value == Approx(2.0 / 3).epsilon(1e-12));
  // Without a cluster there is nothing to say inside (NaN), and outside is not sampled either.
  ClusterObserver gas_only(s);
  Motion moving = m;
  for (auto& v : moving.vx) v = 0.05;  // the lone sphere too
  feed(gas_only, s, moving, 2 * 4 * 5 + 1);
  CHECK(std::isnan(gas_only.cluster_psi6().value));
  CHECK(std::isnan(gas_only.cluster_area_fraction().value));
}

TEST_CASE("the MSD is v^2 t^2 for straight lines, across the periodic boundary too, and 0 for a still sphere",
          "[observers][clusters]") {
  Scene s = default_scene({"N=3", "samples_per_cycle=4"});
  const double L = s.box_side();
  Motion m;
  // One still, one crossing the boundary in x (from 0.95 L at 3 cm/s), one crossing in y backwards.
  m.x0 = {0.5 * L, 0.95 * L, 0.2 * L}, m.y0 = {0.5 * L, 0.3 * L, 0.02 * L};
  m.vx = {0, 0.03, 0.01}, m.vy = {0, 0, -0.02}, m.moving_from = {0, 0, 0};
  ClusterObserver obs(s);
  const int cycles = 30;  // 0.41 s: 1.2 cm in x, several widths of this 2.7 mm box
  feed(obs, s, m, cycles * s.samples_per_cycle);
  REQUIRE(obs.msd().size() == static_cast<size_t>(cycles));
  for (const MsdPoint& p : obs.msd()) {
    const double t = p.lag_s;
    const double expected = (0.03 * 0.03 * t * t + (0.01 * 0.01 + 0.02 * 0.02) * t * t) / 3;
    CHECK(p.msd_m2 == Approx(expected).epsilon(1e-9).margin(1e-18));
  }
  CHECK(obs.msd().back().lag_s == Approx((cycles - 1) / s.nu).epsilon(1e-12));
  CHECK(0.03 * obs.msd().back().lag_s > L);  // the boundary was crossed
}

TEST_CASE("persistence counts, window by window, the immobile spheres that stay immobile",
          "[observers][clusters]") {
  // 60 spheres still throughout; 30 still for the first two windows, then moving; 10 moving from the start.
  // Windows of 2 cycles at 4 samples a cycle, four of them. Immobile: 90, 90, 60, 60 of 100. Persistence from
  // window to window: 90/90, 60/90, 60/60.
  Scene s = default_scene({"N=100", "samples_per_cycle=4", "immobile_window_cycles=2", "rho=0.05"});
  const double L = s.box_side(), window = 2 / s.nu;
  Motion m;
  for (int i = 0; i < 100; ++i) {
    m.x0.push_back(L * (i % 10) / 10),
        m.y0.push_back(L * (i / 10) / 10);  // 10 x 10, 2.7 mm apart: no contacts
    const bool moves = i >= 60;
    m.vx.push_back(moves ? 0.05 : 0), m.vy.push_back(0);
    m.moving_from.push_back(i >= 90 ? 0 : (moves ? 2 * window : 1e9));
  }
  ClusterObserver obs(s);
  feed(obs, s, m, 4 * 2 * 4 + 1);
  REQUIRE(obs.windows() == 4);
  CHECK(obs.immobile_fraction().value == Approx((0.9 + 0.9 + 0.6 + 0.6) / 4).epsilon(1e-12));
  CHECK(obs.persistence().value == Approx((1.0 + 60.0 / 90 + 1.0) / 3).epsilon(1e-12));
  CHECK(obs.cluster_count().value == 0);  // still, but none within contact of another
}
