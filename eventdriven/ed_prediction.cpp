// The event-driven backend's prediction (ed_backend.hpp): each sphere's next event over its block of cells,
// pairs exact or through the resting-flying window, the plate from its cache.
#include <algorithm>
#include <cmath>

#include "eventdriven/ed_backend.hpp"
#include "eventdriven/first_root.hpp"
#include "eventdriven/pair_prediction.hpp"
#include "eventdriven/plate_prediction.hpp"
#include "eventdriven/trajectory.hpp"

namespace shaker {

double EventDrivenBackend::plate_event(int i, Kind& kind, double band_entry) const {
  kind = Kind::none;
  if (!scene_.plate) return kInf;
  if (resting_[i]) {
    double t = drive_.next_departure(now_);
    if (t < kInf) kind = Kind::leave;
    return t;
  }
  double horizon = next_change_ < changes_.size() ? changes_[next_change_] : kInf;
  const FlightPlateGap gap{drive_, z_[i], vz_[i], t0_[i], g_, R_};
  double t = std::isnan(band_entry) ? next_plate_impact(gap, now_, plate_clear_until_[i], horizon, max_accel_)
                                    : next_plate_impact_from(gap, band_entry, horizon, max_accel_);
  if (t < kInf) kind = Kind::plate;
  return t;
}

void EventDrivenBackend::nearest_image_shift(double dx, double dy, double& sx, double& sy) const {
  const double half = 0.5 * box_;  // positions stay within a cell of [0, L): one image shift at most
  sx = dx > half ? -box_ : (dx < -half ? box_ : 0.0), sy = dy > half ? -box_ : (dy < -half ? box_ : 0.0);
}

bool EventDrivenBackend::mixed_pair_window(int i, const Here& here, int j, double& s_in,
                                           double& s_out) const {
  // Horizontal motion only: j's height (the plate's, if it rests) is not needed for the window.
  const double s = now_ - t0_[j];
  double dx = x_[j] + vx_[j] * s - here.x, dy = y_[j] + vy_[j] * s - here.y, sx, sy;
  nearest_image_shift(dx, dy, sx, sy);
  dx += sx, dy += sy;
  return horizontal_contact_window(dx, dy, vx_[j] - vx_[i], vy_[j] - vy_[i], 4 * R_ * R_, s_in, s_out);
}

double EventDrivenBackend::pair_event(int i, const Here& here, int j, double horizon) const {
  double xj, yj, zj, vzj, sx, sy;
  position_at(j, now_, xj, yj, zj, vzj);
  double dx = xj - here.x, dy = yj - here.y;
  nearest_image_shift(dx, dy, sx, sy);
  dx += sx, dy += sy;
  double dz = zj - here.z;
  double ux = vx_[j] - vx_[i], uy = vy_[j] - vy_[i], uz = vzj - here.vz;
  const double contact2 = 4 * R_ * R_;
  if (resting_[i] == resting_[j]) {
    // Both free (gravity cancels) or both on the plate (same vertical motion): relative motion is linear.
    double s = linear_contact_time(dx * dx + dy * dy + dz * dz, dx * ux + dy * uy + dz * uz,
                                   ux * ux + uy * uy + uz * uz, contact2);
    return now_ + s;
  }
  // One on the plate, one in flight: the vertical gap is a parabola against a cosine; search safely, and only
  // while they are horizontally within reach.
  double s_in, s_out;
  if (!horizontal_contact_window(dx, dy, ux, uy, contact2, s_in, s_out)) return kInf;
  double end = std::min({horizon, now_ + 0.25 * drive_.period(), now_ + s_out});
  if (end <= now_ + s_in) return kInf;
  double T = end - now_;
  double dv0 = std::sqrt(ux * ux + uy * uy + uz * uz), dr0 = std::sqrt(dx * dx + dy * dy + dz * dz);
  double a = max_accel_;
  double M = 2 * (dv0 + a * T) * (dv0 + a * T) + 2 * a * (dr0 + dv0 * T + 0.5 * a * T * T);
  auto gap = [&](double t, double& f, double& df) {
    double x1, y1, z1, w1, x2, y2, z2, w2;
    position_at(i, t, x1, y1, z1, w1);
    position_at(j, t, x2, y2, z2, w2);
    double rx = x2 - x1 + sx, ry = y2 - y1 + sy, rz = z2 - z1;
    f = rx * rx + ry * ry + rz * rz - contact2;
    df = 2 * (rx * ux + ry * uy + rz * (w2 - w1));
  };
  const double tol = 1e-9 * contact2;
  double f, df;
  double start = now_ + s_in;
  gap(start, f, df);
  if (f <= tol) {
    if (df < 0) return start;
    start += (df + 1e-300) / M;
    gap(start, f, df);
  }
  RootSearch r = first_root_from(gap, start, f, df, end, M, tol);
  return r.found ? r.time : kInf;
}

template <class Cells, class BeforeMixed>
void EventDrivenBackend::search_pairs(int i, const Here& here, const Cells& cells, int count, double& best,
                                      Pending& event, BeforeMixed&& before_mixed) {
  // A mixed pair needs the search horizon only while it could still touch beyond it.
  bool mixed = false, beyond_horizon = false;
  const double cap = now_ + 0.25 * drive_.period();
  cells_.for_each_in(cells, count, [&](int j) {
    if (j == i) return;
    if (resting_[i] != resting_[j]) {
      double s_in, s_out;
      if (mixed_pair_window(i, here, j, s_in, s_out)) mixed = true, beyond_horizon |= now_ + s_out > cap;
      return;
    }
    double t = pair_event(i, here, j, best);
    if (t < best) best = t, event = {Kind::pair, 0, j, collisions_[j]};
  });
  before_mixed();
  if (!mixed) return;
  if (beyond_horizon && best > cap) best = cap, event = {Kind::search_horizon, 0, -1, 0};
  cells_.for_each_in(cells, count, [&](int j) {
    if (j == i || resting_[i] == resting_[j]) return;
    double t = pair_event(i, here, j, best);
    if (t < best) best = t, event = {Kind::pair, 0, j, collisions_[j]};
  });
}

void EventDrivenBackend::schedule(int i, const Here& here) {
  // Cell crossings: the cell index is authoritative, positions are kept in that cell's frame.
  double best = physical_time_[i];
  Pending event = physical_[i];
  const int n = grid_.cells_per_side();
  if (n > 1) {
    const double cs = grid_.cell_size();
    const int cx = cells_.cell[i] % n, cy = cells_.cell[i] / n;
    auto consider = [&](double v, double pos, int c, std::int8_t plus, std::int8_t minus) {
      if (v > 0) {
        double t = now_ + std::max(0.0, ((c + 1) * cs - pos) / v);
        if (t < best) best = t, event = {Kind::cell, plus, -1, 0};
      } else if (v < 0) {
        double t = now_ + std::max(0.0, (c * cs - pos) / v);
        if (t < best) best = t, event = {Kind::cell, minus, -1, 0};
      }
    };
    consider(vx_[i], here.x, cx, 0, 1);
    consider(vy_[i], here.y, cy, 2, 3);
  }
  pending_[i] = event;
  calendar_.set(i, best);
}

void EventDrivenBackend::predict(int i) {
  Here here;
  position_at(i, now_, here.x, here.y, here.z, here.vz);
  // The plate event depends only on the sphere's own trajectory: a cell crossing or a stale partner does not
  // change it, so it is kept per trajectory (collisions_) and drive segment. A flight's impact is searched
  // only when it could come first: until then the cache holds the time the flight comes down to the plate's
  // largest height, a lower bound (Kind::plate_not_before).
  double band_entry_now = NAN;  // the bound when computed at now_ (the impact search then starts from it)
  if (plate_cache_count_[i] != collisions_[i] || plate_cache_epoch_[i] != next_change_ ||
      plate_cache_time_[i] < now_) {
    if (scene_.plate && !resting_[i]) {
      band_entry_now = plate_cache_time_[i] =
          plate_band_entry({drive_, z_[i], vz_[i], t0_[i], g_, R_}, now_, plate_clear_until_[i], max_accel_);
      plate_cache_kind_[i] = Kind::plate_not_before;
    } else {
      Kind kind;
      plate_cache_time_[i] = plate_event(i, kind);
      plate_cache_kind_[i] = kind;
    }
    plate_cache_count_[i] = collisions_[i];
    plate_cache_epoch_[i] = next_change_;
  }
  double best = kInf;
  Pending event;
  if (plate_cache_kind_[i] != Kind::plate_not_before && plate_cache_time_[i] < best)
    best = plate_cache_time_[i], event = {plate_cache_kind_[i], 0, -1, 0};
  int count;
  const auto& cells = grid_.neighbour_table(cells_.cell[i], count);
  // The impact is searched after the exact pairs (which need no horizon) and before the mixed pairs (whose
  // search stops at the best so far, which must then include the plate).
  search_pairs(i, here, cells, count, best, event, [&] {
    if (plate_cache_kind_[i] != Kind::plate_not_before || plate_cache_time_[i] >= best) return;
    Kind kind;
    plate_cache_time_[i] = plate_event(i, kind, band_entry_now);
    plate_cache_kind_[i] = kind;
    if (plate_cache_time_[i] < best) best = plate_cache_time_[i], event = {kind, 0, -1, 0};
  });
  physical_[i] = event, physical_time_[i] = best;
  schedule(i, here);
}

void EventDrivenBackend::predict_after_crossing(int i, int direction) {
  const Pending& kept = physical_[i];
  if (kept.kind == Kind::pair && collisions_[kept.partner] != kept.partner_count) return predict(i);
  Here here;
  position_at(i, now_, here.x, here.y, here.z, here.vz);
  // The row or column of three cells that the crossing brought into the block.
  const int n = grid_.cells_per_side(), cx = cells_.cell[i] % n, cy = cells_.cell[i] / n;
  std::array<int, 3> cells;
  for (int k = -1; k <= 1; ++k)
    cells[k + 1] = direction < 2 ? grid_.cell_at(cx + (direction == 0 ? 1 : -1), cy + k)
                                 : grid_.cell_at(cx + k, cy + (direction == 2 ? 1 : -1));
  double best = physical_time_[i];
  Pending event = kept;
  // A plate bound above the kept minimum stays above the new one.
  search_pairs(i, here, cells, 3, best, event, [] {});
  physical_[i] = event, physical_time_[i] = best;
  schedule(i, here);
}

void EventDrivenBackend::predict_all() {
  for (int i = 0; i < n_; ++i) predict(i);
}

}  // namespace shaker
