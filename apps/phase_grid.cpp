#include "apps/phase_grid.hpp"

#include <algorithm>
#include <cctype>

#include "apps/cli_options.hpp"
#include "core/error.hpp"
#include "core/number_format.hpp"
#include "core/scene.hpp"
#include "core/scene_keys.hpp"

namespace shaker {

namespace {

// Keys whose values are words: a map needs numbers.
const std::vector<std::string> word_keys = {"protocol",  "layout", "match",    "tangential_velocity",
                                            "lever_arm", "plate",  "schedule", "clip_normal_force",
                                            "precision"};

// key and list as the user gave them in `shown` (--vary KEY=LIST, or --rho LIST), which every refusal quotes;
// option names the list in number_list's refusals.
GridAxis axis_from(const std::string& key, const std::string& list, const std::string& option,
                   const std::string& shown) {
  GridAxis axis{key, {}};
  const auto& keys = scene_keys();
  if (std::none_of(keys.begin(), keys.end(), [&](const auto& k) { return k.first == key; }))
    throw InputError(shown + ": " + key + " is not a scene key (shaker keys lists them)");
  if (key == "Gamma" || key == "A")
    throw InputError(shown + ": every sweep varies " + key + "; its schedule is --gammas");
  if (key == "seed") throw InputError(shown + ": seeds are given with --seeds");
  if (std::find(word_keys.begin(), word_keys.end(), key) != word_keys.end())
    throw InputError(shown + ": " + key + " takes a word, and a map needs numbers; set it with --set");
  axis.values = number_list(list, option);
  // Each value names its directory exactly (exact_value): a repeated one would share a directory.
  for (size_t k = 0; k < axis.values.size(); ++k)
    if (std::find(axis.values.begin(), axis.values.begin() + k, axis.values[k]) != axis.values.begin() + k)
      throw InputError(shown + ": " + exact_value(axis.values[k]) + " is given twice");
  return axis;
}

}  // namespace

std::vector<GridAxis> phase_grid_axes(const std::vector<std::string>& vary, const std::string& rho_list,
                                      const std::string& nu_list) {
  std::vector<GridAxis> axes;
  if (vary.empty()) {
    axes.push_back(axis_from("rho", rho_list, "--rho", "--rho " + rho_list));
    axes.push_back(axis_from("nu", nu_list, "--nu", "--nu " + nu_list));
    return axes;
  }
  if (vary.size() > 2)
    throw InputError("--vary: given " + std::to_string(vary.size()) + " times; a map has at most two keys");
  for (const auto& text : vary) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--vary " + text + ": expected KEY=LIST, e.g. --vary gamma_s=0,50,100,200");
    const std::string key = text.substr(0, eq);
    axes.push_back(axis_from(key, text.substr(eq + 1), "--vary " + key, "--vary " + text));
  }
  if (axes.size() == 2 && axes[0].key == axes[1].key)
    throw InputError("--vary " + axes[0].key + ": given twice; vary two different keys");
  return axes;
}

std::string axis_symbol(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> greek = {
      {"rho", "ρ"},       {"nu", "ν"},   {"gamma_n", "γ_n"},
      {"gamma_s", "γ_s"}, {"beta", "β"}, {"beta_wall", "β_{wall}"},
      {"tau", "τ"}};
  for (const auto& [name, symbol] : greek)
    if (name == key) return symbol;
  // gnuplot's enhanced text: e_wall as e with the subscript "wall".
  const auto under = key.find('_');
  return under == std::string::npos ? key : key.substr(0, under) + "_{" + key.substr(under + 1) + "}";
}

std::string axis_title(const std::string& key) {
  if (key == "rho") return "filling fraction ρ";
  if (key == "nu") return "plate frequency ν [Hz]";
  for (const SceneKey& entry : scene_key_table()) {
    if (entry.name != key) continue;
    std::string braced;  // s^-1 as s^{-1}
    const std::string& unit = entry.unit;
    for (size_t k = 0; k < unit.size(); ++k) {
      braced += unit[k];
      if (unit[k] != '^') continue;
      size_t end = k + 1;
      while (end < unit.size() && (unit[end] == '-' || std::isdigit(static_cast<unsigned char>(unit[end]))))
        ++end;
      braced += "{" + unit.substr(k + 1, end - k - 1) + "}";
      k = end - 1;
    }
    return entry.meaning + " " + axis_symbol(key) + (braced.empty() ? "" : " [" + braced + "]");
  }
  return axis_symbol(key);
}

}  // namespace shaker
