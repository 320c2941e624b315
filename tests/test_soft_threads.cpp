// One soft-sphere run on several threads must be the serial run, bit for bit: same positions, velocities,
// spins and counters after many steps and list rebuilds, for every physics instance.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "helpers.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;

namespace {

struct Outcome {
  State state;
  Counters counters;
  Measures diagnostics;
};

Outcome run(const Scene& scene, int threads, double cycles, int switch_at_cycle = -1) {
  SoftSphereBackend b(scene, initial_state(scene));
  b.set_threads(switch_at_cycle >= 0 ? 1 : threads);
#ifdef SHAKER_TEST_OPENMP
  if (switch_at_cycle < 0) REQUIRE(b.threads() == threads);
#endif
  for (int k = 1; k <= cycles; ++k) {
    b.advance_to(b.time() + 1 / scene.nu);
    if (k == switch_at_cycle) b.set_threads(threads);
  }
  return {b.state(), b.counters(), b.diagnostics()};
}

void check_identical(const Outcome& a, const Outcome& b) {
  REQUIRE(a.state.size() == b.state.size());
  int differing = 0;
  for (int i = 0; i < a.state.size(); ++i)
    differing +=
        a.state.x[i] != b.state.x[i] || a.state.y[i] != b.state.y[i] || a.state.z[i] != b.state.z[i] ||
        a.state.vx[i] != b.state.vx[i] || a.state.vy[i] != b.state.vy[i] || a.state.vz[i] != b.state.vz[i] ||
        a.state.wx[i] != b.state.wx[i] || a.state.wy[i] != b.state.wy[i] || a.state.wz[i] != b.state.wz[i];
  CHECK(differing == 0);
  CHECK(a.counters.at("pair_contact_steps") == b.counters.at("pair_contact_steps"));
  CHECK(a.counters.at("wall_contact_steps") == b.counters.at("wall_contact_steps"));
  CHECK(a.counters.at("neighbour_rebuilds") == b.counters.at("neighbour_rebuilds"));
  CHECK(a.diagnostics.at("deepest_overlap_over_R") == b.diagnostics.at("deepest_overlap_over_R"));
}

}  // namespace

TEST_CASE("threaded soft-sphere runs are the serial run bit for bit", "[soft][threads][two_cores]") {
  struct Case {
    const char* name;
    std::vector<std::string> overrides;
  };
  // A gas, a layer condensing into clusters (many lasting contacts), and the other physics instances.
  for (const Case& c : {Case{"gas, Gamma = 2", {"Gamma=2"}},
                        Case{"clusters, Gamma = 0.6", {"Gamma=0.6", "rho=0.6", "layout=lattice"}},
                        Case{"no rotation, clipped", {"Gamma=1", "gamma_s=0", "clip_normal_force=true"}},
                        Case{"translational slip", {"Gamma=1", "tangential_velocity=translational"}},
                        // 7 cell rows: bands of 2-3 rows, pairs reaching across bands and the periodic edge
                        Case{"small box", {"N=40", "Gamma=1"}}}) {
    INFO(c.name);
    std::vector<std::string> o = {"N=3000", "samples_per_cycle=4"};
    o.insert(o.end(), c.overrides.begin(), c.overrides.end());
    Scene scene = default_scene(o);
    // Under the sanitizers 3 cycles, threads switched on after 2 (6 and 3 otherwise): still several list
    // rebuilds, and every pair, band and instance path.
    const int cycles = test::kSanitized ? 3 : 6, switch_at = test::kSanitized ? 2 : 3;
    Outcome serial = run(scene, 1, cycles);
    CHECK(serial.counters.at("pair_contact_steps") > 0);  // the pair forces are exercised
    CHECK(serial.counters.at("neighbour_rebuilds") > 2);
    for (int threads : {2, 3}) {
      INFO("threads " << threads);
      check_identical(serial, run(scene, threads, cycles));
    }
    // Threads switched on mid-run (as a resumed run may) change nothing either.
    check_identical(serial, run(scene, 2, cycles, switch_at));
  }
}

TEST_CASE("thread counts outside [1, 1024] are refused", "[soft][threads]") {
  Scene s = default_scene({"N=500"});
  SoftSphereBackend b(s, initial_state(s));
  CHECK_THROWS_AS(b.set_threads(0), InputError);
  CHECK_THROWS_AS(b.set_threads(5000), InputError);
}
