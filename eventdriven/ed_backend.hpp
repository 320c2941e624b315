#pragma once
// Exact event-driven dynamics of inelastic hard spheres on the vibrated plate.
//
// The rooms: how a sphere moves between events (trajectory.hpp), when a pair meets (pair_prediction.hpp)
// and when a sphere meets the plate (plate_prediction), what a collision does (collision_rules), the
// remedies for inelastic collapse (collapse_remedies.hpp), who is near whom (cell_lists.hpp), the calendar
// (event_calendar.hpp, no physics), checkpoints (ed_checkpoint.cpp) and watchdogs (ed_watchdogs.cpp). This
// class is split by what it does: the event loop (ed_backend.cpp), prediction (ed_prediction.cpp), the event
// handlers (ed_collisions.cpp), the remedies' application (ed_remedies.cpp) and the samples and time
// integrals (ed_sampling.cpp). Each sphere carries its own time t0 and is brought to the
// present only when an event or a sample touches it. One pending event per sphere; an event with a partner
// is stale when the partner's collision count moved on since the prediction. A run that still collapses
// (more than max_events_per_particle_second events per sphere per second) stops with IntegrityError.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "core/backend.hpp"
#include "core/cell_grid.hpp"
#include "core/drive.hpp"
#include "core/scene.hpp"
#include "eventdriven/cell_lists.hpp"
#include "eventdriven/event_calendar.hpp"
#include "eventdriven/speed_restitution.hpp"

namespace shaker {

// The time of an event that never comes, and the end of a no-contact window that never opened.
inline constexpr double kInf = INFINITY;

class EventDrivenBackend final : public Backend {
 public:
  EventDrivenBackend(const Scene& scene, const State& initial);

  std::string name() const override { return "ed"; }
  void advance_to(double t) override;
  double time() const override { return now_; }
  const State& state() override;
  Counters counters() const override;
  Measures diagnostics() const override;
  Measures law_parameters() const override;
  std::string work_unit() const override { return "events"; }
  KineticIntegrals kinetic_integrals() const override;
  void save(ArchiveWriter& archive) const override;
  void load(ArchiveReader& archive) override;

  // Overlaps beyond tolerance, particles below the plate, calendar order: empty when all is well.
  std::string check_consistency(double overlap_tolerance) const;
  double rest_speed() const { return rest_speed_; }
  static constexpr double max_events_per_particle_second = 1e6;

 private:
  // search_horizon: pairs of a resting and a flying sphere are searched only a quarter period ahead; at this
  // event the sphere predicts again.
  // plate_not_before: in the plate cache only, an impact not yet searched and not before the cached time.
  enum class Kind : std::uint8_t { none, pair, plate, cell, leave, search_horizon, plate_not_before };
  struct Pending {
    Kind kind = Kind::none;
    std::int8_t direction = 0;  // cell crossing: 0 +x, 1 -x, 2 +y, 3 -y
    int partner = -1;
    std::uint64_t partner_count = 0;
  };

