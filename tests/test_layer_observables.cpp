// The layer observables that feed Fig. 6 and the gas-energy row, the histograms and the block errors, each on
// a hand-built state whose answer is known: thresholds straddled on both sides, bond order on lattices of
// either symmetry, histogram bins that must contain the values, and block means with a known spread.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/cell_grid.hpp"
#include "core/initial_state.hpp"
#include "core/layer_observer.hpp"
#include "core/observers.hpp"
#include "helpers.hpp"

using namespace shaker;

namespace {
Scene layer_scene() {
  Scene s;  // the paper's R, g and nu; a large box for hand-placed patches
  s.N = 100;
  s.rho = 0.05;
  return s;
}
State patch(const Scene& s, const std::vector<std::array<double, 2>>& xy, double z) {
  State st = test::empty_state(s);
  st.resize(static_cast<int>(xy.size()));
  st.box = s.box_side();
  const double c = 0.5 * st.box;
  for (size_t i = 0; i < xy.size(); ++i) st.x[i] = c + xy[i][0], st.y[i] = c + xy[i][1], st.z[i] = z;
  return st;
}
}  // namespace

TEST_CASE("moving with the plate: gap below 0.05 R and speed within 5% of gT/2, on both sides of each",
          "[observers][layer]") {
  Scene s = layer_scene();
  const double R = s.R, half_period_speed = s.g / s.nu / 2;  // g T / 2
  State st = patch(s, {{0, 0}, {10 * R, 0}, {20 * R, 0}, {30 * R, 0}, {40 * R, 0}}, R);
  const double zp = 1e-4, vp = 0.02;
  const double gaps[] = {0.04, 0.06, 0.04, 0.04, 0.04}, speeds[] = {0.04, 0.0, 0.06, -0.04, -0.06};
  for (int i = 0; i < 5; ++i) st.z[i] = zp + R + gaps[i] * R, st.vz[i] = vp + speeds[i] * half_period_speed;
  LayerObserver obs(s);
  LayerSample out = obs.sample(st, zp, vp, false);
  CHECK(out.with_plate == Approx(2.0 / 5).epsilon(1e-12));  // spheres 0 and 3
  // The gas: spheres 1, 2 and 4, their mean vz^2 / 2.
  double gas = 0;
  for (int i : {1, 2, 4}) gas += 0.5 * st.vz[i] * st.vz[i] / 3;
  CHECK(out.gas_vertical_energy == Approx(gas).epsilon(1e-12));
}

TEST_CASE("slow: horizontal speed below 5% of sqrt(2 E_1), E_1 = (1/6)(pi g / omega)^2",
          "[observers][layer]") {
  Scene s = layer_scene();
  LayerObserver obs(s);
  // E_1 for 70 Hz: (g / 2 nu)^2 / 6 = 8.1667 cm^2/s^2.
  CHECK(obs.single_ball_energy() == Approx(std::pow(s.g / (2 * s.nu), 2) / 6).epsilon(1e-12));
  const double v = 0.05 * std::sqrt(2 * obs.single_ball_energy());
  State st = patch(s, {{0, 0}, {10 * s.R, 0}, {20 * s.R, 0}, {30 * s.R, 0}}, 5 * s.R);
  st.vx[0] = 0.96 * v, st.vy[1] = -0.98 * v, st.vx[2] = 0.8 * v, st.vy[2] = 0.8 * v;  // |v| = 1.13 v
  st.vx[3] = 1.02 * v;
  CHECK(obs.sample(st, 0, 0, false).slow == Approx(0.5).epsilon(1e-12));
}

