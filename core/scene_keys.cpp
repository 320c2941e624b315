// Every key a scene file may hold, declared once: its meaning and unit, its allowed values, its default, and
// how it is read. `shaker keys`, the Python keys(), the unknown-key check, the axis titles of a phase diagram
// and every refusal come from this table. The order is the reading order: a key may use those above it.
#include "core/scene_keys.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/drive_protocols.hpp"
#include "core/scene.hpp"
#include "core/scene_setter.hpp"

namespace shaker {

namespace {

using Field = double Scene::*;
// The defaults are the struct's initialisers, written once in core/scene.hpp.
const Scene& defaults() {
  static const Scene scene;
  return scene;
}

std::string shown(double v) {
  return readable_value(v);
}

SceneKey positive(const char* name, Field field, double hi, const char* meaning, const char* unit) {
  return {name,
          meaning,
          unit,
          std::isfinite(hi) ? "(0, " + shown(hi) + "]" : "> 0",
          shown(defaults().*field),
          [=](const SceneSetter& set, Scene& s) { set.positive(name, s.*field, hi); }};
}
SceneKey non_negative(const char* name, Field field, double hi, const char* meaning, const char* unit,
                      std::string fallback = "") {
  return {name,
          meaning,
          unit,
          std::isfinite(hi) ? "[0, " + shown(hi) + "]" : ">= 0",
          fallback.empty() ? shown(defaults().*field) : fallback,
          [=](const SceneSetter& set, Scene& s) { set.non_negative(name, s.*field, hi); }};
}
SceneKey range(const char* name, Field field, double lo, double hi, const char* meaning, const char* unit) {
  return {name,
          meaning,
          unit,
          "[" + shown(lo) + ", " + shown(hi) + "]",
          shown(defaults().*field),
          [=](const SceneSetter& set, Scene& s) { set.range(name, s.*field, lo, hi); }};
}
SceneKey whole(const char* name, Field field, double lo, double hi, const char* meaning) {
  return {name,
          meaning,
          "cycles",
          "a whole number in [" + shown(lo) + ", " + shown(hi) + "]",
          shown(defaults().*field),
          [=](const SceneSetter& set, Scene& s) { set.whole(name, s.*field, lo, hi); }};
}
template <class Int>
SceneKey integer(const char* name, Int Scene::*field, long long lo, long long hi, const char* meaning) {
  return {name,
          meaning,
          "",
          "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
          std::to_string(defaults().*field),
          [=](const SceneSetter& set, Scene& s) { set.integer(name, s.*field, lo, hi); }};
}
SceneKey boolean(const char* name, bool Scene::*field, const char* meaning) {
  return {name,
          meaning,
          "",
          "true, false",
          defaults().*field ? "true" : "false",
          [=](const SceneSetter& set, Scene& s) { set.boolean(name, s.*field); }};
}
template <class E>
SceneKey choice(const char* name, E Scene::*field, std::vector<std::pair<const char*, E>> options,
                const char* meaning) {
  std::string allowed, fallback;
  for (const auto& [text, value] : options) {
    allowed += (allowed.empty() ? "" : ", ") + std::string(text);
    if (value == defaults().*field) fallback = text;
  }
  return {name,    meaning,  "",
          allowed, fallback, [=](const SceneSetter& set, Scene& s) { set.choice(name, s.*field, options); }};
}

std::vector<ScheduleStep> parse_schedule(const SceneSetter& set, const std::string& text) {
  std::vector<ScheduleStep> steps;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    auto colon = item.find(':');
    if (colon == std::string::npos) set.fail("schedule", "each entry must be Gamma:cycles");
    double gamma = 0, cycles = 0;
    std::string a = trim(item.substr(0, colon)), b = trim(item.substr(colon + 1));
    auto r1 = std::from_chars(a.data(), a.data() + a.size(), gamma);
    auto r2 = std::from_chars(b.data(), b.data() + b.size(), cycles);
    if (r1.ec != std::errc() || r1.ptr != a.data() + a.size() || r2.ec != std::errc() ||
        r2.ptr != b.data() + b.size())
      set.fail("schedule", "entry '" + item + "' is not Gamma:cycles");
    if (!(gamma >= 0 && gamma <= 100) || !(cycles >= 1 && cycles <= 1e9) || cycles != std::floor(cycles))
      set.fail("schedule", "entry '" + item + "': Gamma in [0, 100], cycles a whole number in [1, 1e9]");
    steps.push_back({gamma, cycles});
  }
  if (steps.empty()) set.fail("schedule", "needs at least one Gamma:cycles entry");
  return steps;
}

std::vector<SceneKey> particle_and_contact_keys() {
  using S = Scene;
  return {
      // Particles.
      positive("R", &S::R, 1, "sphere radius", "m"),
      positive("m", &S::m, 1e6, "sphere mass", "kg"),
      positive("g", &S::g, 1e4, "gravitational acceleration", "m/s^2"),
      // The soft contact law (pair and plate alike).
      positive("Y", &S::Y, 1e16, "contact stiffness per unit mass", "s^-2"),
      non_negative("gamma_n", &S::gamma_n, 1e9, "normal dashpot per unit mass", "s^-1"),
      non_negative("gamma_s", &S::gamma_s, 1e9, "tangential viscous friction per unit mass", "s^-1"),
      {"stiffness_scale",
       "s: the contact law as given scaled to Y s^2, gamma_n s, gamma_s s (pair and plate): every "
       "restitution "
       "kept, contact times and dt divided by s",
       "", "[0.001, 10000]", "1",
       [](const SceneSetter& set, Scene& s) {
         set.range("stiffness_scale", s.stiffness_scale, 1e-3, 1e4);
         s.Y *= s.stiffness_scale * s.stiffness_scale, s.gamma_n *= s.stiffness_scale,
             s.gamma_s *= s.stiffness_scale;
       }},
      {"restitution_target", "if set, gamma_n is chosen so that the pair restitution equals this", "",
       "(0, 1]", "unset",
       [](const SceneSetter& set, Scene& s) {
         set.number("restitution_target", s.restitution_target);
         if (set.given("restitution_target") && !(s.restitution_target > 0 && s.restitution_target <= 1))
           set.fail("restitution_target", "allowed range (0, 1]");
       }},
      boolean("clip_normal_force", &S::clip_normal_force,
              "true: the normal force is never attractive; false: the paper's law as written"),
      choice("tangential_velocity", &S::tangential_velocity,
             {{"contact_point", TangentialVelocity::contact_point},
              {"translational", TangentialVelocity::translational}},
             "slip velocity: at the contact point, spin included, or translational (the paper's text)"),
      choice("lever_arm", &S::lever_arm, {{"contact", LeverArm::contact}, {"radius", LeverArm::radius}},
             "tangential lever: to the contact (d/2, z - z_p) or the radius R (as LAMMPS)"),
      {"mu",
       "Coulomb friction coefficient: tangential force at most mu |F_n| (soft), impulse at most mu |J_n| "
       "(event-driven, Walton's rule); none: no cap, the paper's law",
       "", "none, or a number in [0, 1e6]", "none",
       [](const SceneSetter& set, Scene& s) {
         if (!set.given("mu") || trim(set.raw.at("mu")) == "none") return;
         const std::string allowed = "allowed values: none, or a number in [0, 1e6]";
         set.number("mu", s.mu, allowed);
         if (!(s.mu >= 0 && s.mu <= 1e6)) set.fail("mu", allowed);
       }},
      boolean("plate", &S::plate, "true: a vibrated plate at the bottom"),
      choice("law", &S::law, {{"linear", ContactLawKind::linear}, {"hertz", ContactLawKind::hertz}},
             "soft contact law: linear spring-dashpot (Y, gamma_n; the paper's) or viscoelastic Hertz "
             "(hertz_K, hertz_A); gamma_s, mu and clip_normal_force for both"),
      non_negative("hertz_K", &S::hertz_K, 1e30,
                   "Hertz stiffness per unit mass, F/m = hertz_K (delta^3/2 + 3/2 hertz_A delta^1/2 "
                   "d delta/dt); 0: hertz_K and hertz_A matched to the linear law's pair e and t_c at "
                   "hertz_speed",
                   "s^-2 m^-1/2"),
      non_negative("hertz_A", &S::hertz_A, 1, "Hertz damping time (with hertz_K = 0: matched)", "s"),
      positive("hertz_speed", &S::hertz_speed, 100,
               "Hertz reference impact speed: dt is the pair contact time there / dt_fraction, and the "
               "match is made there",
               "m/s"),
  };
}

std::vector<SceneKey> drive_keys() {
  using S = Scene;
  return {
      // The drive. Below 0.01 Hz a cycle outlasts any run and the step count per cycle overflows.
      range("nu", &S::nu, 0.01, 1e6, "plate frequency", "Hz"),
      {"Gamma", "dimensionless acceleration A omega^2 / g (give Gamma or A)", "", "[0, 100]", "2",
       [](const SceneSetter& set, Scene& s) {
         if (set.given("Gamma") && set.given("A"))
           throw InputError(set.origin.at("A") + ": A = " + set.raw.at("A") +
                            ": give either Gamma or A, not both");
         set.range("Gamma", s.Gamma, 0, 100);
       }},
      {"A", "plate amplitude (give Gamma or A)", "m", "Gamma = A omega^2 / g in [0, 100]", "from Gamma",
       [](const SceneSetter& set, Scene& s) {
         if (!set.given("A")) return;
         double A = 0;
         set.non_negative("A", A);
         s.Gamma = A * s.omega() * s.omega() / s.g;
         if (s.Gamma > 100) set.fail("A", "gives Gamma > 100");
       }},
      {"protocol", "the drive's envelope", "", drive_protocol_names(), "constant",
       [](const SceneSetter& set, Scene& s) {
         if (!set.given("protocol")) return;
         s.protocol = trim(set.raw.at("protocol"));
         if (!find_drive_protocol(s.protocol))
           set.fail("protocol", "allowed values: " + drive_protocol_names());
       }},
      positive("tau", &S::tau, 1e9, "ramp time: A/A0 = 1 - t/tau down, Gamma rising at Gamma/tau up", "s"),
      range("ramp_hold_cycles", &S::ramp_hold_cycles, 0, 1e9,
            "cycles at the starting amplitude before the ramp starts", "cycles"),
      {"schedule", "Gamma:cycles list for protocol = schedule, e.g. 6:200, 2:200, 1:200", "",
       "Gamma in [0, 100], cycles a whole number in [1, 1e9]", "none",
       [](const SceneSetter& set, Scene& s) {
         if (set.given("schedule")) s.schedule = parse_schedule(set, set.raw.at("schedule"));
         if (set.given("schedule") && s.protocol != "schedule")
           set.fail("schedule",
                    "is read only with protocol = schedule (it would be ignored); set protocol = schedule");
         if (s.protocol == "schedule" && s.schedule.empty())
           throw InputError(set.source + ": protocol = schedule needs a schedule = Gamma:cycles, ... key");
         if (s.protocol == "schedule") s.Gamma = s.schedule.front().gamma;
       }},
      {"ramp_from_Gamma", "up_ramp: the Gamma it rises from", "", "[0, Gamma)", "0",
       [](const SceneSetter& set, Scene& s) {
         set.range("ramp_from_Gamma", s.ramp_from_Gamma, 0, 100);
         if (set.given("ramp_from_Gamma") && s.protocol != "up_ramp")
           set.fail("ramp_from_Gamma",
                    "is read only with protocol = up_ramp (it would be ignored); set protocol = up_ramp");
         if (set.given("ramp_from_Gamma") && !(s.ramp_from_Gamma < s.Gamma))
           set.fail("ramp_from_Gamma", "allowed range [0, Gamma), Gamma = " + exact_value(s.Gamma));
       }},
  };
}

std::vector<SceneKey> layer_keys() {
  using S = Scene;
  return {
      // The layer. About 1 KiB per sphere across the backends: 10^7 fits this machine.
      integer("N", &S::N, 1, 10'000'000, "number of spheres"),
      {"rho", "filling fraction N pi R^2 / L^2", "", "[1e-4, 0.9069)", shown(defaults().rho),
       [](const SceneSetter& set, Scene& s) {
         set.number("rho", s.rho);
         // Below 1e-4 the box holds more than 10^4 disc areas a sphere; its cell grids grow with the area.
         if (set.given("rho") && !(s.rho >= 1e-4 && s.rho < 0.9069))
           set.fail("rho", "allowed range [1e-4, 0.9069), from a dilute gas to the close packing of discs");
       }},
      choice("layout", &S::layout, {{"random", InitialLayout::random}, {"lattice", InitialLayout::lattice}},
             "initial layout: random (sequential addition) or lattice (for dense layers)"),
      // A state holds at most 1e3 m/s.
      non_negative("initial_speed", &S::initial_speed, 100,
                   "standard deviation of the initial velocity components", "m/s"),
      // GSL's mt19937 keeps 32 bits of its seed and takes 0 as 4357: a wider range would give equal runs
      // under different seeds.
      integer("seed", &S::seed, 1, 4294967295LL, "random seed"),
      range(
          "initial_gap", &S::initial_gap, 0, 1e4,
          "gap between the spheres and the plate at the start, in units of R (a single ball dropped onto its "
          "orbit)",
          ""),
  };
}

std::vector<SceneKey> sampling_keys() {
  using S = Scene;
  return {
      // Integration and sampling.
      non_negative("dt", &S::dt, INFINITY, "time step (0: t_c / dt_fraction)", "s", "0"),
      range("dt_fraction", &S::dt_fraction, 1, 1e7,
            "the time step as a fraction of the pair contact duration", ""),
      range("skin", &S::skin, 0.01, 10, "Verlet-list skin in units of R", ""),
      choice(
          "precision", &S::precision, {{"double", Precision::double_storage}, {"mixed", Precision::mixed}},
          "soft backend's storage of velocities, spins and accelerations: double, or mixed (float storage, "
          "double positions and arithmetic; faster from N ~ 10^5)"),
      whole("equilibrate_cycles", &S::equilibrate_cycles, 0, 1e9, "cycles run before averaging"),
      whole("average_cycles", &S::average_cycles, 1, 1e9, "cycles averaged over"),
      integer("samples_per_cycle", &S::samples_per_cycle, 1, 100000,
              "sample slots per cycle: one state sample at a random phase in each, the energies integrated "
              "over each"),
      whole("immobile_window_cycles", &S::immobile_window_cycles, 1, 1e6,
            "cycles over which a sphere must stay within immobile_displacement of where it was to count as "
            "immobile (clusters)"),
      positive(
          "immobile_displacement", &S::immobile_displacement, 10,
          "horizontal displacement, in units of R, that an immobile sphere never exceeds over its window",
          ""),
      positive("with_plate_gap", &S::with_plate_gap, 1,
               "soft backend's P_0: a sphere moves with the plate when its centre is within this many R of "
               "touching it",
               ""),
      positive(
          "with_plate_speed", &S::with_plate_speed, 10,
          "soft backend's P_0: ... and its vertical speed within this fraction of g T / 2 of the plate's",
          ""),
  };
}

std::vector<SceneKey> event_driven_keys() {
  using S = Scene;
  return {
      // The event-driven collision law.
      range("e", &S::e, 0, 1, "event-driven pair normal restitution", ""),
      range("e_wall", &S::e_wall, 0, 1, "event-driven plate normal restitution", ""),
      range("beta", &S::beta, -1, 1, "event-driven pair tangential restitution, -1 smooth", ""),
      range("beta_wall", &S::beta_wall, -1, 1, "event-driven plate tangential restitution, -1 smooth", ""),
      choice("match", &S::match, {{"none", EdMatch::none}, {"soft", EdMatch::soft}},
             "soft: take the event-driven e and beta from the soft contact law"),
      {"tc_model",
       "event-driven TC window (0: a thousandth of the soft pair contact duration; contact: that whole "
       "duration)",
       "s", "contact, or a number >= 0", "0",
       [](const SceneSetter& set, Scene& s) {
         if (set.given("tc_model") && trim(set.raw.at("tc_model")) == "contact")
           s.tc_model_contact = true;
         else
           set.non_negative("tc_model", s.tc_model);
       }},
      non_negative("rest_speed", &S::rest_speed, INFINITY,
                   "event-driven: rebound speed below which a sphere rests on the plate (0: g t_c,wall/2)",
                   "m/s", "0"),
      range("leaning_nz", &S::leaning_nz, 0, 1,
            "event-driven: |n_z| of a pair contact above which a gentle contact parts at rest_speed", ""),
      range("parting_fraction", &S::parting_fraction, 0, 1,
            "event-driven: speed at which a pair left approaching by a rest on the plate is parted, in units "
            "of rest_speed",
            ""),
  };
}

std::vector<SceneKey> build_table() {
  std::vector<SceneKey> table;
  for (auto part : {particle_and_contact_keys, drive_keys, layer_keys, sampling_keys, event_driven_keys})
    for (SceneKey& key : part()) table.push_back(std::move(key));
  return table;
}

}  // namespace

std::string SceneKey::help() const {
  return meaning + (unit.empty() ? "" : " [" + unit + "]") + ". Allowed: " + allowed +
         ". Default: " + fallback;
}

const std::vector<SceneKey>& scene_key_table() {
  static const std::vector<SceneKey> table = build_table();
  return table;
}

const std::vector<std::pair<std::string, std::string>>& scene_keys() {
  static const std::vector<std::pair<std::string, std::string>> keys = [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const SceneKey& key : scene_key_table()) out.emplace_back(key.name, key.help());
    return out;
  }();
  return keys;
}

}  // namespace shaker
