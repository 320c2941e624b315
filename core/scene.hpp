#pragma once
// The physical scene and run parameters, validated, in SI units. Keys follow the paper's symbols.
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace shaker {

enum class TangentialVelocity { contact_point, translational };
// Lever arm of the tangential force (slip and torque): to the contact point (d/2 for a pair, z - z_p on the
// plate; exact angular momentum) or the sphere radius R (LAMMPS gran/hooke and wall/gran).
enum class LeverArm { contact, radius };
enum class ContactLawKind { linear, hertz };
enum class InitialLayout { random, lattice };
enum class EdMatch { none, soft };
// Storage of the soft backend's velocities, spins and accelerations: double, or float (mixed: positions and
// all arithmetic stay double). Mixed halves the bytes a step streams, which pays where the layer outgrows the
// cache; docs/BENCHMARKS.md has its error against double.
enum class Precision { double_storage, mixed };

struct ScheduleStep {
  double gamma;   // dimensionless acceleration held during this step
  double cycles;  // whole oscillation cycles
};

struct Scene {
  // Particles (paper's values).
  double R = 0.595e-3;  // m, radius
  double m = 1.0;       // kg; the paper sets m = 1 "without loss of generality"
  double g = 9.8;       // m/s^2
  // Contact law: forces are per unit mass of one particle (the paper writes Y m_i, gamma_n m_i).
  double Y = 1e7;                  // s^-2, spring constant per unit mass
  double gamma_n = 200;            // s^-1, normal dashpot per unit mass
  double gamma_s = 100;            // s^-1, tangential viscous friction per unit mass
  double restitution_target = 0;   // if > 0, gamma_n is chosen so that the pair restitution equals it
  double stiffness_scale = 1;      // s: Y, gamma_n, gamma_s as given become s^2 Y, s gamma_n, s gamma_s
  bool clip_normal_force = false;  // false: the paper's law as written (may turn attractive)
  TangentialVelocity tangential_velocity = TangentialVelocity::contact_point;
  LeverArm lever_arm = LeverArm::contact;
  // Coulomb friction coefficient, both backends: |F_t| <= mu |F_n| (soft), Walton's rule (event-driven).
  // Infinite (the default, "none") is the paper's law: no cap.
  double mu = std::numeric_limits<double>::infinity();
  bool plate = true;  // false: no plate (free gas tests)
  // The soft law: the paper's linear spring-dashpot, or viscoelastic Hertz F/m = hertz_K (delta^{3/2} +
  // 3/2 hertz_A delta^{1/2} d delta/dt) with the same tangential gamma_s (core/hertz_law.hpp).
  ContactLawKind law = ContactLawKind::linear;
  double hertz_K = 0;      // s^-2 m^-1/2; 0: matched to the linear law's pair e and t_c at hertz_speed
  double hertz_A = 0;      // s
  double hertz_speed = 1;  // m/s: the impact speed the step is chosen for and the match is made at

  // Drive.
  double nu = 70;                     // Hz
  double Gamma = 2.0;                 // A omega^2 / g at the start of the drive
  std::string protocol = "constant";  // a name in core/drive_protocols.cpp's table
  double tau = 1000;                  // s, ramp decay time of A/A0 = 1 - t/tau
  double ramp_hold_cycles = 0;        // cycles at A0 before the ramp starts
  double ramp_from_Gamma = 0;         // up_ramp: the Gamma it rises from
  std::vector<ScheduleStep> schedule;

  // Layer.
  int N = 2000;
  double rho = 0.463;  // filling fraction N pi R^2 / L^2
  InitialLayout layout = InitialLayout::random;
  double initial_speed = 0.05;  // m/s, standard deviation of each initial velocity component
  double initial_gap = 0.01;    // R: the spheres start this far above the plate (at its top, t = 0)
  std::uint64_t seed = 1;

  // Integration and sampling.
  double dt = 0;                                    // s; 0 means contact_duration_pair / dt_fraction
  double dt_fraction = 50;                          // dt = t_c / dt_fraction
  double skin = 0.3;                                // Verlet skin in units of R
  Precision precision = Precision::double_storage;  // soft backend only
  double equilibrate_cycles = 100;
  double average_cycles = 100;
  int samples_per_cycle = 20;
  double immobile_window_cycles = 20;   // cycles over which an immobile sphere stays put (cluster_observer)
  double immobile_displacement = 0.25;  // R: how far it may move within them (docs/MODEL.md argues both)
  // Moving with the plate (P_0, the soft backend's test; core/time_averages.hpp): the centre within
  // with_plate_gap R of touching, the vertical speed within with_plate_speed gT/2 of the plate's.
  double with_plate_gap = 0.05;
  double with_plate_speed = 0.05;

  // Event-driven collision law.
  double e = 0.95;        // pair normal restitution
  double e_wall = 0.95;   // plate normal restitution
  double beta = -1;       // pair tangential restitution (-1 smooth)
  double beta_wall = -1;  // plate tangential restitution
  EdMatch match = EdMatch::none;
  double tc_model = 0;            // s, TC-model window; 0: the collapse rule (collapse_remedies.hpp)
  bool tc_model_contact = false;  // tc_model = contact: the soft pair contact duration
  double rest_speed = 0;     // m/s, rebound speed below which a sphere rests on the plate; 0: g t_c,wall / 2
  double leaning_nz = 1e-6;  // |n_z| above which a gentle pair contact gets the minimum rebound
  double parting_fraction = 1e-6;  // horizontal parting speed, in units of rest_speed

  // Where each key was set (file:line or --set), for messages.
  std::map<std::string, std::string> origin;
  std::map<std::string, std::string> raw;  // every key as given (for summary.json)

  double omega() const;      // rad/s
  double amplitude() const;  // m, A0 = Gamma g / omega^2
  double box_side() const;   // m, L from N and rho
  double cycle() const { return 1.0 / nu; }
};

// Reads an INI scene file (Boost.Program_options) then applies KEY=VALUE overrides. Throws InputError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// A scene file's text (`path` names it in messages), then the overrides.
Scene scene_from_text(const std::string& text, const std::string& path,
                      const std::vector<std::string>& overrides = {});
// The built-in default: the paper's monolayer, parameters as printed.
Scene default_scene(const std::vector<std::string>& overrides = {});
// `scene` with KEY=VALUE overrides applied and everything resolved again. The one way to derive a scene from
// another (a sweep's point, a seed): `raw` stays the complete description, which checkpoints store and resume
// rebuilds from. Numbers should be written by exact_value so they survive the round trip.
Scene with_keys(const Scene& scene, const std::vector<std::string>& overrides);
// A double as a scene value that parses back to the same double.
std::string exact_value(double value);
// The same, with the exponent as people write it (1e6, 1e-6): the ranges `shaker keys` and the refusals show.
std::string readable_value(double value);
// Every key that a scene file may contain, with its help text.
const std::vector<std::pair<std::string, std::string>>& scene_keys();

}  // namespace shaker
