// precision = mixed: the soft engine with float velocities, spins and accelerations. Its collisions must be
// the double engine's to float rounding, and it must keep the promises of the double path: threads
// bit-identical to one thread, checkpoints exact. Its error on the observables is measured in
// bench/, not here (docs/BENCHMARKS.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/archive.hpp"
#include "core/initial_state.hpp"
#include "core/spring_dashpot.hpp"
#include "helpers.hpp"
#include "softsphere/soft_backend.hpp"

using namespace shaker;
using shaker::test::free_scene;
using shaker::test::head_on;

namespace {

// A head-on pair at relative speed v: the rebound speed over v after the contact, stepped to separation.
double head_on_restitution(Scene s, double v) {
  SoftSphereBackend b(s, head_on(s, v));
  const double h = b.time_step();
  bool touched = false;
  for (long k = 1; k < 100000; ++k) {
    b.advance_to(k * h);
    const State& now = b.state();
    const double d = std::abs(now.x[1] - now.x[0]);
    touched = touched || d < 2 * s.R;
    if (touched && d > 2 * s.R) return (now.vx[1] - now.vx[0]) / v;
  }
  FAIL("the spheres never separated");
  return 0;
}

bool same_state(const State& a, const State& b) {
  for (int i = 0; i < a.size(); ++i)
    if (a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.z[i] != b.z[i] || a.vx[i] != b.vx[i] ||
        a.vy[i] != b.vy[i] || a.vz[i] != b.vz[i] || a.wx[i] != b.wx[i] || a.wy[i] != b.wy[i] ||
        a.wz[i] != b.wz[i])
      return false;
  return true;
}

}  // namespace

TEST_CASE("mixed precision: a head-on collision is the double engine's to float rounding",
          "[soft][precision]") {
  Scene s = free_scene(2);
  s.gamma_s = 0;
  const double e_double = head_on_restitution(s, 0.1);
  s.precision = Precision::mixed;
  const double e_mixed = head_on_restitution(s, 0.1);
  // The initial velocities are rounded to float once, then about 50 steps of contact store them again
  // (relative rounding 2^-24 each); no change of velocity happens in flight. So the rebound speed carries
  // some 50 roundings: 60 epsilons (2^-23) bound them.
  const double bound = 60 * std::numeric_limits<float>::epsilon();
  CHECK(std::abs(e_mixed - e_double) < bound);
  CHECK(e_mixed != e_double);  // the float storage is in use
  CHECK(e_double == Approx(restitution(s, ContactGeometry::pair)).epsilon(0.005));
}

TEST_CASE("mixed precision: threads are bit-identical to one thread, checkpoints exact",
          "[soft][precision][two_cores]") {
  Scene s = default_scene({"N=3000", "Gamma=2", "samples_per_cycle=4", "precision=mixed"});
  auto cycles = [&](SoftSphereBackend& b, int count) {
    for (int k = 0; k < count; ++k) b.advance_to(b.time() + 1 / s.nu);
  };
  SoftSphereBackend serial(s, initial_state(s));
  cycles(serial, 4);
  CHECK(serial.counters().at("pair_contact_steps") > 0);

  SoftSphereBackend threaded(s, initial_state(s));
  threaded.set_threads(2);
  cycles(threaded, 4);
  CHECK(same_state(serial.state(), threaded.state()));

  SoftSphereBackend first(s, initial_state(s));
  cycles(first, 2);
  ArchiveWriter writer;
  first.save(writer);
  SoftSphereBackend resumed(s, initial_state(s));
  ArchiveReader reader(writer.bytes(), "in memory");
  resumed.load(reader);
  cycles(resumed, 2);
  CHECK(same_state(serial.state(), resumed.state()));
  CHECK(serial.counters().at("pair_contact_steps") == resumed.counters().at("pair_contact_steps"));
}
