#pragma once
// Exact event-driven dynamics of inelastic hard spheres on the vibrated plate.
//
// Motion between events (free flight: linear horizontally, a parabola vertically, constant spin; or resting
// on the plate: z = z_p(t) + R) owns all root finding; what happens at an event is in collision_rules; the
// calendar (event_calendar) knows no physics. Each particle carries its own time t0 and is brought to the
// present only when an event or a sample touches it. One pending event per particle; an event with a partner
// is stale when the partner's collision counter moved on since the prediction.
//
// Remedies for inelastic collapse (counted in counters()):
//  - TC model: a pair collision within t_c of either sphere's previous collision is elastic (e = 1, smooth),
//    t_c = tc_model, by default the soft law's pair contact duration.
//  - Resting: a sphere whose rebound speed relative to the plate is below rest_speed (by default g t_c,wall /
//  2,
//    the speed whose flight is no longer than a soft contact) moves with the plate; it leaves when the plate
//    accelerates downward faster than g, or when another sphere knocks it off. While resting its horizontal
//    velocity and spin stay constant (the plate's tangential restitution acted at the impacts).
//  - Minimum rebound: a sphere cannot rest on or lean against another in hard-sphere dynamics (it would
//  collide
//    again at once, forever); a contact off the horizontal (|n_z| > 1e-6) that would part slower than
//    rest_speed parts at rest_speed instead (momentum conserved; a tiny energy input, counted). Horizontal
//    contacts (between spheres resting on the plate) are untouched.
//  - A run that still collapses (more than max_events_per_particle_second events per sphere per second) stops
//    with IntegrityError.
#include <array>
#include <cstdint>
#include <vector>

#include "core/backend.hpp"
#include "core/cell_grid.hpp"
#include "core/drive.hpp"
#include "core/scene.hpp"
#include "eventdriven/event_calendar.hpp"

namespace shaker {

class EventDrivenBackend final : public Backend {
 public:
  EventDrivenBackend(const Scene& scene, const State& initial);

  std::string name() const override { return "ed"; }
  void advance_to(double t) override;
  double time() const override { return now_; }
  const State& state() override;
  Counters counters() const override;
  std::string work_unit() const override { return "events"; }
  void save(ArchiveWriter& archive) const override;
  void load(ArchiveReader& archive) override;

  // Exact time integral of vz^2 summed over spheres since the start, m^2/s (for exact time averages).
  double vertical_square_velocity_integral() const;
  // Overlaps beyond tolerance, particles below the plate, calendar order: empty when all is well.
  std::string check_consistency(double overlap_tolerance) const;
  double pair_restitution() const { return e_; }
  double wall_restitution() const { return e_wall_; }
  double rest_speed() const { return rest_speed_; }
  static constexpr double max_events_per_particle_second = 1e6;

 private:
  enum class Kind : std::uint8_t { none, pair, plate, cell, leave, recheck };
  struct Pending {
    Kind kind = Kind::none;
    std::int8_t direction = 0;  // cell crossing: 0 +x, 1 -x, 2 +y, 3 -y
    int partner = -1;
    std::uint64_t partner_count = 0;
  };

  void update(int i, double t);  // bring sphere i to time t
  void position_at(int i, double t, double& x, double& y, double& z, double& vz) const;
  void predict(int i);
  double plate_event(int i, Kind& kind) const;
  double pair_event(int i, int j, double horizon) const;
  void do_pair(int i, int j);
  void do_plate(int i);
  void do_cell(int i, int direction);
  void do_leave(int i);
  void link(int i, int cell);
  void unlink(int i);
  void predict_all();
  void check_rate();

  Scene scene_;
  Drive drive_;
  CellGrid grid_;
  int n_;
  double box_, R_, g_, e_, e_wall_, beta_, beta_wall_, tc_, rest_speed_;
  double max_accel_;  // bound of |z''| of the plate-sphere gap: g + max plate acceleration
  double now_ = 0, start_time_ = 0;

  std::vector<double> t0_, x_, y_, z_, vx_, vy_, vz_, wx_, wy_, wz_, last_collision_, plate_clear_until_;
  std::vector<double> vz2_integral_;
  std::vector<std::uint8_t> resting_;
  std::vector<std::uint64_t> count_;
  std::vector<int> cell_, head_, next_, prev_;
  std::vector<Pending> pending_;
  // Plate (or leave) event of each sphere's current trajectory, reused across cell crossings.
  std::vector<double> plate_cache_time_;
  std::vector<Kind> plate_cache_kind_;
  std::vector<std::uint64_t> plate_cache_count_;
  std::vector<size_t> plate_cache_epoch_;
  EventCalendar calendar_;
  std::vector<double> changes_;
  size_t next_change_ = 0;

  std::uint64_t events_ = 0, pair_events_ = 0, plate_events_ = 0, cell_events_ = 0, leave_events_ = 0,
                recheck_events_ = 0, stale_events_ = 0, tc_elastic_ = 0, rest_entries_ = 0,
                initial_projections_ = 0, drive_changes_ = 0, min_rebounds_ = 0;
  std::uint64_t rate_events_ = 0;
  double rate_time_ = 0;

  struct RecentEvent {
    double time;
    int particle, partner, kind;
  };
  std::array<RecentEvent, 16> recent_{};  // for the watchdog's diagnostic

  State sync_;
  double sync_time_ = -1;
};

}  // namespace shaker
