#include "eventdriven/ed_backend.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "eventdriven/collapse_remedies.hpp"
#include "eventdriven/overlap_projection.hpp"
#include "eventdriven/trajectory.hpp"

namespace shaker {

// The restitutions: the soft Hertz law's at every speed (matched by construction), the soft linear law's
// (match = soft), or the scene's constants.
void EventDrivenBackend::choose_restitutions(const Scene& scene) {
  if (scene.law == ContactLawKind::hertz) {  // the soft law's at every speed: matched by construction
    pair_law_.emplace(scene, ContactGeometry::pair), wall_law_.emplace(scene, ContactGeometry::wall);
    e_ = pair_law_->normal(scene.hertz_speed), e_wall_ = wall_law_->normal(scene.hertz_speed);
    beta_ = pair_law_->tangential(scene.hertz_speed), beta_wall_ = wall_law_->tangential(scene.hertz_speed);
  } else if (scene.match == EdMatch::soft) {
    e_ = restitution(scene, ContactGeometry::pair);
    e_wall_ = restitution(scene, ContactGeometry::wall);
    beta_ = tangential_restitution(scene, ContactGeometry::pair);
    beta_wall_ = tangential_restitution(scene, ContactGeometry::wall);
  } else {
    e_ = scene.e, e_wall_ = scene.e_wall, beta_ = scene.beta, beta_wall_ = scene.beta_wall;
  }
}

EventDrivenBackend::EventDrivenBackend(const Scene& scene, const State& initial)
    : scene_(scene),
      drive_(scene),
      grid_(initial.box, 2 * scene.R),
      n_(initial.size()),
      box_(initial.box),
      R_(scene.R),
      g_(scene.g) {
  choose_restitutions(scene);
  spins_change_ = beta_ != -1 || beta_wall_ != -1;
  if (grid_.cells_per_side() < 4) {
    // With fewer cells the 3x3 block wraps onto itself and the nearest image is not the one a collision
    // comes from: spheres passed through each other. Four cells of a diameter make every neighbour's
    // image in the block the nearest one.
    std::ostringstream msg;
    msg << "scene: box side L = " << initial.box / scene.R
        << " R is below the event-driven backend's 8 R (four cells of one diameter per side, which its "
           "nearest-image pair search needs); raise N or lower rho";
    throw InputError(msg.str());
  }
  tc_ = tc_window(scene), rest_speed_ = shaker::rest_speed(scene);
  max_accel_ = g_ + (scene.plate ? drive_.max_plate_acceleration() : 0.0);
  plate_top_ = drive_.max_amplitude();
  now_ = start_time_ = rate_time_ = initial.time;

  auto load = [&](std::vector<double>& dst, const Eigen::ArrayXd& src) {
    dst.assign(src.data(), src.data() + n_);
  };
  load(x_, initial.x), load(y_, initial.y), load(z_, initial.z);
  load(vx_, initial.vx), load(vy_, initial.vy), load(vz_, initial.vz);
  load(wx_, initial.wx), load(wy_, initial.wy), load(wz_, initial.wz);
  t0_.assign(n_, now_);
  rest_sine_time_.assign(n_, NAN), rest_sine_.assign(n_, 0.0);
  last_collision_.assign(n_, -kInf);
  plate_clear_until_.assign(n_, -kInf);
  for (auto* a : {&vz2_integral_, &int_horizontal_, &int_fourth_, &int_rest_time_, &int_flight_vz2_})
    a->assign(n_, 0.0);
  resting_.assign(n_, 0);
  collisions_.assign(n_, 0);
  pending_.assign(n_, Pending{});
  physical_.assign(n_, Pending{});
  physical_time_.assign(n_, kInf);
  plate_cache_time_.assign(n_, -kInf);
  plate_cache_kind_.assign(n_, Kind::none);
  plate_cache_count_.assign(n_, ~std::uint64_t(0));
  plate_cache_epoch_.assign(n_, ~size_t(0));
  cells_.reset(n_, grid_.cell_count());
  calendar_.reset(n_);
  sync_.resize(n_);
  sync_.box = box_, sync_.radius = R_;

  for (int i = 0; i < n_; ++i) x_[i] = wrap_periodic(x_[i], box_), y_[i] = wrap_periodic(y_[i], box_);
  // A state handed over from the soft backend carries the overlaps of its contacts: separate them first.
  const OverlapProjection projection =
      project_overlaps(x_, y_, z_, box_, R_, scene.plate ? drive_.plate_height(now_) : -kInf);
  if (!projection.resolved) {
    std::ostringstream msg;
    msg << "initial state: the event-driven backend could not separate its overlapping spheres in "
        << projection.sweeps << " sweeps (largest displacement " << projection.max_displacement / R_
        << " R); start from shaker init, or from a state whose overlaps are smaller";
    throw InputError(msg.str());
  }
  counts_.initial_plate_projections = projection.plate_lifts;
  counts_.initial_pair_separations = projection.pair_pushes;
  initial_max_displacement_ = projection.max_displacement;
  for (int i = 0; i < n_; ++i) {
    cells_.link(i, grid_.cell_of(x_[i], y_[i]));
    if (!scene.plate) continue;
    double zp = drive_.plate_height(now_), vp = drive_.plate_velocity(now_);
    if (rests_on_plate(z_[i] - R_ - zp, R_, vz_[i] - vp, drive_.plate_acceleration(now_), g_, rest_speed_))
      resting_[i] = 1, vz_[i] = vp, z_[i] = zp + R_;
  }
  for (double t : drive_.change_times())
    if (t > now_) changes_.push_back(t);
  energy_.initial = total_energy_now();
  predict_all();
}

void EventDrivenBackend::advance_to(double t) {
  if (t < now_) throw std::logic_error("EventDrivenBackend::advance_to: time runs backwards");
  for (;;) {
    double change = next_change_ < changes_.size() ? changes_[next_change_] : kInf;
    double te = calendar_.top_time();
    if (std::min(te, change) > t) break;
    if (change <= te) {
      // The plate's velocity (or its slope) jumps: bring everyone here and predict anew.
      now_ = change;
      for (int i = 0; i < n_; ++i) update(i, now_);
      ++next_change_;
      ++counts_.drive_changes;
      predict_all();
      continue;
    }
    int i = calendar_.top();
    now_ = te;
    ++counts_.events;
    const Pending p = pending_[i];
    recent_[counts_.events % recent_.size()] = {now_, i, p.kind == Kind::pair ? p.partner : -1,
                                                static_cast<int>(p.kind)};
    switch (p.kind) {
      case Kind::pair:
        if (collisions_[p.partner] != p.partner_count) {
          ++counts_.stale_events;
          predict(i);
        } else {
          do_pair(i, p.partner);
        }
        break;
      case Kind::plate:
        do_plate(i);
        break;
      case Kind::cell:
        do_cell(i, p.direction);
        break;
      case Kind::leave:
        do_leave(i);
        break;
      case Kind::search_horizon:
        ++counts_.rechecks;
        predict(i);
        break;
      case Kind::none:
        calendar_.set(i, kInf);
        break;
      case Kind::plate_not_before:  // a bound, never scheduled
        throw std::logic_error("EventDrivenBackend: a plate bound was scheduled as an event");
    }
    if ((counts_.events & 0xFFFF) == 0) check_rate();
  }
  now_ = t;
  check_rate();
#if !defined(NDEBUG) || defined(SHAKER_CHECKS)
  // Debug and sanitizer builds verify every advance: no overlap beyond rounding, nobody under the plate,
  // calendar in order.
  if (std::string broken = check_consistency(1e-9); !broken.empty())
    throw IntegrityError("event-driven consistency check failed at t = " + std::to_string(now_) +
                         " s: " + broken);
#endif
}

Counters EventDrivenBackend::counters() const {
  Counters c;
  for (const auto& [name, field] : EventCounts::fields) c[name] = counts_.*field;
  c["collisions"] = counts_.pair_collisions + counts_.plate_collisions;  // the physics among the events
  return c;
}

Measures EventDrivenBackend::diagnostics() const {
  Measures out = remedy_diagnostics();
  add_energy_diagnostics(out);
  return out;
}

Measures EventDrivenBackend::remedy_diagnostics() const {
  // Each remedy's share of the events it could touch: pair collisions (TC, minimum rebound, horizontal
  // parting) and plate impacts (rest on the plate).
  auto share = [](std::uint64_t used, std::uint64_t could) {
    return could ? double(used) / double(could) : 0.0;
  };
  return {{"remedy_tc_elastic_fraction", share(counts_.remedy_tc_elastic, counts_.pair_collisions)},
          {"remedy_min_rebound_fraction", share(counts_.remedy_min_rebound, counts_.pair_collisions)},
          {"remedy_horizontal_parting_fraction",
           share(counts_.remedy_horizontal_parting, counts_.pair_collisions)},
          {"remedy_rest_on_plate_fraction", share(counts_.remedy_rest_on_plate, counts_.plate_collisions)},
          {"initial_max_displacement_over_R", initial_max_displacement_ / R_}};
}

Measures EventDrivenBackend::law_parameters() const {
  return {{"restitution_pair", e_},
          {"restitution_wall", e_wall_},
          {"tangential_restitution_pair", beta_},  // -1: smooth
          {"tangential_restitution_wall", beta_wall_},
          {"tc_model_s", tc_},
          {"rest_speed_m_s", rest_speed_}};
}

}  // namespace shaker