TEST_CASE("hexagonal order: a triangular patch's centre is hexagonal, a square patch's is not",
          "[observers][layer]") {
  Scene s = layer_scene();
  const double d = 2 * s.R;
  std::vector<std::array<double, 2>> triangular = {{0, 0}};
  for (int k = 0; k < 6; ++k)
    triangular.push_back({d * std::cos(k * std::numbers::pi / 3), d * std::sin(k * std::numbers::pi / 3)});
  std::vector<std::array<double, 2>> square;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b) square.push_back({a * d, b * d});
  LayerObserver obs(s);
  // Only the centre has at least 4 neighbours within 2.5 R: 1 of 7 is hexagonal (|psi_6| = 1).
  CHECK(obs.sample(patch(s, triangular, s.R), 0, 0, true).hexagonal == Approx(1.0 / 7).epsilon(1e-12));
  // The square centre has 4 neighbours at 0, 90, 180, 270 degrees: psi_6 = 1 - 1 + 1 - 1 = 0 (a four-fold
  // order parameter would call it perfect).
  CHECK(obs.sample(patch(s, square, s.R), 0, 0, true).hexagonal == 0);
  // The threshold |psi_6| > 0.7: neighbours at 0, 60, 120, 270 degrees give |psi_6| = |1 + 1 + 1 - 1| / 4 =
  // 0.5 (not hexagonal); at 0, 60, 120, 180, 250 degrees |4 + exp(i 60 deg)| / 5 = 0.917 (hexagonal).
  auto star = [&](std::vector<double> degrees) {
    std::vector<std::array<double, 2>> p = {{0, 0}};
    for (double g : degrees)
      p.push_back({d * std::cos(g * std::numbers::pi / 180), d * std::sin(g * std::numbers::pi / 180)});
    return patch(s, p, s.R);
  };
  CHECK(obs.sample(star({0, 60, 120, 270}), 0, 0, true).hexagonal == 0);
  CHECK(obs.sample(star({0, 60, 120, 180, 250}), 0, 0, true).hexagonal == Approx(1.0 / 6).epsilon(1e-12));
  // Neighbours count out to 2.5 R: a loose triangular patch at spacing 2.4 R is still ordered.
  std::vector<std::array<double, 2>> loose = {{0, 0}};
  for (int k = 0; k < 6; ++k)
    loose.push_back(
        {1.2 * d * std::cos(k * std::numbers::pi / 3), 1.2 * d * std::sin(k * std::numbers::pi / 3)});
  CHECK(obs.sample(patch(s, loose, s.R), 0, 0, true).hexagonal == Approx(1.0 / 7).epsilon(1e-12));
  // A rotated triangular patch is as hexagonal: |psi_6| does not depend on the orientation.
  std::vector<std::array<double, 2>> turned = {{0, 0}};
  for (int k = 0; k < 6; ++k)
    turned.push_back(
        {d * std::cos(0.3 + k * std::numbers::pi / 3), d * std::sin(0.3 + k * std::numbers::pi / 3)});
  CHECK(obs.sample(patch(s, turned, s.R), 0, 0, true).hexagonal == Approx(1.0 / 7).epsilon(1e-12));
}

TEST_CASE("histograms: each value lands in the bin that contains it, for v_x and for v_z", "[observers]") {
  Scene s = layer_scene();
  const double a = 0.01;
  // v_x takes -2a, a, 3a; v_y = 0; v_z takes -a and 2a: the bins holding them, and only those, are filled.
  State st = patch(s, {{0, 0}, {4 * s.R, 0}, {8 * s.R, 0}, {12 * s.R, 0}, {16 * s.R, 0}, {20 * s.R, 0}}, s.R);
  const double vx[] = {-2 * a, a, 3 * a, -2 * a, a, 3 * a}, vz[] = {-a, 2 * a, -a, 2 * a, -a, 2 * a};
  for (int i = 0; i < 6; ++i) st.vx[i] = vx[i], st.vz[i] = vz[i];
  VelocityObserver obs;
  obs.sample(st, 0);
  const double v_rms = std::sqrt((4 + 1 + 9) * a * a / 3 / 2);  // over the vx and vy components
  Histogram hx = obs.vx_histogram(), hz = obs.vz_histogram();
  auto check = [](const Histogram& h, const std::vector<std::pair<double, double>>& expected) {
    const double width = h.centres[1] - h.centres[0];
    for (size_t k = 0; k < h.centres.size(); ++k) {
      double share = 0;
      for (auto [value, fraction] : expected)
        if (std::abs(h.centres[k] - value) < 0.5 * width) share += fraction;
      INFO("bin centre " << h.centres[k] << ", width " << width);
      CHECK(h.density[k] * width == Approx(share).margin(1e-12));
    }
  };
  // v_x and v_y both count: 6 zeros of v_y, two each of -2a, a, 3a among 12 components.
  check(hx, {{-2 * a / v_rms, 2.0 / 12}, {a / v_rms, 2.0 / 12}, {3 * a / v_rms, 2.0 / 12}, {0, 6.0 / 12}});
  check(hz, {{-a, 0.5}, {2 * a, 0.5}});
}

TEST_CASE("block error: the spread of the block means with the n - 1 divisor, over sqrt(blocks)",
          "[observers]") {
  // Ten blocks of three equal values 1, 2, ..., 10: block means 1..10, sample variance 55/6.
  std::vector<double> series;
  for (int b = 1; b <= 10; ++b)
    for (int k = 0; k < 3; ++k) series.push_back(b);
  Estimate e = block_average(series, 10);
  CHECK(e.value == Approx(5.5).epsilon(1e-14));
  CHECK(e.error == Approx(std::sqrt(55.0 / 6 / 10)).epsilon(1e-12));
}

