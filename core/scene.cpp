#include "core/scene.hpp"

#include <boost/program_options.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/drive_protocols.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/spring_dashpot.hpp"

namespace po = boost::program_options;

namespace shaker {

double Scene::omega() const {
  return 2 * std::numbers::pi * nu;
}
double Scene::amplitude() const {
  return Gamma * g / (omega() * omega());
}
double Scene::box_side() const {
  return std::sqrt(N * std::numbers::pi * R * R / rho);
}

namespace {

struct Setter {
  const std::map<std::string, std::string>& raw;
  const std::map<std::string, std::string>& origin;

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    auto it = origin.find(key);
    std::string where = it != origin.end() ? it->second : std::string("scene");
    throw InputError(where + ": " + key + " = " + raw.at(key) + ": " + why);
  }

  // `allowed` (e.g. "allowed range [0, 1]") goes into every refusal, so that "not a number" says what is.
  double number(const std::string& key, double& out, const std::string& allowed = "") const {
    auto it = raw.find(key);
    if (it == raw.end()) return out;
    const std::string& text = it->second;
    const char* begin = text.data() + (text.size() > 1 && text[0] == '+' ? 1 : 0);  // "+1" is a number
    double v = 0;
    auto [ptr, ec] = std::from_chars(begin, text.data() + text.size(), v);
    const std::string tail = allowed.empty() ? "" : "; " + allowed;
    if (ec == std::errc::result_out_of_range) fail(key, "beyond the range of a double" + tail);
    if (ec != std::errc() || ptr != text.data() + text.size()) fail(key, "not a number" + tail);
    if (!std::isfinite(v)) fail(key, "must be finite" + tail);
    out = v;
    return v;
  }
  // hi: the largest value that still works (beyond it a derived quantity overflows or no run can end).
  void positive(const std::string& key, double& out, double hi = INFINITY) const {
    number(key, out, "must be > 0");
    if (raw.count(key) && !(out > 0)) fail(key, "must be > 0");
    if (raw.count(key) && out > hi) fail(key, "allowed range (0, " + exact_value(hi) + "]");
  }
  void non_negative(const std::string& key, double& out, double hi = INFINITY) const {
    number(key, out, "must be >= 0");
    if (raw.count(key) && !(out >= 0)) fail(key, "must be >= 0");
    if (raw.count(key) && out > hi) fail(key, "allowed range [0, " + exact_value(hi) + "]");
  }
  void range(const std::string& key, double& out, double lo, double hi) const {
    std::ostringstream r;
    r << "allowed range [" << lo << ", " << hi << "]";
    number(key, out, r.str());
    if (raw.count(key) && !(out >= lo && out <= hi)) fail(key, r.str());
  }
  // A count of whole cycles (a fraction used to be rounded silently and reported unrounded).
  void whole(const std::string& key, double& out, double lo, double hi) const {
    range(key, out, lo, hi);
    if (raw.count(key) && out != std::floor(out)) fail(key, "a whole number of cycles");
  }
  template <class Int>
  void integer(const std::string& key, Int& out, long long lo, long long hi) const {
    auto it = raw.find(key);
    if (it == raw.end()) return;
    const std::string& text = it->second;
    long long v = 0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || ptr != text.data() + text.size()) fail(key, "not an integer");
    if (v < lo || v > hi) {
      std::ostringstream r;
      r << "allowed range [" << lo << ", " << hi << "]";
      fail(key, r.str());
    }
    out = static_cast<Int>(v);
  }
  void boolean(const std::string& key, bool& out) const {
    auto it = raw.find(key);
    if (it == raw.end()) return;
    if (it->second == "true" || it->second == "1" || it->second == "yes")
      out = true;
    else if (it->second == "false" || it->second == "0" || it->second == "no")
      out = false;
    else
      fail(key, "allowed values: true, false");
  }
  template <class E>
  void choice(const std::string& key, E& out,
              std::initializer_list<std::pair<const char*, E>> options) const {
    auto it = raw.find(key);
    if (it == raw.end()) return;
    std::string allowed;
    for (auto& [name, value] : options) {
      if (it->second == name) {
        out = value;
        return;
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(name);
    }
    fail(key, "allowed values: " + allowed);
  }
};

std::string trim(const std::string& s) {
  auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<ScheduleStep> parse_schedule(const Setter& set, const std::string& text) {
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

// The soft contact law (pair and plate alike).
void read_contact_keys(const Setter& set, const std::map<std::string, std::string>& raw, Scene& s) {
  set.positive("Y", s.Y, 1e16);
  set.non_negative("gamma_n", s.gamma_n, 1e9);
  set.non_negative("gamma_s", s.gamma_s, 1e9);
  // The contact law stiffened s times faster: t_c / s, every restitution and dt = t_c/dt_fraction with it.
  set.range("stiffness_scale", s.stiffness_scale, 1e-3, 1e4);
  s.Y *= s.stiffness_scale * s.stiffness_scale, s.gamma_n *= s.stiffness_scale,
      s.gamma_s *= s.stiffness_scale;
  set.number("restitution_target", s.restitution_target);
  if (raw.count("restitution_target") && !(s.restitution_target > 0 && s.restitution_target <= 1))
    set.fail("restitution_target", "allowed range (0, 1]");
  set.boolean("clip_normal_force", s.clip_normal_force);
  set.choice("tangential_velocity", s.tangential_velocity,
             {{"contact_point", TangentialVelocity::contact_point},
              {"translational", TangentialVelocity::translational}});
  set.choice("lever_arm", s.lever_arm, {{"contact", LeverArm::contact}, {"radius", LeverArm::radius}});
  if (raw.count("mu") && trim(raw.at("mu")) != "none") {
    const std::string allowed = "allowed values: none, or a number in [0, 1e6]";
    set.number("mu", s.mu, allowed);
    if (!(s.mu >= 0 && s.mu <= 1e6)) set.fail("mu", allowed);
  }
}

// How long a run lasts and how it samples the layer.
void read_sampling_keys(const Setter& set, const std::map<std::string, std::string>& raw, Scene& s) {
  set.whole("equilibrate_cycles", s.equilibrate_cycles, 0, 1e9);
  set.whole("average_cycles", s.average_cycles, 1, 1e9);
  set.integer("samples_per_cycle", s.samples_per_cycle, 1, 100000);
  set.whole("immobile_window_cycles", s.immobile_window_cycles, 1, 1e6);
  set.positive("immobile_displacement", s.immobile_displacement, 10);
  set.positive("with_plate_gap", s.with_plate_gap, 1);
  set.positive("with_plate_speed", s.with_plate_speed, 10);
  // Every averaged slot is kept (its energies and fractions), counted in an int.
  if (s.average_cycles * s.samples_per_cycle > 2e9)
    set.fail(raw.count("samples_per_cycle") ? "samples_per_cycle" : "average_cycles",
             "average_cycles x samples_per_cycle = " + exact_value(s.average_cycles * s.samples_per_cycle) +
                 " averaged slots; at most 2e9 are kept");
}

// The plate's drive: frequency, amplitude and the protocol with its keys.
void read_drive_keys(const Setter& set, const std::map<std::string, std::string>& raw,
                     const std::map<std::string, std::string>& origin, const std::string& source, Scene& s) {
  // Below 0.01 Hz a cycle outlasts any run and the step count per cycle overflows what a run counts in.
  set.range("nu", s.nu, 0.01, 1e6);
  if (raw.count("Gamma") && raw.count("A"))
    throw InputError(origin.at("A") + ": A = " + raw.at("A") + ": give either Gamma or A, not both");
  set.range("Gamma", s.Gamma, 0, 100);
  if (raw.count("A")) {
    double A = 0;
    set.non_negative("A", A);
    s.Gamma = A * s.omega() * s.omega() / s.g;
    if (s.Gamma > 100) set.fail("A", "gives Gamma > 100");
  }
  if (raw.count("protocol")) {
    s.protocol = trim(raw.at("protocol"));
    if (!find_drive_protocol(s.protocol)) set.fail("protocol", "allowed values: " + drive_protocol_names());
  }
  set.positive("tau", s.tau, 1e9);
  set.range("ramp_hold_cycles", s.ramp_hold_cycles, 0, 1e9);
  if (raw.count("schedule")) s.schedule = parse_schedule(set, raw.at("schedule"));
  if (raw.count("schedule") && s.protocol != "schedule")
    set.fail("schedule",
             "is read only with protocol = schedule (it would be ignored); set protocol = schedule");
  if (s.protocol == "schedule" && s.schedule.empty())
    throw InputError(source + ": protocol = schedule needs a schedule = Gamma:cycles, ... key");
  if (s.protocol == "schedule") s.Gamma = s.schedule.front().gamma;
  set.range("ramp_from_Gamma", s.ramp_from_Gamma, 0, 100);
  if (raw.count("ramp_from_Gamma") && s.protocol != "up_ramp")
    set.fail("ramp_from_Gamma",
             "is read only with protocol = up_ramp (it would be ignored); set protocol = up_ramp");
  if (raw.count("ramp_from_Gamma") && !(s.ramp_from_Gamma < s.Gamma))
    set.fail("ramp_from_Gamma", "allowed range [0, Gamma), Gamma = " + exact_value(s.Gamma));
}

Scene build_scene(std::map<std::string, std::string> raw, std::map<std::string, std::string> origin,
                  const std::string& source) {
  Scene s;
  Setter set{raw, origin};
  set.positive("R", s.R, 1);
  set.positive("m", s.m, 1e6);
  set.positive("g", s.g, 1e4);
  read_contact_keys(set, raw, s);
  set.boolean("plate", s.plate);
  read_drive_keys(set, raw, origin, source, s);
  set.integer("N", s.N, 1, 10'000'000);  // ~1 KiB per sphere across the backends: 10^7 fits this machine
  set.number("rho", s.rho);
  // Below 1e-4 the box holds more than 10^4 disc areas a sphere, and its cell grids grow with the area.
  if (raw.count("rho") && !(s.rho >= 1e-4 && s.rho < 0.9069))
    set.fail("rho", "allowed range [1e-4, 0.9069), from a dilute gas to the close packing of discs");
  set.choice("layout", s.layout, {{"random", InitialLayout::random}, {"lattice", InitialLayout::lattice}});
  set.non_negative("initial_speed", s.initial_speed, 100);  // a state holds at most 1e3 m/s
  // GSL's mt19937 keeps 32 bits of its seed and takes 0 as 4357: a wider range would give equal
  // runs under different seeds.
  set.integer("seed", s.seed, 1, 4294967295LL);
  set.non_negative("dt", s.dt);
  set.range("dt_fraction", s.dt_fraction, 1, 1e7);
  set.range("skin", s.skin, 0.01, 10);
  set.choice("precision", s.precision, {{"double", Precision::double_storage}, {"mixed", Precision::mixed}});
  read_sampling_keys(set, raw, s);
  set.range("e", s.e, 0, 1);
  set.range("e_wall", s.e_wall, 0, 1);
  set.range("beta", s.beta, -1, 1);
  set.range("beta_wall", s.beta_wall, -1, 1);
  set.choice("match", s.match, {{"none", EdMatch::none}, {"soft", EdMatch::soft}});
  if (raw.count("tc_model") && trim(raw.at("tc_model")) == "contact")
    s.tc_model_contact = true;
  else
    set.non_negative("tc_model", s.tc_model);
  set.non_negative("rest_speed", s.rest_speed);
  set.range("leaning_nz", s.leaning_nz, 0, 1);
  set.range("parting_fraction", s.parting_fraction, 0, 1);

  if (s.box_side() < 2 * s.R) {
    std::ostringstream msg;
    msg << source << ": box side L = " << s.box_side() << " m from N = " << s.N << " and rho = " << s.rho
        << " is smaller than one sphere (2R = " << 2 * s.R << " m)";
    throw InputError(msg.str());
  }
  // A derived quantity fails for the keys it comes from: the message names the first of them the user gave
  // (where, and its value), not the derived one.
  auto given = [&](std::initializer_list<const char*> keys) {
    for (const char* key : keys)
      if (raw.count(key)) return origin.at(key) + ": " + key + " = " + raw.at(key);
    return source;
  };
  try {
    if (s.restitution_target > 0) s.gamma_n = gamma_n_for_restitution(s, s.restitution_target);
    normal_law(s, ContactGeometry::pair).damped_freq();
  } catch (const InputError& err) {
    throw InputError(given({"restitution_target", "gamma_n", "Y"}) + ": " + std::string(err.what()));
  }
  double dt = time_step(s), limit = stable_time_step_limit(s);
  // Below a billionth of a cycle the step counts leave the integers a run counts in (dt = 1e-300 became one
  // step per sample, past the stability limit) and the run could not end in a lifetime anyway.
  const double shortest = 1e-9 / s.nu;
  if (!(dt >= shortest) || dt > limit) {
    std::ostringstream msg;
    msg << (raw.count("dt") ? origin.at("dt") + ": dt = " + raw.at("dt")
                            : given({"dt_fraction", "Y", "gamma_n", "restitution_target", "nu", "R"}) +
                                  ": dt = t_c/dt_fraction = " + exact_value(dt));
    if (dt > limit)
      msg << " s exceeds the velocity-Verlet stability limit 2/sqrt(14 Y) = " << limit
          << " s for a close-packed layer on the plate";
    else
      msg << " s is below 1e-9 of a plate cycle (more than 10^9 steps per cycle)";
    msg << "; allowed range [" << shortest << ", " << limit << "] s";
    throw InputError(msg.str());
  }
  s.raw = std::move(raw);
  s.origin = std::move(origin);
  return s;
}

void apply_overrides(const std::vector<std::string>& overrides, std::map<std::string, std::string>& raw,
                     std::map<std::string, std::string>& origin) {
  std::map<std::string, bool> known;
  for (auto& [k, h] : scene_keys()) known[k] = true;
  // Gamma and A within one list of overrides are refused as in a scene file; an override of one of the two
  // replaces the other where it came from the file (or an earlier list).
  std::map<std::string, std::string> given;
  for (const auto& item : overrides) {
    auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("--set " + item + ": expected KEY=VALUE");
    std::string key = trim(item.substr(0, eq)), value = trim(item.substr(eq + 1));
    if (!known.count(key))
      throw InputError("--set " + item + ": unknown key '" + key + "' (see shaker keys)");
    const std::string partner = key == "A" ? "Gamma" : key == "Gamma" ? "A" : "";
    if (!partner.empty() && given.count(partner))
      throw InputError("--set " + item + ": give either Gamma or A, not both (--set " + given[partner] + ")");
    given[key] = item;
    if (key == "A") raw.erase("Gamma");
    if (key == "Gamma") raw.erase("A");
    raw[key] = value;
    origin[key] = "--set " + key;
  }
}

}  // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  refuse_irregular_file(path, "a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open scene file");
  constexpr std::size_t kLimit = 1 << 20;
  std::string text(kLimit + 1, '\0');  // at most the limit and one byte more, whatever the file's size
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kLimit) throw InputError(path + ": scene file larger than 1 MiB; not a scene file");
  if (text.rfind("\xEF\xBB\xBF", 0) == 0)
    text.erase(0, 3);  // a UTF-8 byte-order mark (it hid in "unknown key")
  if (text.find('\0') != std::string::npos) throw InputError(path + ": binary data in scene file");