  // A sphere brought to the present (now_) without changing its stored trajectory.
  struct Here {
    double x, y, z, vz;
  };
  void update(int i, double t);  // bring sphere i to time t
  // The time integrals of sphere i's trajectory piece from its t0 to t.
  KineticIntegrals segment_integrals(int i, double t) const;
  void position_at(int i, double t, double& x, double& y, double& z, double& vz) const;
  // The plate's height and velocity at t, kept for the last t asked: an event asks for its own time many
  // times (every resting neighbour), a sample for the sample time.
  void plate_at(double t, double& height, double& velocity) const;
  // Sphere i's next event: its earliest physical event (plate, pair, search horizon) over the 3x3 block of
  // cells, kept as physical_, then the cell crossing if that comes first.
  void predict(int i);
  // After a cell crossing: the physical event is unchanged unless its partner has collided since, so only
  // the cells that entered the block are searched (the old block's pairs are already in the minimum).
  void predict_after_crossing(int i, int direction);
  // Pairs of i with the spheres of `cells`, lowering best / event: exact (linear) pairs first, then pairs
  // of a resting and a flying sphere, searched up to the best so far and at most a quarter period ahead.
  // before_mixed runs between the two.
  template <class Cells, class BeforeMixed>
  void search_pairs(int i, const Here& here, const Cells& cells, int count, double& best, Pending& event,
                    BeforeMixed&& before_mixed);
  void schedule(int i, const Here& here);
  // band_entry: plate_band_entry at now_ when the caller has it (NaN: computed here).
  double plate_event(int i, Kind& kind, double band_entry = NAN) const;
  double pair_event(int i, const Here& here, int j, double horizon) const;
  // The box translation (sx, sy) that brings a horizontal separation (dx, dy) to its nearest image.
  void nearest_image_shift(double dx, double dy, double& sx, double& sy) const;
  // A resting and a flying sphere: when they are horizontally within contact reach (false: never, ahead).
  bool mixed_pair_window(int i, const Here& here, int j, double& s_in, double& s_out) const;
  // After a collision that leaves sphere i off the plate: until when no plate impact can come (-inf: none).
  double plate_clearance(int i, double zp, double vp) const;
  // A resting sphere's integral of the plate velocity squared from t0_[i] to t; sine_t caches sin(2 omega t)
  // across the spheres of one call (NaN: not yet).
  double resting_speed_square_integral(int i, double t, double& sine_t) const;
  // The collapse remedies' application (ed_remedies.cpp), each counting its uses.
  bool within_tc_window(int i, int j);  // the pair collides elastically (the TC model)
  void rebound_at_least(Eigen::Vector3d& va, Eigen::Vector3d& vb, const Eigen::Vector3d& n);
  // After a pair collision: which of the two rest on the plate, and the others' no-contact windows.
  void settle_pair_on_plate(int i, int j, double clearance[2]);
  void part_horizontally(int i, int j, const Eigen::Vector3d& n);
  void settle_after_plate_impact(int i, double plate_height, double plate_velocity);
  void do_pair(int i, int j);
  void do_plate(int i);
  void do_cell(int i, int direction);
  void do_leave(int i);
  void predict_all();
  void check_rate();
  void check_loaded(ArchiveReader& archive) const;  // ed_checkpoint.cpp: what a run can have written
  using SphereArray = std::vector<double> EventDrivenBackend::*;
  static auto archived_arrays() -> const std::vector<std::pair<const char*, SphereArray>>&;

  Scene scene_;
  Drive drive_;
  CellGrid grid_;
  int n_;
  double box_, R_, g_, e_, e_wall_, beta_, beta_wall_, tc_, rest_speed_;
  // law = hertz: the restitutions at each impact's normal speed (e_ and the others hold those at
  // hertz_speed).
  std::optional<SpeedRestitution> pair_law_, wall_law_;
  void choose_restitutions(const Scene& scene);
  double max_accel_;  // bound of |z''| of the plate-sphere gap: g + max plate acceleration
  double plate_top_;  // the plate's highest reach (its largest amplitude)
  double now_ = 0, start_time_ = 0;

  std::vector<double> t0_, x_, y_, z_, vx_, vy_, vz_, wx_, wy_, wz_, last_collision_, plate_clear_until_;
  // sin(2 omega t0) of each sphere's segment start, for the resting spheres' plate integral (NaN: not yet).
  mutable std::vector<double> rest_sine_time_, rest_sine_;
  // Per sphere, the exact time integrals up to t0 (core/time_averages.hpp): vz^2 in all, vx^2 + vy^2,
  // vx^4 + vy^4, the time spent resting on the plate (the event-driven "with the plate") and vz^2 in flight.
  std::vector<double> vz2_integral_, int_horizontal_, int_fourth_, int_rest_time_, int_flight_vz2_;
  std::vector<std::uint8_t> resting_;
  std::vector<std::uint64_t> collisions_;  // per sphere: its collisions so far (a partner's staleness test)
  CellLists cells_;
  std::vector<Pending> pending_;
  // Each sphere's earliest physical event and its time, without cell crossings (predict_after_crossing).
  std::vector<Pending> physical_;
  std::vector<double> physical_time_;
  // Plate (or leave) event of each sphere's current trajectory, reused across cell crossings.
  std::vector<double> plate_cache_time_;
  std::vector<Kind> plate_cache_kind_;
  std::vector<std::uint64_t> plate_cache_count_;
  std::vector<size_t> plate_cache_epoch_;
  EventCalendar calendar_;
  std::vector<double> changes_;
  size_t next_change_ = 0;

