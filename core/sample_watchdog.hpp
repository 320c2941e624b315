#pragma once
// Backend-independent watchdogs on every state sample of a run: non-finite values, a speed the drive cannot
// explain, a sphere through the plate. A failure throws IntegrityError naming the sphere and the remedy.
#include "core/drive.hpp"
#include "core/scene.hpp"
#include "core/state.hpp"

namespace shaker {

struct SampleWatchdog {
  const Scene& scene;
  const Drive& drive;
  double run_start;            // s, the run's first time (free fall without a plate counts from it)
  double initial_speed_bound;  // m/s, the fastest sphere of the run's first state

  void check(const State& s, double t) const;
};

}  // namespace shaker