  return scene_from_text(text, path, overrides);
}

Scene scene_from_text(const std::string& text, const std::string& path,
                      const std::vector<std::string>& overrides) {
  // Line of each key, for messages (Boost.Program_options does not report lines).
  std::map<std::string, std::string> origin;
  {
    std::istringstream lines(text);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      std::string t = trim(line);
      if (t.empty() || t[0] == '#' || t[0] == ';') continue;
      if (t[0] == '[') throw InputError(path + ":" + std::to_string(number) + ": sections are not used");
      auto eq = t.find('=');
      if (eq == std::string::npos)
        throw InputError(path + ":" + std::to_string(number) + ": expected KEY = VALUE, got '" + t + "'");
      std::string key = trim(t.substr(0, eq));
      if (origin.count(key))
        throw InputError(path + ":" + std::to_string(number) + ": key '" + key + "' set twice (first at " +
                         origin[key] + ")");
      origin[key] = path + ":" + std::to_string(number);
    }
  }

  po::options_description desc;
  for (auto& [key, help] : scene_keys())
    desc.add_options()(key.c_str(), po::value<std::string>(), help.c_str());
  po::variables_map vm;
  std::istringstream stream(text);
  try {
    po::store(po::parse_config_file(stream, desc, false), vm);
  } catch (const po::unknown_option& err) {
    std::string key = err.get_option_name();
    std::string where = origin.count(key) ? origin[key] : path;
    throw InputError(where + ": unknown key '" + key + "' (shaker keys lists the allowed keys)");
  } catch (const po::error& err) {
    throw InputError(path + ": " + err.what());
  }
  std::map<std::string, std::string> raw;
  for (auto& [key, value] : vm) raw[key] = trim(value.as<std::string>());
  apply_overrides(overrides, raw, origin);
  return build_scene(std::move(raw), std::move(origin), path);
}

Scene with_keys(const Scene& scene, const std::vector<std::string>& overrides) {
  std::map<std::string, std::string> raw = scene.raw, origin = scene.origin;
  apply_overrides(overrides, raw, origin);
  return build_scene(std::move(raw), std::move(origin), "scene");
}

std::string exact_value(double value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;  // the shortest that parses back
  return std::string(text, end);
}

Scene default_scene(const std::vector<std::string>& overrides) {
  std::map<std::string, std::string> raw, origin;
  apply_overrides(overrides, raw, origin);
  return build_scene(std::move(raw), std::move(origin), "scene");
}

}  // namespace shaker
