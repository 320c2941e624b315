#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/cell_grid.hpp"
#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/xyz_io.hpp"
#include "helpers.hpp"

using namespace shaker;

namespace {
std::string bytes(const State& s) {
  std::ostringstream out;
  write_xyz(out, s);
  return out.str();
}
}  // namespace

TEST_CASE("random initial layer: exact N and rho, no overlaps, above the plate", "[initial]") {
  Scene s;
  s.N = 600;
  State st = initial_state(s);
  REQUIRE(st.size() == 600);
  CHECK(s.N * std::numbers::pi * s.R * s.R / (st.box * st.box) == Approx(s.rho).epsilon(1e-14));
  CHECK(test::min_pair_distance(st) >= 2 * s.R);
  for (int i = 0; i < st.size(); ++i) {
    CHECK(st.z[i] - s.R > s.amplitude());
    CHECK(st.x[i] >= 0);
    CHECK(st.x[i] < st.box);
  }
  REQUIRE_NOTHROW(validate_state(st, s, "initial"));
}

TEST_CASE("initial layer is deterministic in the seed", "[initial]") {
  Scene s;
  s.N = 300;
  std::string a = bytes(initial_state(s)), b = bytes(initial_state(s));
  CHECK(a == b);
  s.seed = 2;
  CHECK(bytes(initial_state(s)) != a);
}

TEST_CASE("initial velocities are isotropic Gaussian with the requested spread", "[initial]") {
  Scene s;
  s.N = 2000;
  s.initial_speed = 0.05;
  State st = initial_state(s);
  for (const auto* v : {&st.vx, &st.vy, &st.vz}) {
    double mean = v->mean(), var = (*v - mean).square().mean();
    CHECK(std::abs(mean) < 5 * 0.05 / std::sqrt(2000.0));
    CHECK(std::sqrt(var) == Approx(0.05).epsilon(0.06));
  }
}

