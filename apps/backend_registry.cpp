#include "apps/backend_registry.hpp"

#include <functional>

#include "core/error.hpp"
#include "eventdriven/collapse_remedies.hpp"
#include "eventdriven/ed_backend.hpp"
#include "softsphere/soft_backend.hpp"
#include "softsphere/soft_watchdog.hpp"

namespace shaker {

namespace {
using Maker = std::unique_ptr<Backend> (*)(const Scene&, const State&);
struct Entry {
  const char* name;
  Maker make;
  // Peak resident bytes per sphere, rounded up from `/usr/bin/time -f %M shaker run default --set N=200000`
  // over one averaged cycle (soft 559, event-driven 683, with the cluster observer; docs/RELIABILITY.md).
  double bytes_per_sphere;
};
constexpr Entry kBackends[] = {
    {"soft",
     [](const Scene& s, const State& st) -> std::unique_ptr<Backend> {
       return std::make_unique<SoftSphereBackend>(s, st);
     },
     600},
    {"ed",
     [](const Scene& s, const State& st) -> std::unique_ptr<Backend> {
       return std::make_unique<EventDrivenBackend>(s, st);
     },
     720},
};

const Entry& find_entry(const std::string& name) {
  for (const Entry& e : kBackends)
    if (name == e.name) return e;
  std::string allowed;
  for (const Entry& e : kBackends) allowed += (allowed.empty() ? "" : ", ") + std::string(e.name);
  throw InputError("--backend " + name + ": unknown backend; allowed: " + allowed);
}
Maker find(const std::string& name) {
  return find_entry(name).make;
}
}  // namespace

std::unique_ptr<Backend> make_backend(const std::string& name, const Scene& scene, const State& initial) {
  return find(name)(scene, initial);
}

double run_memory_estimate(const std::string& name, const Scene& scene) {
  constexpr double kProgram = 32.0 * (1 << 20);  // the program, its libraries and the fixed buffers
  // The run keeps a row per cycle (observables.csv, 64 B) and per averaged sample slot five doubles of the
  // velocity observer and five of the layer observer (core/observers, core/layer_observer): 10^9 cycles
  // asked for 1.6 TB and died in vector::reserve.
  constexpr double kPerCycle = 64, kPerSample = 10 * 8;
  const double cycles = scene.equilibrate_cycles + scene.average_cycles;
  return kProgram + scene.N * find_entry(name).bytes_per_sphere + cycles * kPerCycle +
         scene.average_cycles * scene.samples_per_cycle * kPerSample;
}

BackendFactory backend_factory(const std::string& name) {
  Maker make = find(name);
  return [make](const Scene& scene, const State& state) { return make(scene, state); };
}

std::vector<RemedyKey> remedy_keys(const std::string& name, const Scene& scene) {
  std::vector<RemedyKey> keys;
  if (name == "ed")
    for (const RemedyThreshold& t : remedy_thresholds(scene)) keys.push_back({t.key, t.value});
  return keys;
}

std::optional<std::string> drive_warning(const std::string& name, const Scene& scene, double gamma_max) {
  find_entry(name);  // refuses an unknown name
  return name == "soft" ? fast_plate_warning(scene, gamma_max) : std::nullopt;
}

double drive_forecast(const std::string& name, const Scene& scene, double gamma_max) {
  return name == "soft" ? fast_plate_overlap_forecast_R(scene, gamma_max) : 0;
}

}  // namespace shaker
