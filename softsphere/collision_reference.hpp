#pragma once
// The exact collision a probe stages (collision_probe.hpp), for measuring the integrator's error: the full
// three-dimensional two-body law (normal spring-dashpot, tangential dashpot on the slip, rotation, gravity,
// the moving plate) integrated by GSL's rk8pd at relative tolerance 1e-12. Contact onset and end are located
// by bisection on the smooth continuation of the current phase, so no step straddles the force's jumps. The
// law is written here again, from MODEL.md, not called from linear_spring_dashpot.hpp: the reference does not
// share the backend's code.
#include "softsphere/collision_probe.hpp"

namespace shaker {

// Velocities read at measured_at (which must lie after the contact ends), as probe() reads them.
ProbeResult reference_collision(const Collision& c, double measured_at);

}  // namespace shaker