  // What happened, by the names summary.json gives them; the checkpoint stores them in this order.
  struct EventCounts {
    std::uint64_t events = 0, pair_collisions = 0, plate_collisions = 0, cell_crossings = 0,
                  plate_departures = 0, rechecks = 0, stale_events = 0, remedy_tc_elastic = 0,
                  remedy_rest_on_plate = 0, initial_plate_projections = 0, drive_changes = 0,
                  remedy_min_rebound = 0, remedy_horizontal_parting = 0, initial_pair_separations = 0;
    using Field = std::uint64_t EventCounts::*;
    static constexpr std::array<std::pair<const char*, Field>, 14> fields{{
        {"events", &EventCounts::events},
        {"pair_collisions", &EventCounts::pair_collisions},
        {"plate_collisions", &EventCounts::plate_collisions},
        {"cell_crossings", &EventCounts::cell_crossings},
        {"plate_departures", &EventCounts::plate_departures},
        {"rechecks", &EventCounts::rechecks},
        {"stale_events", &EventCounts::stale_events},
        {"remedy_tc_elastic", &EventCounts::remedy_tc_elastic},
        {"remedy_rest_on_plate", &EventCounts::remedy_rest_on_plate},
        {"initial_plate_projections", &EventCounts::initial_plate_projections},
        {"drive_changes", &EventCounts::drive_changes},
        {"remedy_min_rebound", &EventCounts::remedy_min_rebound},
        {"remedy_horizontal_parting", &EventCounts::remedy_horizontal_parting},
        {"initial_pair_separations", &EventCounts::initial_pair_separations},
    }};
  };
  EventCounts counts_;
  // The energy ledger, per unit mass (J/kg) summed over the spheres, every term exact (ed_energy.cpp):
  // the plate's work (impulse times plate speed at impacts, the change of a resting sphere's energy as the
  // plate carries it), the pair and plate losses of the collision rules, what the remedies add, and the
  // total energy at construction.
  struct EnergyLedger {
    double plate_work = 0, pair_loss = 0, plate_loss = 0, remedy_gain = 0, initial = 0;
    std::vector<double> values() const { return {plate_work, pair_loss, plate_loss, remedy_gain, initial}; }
  };
  EnergyLedger energy_;
  // Sphere i's kinetic (translation and spin) and gravitational energy per unit mass at its t0.
  double sphere_energy(int i) const;
  double total_energy_now() const;   // all spheres at now_
  double pending_rest_work() const;  // the plate's work on the resting spheres since their t0
  void add_energy_diagnostics(Measures& out) const;
  Measures remedy_diagnostics() const;   // each remedy's share, the initial displacement
  double initial_max_displacement_ = 0;  // m, by the overlap projection of the initial state
  std::uint64_t rate_events_ = 0;        // events at rate_time_, for the collapse watchdog
  double rate_time_ = 0;

  struct RecentEvent {
    double time;
    int particle, partner, kind;
  };
  std::array<RecentEvent, 16> recent_{};  // for the watchdog's diagnostic

  State sync_;
  double sync_time_ = -1;
  bool spins_change_ = true, spins_synced_ = false;  // spins_change_: a rough pair or wall law
  mutable double plate_memo_time_ = -INFINITY, plate_memo_height_ = 0, plate_memo_velocity_ = 0;
};

}  // namespace shaker
