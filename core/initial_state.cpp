#include "core/initial_state.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>

#include "core/cell_grid.hpp"
#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/run.hpp"

namespace shaker {

namespace {
using Rng = std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)>;

Rng make_rng(std::uint64_t seed) {
  Rng rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), static_cast<unsigned long>(seed));
  return rng;
}

void place_random(State& s, const Scene& scene, gsl_rng* rng) {
  const double L = s.box, d2 = 4 * scene.R * scene.R;
  CellGrid grid(L, 2 * scene.R);
  int n = grid.cells_per_side();
  std::vector<std::vector<int>> members(grid.cell_count());
  // Random sequential addition of discs jams at a filling fraction of 0.547: above it no number of tries
  // places the layer (N = 2e5 at 0.6 spent 70 s finding that out).
  constexpr double kJamming = 0.547;
  if (scene.rho > kJamming) {
    std::ostringstream msg;
    msg << "scene: rho = " << scene.rho
        << " with layout = random: random sequential addition of discs jams at "
        << "rho = " << kJamming << "; use layout = lattice (or a state file, --initial)";
    throw InputError(msg.str());
  }
  const long long max_tries = 2000LL * scene.N + 100000;
  long long tries = 0;
  for (int placed = 0; placed < scene.N;) {
    if ((tries & 0xFFFFF) == 0 && stop_signal() != 0)
      throw RunInterrupted("interrupted while placing the initial layer; nothing was written");
    if (++tries > max_tries) {
      std::ostringstream msg;
      msg << "scene: random placement of N = " << scene.N << " at rho = " << scene.rho << " placed only "
          << placed << " spheres in " << max_tries
          << " tries (random sequential addition jams near rho = 0.547); "
          << "use layout = lattice or a lower rho";
      throw InputError(msg.str());
    }
    double x = gsl_rng_uniform(rng) * L, y = gsl_rng_uniform(rng) * L;
    int cx = grid.column_of(x), cy = grid.column_of(y);
    bool free = true;
    for (int dy = -1; dy <= 1 && free; ++dy)
      for (int dx = -1; dx <= 1 && free; ++dx) {
        if (n < 3 && (dx != 0 || dy != 0)) continue;
        for (int j : members[grid.cell_at(cx + dx, cy + dy)]) {
          double rx = minimum_image(x - s.x[j], L), ry = minimum_image(y - s.y[j], L);
          if (rx * rx + ry * ry < d2) {
            free = false;
            break;
          }
        }
      }
    if (n < 3 && free)  // tiny box: brute force
      for (int j = 0; j < placed && free; ++j) {
        double rx = minimum_image(x - s.x[j], L), ry = minimum_image(y - s.y[j], L);
        free = rx * rx + ry * ry >= d2;
      }
    if (!free) continue;
    s.x[placed] = x, s.y[placed] = y;
    members[grid.cell_at(cx, cy)].push_back(placed);
    ++placed;
  }
}

void place_lattice(State& s, const Scene& scene, gsl_rng* rng) {
  const double L = s.box;
  int cols = static_cast<int>(std::floor(L / (2 * scene.R)));
  int rows = static_cast<int>(std::floor(L / (std::sqrt(3.0) * scene.R)));
  if (rows % 2) --rows;  // even row count keeps the triangular lattice periodic
  if (cols < 1 || rows < 2 || static_cast<long long>(cols) * rows < scene.N) {
    std::ostringstream msg;
    msg << "scene: a triangular lattice in L = " << L << " m holds " << static_cast<long long>(cols) * rows
        << " spheres, fewer than N = " << scene.N << "; lower rho";
    throw InputError(msg.str());
  }
  double ax = L / cols, ay = L / rows;
  std::vector<int> sites(static_cast<size_t>(cols) * rows);
  std::iota(sites.begin(), sites.end(), 0);
  gsl_ran_shuffle(rng, sites.data(), sites.size(), sizeof(int));
  for (int i = 0; i < scene.N; ++i) {
    int r = sites[i] / cols, c = sites[i] % cols;
    s.x[i] = wrap_periodic((c + 0.5 * (r % 2) + 0.25) * ax, L);
    s.y[i] = wrap_periodic((r + 0.5) * ay, L);
  }
}
}  // namespace

State initial_state(const Scene& scene) {
  State s;
  s.resize(scene.N);
  s.box = scene.box_side();
  s.radius = scene.R;
  s.time = 0;
  Rng rng = make_rng(scene.seed);
  if (scene.layout == InitialLayout::random)
    place_random(s, scene, rng.get());
  else
    place_lattice(s, scene, rng.get());
  double floor = scene.plate ? Drive(scene).plate_height(0) : 0.0;
  for (int i = 0; i < scene.N; ++i) {
    s.z[i] = floor + scene.R * (1 + scene.initial_gap);  // clear of the plate
    s.vx[i] = gsl_ran_gaussian_ziggurat(rng.get(), scene.initial_speed);
    s.vy[i] = gsl_ran_gaussian_ziggurat(rng.get(), scene.initial_speed);
    s.vz[i] = gsl_ran_gaussian_ziggurat(rng.get(), scene.initial_speed);
  }
  return s;
}

