// shaker laws and shaker keys: what a scene's contact law gives, and every scene key.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "core/error.hpp"
#include "core/hertz_law.hpp"
#include "core/scene_keys.hpp"
#include "core/spring_dashpot.hpp"
#include "softsphere/collision_probe.hpp"
#include "softsphere/soft_backend.hpp"

namespace po = boost::program_options;

namespace shaker {

namespace {
// The Hertz law's e(v), t_c(v) and beta(v), pair and plate, over three decades of impact speed down from the
// fastest the scene will see: hertz_speed, or the soft watchdog's forecast 6 A omega if faster.
nlohmann::json hertz_table(const Scene& s) {
  const double top = std::max(s.hertz_speed, 6 * s.Gamma * s.g / s.omega());
  nlohmann::json rows = nlohmann::json::array();
  for (double f : {1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001}) {
    const double v = top * f;
    const HertzCollision pair = hertz_law(s, ContactGeometry::pair).at(v);
    const HertzCollision wall = hertz_law(s, ContactGeometry::wall).at(v);
    rows.push_back(
        {{"speed", v},
         {"restitution_pair", pair.restitution},
         {"contact_duration_pair", pair.contact_duration},
         {"tangential_restitution_pair", slip_restitution(s, ContactGeometry::pair, pair.contact_duration)},
         {"restitution_wall", wall.restitution},
         {"contact_duration_wall", wall.contact_duration},
         {"tangential_restitution_wall", slip_restitution(s, ContactGeometry::wall, wall.contact_duration)}});
  }
  return rows;
}

void print_hertz_law(const Scene& s, const nlohmann::json& rows) {
  std::cout << "viscoelastic Hertz, hertz_K = " << s.hertz_K << " s^-2 m^-1/2, hertz_A = " << s.hertz_A
            << " s, gamma_s = " << s.gamma_s << " s^-1, "
            << (s.clip_normal_force ? "normal force clipped at zero" : "normal force as written") << "\n";
  if (!s.raw.count("hertz_K"))
    std::cout << "  matched to the linear law's pair restitution and contact time at hertz_speed = "
              << s.hertz_speed << " m/s\n";
  std::cout << "  speed m/s   pair e      t_c s        beta        plate e     t_c s        beta\n";
  for (const auto& r : rows)
    std::cout << "  " << std::setw(10) << r["speed"].get<double>() << "  " << std::setw(10)
              << r["restitution_pair"].get<double>() << "  " << std::setw(11)
              << r["contact_duration_pair"].get<double>() << "  " << std::setw(10)
              << r["tangential_restitution_pair"].get<double>() << "  " << std::setw(10)
              << r["restitution_wall"].get<double>() << "  " << std::setw(11)
              << r["contact_duration_wall"].get<double>() << "  " << std::setw(10)
              << r["tangential_restitution_wall"].get<double>() << "\n";
}

void print_linear_law(const Scene& s, const NormalLaw& pair, const NormalLaw& wall, double dt) {
  std::cout << "linear spring-dashpot, Y = " << s.Y << " s^-2, gamma_n = " << s.gamma_n
            << " s^-1, gamma_s = " << s.gamma_s << " s^-1, "
            << (s.clip_normal_force ? "normal force clipped at zero (never attractive)"
                                    : "normal force as written (turns attractive before separation)")
            << "\n";
  std::cout << "  pair (reduced mass m/2):  restitution " << pair.restitution() << ", contact "
            << pair.contact_duration() << " s, tangential restitution "
            << tangential_restitution(s, ContactGeometry::pair) << "\n";
  std::cout << "  sphere on the plate:      restitution " << wall.restitution() << ", contact "
            << wall.contact_duration() << " s, tangential restitution "
            << tangential_restitution(s, ContactGeometry::wall) << "\n";
  std::cout << "  gamma_n giving pair restitution 0.95: " << gamma_n_for_restitution(s, 0.95) << " s^-1\n";
  std::cout << "  time step " << dt << " s (t_c/" << pair.contact_duration() / dt << "; stable below "
            << stable_time_step_limit(s) << " s)\n";
}
}  // namespace

std::string laws_json(const Scene& s, bool measure) {
  NormalLaw pair = normal_law(s, ContactGeometry::pair), wall = normal_law(s, ContactGeometry::wall);
  double dt = SoftSphereBackend::fitted_time_step(s);
  nlohmann::json j = {
      {"restitution_pair", pair.restitution()},
      {"restitution_wall", wall.restitution()},
      {"contact_duration_pair", pair.contact_duration()},
      {"contact_duration_wall", wall.contact_duration()},
      {"force_zero_time_pair", pair.force_zero_time()},
      {"force_zero_time_wall", wall.force_zero_time()},
      {"tangential_restitution_pair", tangential_restitution(s, ContactGeometry::pair)},
      {"tangential_restitution_wall", tangential_restitution(s, ContactGeometry::wall)},
      {"gamma_n", s.gamma_n},
      {"gamma_n_for_restitution_0.95", gamma_n_for_restitution(s, 0.95)},
      {"clip_normal_force", s.clip_normal_force},
      {"coulomb_mu", std::isfinite(s.mu) ? nlohmann::json(s.mu) : nlohmann::json(nullptr)},  // null: no cap
      {"dt", dt},
      {"dt_stability_limit", stable_time_step_limit(s)},
      {"max_overlap_per_impact_speed_pair", pair.max_overlap_per_speed()},
  };
  if (s.law == ContactLawKind::hertz) {
    // The linear law's numbers above are not this law's: its own at each speed instead.
    for (const char* key :
         {"restitution_pair", "restitution_wall", "contact_duration_pair", "contact_duration_wall",
          "force_zero_time_pair", "force_zero_time_wall", "tangential_restitution_pair",
          "tangential_restitution_wall", "gamma_n_for_restitution_0.95", "max_overlap_per_impact_speed_pair"})
      j.erase(key);
    j["law"] = "hertz", j["hertz_K"] = s.hertz_K, j["hertz_A"] = s.hertz_A, j["by_speed"] = hertz_table(s);
  }
  if (measure) {
    ProbeResult pair_probe, wall_probe;
    pair_probe = probe_pair(s, 0.1, 0.0, dt, 0.5);
    wall_probe = probe_wall(s, 0.05, 0.02, dt, 0.5);
    j["measured_restitution_pair"] = pair_probe.restitution;
    j["measured_contact_duration_pair"] = pair_probe.contact_duration;
    j["measured_restitution_wall"] = wall_probe.restitution;
    j["measured_contact_duration_wall"] = wall_probe.contact_duration;
    j["measured_tangential_restitution_wall"] = wall_probe.tangential_restitution;
  }
  return j.dump(2);
}

int command_laws(const std::vector<std::string>& args) {
  po::options_description desc("shaker laws options");
  add_scene_options(desc);
  desc.add_options()("json", "print JSON for scripts")(
      "measure",
      "also integrate a head-on pair collision and an oblique plate impact at the scene's time step");
  auto p = parse(args, desc, "usage: shaker laws SCENE [--json] [--measure] [--set KEY=VALUE ...]");
  if (p.help) return 0;
  Scene s = scene_from_argument(p.vm["scene"].as<std::string>(), overrides_of(p.vm));
  NormalLaw pair = normal_law(s, ContactGeometry::pair), wall = normal_law(s, ContactGeometry::wall);
  double dt = SoftSphereBackend::fitted_time_step(s);
  const nlohmann::json j = nlohmann::json::parse(laws_json(s, p.vm.count("measure") > 0));
  if (p.vm.count("json")) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << std::setprecision(6);
  if (s.law == ContactLawKind::hertz) {
    print_hertz_law(s, j["by_speed"]);
    std::cout << "  time step " << dt << " s (pair t_c at hertz_speed / " << s.dt_fraction
              << "; stable below " << stable_time_step_limit(s) << " s)\n";
  } else {
    print_linear_law(s, pair, wall, dt);
  }
  std::cout << "  tangential slip reading: "
            << (s.tangential_velocity == TangentialVelocity::contact_point
                    ? "contact point (v + R w x n)"
                    : "translational only (paper's text)")
            << "\n";
  std::cout << "  tangential lever arm: "
            << (s.lever_arm == LeverArm::contact ? "to the contact point (d/2; z - z_p on the plate)"
                                                 : "the radius R (as LAMMPS)")
            << "\n";
  if (std::isfinite(s.mu))
    std::cout << "  Coulomb cap: |F_t| <= mu |F_n| with mu = " << s.mu
              << " (event-driven: Walton's rule); the tangential restitutions above hold inside the cone\n";
  else
    std::cout << "  Coulomb cap: none (mu = none, the paper's law)\n";
  if (p.vm.count("measure"))
    std::cout << "  measured at this step: pair restitution " << j["measured_restitution_pair"].get<double>()
              << ", contact " << j["measured_contact_duration_pair"].get<double>() << " s; plate restitution "
              << j["measured_restitution_wall"].get<double>() << ", contact "
              << j["measured_contact_duration_wall"].get<double>() << " s, tangential "
              << j["measured_tangential_restitution_wall"].get<double>() << "\n";
  return 0;
}

int command_keys(const std::vector<std::string>& args) {
  if (args.size() > 1 || (args.size() == 1 && args[0] != "--markdown"))
    throw InputError("keys " + args.back() +
                     ": unknown option; allowed: --markdown (the table of docs/KEYS.md)");
  if (args.empty()) {
    for (auto& [key, help] : scene_keys())
      std::cout << std::left << std::setw(20) << key << " " << help << "\n";
    return 0;
  }
  auto cell = [](const std::string& text) {  // a '|' inside a cell would end it
    std::string out;
    for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::cout << "| key | meaning | unit | allowed | default |\n| --- | --- | --- | --- | --- |\n";
  for (const SceneKey& key : scene_key_table())
    std::cout << "| `" << key.name << "` | " << cell(key.meaning) << " | " << cell(key.unit) << " | "
              << cell(key.allowed) << " | " << cell(key.fallback) << " |\n";
  return 0;
}

}  // namespace shaker
