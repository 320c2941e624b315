#pragma once
// The paper's soft-sphere molecular dynamics: linear spring-dashpot normal force, viscous tangential force on
// the contact-point slip, rotation, the plate as a moving wall with the same law (core/spring_dashpot.hpp has
// the analytic facts of that law).
//
// Integrator: velocity Verlet with an explicit velocity predictor for the dashpot. Per step h:
//   v(n+1/2) = v(n) + h/2 a(n);  x(n+1) = x(n) + h v(n+1/2)
//   a(n+1)   = F(x(n+1), v(n+1/2) + h/2 a(n)) / m       (predicted v(n+1), second-order accurate)
//   v(n+1)   = v(n+1/2) + h/2 a(n+1)
// The last half kick is fused into the next step's first one, so velocities are stored at half steps and
// synchronised only when a sample asks (state()). F is the cell average of the contact forces over
// [t(n+1) - h/2, t(n+1) + h/2] (contact_law.hpp), which keeps contact onset and end at second order. The
// step is shrunk slightly so that a whole number of steps fits between samples: every sample time is hit
// exactly on a uniform step grid.
//
// Where the pieces live: the contact law in contact_law.hpp and its laws, the time step's loops in
// soft_kernels.cpp, the neighbour list in verlet_list, the
// threads' share of the pair loop in thread_bands, checkpoints in soft_checkpoint.cpp. The list is rebuilt
// when any sphere has moved more than half the skin. The physics a scene does not use (rotation when
// gamma_s = 0, the plate, force clipping, spin in the slip, the Coulomb cap) is chosen once at construction
// as a template instance; the hot loops carry no per-particle branches for it.
#include <array>
#include <utility>
#include <vector>

#include "core/backend.hpp"
#include "core/cell_grid.hpp"
#include "core/drive.hpp"
#include "core/scene.hpp"
#include "softsphere/contact_laws.hpp"
#include "softsphere/thread_bands.hpp"
#include "softsphere/verlet_list.hpp"

namespace shaker {

// What the facade (soft_backend.hpp) asks of an engine beyond Backend.
class SoftSphereEngineBase : public Backend {
 public:
  virtual double time_step() const = 0;
  virtual int threads() const = 0;
  // The step a scene gets: its dt (or t_c / dt_fraction), shrunk to fit a whole number into
  // a sample interval.
  static double fitted_time_step(const Scene& scene);
};

// Real: the storage of velocities, spins and accelerations (double, or float for precision = mixed).
// Positions, the list's reference positions and all arithmetic are double either way.
template <class Real>
class SoftSphereEngine final : public SoftSphereEngineBase {
 public:
  SoftSphereEngine(const Scene& scene, const State& initial);

  std::string name() const override { return "soft"; }
  void advance_to(double t) override;
  double time() const override { return time_; }
  const State& state() override;
  Counters counters() const override;
  Measures diagnostics() const override;
  Measures law_parameters() const override;
  std::string work_unit() const override { return "steps"; }
  KineticIntegrals kinetic_integrals() const override { return integrals_; }
  double stop_grid() const override { return dt_; }
  void save(ArchiveWriter& archive) const override;
  void load(ArchiveReader& archive) override;

  double time_step() const override { return dt_; }
  // Threads for one run (OpenMP). Any count gives bit-identical trajectories: each sphere's forces are
  // summed in the serial order (pair by pair along the list), the list is built in the serial order, and the
  // only reductions are counts. Worth it from about N = 10^4; below that the step is too short to share.
  void set_threads(int threads) override;
  int threads() const override { return threads_; }

