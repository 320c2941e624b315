#pragma once
// One pending event per particle, earliest first; ties break on the particle index, so the order of events
// is deterministic. The calendar knows nothing of physics.
//
// A calendar queue: time is cut into buckets of equal width. The events of the current bucket sit in a
// small indexed binary heap; later buckets of the next revolution are unsorted linked lists in a ring, and
// events beyond the ring wait in one far list, sorted into the ring once a revolution. An event update is
// then O(1) unless it lands in the current bucket. Bucket numbers grow with time, so the order of events is
// exactly that of (time, index), whatever the width: the width only decides the speed, and it adapts to
// the measured event rate (about kTargetPerBucket events per bucket).
#include <cstdint>
#include <vector>

#include "core/archive.hpp"

namespace shaker {

class EventCalendar {
 public:
  explicit EventCalendar(int n = 0) { reset(n); }
  void reset(int n);
  // The particle with the earliest event, and that time (+inf, and any particle, when none is finite).
  int top() {
    settle();
    return near_.empty() ? 0 : near_[0].particle;
  }
  double top_time() {
    settle();
    return near_.empty() ? INFINITY_TIME : near_[0].time;
  }
  double time_of(int particle) const { return time_[particle]; }
  void set(int particle, double t);

  // The times alone define the order, so a checkpoint holds them and load rebuilds the rest.
  void save(ArchiveWriter& a) const { a.put("calendar.time", time_); }
  void load(ArchiveReader& a, double now);  // refuses times before now
  // Every particle is where its time belongs and the heap is in order (for debug checks).
  bool consistent() const;

 private:
  static constexpr double INFINITY_TIME = __builtin_inf();
  static constexpr int kTargetPerBucket = 4;
  enum class Where : std::uint8_t { none, near, ring, far };
  struct Key {
    double time;
    int particle;
    bool operator<(const Key& o) const { return time < o.time || (time == o.time && particle < o.particle); }
  };

  std::int64_t bucket_of(double t) const;
  void place(int p);
  void remove(int p);
  void link(int p, int& head);
  void unlink(int p, int& head);
  int& list_of(int p);
  void push_near(int p);
  void remove_near(int k);
  void up(int k);
  void down(int k);
  void settle();
  void refill_ring();
  void rebuild(double width);

  std::vector<double> time_;
  std::vector<Where> where_;
  std::vector<int> slot_;  // near: position in near_; ring: ring slot
  std::vector<int> next_, prev_;
  std::vector<Key> near_;
  std::vector<int> ring_head_;
  int far_head_ = -1;
  int ring_count_ = 0, far_count_ = 0, finite_count_ = 0;
  double origin_ = 0, width_ = 0;
  std::int64_t current_ = 0, far_from_ = 0;  // near holds buckets <= current_, the ring those < far_from_
  std::int64_t popped_ = 0;                  // events taken from the ring since the last refill
};

}  // namespace shaker