TEST_CASE("random placement beyond the jamming density fails quickly with a clear error", "[initial]") {
  Scene s;
  s.N = 400;
  s.rho = 0.7;
  try {
    initial_state(s);
    FAIL("expected an error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("layout = lattice") != std::string::npos);
  }
}

TEST_CASE("lattice layout reaches dense layers without overlap", "[initial]") {
  Scene s;
  s.N = 500;
  s.rho = 0.85;
  s.layout = InitialLayout::lattice;
  State st = initial_state(s);
  CHECK(test::min_pair_distance(st) >= 2 * s.R * (1 - 1e-12));
}

TEST_CASE("validate_state rejects overlaps, spheres under the plate and wrong counts", "[initial]") {
  Scene s;
  s.N = 50;
  State st = initial_state(s);
  State bad = st;
  bad.x[1] = bad.x[0], bad.y[1] = bad.y[0];
  CHECK_THROWS_WITH(validate_state(bad, s, "f.xyz"), Catch::Contains("overlap"));
  bad = st;
  bad.z[3] = -1e-3;
  CHECK_THROWS_WITH(validate_state(bad, s, "f.xyz"), Catch::Contains("below the plate"));
  Scene other = s;
  other.N = 51;
  CHECK_THROWS_WITH(validate_state(st, other, "f.xyz"), Catch::Contains("N = 51"));
}

TEST_CASE("validate_state accepts each limit at its bound and refuses it just past", "[initial]") {
  Scene s;
  s.N = 50;
  const State st = initial_state(s);
  const double inf = std::numeric_limits<double>::infinity();
  auto refused = [&](auto&& edit) {
    State t = st;
    edit(t);
    try {
      validate_state(t, s, "f.xyz");
    } catch (const InputError& e) {
      UNSCOPED_INFO(e.what());
      return true;
    }
    return false;
  };
  // Time in [0, 1e7] s.
  CHECK_FALSE(refused([](State& t) { t.time = 0; }));
  CHECK_FALSE(refused([](State& t) { t.time = 1e7; }));
  CHECK(refused([&](State& t) { t.time = std::nextafter(1e7, inf); }));
  CHECK(refused([&](State& t) { t.time = std::nextafter(0.0, -inf); }));
  // Speeds and spins times R at most 1e3 m/s, heights at most 1e3 m.
  CHECK_FALSE(refused([](State& t) { t.vx[7] = kMaxStateSpeed, t.vy[7] = t.vz[7] = 0; }));
  CHECK(refused([&](State& t) { t.vx[7] = std::nextafter(kMaxStateSpeed, inf); }));
  CHECK_FALSE(refused([&](State& t) { t.wy[7] = 0.999999 * kMaxStateSpeed / s.R; }));
  CHECK(refused([&](State& t) { t.wy[7] = 1.000001 * kMaxStateSpeed / s.R; }));
  CHECK_FALSE(refused([](State& t) { t.z[7] = kMaxStateHeight; }));
  CHECK(refused([&](State& t) { t.z[7] = std::nextafter(kMaxStateHeight, inf); }));
  // A sphere up to R/2 into the plate (the soft watchdog's limit) is a state a soft run can hold.
  const double plate = Drive(s).plate_height(st.time);
  CHECK_FALSE(refused([&](State& t) { t.z[7] = plate + 0.501 * s.R; }));
  CHECK(refused([&](State& t) { t.z[7] = plate + 0.499 * s.R; }));
}

TEST_CASE("a cell grid has at most 2^14 cells a side however dilute the layer and at least one", "[grid]") {
  // The most dilute layer a scene allows (rho = 1e-4) at N = 10^5: L = sqrt(N pi / rho) R = 56050 R, so
  // 28025 cells of a diameter per side, 7.9e8 cells (3 GB of heads). The grid caps a side at 2^14 cells.
  Scene s = default_scene({"N=100000", "rho=1e-4"});
  const CellGrid grid(s.box_side(), 2 * s.R);
  CHECK(grid.cells_per_side() == 16384);
  CHECK(grid.cell_size() >= 2 * s.R);
  CHECK(CellGrid(100 * s.R, 2 * s.R).cells_per_side() == 50);  // below the cap: cells of one diameter
  // A box narrower than one cell (a single ball's, rho = 0.001: L = 56 R against cells of 100 R) is one cell,
  // which bins every sphere.
  CellGrid one(56 * s.R, 100 * s.R);
  REQUIRE(one.cells_per_side() == 1);
  const double x[] = {0.1 * s.R, 30 * s.R}, y[] = {50 * s.R, 2 * s.R};
  one.bin(x, y, 2);
  CHECK(one.start(1) - one.start(0) == 2);
  // A position a hair below the box edge: 0.7 (1 - 2^-53) times 1 / (0.7 / 3) rounds to 3, past the last of
  // the three columns; it belongs to the last.
  const CellGrid three(0.7, 0.2);
  REQUIRE(three.cells_per_side() == 3);
  CHECK(three.column_of(std::nextafter(0.7, 0.0)) == 2);
  CHECK(three.cell_of(std::nextafter(0.7, 0.0), std::nextafter(0.7, 0.0)) == 8);
}

TEST_CASE("cell grid: bins every particle once and finds all close pairs", "[grid]") {
  Scene s;
  s.N = 400;
  State st = initial_state(s);
  CellGrid grid(st.box, 3 * s.R);
  grid.bin(st.x.data(), st.y.data(), st.size());
  std::vector<int> seen(st.size(), 0);
  for (int c = 0; c < grid.cell_count(); ++c)
    for (int p = grid.start(c); p < grid.start(c + 1); ++p) ++seen[grid.order()[p]];
  for (int v : seen) CHECK(v == 1);
  // Pairs within 3R by brute force equal those found through neighbour cells.
  long brute = 0, via_cells = 0;
  for (int i = 0; i < st.size(); ++i)
    for (int j = i + 1; j < st.size(); ++j) {
      double dx = minimum_image(st.x[i] - st.x[j], st.box), dy = minimum_image(st.y[i] - st.y[j], st.box);
      brute += dx * dx + dy * dy < 9 * s.R * s.R;
    }
  std::array<int, 9> cells;
  for (int i = 0; i < st.size(); ++i) {
    int count = grid.neighbour_cells(grid.cell_of_particle()[i], cells);
    for (int k = 0; k < count; ++k)
      for (int p = grid.start(cells[k]); p < grid.start(cells[k] + 1); ++p) {
        int j = grid.order()[p];
        if (j <= i) continue;
        double dx = minimum_image(st.x[i] - st.x[j], st.box), dy = minimum_image(st.y[i] - st.y[j], st.box);
        via_cells += dx * dx + dy * dy < 9 * s.R * s.R;
      }
  }
  CHECK(brute > 0);
  CHECK(via_cells == brute);
}
