#pragma once
// The scene keys' table (core/scene_keys.cpp): one entry per key, the only place a key is declared besides
// its field in core/scene.hpp.
#include <functional>
#include <string>
#include <vector>

#include "core/scene.hpp"

namespace shaker {

struct SceneSetter;

struct SceneKey {
  std::string name;
  std::string meaning;   // what it is, in words
  std::string unit;      // SI, "" for a pure number
  std::string allowed;   // the allowed values or range, as `shaker keys` shows them
  std::string fallback;  // the default, as shown
  // Reads the key's text into the scene (nothing when it is not given) and refuses what is not allowed.
  std::function<void(const SceneSetter&, Scene&)> read;

  std::string help() const;  // "meaning [unit]. Allowed: ... Default: ..."
};

// In reading order: a key's reader may use the keys above it.
const std::vector<SceneKey>& scene_key_table();

}  // namespace shaker
