#include "softsphere/soft_backend.hpp"

#include "softsphere/soft_engine.hpp"

namespace shaker {

namespace {
std::unique_ptr<SoftSphereEngineBase> engine_for(const Scene& scene, const State& initial) {
  if (scene.precision == Precision::mixed) return std::make_unique<SoftSphereEngine<float>>(scene, initial);
  return std::make_unique<SoftSphereEngine<double>>(scene, initial);
}
}  // namespace

SoftSphereBackend::SoftSphereBackend(const Scene& scene, const State& initial)
    : engine_(engine_for(scene, initial)) {}
SoftSphereBackend::~SoftSphereBackend() = default;

void SoftSphereBackend::advance_to(double t) {
  engine_->advance_to(t);
}
double SoftSphereBackend::time() const {
  return engine_->time();
}
const State& SoftSphereBackend::state() {
  return engine_->state();
}
Counters SoftSphereBackend::counters() const {
  return engine_->counters();
}
Measures SoftSphereBackend::diagnostics() const {
  return engine_->diagnostics();
}
Measures SoftSphereBackend::law_parameters() const {
  return engine_->law_parameters();
}
KineticIntegrals SoftSphereBackend::kinetic_integrals() const {
  return engine_->kinetic_integrals();
}
double SoftSphereBackend::stop_grid() const {
  return engine_->stop_grid();
}
void SoftSphereBackend::save(ArchiveWriter& archive) const {
  engine_->save(archive);
}
void SoftSphereBackend::load(ArchiveReader& archive) {
  engine_->load(archive);
}
double SoftSphereBackend::time_step() const {
  return engine_->time_step();
}
double SoftSphereBackend::fitted_time_step(const Scene& scene) {
  return SoftSphereEngineBase::fitted_time_step(scene);
}
void SoftSphereBackend::set_threads(int threads) {
  engine_->set_threads(threads);
}
int SoftSphereBackend::threads() const {
  return engine_->threads();
}

}  // namespace shaker