namespace {
// The hexagonal fraction by its definition (docs/MODEL.md), written again by brute force: every pair by
// minimum image, bonds closer than 2.5 R, psi_6 = sum exp(6 i theta) by atan2, hexagonal when a sphere has at
// least 4 bonds and |psi_6| / bonds > 0.7.
double hexagonal_by_brute_force(const State& s) {
  int hexagonal = 0;
  for (int i = 0; i < s.size(); ++i) {
    double re = 0, im = 0;
    int bonds = 0;
    for (int j = 0; j < s.size(); ++j) {
      if (j == i) continue;
      const double dx = minimum_image(s.x[j] - s.x[i], s.box), dy = minimum_image(s.y[j] - s.y[i], s.box);
      if (dx * dx + dy * dy >= 6.25 * s.radius * s.radius) continue;
      const double theta = std::atan2(dy, dx);
      re += std::cos(6 * theta), im += std::sin(6 * theta), ++bonds;
    }
    hexagonal += bonds >= 4 && std::hypot(re, im) / bonds > 0.7;
  }
  return static_cast<double>(hexagonal) / s.size();
}

// A periodic lattice filling the box: `columns` spheres a row at spacing a = L / columns, `rows` rows L /
// rows apart, every other row shifted by a/2 when `triangular`; the scene's rho is set so that its box is L.
struct Lattice {
  Scene scene;
  State state;
};
Lattice periodic_lattice(int columns, int rows, double spacing_over_R, bool triangular) {
  Lattice l;
  Scene& s = l.scene;
  s.N = columns * rows;
  const double L = columns * spacing_over_R * s.R;
  s.rho = s.N * std::numbers::pi * s.R * s.R / (L * L);
  l.state = test::empty_state(s);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) {
      const int i = r * columns + c;
      l.state.x[i] = (c + (triangular && r % 2 ? 0.5 : 0.0)) * L / columns;
      l.state.y[i] = (r + 0.5) * L / rows;
      l.state.z[i] = s.R;
    }
  return l;
}
}  // namespace

TEST_CASE(
    "the hexagonal fraction on whole layers: triangular, square, random and defective, against brute force",
    "[observers][layer]") {
  // 20 columns and 24 rows: rows 0.83 of a spacing apart, 4% short of the ideal 0.866 (no square box holds a
  // perfect triangular lattice), so every sphere has its six bonds within 4 degrees of 60: |psi_6| near 1.
  Lattice tri = periodic_lattice(20, 24, 2.1, true);
  LayerObserver obs_tri(tri.scene);
  CHECK(obs_tri.sample(tri.state, 0, 0, true).hexagonal == 1.0);
  CHECK(hexagonal_by_brute_force(tri.state) == 1.0);
  // A square lattice at 2.1 R: four bonds at right angles (the diagonals at 2.97 R are out of reach),
  // psi_6 = 0.
  Lattice sq = periodic_lattice(20, 20, 2.1, false);
  LayerObserver obs_sq(sq.scene);
  CHECK(obs_sq.sample(sq.state, 0, 0, true).hexagonal == 0.0);
  // A square lattice at 1.7 R reaches its diagonals (2.4 R): 8 bonds, psi_6 = 4 - 4 cancels again.
  Lattice dense_sq = periodic_lattice(20, 20, 1.7, false);
  LayerObserver obs_dense(dense_sq.scene);
  CHECK(obs_dense.sample(dense_sq.state, 0, 0, true).hexagonal == hexagonal_by_brute_force(dense_sq.state));
  // Defects: a row shifted by a quarter spacing (a stacking fault) and a sphere moved into a hole.
  Lattice faulty = periodic_lattice(20, 24, 2.1, true);
  for (int c = 0; c < 20; ++c) faulty.state.x[10 * 20 + c] += 0.25 * 2.1 * faulty.scene.R;
  faulty.state.x[5 * 20 + 7] += 0.5 * 2.1 * faulty.scene.R,
      faulty.state.y[5 * 20 + 7] += 0.29 * 2.1 * faulty.scene.R;
  LayerObserver obs_faulty(faulty.scene);
  const double faulty_fraction = obs_faulty.sample(faulty.state, 0, 0, true).hexagonal;
  CHECK(faulty_fraction == hexagonal_by_brute_force(faulty.state));
  CHECK(faulty_fraction < 1.0);
  CHECK(faulty_fraction > 0.8);  // the fault spoils its own rows and neighbours, not the layer
  // A random layer at the paper's filling fraction (sequential addition), several seeds.
  for (int seed : {1, 2, 3}) {
    Scene s;
    s.N = 600, s.seed = static_cast<std::uint64_t>(seed);
    const State st = initial_state(s);
    LayerObserver obs(s);
    INFO("seed " << seed);
    CHECK(obs.sample(st, 0, 0, true).hexagonal == hexagonal_by_brute_force(st));
  }
}
