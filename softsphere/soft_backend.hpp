#pragma once
// The paper's soft-sphere molecular dynamics as a Backend. The engine (soft_engine.hpp: the integrator, the
// contact law's loops, the neighbour list) is instantiated for the scene's `precision`: velocities, spins and
// accelerations stored as double, or as float for precision = mixed.
#include <memory>

#include "core/backend.hpp"
#include "core/scene.hpp"

namespace shaker {

class SoftSphereEngineBase;

class SoftSphereBackend final : public Backend {
 public:
  SoftSphereBackend(const Scene& scene, const State& initial);
  ~SoftSphereBackend() override;

  std::string name() const override { return "soft"; }
  void advance_to(double t) override;
  double time() const override;
  const State& state() override;
  Counters counters() const override;
  Measures diagnostics() const override;
  Measures law_parameters() const override;
  std::string work_unit() const override { return "steps"; }
  KineticIntegrals kinetic_integrals() const override;
  double stop_grid() const override;
  void save(ArchiveWriter& archive) const override;
  void load(ArchiveReader& archive) override;

  double time_step() const;
  // The step a scene gets: its dt (or t_c / dt_fraction), shrunk to fit a whole number into
  // a sample interval.
  static double fitted_time_step(const Scene& scene);
  // Threads for one run (OpenMP). Any count gives bit-identical trajectories: each sphere's forces are
  // summed in the serial order (pair by pair along the list), the list is built in the serial order, and the
  // only reductions are counts. Worth it from about N = 10^4; below that the step is too short to share.
  void set_threads(int threads) override;
  int threads() const;

 private:
  std::unique_ptr<SoftSphereEngineBase> engine_;
};

}  // namespace shaker
