#pragma once
// Two-body self-tests of the soft contact law as integrated (after MercuryDPM's): one collision, staged,
// run through the backend and measured. Used by `shaker laws --measure`, the accuracy benchmark and the
// tests; softsphere/collision_reference.hpp integrates the same staged collision exactly for comparison.
#include "core/scene.hpp"
#include "core/state.hpp"

namespace shaker {

// One staged collision: a scene holding just the colliding spheres (two for a pair, one over the plate for a
// wall impact) and their start state, a little before contact.
struct Collision {
  Scene scene;
  State start;
  bool pair = true;
  double normal_speed = 0, tangential_speed = 0;  // approach and slip at the start, m/s
};

// A pair approaching head-on along x at normal_speed, slipping along y at tangential_speed (no gravity);
// onset_phase in [0, 1) places the first contact within a step, so that errors can be maximised over phases.
Collision stage_pair(const Scene& scene, double normal_speed, double tangential_speed, double dt,
                     double onset_phase);
// A sphere hitting a still plate, no gravity.
Collision stage_wall(const Scene& scene, double normal_speed, double tangential_speed, double dt,
                     double onset_phase);
// A sphere falling onto the scene's vibrating plate under gravity, spinning, at plate phase plate_phase
// (radians of omega t) near the onset.
Collision stage_drop(const Scene& scene, double normal_speed, double tangential_speed, double dt,
                     double onset_phase, double plate_phase);

struct ProbeResult {
  double restitution = 0;             // normal velocity at measured_at / normal_speed (separating positive)
  double contact_duration = 0;        // s, overlap start to end (interpolated within a step for the backend)
  double tangential_restitution = 0;  // -(contact-point slip at measured_at) / tangential_speed
  double max_overlap = 0;             // m
  double measured_at = 0;             // s, when the velocities were read: in free flight after the contact
  double dt = 0;                      // s, the step used (0 for the reference)
  long steps = 0;
};

// The collision through the soft backend, read one step after the contact ends.
ProbeResult probe(const Collision& c);
// The velocities of a state measured as ProbeResult reads them.
void measure_collision(const Collision& c, const State& s, ProbeResult& r);

// Shorthands: stage and probe.
ProbeResult probe_pair(const Scene& scene, double normal_speed, double tangential_speed, double dt,
                       double onset_phase);
ProbeResult probe_wall(const Scene& scene, double normal_speed, double tangential_speed, double dt,
                       double onset_phase);

}  // namespace shaker
