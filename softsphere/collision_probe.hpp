#pragma once
// Two-body self-tests of the soft contact law as integrated (after MercuryDPM's): one collision, measured.
// Used by `shaker laws --measure`, the accuracy benchmark and as a user's check of a time step.
#include "core/scene.hpp"

namespace shaker {

struct ProbeResult {
  double restitution = 0;             // -(normal relative speed after) / (before)
  double contact_duration = 0;        // s, overlap start to end, interpolated within a step
  double tangential_restitution = 0;  // -(contact-point slip after) / (before), the event-driven convention
  double max_overlap = 0;             // m
  double dt = 0;                      // s, the step used
  long steps = 0;
};

// A pair approaching at normal_speed with tangential relative speed tangential_speed (no gravity, no plate);
// onset_phase in [0, 1) places the first contact within a step, so that errors can be maximised over phases.
ProbeResult probe_pair(const Scene& scene, double normal_speed, double tangential_speed, double dt,
                       double onset_phase);
// A sphere hitting a still plate (no gravity).
ProbeResult probe_wall(const Scene& scene, double normal_speed, double tangential_speed, double dt,
                       double onset_phase);

}  // namespace shaker