State placeholder_state(const Scene& scene, double time) {
  State s;
  s.resize(scene.N);
  s.box = scene.box_side(), s.radius = scene.R, s.time = time;
  const double spacing = 2.2 * scene.R,
               lowest = (scene.plate ? Drive(scene).max_amplitude() : 0.0) + 1.1 * scene.R;
  const int per_side = std::max(1, static_cast<int>(s.box / spacing)), per_layer = per_side * per_side;
  for (int i = 0; i < scene.N; ++i) {
    const int layer = i / per_layer, site = i % per_layer;
    s.x[i] = (site % per_side + 0.5) * s.box / per_side, s.y[i] = (site / per_side + 0.5) * s.box / per_side;
    s.z[i] = lowest + layer * spacing;
  }
  return s;
}

void validate_state(const State& s, const Scene& scene, const std::string& name, bool lines) {
  auto fail = [&](const std::string& why) { throw InputError(name + ": " + why); };
  // A sphere as a message names it: with its line when the state is a file (two header lines first).
  auto sphere = [&](int i) {
    return "sphere " + std::to_string(i) + (lines ? " (line " + std::to_string(i + 3) + ")" : "");
  };
  if (s.size() != scene.N)
    fail("holds " + std::to_string(s.size()) + " spheres but the scene has N = " + std::to_string(scene.N));
  if (std::abs(s.box - scene.box_side()) > 1e-9 * scene.box_side()) {
    std::ostringstream msg;
    msg << "box side " << s.box << " m differs from the scene's L = " << scene.box_side() << " m (N, R, rho)";
    fail(msg.str());
  }
  if (s.radius != scene.R) fail("sphere radius differs from the scene's R");
  // Sample times are Time + k / (nu K): beyond this they no longer resolve a step (Time = 1e300 gave no
  // step at all and a plausible-looking summary).
  if (!(s.time >= 0 && s.time <= 1e7)) {
    std::ostringstream msg;
    msg << "Time = " << s.time << " s: allowed range [0, 1e7] s";
    fail(msg.str());
  }
  // Finite, and within what a shaken layer can do (a plate at Gamma <= 100 moves at metres per second):
  // a NaN or 1e300 m/s was blamed on the time step or the stiffness, far into the run.
  for (int i = 0; i < s.size(); ++i) {
    const double values[] = {s.x[i], s.y[i], s.z[i], s.vx[i], s.vy[i], s.vz[i], s.wx[i], s.wy[i], s.wz[i]};
    for (double v : values)
      if (!std::isfinite(v)) fail(sphere(i) + " has a non-finite position, velocity or spin");
    const double speed = std::hypot(s.vx[i], s.vy[i], s.vz[i]);
    const double rim = scene.R * std::hypot(s.wx[i], s.wy[i], s.wz[i]);
    if (speed > kMaxStateSpeed || rim > kMaxStateSpeed) {
      std::ostringstream msg;
      msg << sphere(i) << " moves at " << std::max(speed, rim)
          << " m/s (speed, or spin times R); allowed: at most " << kMaxStateSpeed << " m/s";
      fail(msg.str());
    }
    if (s.z[i] > kMaxStateHeight) {
      std::ostringstream msg;
      msg << sphere(i) << " is at z = " << s.z[i] << " m; allowed: at most " << kMaxStateHeight << " m";
      fail(msg.str());
    }
  }
  Drive drive(scene);
  double floor = drive.plate_height(s.time);
  // Overlap a soft contact may legitimately carry: up to the soft backend's watchdog limit. The event-driven
  // backend separates such overlaps itself (eventdriven/overlap_projection).
  const double tolerance = 0.5 * scene.R;
  for (int i = 0; i < s.size(); ++i)
    if (scene.plate && s.z[i] - scene.R < floor - tolerance) {
      std::ostringstream msg;
      msg << sphere(i) << " lies below the plate: z - R = " << s.z[i] - scene.R << " m, plate at " << floor
          << " m";
      fail(msg.str());
    }
  CellGrid grid(s.box, 2 * scene.R);
  grid.bin(s.x.data(), s.y.data(), s.size());
  const double min_d = 2 * scene.R - tolerance;
  for (int i = 0; i < s.size(); ++i)
    grid.for_each_in_block(grid.cell_of_particle()[i], [&](int j) {
      if (j <= i) return;
      double rx = minimum_image(s.x[j] - s.x[i], s.box), ry = minimum_image(s.y[j] - s.y[i], s.box);
      double rz = s.z[j] - s.z[i];
      if (rx * rx + ry * ry + rz * rz < min_d * min_d)
        fail("spheres " + std::to_string(i) + " and " + std::to_string(j) +
             (lines ? " (lines " + std::to_string(i + 3) + ", " + std::to_string(j + 3) + ")" : "") +
             " overlap by more than 0.5 R (the soft backend's watchdog limit)");
    });
}

}  // namespace shaker
