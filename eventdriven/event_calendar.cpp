#include "eventdriven/event_calendar.hpp"

#include <algorithm>
#include <cmath>

namespace shaker {

void EventCalendar::reset(int n) {
  time_.assign(n, INFINITY_TIME);
  where_.assign(n, Where::none);
  slot_.assign(n, -1);
  next_.assign(n, -1), prev_.assign(n, -1);
  near_.clear();
  near_.reserve(n);
  int ring = 16;
  while (ring < n) ring *= 2;
  ring_head_.assign(ring, -1);
  far_head_ = -1;
  ring_count_ = far_count_ = finite_count_ = 0;
  origin_ = 0, width_ = 0;
  current_ = 0, far_from_ = ring;
  popped_ = 0;
}

std::int64_t EventCalendar::bucket_of(double t) const {
  // Monotone in t (correctly rounded subtraction and division), which is all the order needs.
  const double b = std::floor((t - origin_) / width_);
  if (b >= 4e18) return std::int64_t(4e18);
  if (b <= -4e18) return -std::int64_t(4e18);
  return static_cast<std::int64_t>(b);
}

void EventCalendar::link(int p, int& head) {
  prev_[p] = -1;
  next_[p] = head;
  if (head >= 0) prev_[head] = p;
  head = p;
}

void EventCalendar::unlink(int p, int& head) {
  if (prev_[p] >= 0)
    next_[prev_[p]] = next_[p];
  else
    head = next_[p];
  if (next_[p] >= 0) prev_[next_[p]] = prev_[p];
}

void EventCalendar::up(int k) {
  const Key key = near_[k];
  while (k > 0) {
    const int parent = (k - 1) / 2;
    if (!(key < near_[parent])) break;
    near_[k] = near_[parent], slot_[near_[k].particle] = k;
    k = parent;
  }
  near_[k] = key, slot_[key.particle] = k;
}

void EventCalendar::down(int k) {
  const int n = static_cast<int>(near_.size());
  const Key key = near_[k];
  for (;;) {
    int child = 2 * k + 1;
    if (child >= n) break;
    if (child + 1 < n && near_[child + 1] < near_[child]) ++child;
    if (!(near_[child] < key)) break;
    near_[k] = near_[child], slot_[near_[k].particle] = k;
    k = child;
  }
  near_[k] = key, slot_[key.particle] = k;
}

void EventCalendar::push_near(int p) {
  where_[p] = Where::near;
  near_.push_back({time_[p], p});
  up(static_cast<int>(near_.size()) - 1);
}

void EventCalendar::remove_near(int k) {
  const Key last = near_.back();
  near_.pop_back();
  if (k == static_cast<int>(near_.size())) return;
  const Key gone = near_[k];
  near_[k] = last, slot_[last.particle] = k;
  if (last < gone)
    up(k);
  else
    down(k);
}

void EventCalendar::place(int p) {
  const double t = time_[p];
  if (!(t < INFINITY_TIME)) {
    where_[p] = Where::none;
    return;
  }
  ++finite_count_;
  if (width_ ==
      0) {  // no scale yet: the first events are sorted exactly, the width comes at the first settle
    push_near(p);
    return;
  }
  const std::int64_t b = bucket_of(t);
  if (b <= current_) {
    push_near(p);
  } else if (b < far_from_) {
    const int s = static_cast<int>(b & (static_cast<std::int64_t>(ring_head_.size()) - 1));
    where_[p] = Where::ring, slot_[p] = s;
    link(p, ring_head_[s]);
    ++ring_count_;
  } else {
    where_[p] = Where::far;
    link(p, far_head_);
    ++far_count_;
  }
}

void EventCalendar::remove(int p) {
  switch (where_[p]) {
    case Where::none:
      return;
    case Where::near:
      remove_near(slot_[p]);
      break;
    case Where::ring:
      unlink(p, ring_head_[slot_[p]]);
      --ring_count_;
      break;
    case Where::far:
      unlink(p, far_head_);
      --far_count_;
      break;
  }
  where_[p] = Where::none;
  --finite_count_;
}

void EventCalendar::set(int particle, double t) {
  if (where_[particle] == Where::near && width_ > 0 && t < INFINITY_TIME && bucket_of(t) <= current_) {
    // Stays in the current bucket: move it within the heap.
    const int k = slot_[particle];
    const double old = time_[particle];
    time_[particle] = t, near_[k].time = t;
    if (t < old)
      up(k);
    else
      down(k);
    return;
  }
  remove(particle);
  time_[particle] = t;
  place(particle);
}

void EventCalendar::rebuild(double width) {
  // Every finite event placed afresh on buckets of the new width, starting at the earliest (no allocation).
  double earliest = INFINITY_TIME;
  for (double t : time_) earliest = std::min(earliest, t);
  std::fill(where_.begin(), where_.end(), Where::none);
  std::fill(ring_head_.begin(), ring_head_.end(), -1);
  near_.clear();
  far_head_ = -1;
  ring_count_ = far_count_ = finite_count_ = 0;
  origin_ = earliest < INFINITY_TIME ? earliest : 0;
  width_ = width;
  current_ = 0, far_from_ = static_cast<std::int64_t>(ring_head_.size());
  popped_ = 0;
  for (int p = 0; p < static_cast<int>(time_.size()); ++p) place(p);
}

void EventCalendar::refill_ring() {
  // A revolution is done: the far events of the next one move into the ring. Here the width is judged by
  // the events that passed through the buckets of the revolution just finished.
  const std::int64_t ring = static_cast<std::int64_t>(ring_head_.size());
  const double per_bucket = double(popped_) / double(ring);
  if (finite_count_ > 64 && (per_bucket < 0.25 * kTargetPerBucket || per_bucket > 4.0 * kTargetPerBucket)) {
    const double width = width_ * kTargetPerBucket / std::max(per_bucket, 1.0 / double(ring));
    if (width > 0 && std::isfinite(width)) return rebuild(width);
  }
  popped_ = 0;
  far_from_ = current_ + ring;
  int p = far_head_;
  far_head_ = -1, far_count_ = 0;
  while (p >= 0) {
    const int next = next_[p];
    --finite_count_;  // place() counts it again
    place(p);
    p = next;
  }
}

void EventCalendar::settle() {
  // Brings the earliest event into the heap: advance through the ring while the current bucket is empty.
  if (width_ == 0) {
    // Until there are enough events to measure a rate, one heap; then buckets that hold about
    // kTargetPerBucket of them, judged by the median wait (a sphere's mean wait is N / rate).
    if (finite_count_ <= 64) return;
    std::vector<double> waits;
    double earliest = near_[0].time;
    for (const Key& k : near_) waits.push_back(k.time - earliest);
    std::nth_element(waits.begin(), waits.begin() + waits.size() / 2, waits.end());
    const double width = 2 * waits[waits.size() / 2] * kTargetPerBucket / double(waits.size());
    if (!(width > 0) || !std::isfinite(width)) return;
    rebuild(width);
  }
  if (!near_.empty() || finite_count_ == 0) return;
  const std::int64_t mask = static_cast<std::int64_t>(ring_head_.size()) - 1;
  while (near_.empty()) {
    if (ring_count_ == 0 && far_count_ > 0) {
      // Nothing in this revolution: jump to the revolution of the earliest far event.
      double earliest = INFINITY_TIME;
      for (int p = far_head_; p >= 0; p = next_[p]) earliest = std::min(earliest, time_[p]);
      current_ = std::max(current_, bucket_of(earliest) - 1);
      refill_ring();
      if (!near_.empty()) break;
    }
    ++current_;
    if (current_ >= far_from_) {
      refill_ring();
      if (!near_.empty()) break;
    }
    int& head = ring_head_[static_cast<int>(current_ & mask)];
    for (int p = head; p >= 0;) {
      const int next = next_[p];
      --ring_count_;
      push_near(p);
      ++popped_;
      p = next;
    }
    head = -1;
  }
  if (near_.size() > 16u * kTargetPerBucket && finite_count_ > 64) {
    // Far too many in one bucket: narrower buckets, unless they share one time (then no width helps).
    double latest = near_[0].time;
    for (const Key& k : near_) latest = std::max(latest, k.time);
    const double width = (latest - near_[0].time) * kTargetPerBucket / double(near_.size());
    if (width > 0 && width < 0.5 * width_) {
      rebuild(width);
      settle();
    }
  }
}

void EventCalendar::load(ArchiveReader& a, double now) {
  std::vector<double> times;
  a.get("calendar.time", times);
  if (times.size() != time_.size()) a.fail("event calendar has the wrong length");
  // Every pending event lies after the checkpoint's time; a time past 10^7 s (the longest run a state file
  // allows) could not be bucketed.
  for (double t : times)
    if (!(t >= now && (t == INFINITY || t < now + 1e7)))
      a.fail("event calendar holds a time that is not a time after the checkpoint's");
  const int n = static_cast<int>(times.size());
  reset(n);
  time_ = times;
  for (int p = 0; p < n; ++p) place(p);
}

bool EventCalendar::consistent() const {
  const int n = static_cast<int>(time_.size());
  const std::int64_t mask = static_cast<std::int64_t>(ring_head_.size()) - 1;
  int finite = 0, ring = 0, far = 0;
  for (int p = 0; p < n; ++p) {
    const double t = time_[p];
    if (!(t < INFINITY_TIME)) {
      if (where_[p] != Where::none) return false;
      continue;
    }
    ++finite;
    const std::int64_t b = width_ > 0 ? bucket_of(t) : current_;
    switch (where_[p]) {
      case Where::none:
        return false;
      case Where::near:
        if (b > current_ || slot_[p] < 0 || slot_[p] >= static_cast<int>(near_.size()) ||
            near_[slot_[p]].particle != p || near_[slot_[p]].time != t)
          return false;
        break;
      case Where::ring:
        if (b <= current_ || b >= far_from_ || slot_[p] != static_cast<int>(b & mask)) return false;
        ++ring;
        break;
      case Where::far:
        if (b < far_from_) return false;
        ++far;
        break;
    }
  }
  for (size_t k = 1; k < near_.size(); ++k)
    if (near_[k] < near_[(k - 1) / 2]) return false;
  return finite == finite_count_ && ring == ring_count_ && far == far_count_ &&
         static_cast<int>(near_.size()) + ring + far == finite;
}

}  // namespace shaker
