#pragma once
// The one place that knows every backend: its name on the command line and how to build it.
#include <memory>
#include <string>
#include <vector>

#include "core/backend.hpp"
#include "core/scene.hpp"
#include "core/sweep.hpp"

namespace shaker {

std::unique_ptr<Backend> make_backend(const std::string& name, const Scene& scene, const State& initial);
// The same as a factory for sweeps; refuses an unknown name at once.
BackendFactory backend_factory(const std::string& name);
// Peak memory of one run of the scene on the backend, an upper estimate from measured peak RSS.
double run_memory_estimate(const std::string& name, const Scene& scene);
// The scene keys that set a backend's collapse remedies, with the values the scene gives them (empty for a
// backend without remedies): what a robustness study varies.
struct RemedyKey {
  std::string key;
  double value;
};
std::vector<RemedyKey> remedy_keys(const std::string& name, const Scene& scene);

}  // namespace shaker
