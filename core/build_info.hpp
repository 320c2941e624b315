#pragma once
// What built this binary, for summary.json and the checkpoint format.
namespace shaker {

// The git revision at build time (cmake/revision.cmake runs at every build), "-dirty" with uncommitted
// changes, "unknown" outside a git checkout.
const char* git_revision();
// The release number (CMake's project version).
const char* program_version();
// The dynamics' version: raised by every change that moves a number of either backend (every deliberate
// regeneration of tests/golden), so that a checkpoint is refused exactly when resuming it would not continue
// the same trajectory, and accepted across revisions that leave the numbers alone. 2: event-driven plate
// clearance after a slow touch; 3: plate departures on the ramp; 4: the resting-flying pair screen.
constexpr int kPhysicsVersion = 4;

}  // namespace shaker