 private:
  template <class Model>
  void step(double h);
  template <class Model>
  void drift_range(int begin, int end, double h, double kick, double c, double zp, double vzp,
                   double& moved_far, double& too_deep, double& touching, double& fastest2);
  template <class Model>
  void forces(double t, double predictor);
  template <class Model>
  // Pair forces at t for the cell of half width half_step (0: pointwise), velocities predicted as
  // v + predictor a.
  void pair_forces(double t, double half_step, double reach, double predictor);
  template <class Model>
  void band_forces(const ThreadBand& band, const typename Model::Pair& law, double predictor,
                   long long& contacts, double& deepest, int& deepest_pair);
  // The distance beyond touching from which a pair can enter contact within a cell of step h.
  double onset_reach(double fastest_speed2, double h) const;
  void prepare_bands();
  // Threads split the force loop by bands of cell rows; an all-pairs list (under 3 cell rows) is one band.
  bool banded() const { return threads_ > 1 && list_.row_pairs.size() > 3; }
  // f(tag, array) for the per-sphere arrays a checkpoint holds, in its order, accelerations from `buffer`;
  // positions are vectors of double, the rest of Real.
  template <class Self, class F>
  static void for_each_archived(Self& b, int buffer, F&& f) {
    f("soft.x", b.x_), f("soft.y", b.y_), f("soft.z", b.z_);
    f("soft.vx", b.vx_), f("soft.vy", b.vy_), f("soft.vz", b.vz_);
    f("soft.wx", b.wx_), f("soft.wy", b.wy_), f("soft.wz", b.wz_);
    f("soft.ax", b.ax_[buffer]), f("soft.ay", b.ay_[buffer]), f("soft.az", b.az_[buffer]);
    f("soft.bx", b.alpha_x_[buffer]), f("soft.by", b.alpha_y_[buffer]), f("soft.bz", b.alpha_z_[buffer]);
    f("soft.x_ref", b.x_ref_), f("soft.y_ref", b.y_ref_), f("soft.z_ref", b.z_ref_);
  }
  void reorder_by_cell();
  void note_wall_overlap(double t, double plate_height);
  void rebuild_neighbours();
  void check_watchdogs();

  // The scene's instance (contact_law.hpp's SoftModel): the time step, and the full force evaluation
  // that gives a(0).
  struct Kernels {
    void (SoftSphereEngine::*step)(double);
    void (SoftSphereEngine::*forces)(double, double);
  };
  template <class Model>
  static constexpr Kernels kernels() {
    return {&SoftSphereEngine::template step<Model>, &SoftSphereEngine::template forces<Model>};
  }
  // Entry k is the law's instance of the flags in k's bits (rotation, plate, clip, spin, Coulomb from the
  // top). Spin and Coulomb act only on the tangential force: without rotation they fold onto the instance
  // without them, so 20 of the 32 entries are distinct instances.
  template <class Law, std::size_t... k>
  static constexpr std::array<Kernels, sizeof...(k)> law_kernels(std::index_sequence<k...>) {
    return {kernels<
        SoftModel<Law, (k & 16) != 0, (k & 8) != 0, (k & 4) != 0, (k & 18) == 18, (k & 17) == 17>>()...};
  }
  static Kernels kernels_for(const Scene& scene);  // soft_kernels.cpp
  template <std::size_t... law>
  static Kernels kernels_of(const Scene& scene, std::index_sequence<law...>);
  template <class Model>
  const typename Model::law::Parameters& parameters() const {
    return std::get<ContactLaws::index_of<typename Model::law>()>(law_parameters_);
  }
  Kernels kernels_{};

  Scene scene_;
  Drive drive_;
  int n_;
  double box_, R_, g_;
  ContactLaws::Parameters law_parameters_;  // every registered law's, from the scene
  double max_overlap_;
  CellGrid grid_;
  double dt_, time_ = 0, pending_kick_ = 0;
  long long steps_ = 0;

  // Structure of arrays; velocities are half-step velocities while pending_kick_ > 0.
  std::vector<double> x_, y_, z_;
  std::vector<Real> vx_, vy_, vz_, wx_, wy_, wz_;
  // Accelerations (force / m) and angular accelerations, double-buffered: [cur_] holds a(n).
  std::array<std::vector<Real>, 2> ax_, ay_, az_, alpha_x_, alpha_y_, alpha_z_;
  int cur_ = 0;
  // The time integrals of core/time_averages.hpp: the midpoint sum over steps (half-step velocities). Each
  // step's sum is taken over fixed blocks of kSumBlock spheres, then over the blocks in order, so that any
  // thread count adds the same numbers in the same order.
  static constexpr int kSumBlock = 256;
  KineticIntegrals integrals_;
  std::vector<std::array<double, 5>> block_sums_;
  WithPlateTest with_plate_test_;
  std::vector<double> x_ref_, y_ref_, z_ref_;  // positions at the last list build
  std::vector<int> id_, id_scratch_;           // original number of the sphere in each slot
  std::vector<double> reorder_scratch_;
  std::vector<Real> real_scratch_;  // for Real arrays, unless Real is double
  VerletList list_;
  double cutoff_, half_skin2_, reach_cap_;
  long long rebuilds_ = 0, pair_contact_steps_ = 0, wall_contact_steps_ = 0;
  double deepest_overlap_ = 0;
  int deepest_particle_ = -1, deepest_partner_ = -1;
  double deepest_time_ = 0;

  int threads_ = 1;
  std::vector<ThreadBand> bands_;
  ThreadBand whole_list_;  // one thread: every sphere and every pair

  State sync_;
  double sync_time_ = -1;
};

}  // namespace shaker
