#pragma once
// Scenes that parse but are surely mistakes: said with their numbers, not refused (a study may mean them).
#include <string>
#include <vector>

#include "core/scene.hpp"

namespace shaker {

// One line each: spheres larger than 5 cm (R given in mm, as R = 0.595), a box less than 10 diameters across
// (two spheres or more), a ramp that reaches Gamma = 0 before the averaging starts (the averages are then of
// a layer at rest on a still plate). Gamma below 0 cannot happen: it is refused, and a ramp stops at 0.
std::vector<std::string> scene_warnings(const Scene& scene);

}  // namespace shaker
