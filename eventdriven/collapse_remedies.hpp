#pragma once
// The event-driven backend's remedies for inelastic collapse, as pure functions of what the event sees.
// Hard spheres with e < 1 can collide infinitely often in finite time (a sphere settling on the plate, a
// triplet closing in); each rule below stops one way of doing so, and ed_backend counts every use in
// summary.json. docs/MODEL.md ("Hard spheres") argues the thresholds.
#include <cmath>
#include <type_traits>
#include <vector>

#include "core/scene.hpp"
#include "core/spring_dashpot.hpp"

namespace shaker {

// A sphere whose centre is within this fraction of R of the resting height counts as touching the plate.
constexpr double kPlateTouchFraction = 1e-9;

// TC model: a pair collision within this window after either sphere's previous one is elastic and smooth.
// A collapsing sequence (a sphere trapped between two others, or a neighbour and the plate) collides at
// intervals that shrink geometrically, so it passes through every time scale; the window need only lie far
// below the gas's own collision intervals (milliseconds here) to stop it and leave the gas alone. By default
// it is a thousandth of the soft pair contact duration (0.70 us for the paper's law): in the Gamma = 2 and 1
// gas it touches 0.03-0.06% of the pair collisions, and T_H and T_V do not move when it is divided or
// multiplied by 10 (docs/MODEL.md). tc_model = contact takes the whole contact duration, a modelling choice
// for match = soft.
constexpr double kTcContactFraction = 1e-3;
inline double tc_window(const Scene& s) {
  if (s.tc_model > 0) return s.tc_model;
  const double contact = law_contact_duration(s, ContactGeometry::pair);
  return s.tc_model_contact ? contact : kTcContactFraction * contact;
}
inline bool tc_elastic(double now, double last_collision_i, double last_collision_j, double tc) {
  return now - last_collision_i < tc || now - last_collision_j < tc;
}

// Rest on the plate: below this rebound speed relative to the plate a sphere moves with it. By default
// g t_c,wall / 2, the speed whose flight lasts no longer than a soft contact with the plate.
inline double rest_speed(const Scene& s) {
  return s.rest_speed > 0 ? s.rest_speed : 0.5 * s.g * law_contact_duration(s, ContactGeometry::wall);
}
// A sphere rests when it touches the plate, moves with it to within rest_speed, and the plate does not
// accelerate downward faster than gravity (it would fall behind at once). One test for the three ways in:
// the initial state, a plate impact, and a gentle pair collision that leaves a sphere on the plate.
// gap = z - R - z_p.
// plate_acceleration is the value, or a callable giving it, asked only for a sphere that touches slowly (the
// event-driven backend then evaluates the plate's cosine once in a few thousand collisions).
template <class Acceleration>
bool rests_on_plate(double gap, double R, double speed_relative_to_plate,
                    const Acceleration& plate_acceleration, double g, double rest_speed) {
  if (!(gap <= kPlateTouchFraction * R && std::abs(speed_relative_to_plate) < rest_speed)) return false;
  double acceleration;
  if constexpr (std::is_invocable_v<Acceleration>)
    acceleration = plate_acceleration();
  else
    acceleration = plate_acceleration;
  return acceleration >= -g;
}
// Minimum rebound: a contact off the horizontal (|n_z| > leaning_nz, scene key, default 1e-6) that would
// part slower than rest_speed parts at rest_speed. Any tilt lets gravity or the plate close a slowly parting
// pair again within nanoseconds (seen at n_z = 0.05), so only truly horizontal contacts are spared. Returns
// the speed to add to the parting speed along n (shared equally, momentum conserved), or 0.
inline double min_rebound_boost(double n_z, double parting_speed, double rest_speed, double leaning_nz) {
  return std::abs(n_z) > leaning_nz && parting_speed < rest_speed ? rest_speed - parting_speed : 0.0;
}

// Horizontal parting: putting a sphere on the plate removes its vertical speed and can leave a gentle pair
// still approaching; it parts horizontally at parting_fraction (scene key, default 1e-6) of rest_speed.

// Every threshold above as a scene key with the value a scene resolves it to: what
// a sensitivity study varies.
struct RemedyThreshold {
  const char* key;
  double value;
};
inline std::vector<RemedyThreshold> remedy_thresholds(const Scene& s) {
  return {{"tc_model", tc_window(s)},
          {"rest_speed", rest_speed(s)},
          {"leaning_nz", s.leaning_nz},
          {"parting_fraction", s.parting_fraction}};
}

}  // namespace shaker
