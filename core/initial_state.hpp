#pragma once
// Seeded initial monolayer: spheres just above the plate at its t = 0 height, isotropic Gaussian velocities.
#include "core/scene.hpp"
#include "core/state.hpp"

namespace shaker {

// layout = random: random sequential addition on the cell grid, O(N); fails with InputError (never hangs)
// when the density cannot be reached in a bounded number of tries (RSA jams near rho = 0.547).
// layout = lattice: N sites drawn at random from a triangular lattice with spacing >= 2R, for dense layers.
State initial_state(const Scene& scene);

// A state a backend can be built from before load() overwrites all of it (resume): spheres at rest on a
// cubic lattice of spacing 2.2 R, stacked as high as N needs, clear of the plate's highest reach, at `time`.
// Never fails, whatever the scene's density: resume must not depend on placing the initial layer again.
State placeholder_state(const Scene& scene, double time);

// Checks a state against a scene (count, box, radius, time, finite values within kMaxStateSpeed and
// kMaxStateHeight, no overlap, nothing below the plate), for a state file and a Python dict alike. Throws
// InputError naming `name`, and each sphere's line when `lines` (a file).
constexpr double kMaxStateSpeed = 1e3;   // m/s
constexpr double kMaxStateHeight = 1e3;  // m
void validate_state(const State& state, const Scene& scene, const std::string& name, bool lines = true);

}  // namespace shaker
