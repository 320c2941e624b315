#include "core/scene.hpp"

#include <algorithm>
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
#include "core/hertz_law.hpp"
#include "core/input_file.hpp"
#include "core/scene_keys.hpp"
#include "core/scene_setter.hpp"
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

Scene build_scene(std::map<std::string, std::string> raw, std::map<std::string, std::string> origin,
                  const std::string& source) {
  Scene s;
  const SceneSetter set{raw, origin, source};
  for (const SceneKey& key : scene_key_table()) key.read(set, s);

  // Every averaged slot is kept (its energies and fractions), counted in an int.
  if (s.average_cycles * s.samples_per_cycle > 2e9)
    set.fail(raw.count("samples_per_cycle") ? "samples_per_cycle" : "average_cycles",
             "average_cycles x samples_per_cycle = " + exact_value(s.average_cycles * s.samples_per_cycle) +
                 " averaged slots; at most 2e9 are kept");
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
    const NormalLaw linear = normal_law(s, ContactGeometry::pair);
    linear.damped_freq();
    if (s.law == ContactLawKind::hertz && s.hertz_K == 0) {
      // The Hertz law with the linear law's pair restitution and contact time at hertz_speed.
      const HertzConstants k = hertz_matching(linear.restitution(), linear.contact_duration(), s.hertz_speed,
                                              s.clip_normal_force, ContactGeometry::pair);
      s.hertz_K = k.stiffness, s.hertz_A = k.damping;
    }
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

std::string readable_value(double value) {
  std::string text = exact_value(value);
  const auto e = text.find('e');
  if (e == std::string::npos) return text;
  const bool negative = text[e + 1] == '-';
  std::string exponent = text.substr(e + 1 + (negative || text[e + 1] == '+'));
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return text.substr(0, e + 1) + (negative ? "-" : "") + exponent;
}

Scene default_scene(const std::vector<std::string>& overrides) {
  std::map<std::string, std::string> raw, origin;
  apply_overrides(overrides, raw, origin);
  return build_scene(std::move(raw), std::move(origin), "scene");
}

}  // namespace shaker
