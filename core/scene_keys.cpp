// Every key a scene file may hold, with its help text (`shaker keys`, the Python keys(), unknown-key checks).
#include <string>
#include <utility>
#include <vector>

#include "core/drive_protocols.hpp"
#include "core/scene.hpp"

namespace shaker {

const std::vector<std::pair<std::string, std::string>>& scene_keys() {
  static const std::vector<std::pair<std::string, std::string>> keys = {
      {"R", "sphere radius, m (0.595e-3)"},
      {"m", "sphere mass, kg (1)"},
      {"g", "gravitational acceleration, m/s^2 (9.8)"},
      {"Y", "contact stiffness per unit mass, s^-2 (1e7)"},
      {"gamma_n", "normal dashpot per unit mass, s^-1 (200)"},
      {"gamma_s", "tangential viscous friction per unit mass, s^-1 (100)"},
      {"stiffness_scale",
       "s: the contact law as given scaled to Y s^2, gamma_n s, gamma_s s (pair and plate): every "
       "restitution "
       "kept, contact times and dt divided by s; [1e-3, 1e4] (1)"},
      {"restitution_target", "if set, choose gamma_n so the pair restitution equals this, (0,1]"},
      {"clip_normal_force", "true: normal force never attractive; false: the paper's law as written (false)"},
      {"tangential_velocity", "contact_point (spin included, default) or translational (paper's text)"},
      {"lever_arm", "tangential lever: contact (d/2, z - z_p; default) or radius (R, as LAMMPS)"},
      {"mu",
       "Coulomb friction coefficient: tangential force at most mu |F_n| (soft), impulse at most mu |J_n| "
       "(event-driven, Walton's rule), [0, 1e6]; none: no cap, the paper's law (none)"},
      {"plate", "true: vibrated plate at the bottom (true)"},
      {"nu", "plate frequency, Hz, [0.01, 1e6] (70)"},
      {"Gamma", "dimensionless acceleration A omega^2 / g (2); give Gamma or A"},
      {"A", "plate amplitude, m; give Gamma or A"},
      {"protocol", drive_protocol_names() + " (constant)"},
      {"tau", "ramp time: A/A0 = 1 - t/tau down, Gamma rising at Gamma/tau up, s (1000)"},
      {"ramp_hold_cycles", "cycles at the starting amplitude before the ramp starts (0)"},
      {"ramp_from_Gamma", "up_ramp: the Gamma it rises from, [0, Gamma) (0)"},
      {"schedule", "Gamma:cycles list for protocol = schedule, e.g. 6:200, 2:200, 1:200"},
      {"N", "number of spheres (2000)"},
      {"rho", "filling fraction N pi R^2 / L^2, [1e-4, 0.9069) (0.463)"},
      {"layout", "initial layout: random (sequential addition) or lattice (for dense layers) (random)"},
      {"initial_speed", "standard deviation of initial velocity components, m/s, [0, 100] (0.05)"},
      {"seed", "random seed, an integer from 1 to 4294967295 (1)"},
      {"dt", "time step, s; 0 means t_c / dt_fraction (0)"},
      {"dt_fraction", "time step as a fraction of the pair contact duration, t_c / dt_fraction (50)"},
      {"skin", "Verlet-list skin in units of R (0.3)"},
      {"precision",
       "soft backend's storage of velocities, spins and accelerations: double (default) or mixed "
       "(float storage, double positions and arithmetic; faster from N ~ 10^5)"},
      {"equilibrate_cycles", "cycles run before averaging (100)"},
      {"average_cycles", "cycles averaged over (100)"},
      {"samples_per_cycle",
       "sample slots per cycle: one state sample at a random phase in each, the energies integrated over "
       "each (20)"},
      {"immobile_window_cycles",
       "cycles over which a sphere must stay within immobile_displacement of where it was to count as "
       "immobile (clusters), a whole number >= 1 (20)"},
      {"immobile_displacement",
       "horizontal displacement, in units of R, that an immobile sphere never exceeds over its window, (0, "
       "10] (0.25)"},
      {"with_plate_gap",
       "soft backend's P_0: a sphere moves with the plate when its centre is within this many R of touching "
       "it, (0, 1] (0.05)"},
      {"with_plate_speed",
       "soft backend's P_0: ... and its vertical speed within this fraction of g T / 2 of the plate's, (0, "
       "10] "
       "(0.05)"},
      {"e", "event-driven pair normal restitution (0.95)"},
      {"e_wall", "event-driven plate normal restitution (0.95)"},
      {"beta", "event-driven pair tangential restitution, -1 smooth .. 1 (-1)"},
      {"beta_wall", "event-driven plate tangential restitution (-1)"},
      {"match", "none | soft: take the event-driven e and beta from the soft contact law (none)"},
      {"tc_model",
       "event-driven TC window, s; 0: a thousandth of the soft pair contact duration; contact: that whole "
       "duration (0)"},
      {"leaning_nz",
       "event-driven: |n_z| of a pair contact above which a gentle contact parts at rest_speed (1e-6)"},
      {"parting_fraction",
       "event-driven: speed at which a pair left approaching by a rest on the plate is parted, in units of "
       "rest_speed (1e-6)"},
      {"rest_speed",
       "event-driven: rebound speed below which a sphere rests on the plate, m/s; 0: g t_c,wall/2 (0)"},
  };
  return keys;
}

}  // namespace shaker
