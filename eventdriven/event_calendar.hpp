#pragma once
// One pending event per particle in an indexed binary min-heap: O(log N) update of a particle's event, the
// earliest event at the top. Ties break on the particle index, so the order of events is deterministic.
// The calendar knows nothing of physics.
#include <vector>

#include "core/archive.hpp"

namespace shaker {

class EventCalendar {
 public:
  explicit EventCalendar(int n = 0) { reset(n); }
  void reset(int n) {
    time_.assign(n, 1e300);
    heap_.resize(n);
    slot_.resize(n);
    for (int i = 0; i < n; ++i) heap_[i] = i, slot_[i] = i;
  }
  int top() const { return heap_[0]; }
  double top_time() const { return time_[heap_[0]]; }
  double time_of(int particle) const { return time_[particle]; }
  void set(int particle, double t) {
    double old = time_[particle];
    time_[particle] = t;
    if (t < old)
      up(slot_[particle]);
    else
      down(slot_[particle]);
  }
  void save(ArchiveWriter& a) const {
    a.put("calendar.time", time_);
    a.put("calendar.heap", heap_);
    a.put("calendar.slot", slot_);
  }
  void load(ArchiveReader& a) {
    a.get("calendar.time", time_);
    a.get("calendar.heap", heap_);
    a.get("calendar.slot", slot_);
    if (heap_.size() != time_.size() || slot_.size() != time_.size() || !consistent())
      a.fail("event calendar is inconsistent");
  }
  // Heap order holds (for debug checks).
  bool consistent() const {
    for (size_t k = 1; k < heap_.size(); ++k)
      if (less(heap_[k], heap_[(k - 1) / 2])) return false;
    for (size_t k = 0; k < heap_.size(); ++k)
      if (heap_[k] < 0 || heap_[k] >= static_cast<int>(heap_.size()) ||
          slot_[heap_[k]] != static_cast<int>(k))
        return false;
    return true;
  }

 private:
  bool less(int a, int b) const { return time_[a] < time_[b] || (time_[a] == time_[b] && a < b); }
  void swap_slots(int i, int j) {
    std::swap(heap_[i], heap_[j]);
    slot_[heap_[i]] = i, slot_[heap_[j]] = j;
  }
  void up(int k) {
    while (k > 0) {
      int parent = (k - 1) / 2;
      if (!less(heap_[k], heap_[parent])) break;
      swap_slots(k, parent);
      k = parent;
    }
  }
  void down(int k) {
    const int n = static_cast<int>(heap_.size());
    for (;;) {
      int l = 2 * k + 1, r = l + 1, best = k;
      if (l < n && less(heap_[l], heap_[best])) best = l;
      if (r < n && less(heap_[r], heap_[best])) best = r;
      if (best == k) break;
      swap_slots(k, best);
      k = best;
    }
  }
  std::vector<double> time_;
  std::vector<int> heap_, slot_;
};

}  // namespace shaker
