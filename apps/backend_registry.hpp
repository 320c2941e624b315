#pragma once
// The one place that knows every backend: its name on the command line and how to build it.
#include <memory>
#include <optional>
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
// A forecast that the backend's law cannot take the drive up to gamma_max (the soft watchdog's overlap), as
// a warning's text; the forecast of each grid point too (0 for a backend without one).
std::optional<std::string> drive_warning(const std::string& name, const Scene& scene, double gamma_max);
double drive_forecast(const std::string& name, const Scene& scene, double gamma_max);

}  // namespace shaker
