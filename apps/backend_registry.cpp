#include "apps/backend_registry.hpp"

#include <functional>

#include "core/error.hpp"
#include "eventdriven/ed_backend.hpp"
#include "softsphere/soft_backend.hpp"

namespace shaker {

namespace {
using Maker = std::unique_ptr<Backend> (*)(const Scene&, const State&);
struct Entry {
  const char* name;
  Maker make;
};
constexpr Entry kBackends[] = {
    {"soft",
     [](const Scene& s, const State& st) -> std::unique_ptr<Backend> {
       return std::make_unique<SoftSphereBackend>(s, st);
     }},
    {"ed",
     [](const Scene& s, const State& st) -> std::unique_ptr<Backend> {
       return std::make_unique<EventDrivenBackend>(s, st);
     }},
};

Maker find(const std::string& name) {
  for (const Entry& e : kBackends)
    if (name == e.name) return e.make;
  std::string allowed;
  for (const Entry& e : kBackends) allowed += (allowed.empty() ? "" : ", ") + std::string(e.name);
  throw InputError("--backend " + name + ": unknown backend; allowed: " + allowed);
}
}  // namespace

std::unique_ptr<Backend> make_backend(const std::string& name, const Scene& scene, const State& initial) {
  return find(name)(scene, initial);
}

BackendFactory backend_factory(const std::string& name) {
  Maker make = find(name);
  return [make](const Scene& scene, const State& state) { return make(scene, state); };
}

}  // namespace shaker
