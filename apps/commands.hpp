#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/scene.hpp"

namespace shaker {

int command_run(const std::vector<std::string>& args, const std::string& command_line);
int command_init(const std::vector<std::string>& args);
int command_laws(const std::vector<std::string>& args);
int command_keys(const std::vector<std::string>& args);

// The one place that knows every backend.
std::unique_ptr<Backend> make_backend(const std::string& name, const Scene& scene, const State& initial);
Scene scene_from_argument(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace shaker
