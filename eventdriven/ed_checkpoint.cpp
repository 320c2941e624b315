// The event-driven backend's checkpoint: every sphere's local time and trajectory, the cell lists in their
// order, the pending and physical events, the calendar heap, the plate-event caches and the counters, bit for
// bit, each field tagged and checked on load.
#include <cmath>
#include <string>
#include <vector>

#include "core/archive.hpp"
#include "eventdriven/ed_backend.hpp"

namespace shaker {

// The per-sphere arrays of doubles, in the checkpoint's order: one list for save and load.
auto EventDrivenBackend::archived_arrays() -> const std::vector<std::pair<const char*, SphereArray>>& {
  using B = EventDrivenBackend;
  static const std::vector<std::pair<const char*, SphereArray>> arrays = {
      {"ed.t0", &B::t0_},
      {"ed.x", &B::x_},
      {"ed.y", &B::y_},
      {"ed.z", &B::z_},
      {"ed.vx", &B::vx_},
      {"ed.vy", &B::vy_},
      {"ed.vz", &B::vz_},
      {"ed.wx", &B::wx_},
      {"ed.wy", &B::wy_},
      {"ed.wz", &B::wz_},
      {"ed.last_collision", &B::last_collision_},
      {"ed.plate_clear", &B::plate_clear_until_},
      {"ed.vz2_integral", &B::vz2_integral_},
      {"ed.plate_cache_time", &B::plate_cache_time_},
      {"ed.int_h2", &B::int_horizontal_},
      {"ed.int_h4", &B::int_fourth_},
      {"ed.int_rest_time", &B::int_rest_time_},
      {"ed.int_flight_vz2", &B::int_flight_vz2_},
  };
  return arrays;
}

void EventDrivenBackend::save(ArchiveWriter& a) const {
  a.put("ed.n", n_);
  a.put("ed.now", now_);
  for (const auto& [tag, array] : archived_arrays()) a.put(tag, this->*array);
  a.put("ed.resting", resting_);
  a.put("ed.count", collisions_);
  a.put("ed.cell", cells_.cell);
  a.put("ed.head", cells_.head);
  a.put("ed.next", cells_.next);
  a.put("ed.prev", cells_.prev);
  a.put("ed.pending", pending_);
  a.put("ed.physical", physical_);
  a.put("ed.physical_time", physical_time_);
  a.put("ed.plate_cache_kind", plate_cache_kind_);
  a.put("ed.plate_cache_count", plate_cache_count_);
  a.put("ed.plate_cache_epoch", plate_cache_epoch_);
  a.put("ed.next_change", next_change_);
  calendar_.save(a);
  std::vector<std::uint64_t> counts;
  for (const auto& [name, field] : EventCounts::fields) counts.push_back(counts_.*field);
  counts.push_back(rate_events_);
  a.put("ed.counters", counts);
  a.put("ed.energy", energy_.values());
  a.put("ed.rate_time", rate_time_);
  a.put("ed.recent", recent_);
}

void EventDrivenBackend::load(ArchiveReader& a) {
  int n = 0;
  a.get("ed.n", n);
  if (n != n_) a.fail("sphere count differs from the scene's");
  a.get("ed.now", now_);
  for (const auto& [tag, array] : archived_arrays()) {
    std::vector<double>& v = this->*array;
    a.get(tag, v);
    if (static_cast<int>(v.size()) != n_) a.fail(std::string(tag) + " has the wrong length");
  }
  a.get("ed.resting", resting_);
  a.get("ed.count", collisions_);
  a.get("ed.cell", cells_.cell);
  a.get("ed.head", cells_.head);
  a.get("ed.next", cells_.next);
  a.get("ed.prev", cells_.prev);
  a.get("ed.pending", pending_);
  a.get("ed.physical", physical_);
  a.get("ed.physical_time", physical_time_);
  a.get("ed.plate_cache_kind", plate_cache_kind_);
  a.get("ed.plate_cache_count", plate_cache_count_);
  a.get("ed.plate_cache_epoch", plate_cache_epoch_);
  a.get("ed.next_change", next_change_);
  const size_t N = n_;
  const CellLists& l = cells_;
  if (resting_.size() != N || collisions_.size() != N || l.cell.size() != N || l.next.size() != N ||
      l.prev.size() != N || pending_.size() != N || physical_.size() != N || physical_time_.size() != N ||
      plate_cache_kind_.size() != N || plate_cache_count_.size() != N || plate_cache_epoch_.size() != N ||
      l.head.size() != static_cast<size_t>(grid_.cell_count()) || next_change_ > changes_.size())
    a.fail("event-driven fields disagree with the scene");
  for (int i = 0; i < n_; ++i)
    if (l.cell[i] < 0 || l.cell[i] >= grid_.cell_count() || l.next[i] < -1 || l.next[i] >= n_ ||
        l.prev[i] < -1 || l.prev[i] >= n_ || pending_[i].partner < -1 || pending_[i].partner >= n_ ||
        physical_[i].partner < -1 || physical_[i].partner >= n_)
      a.fail("event-driven indices out of range");
  calendar_.load(a, now_);
  std::vector<std::uint64_t> c;
  a.get("ed.counters", c);
  if (c.size() != EventCounts::fields.size() + 1) a.fail("counter field has the wrong length");
  for (size_t k = 0; k < EventCounts::fields.size(); ++k) counts_.*EventCounts::fields[k].second = c[k];
  rate_events_ = c.back();
  std::vector<double> e;
  a.get("ed.energy", e);
  if (e.size() != 5) a.fail("energy ledger has the wrong length");
  energy_ = {e[0], e[1], e[2], e[3], e[4]};
  a.get("ed.rate_time", rate_time_);
  a.get("ed.recent", recent_);
  check_loaded(a);
  sync_time_ = -1, spins_synced_ = false;
}

void EventDrivenBackend::check_loaded(ArchiveReader& a) const {
  // A checkpoint's hash catches damage on disk; these catch a file that hashes right but holds what no run
  // writes, before the event loop follows an index out of its arrays or round a list forever.
  if (!std::isfinite(now_)) a.fail("event-driven time is not finite");
  for (int i = 0; i < n_; ++i) {
    const double values[] = {x_[i], y_[i], z_[i], vx_[i], vy_[i], vz_[i], wx_[i], wy_[i], wz_[i]};
    for (double v : values)
      if (!std::isfinite(v))
        a.fail("sphere " + std::to_string(i) + " has a position or velocity that is not finite");
    if (!(t0_[i] <= now_ && t0_[i] > now_ - 1e7))
      a.fail("sphere " + std::to_string(i) + " has a bad local time");
    if (resting_[i] > 1) a.fail("sphere " + std::to_string(i) + " is neither resting nor flying");
    auto kind_ok = [](Kind k) { return k <= Kind::search_horizon; };
    const Pending& p = pending_[i];
    if (!kind_ok(p.kind) || p.direction < 0 || p.direction > 3 || (p.kind == Kind::pair && p.partner < 0))
      a.fail("sphere " + std::to_string(i) + " has a pending event no run writes");
    const Pending& q = physical_[i];
    if (!kind_ok(q.kind) || q.kind == Kind::cell || (q.kind == Kind::pair && q.partner < 0))
      a.fail("sphere " + std::to_string(i) + " has a physical event no run writes");
    if (plate_cache_kind_[i] > Kind::plate_not_before)
      a.fail("sphere " + std::to_string(i) + " has a plate cache no run writes");
  }
  // The cell lists: every sphere exactly once, in the cell it names, linked both ways.
  const CellLists& l = cells_;
  int listed = 0;
  for (int c = 0; c < grid_.cell_count(); ++c) {
    int previous = -1;
    for (int j = l.head[c]; j != -1; previous = j, j = l.next[j]) {
      if (j < 0 || j >= n_ || l.cell[j] != c || l.prev[j] != previous || ++listed > n_)
        a.fail("event-driven cell lists are inconsistent");
    }
  }
  if (listed != n_) a.fail("event-driven cell lists do not hold every sphere once");
  for (const auto& r : recent_)
    if (r.kind < 0 || r.kind > static_cast<int>(Kind::search_horizon) || r.particle < 0 || r.particle >= n_ ||
        r.partner < -1 || r.partner >= n_)
      a.fail("event-driven recent events out of range");
}

}  // namespace shaker
