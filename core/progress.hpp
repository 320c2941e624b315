#pragma once
// One updating progress line on stderr, only when stderr is a terminal and not --quiet.
#include <chrono>
#include <string>

#include "core/backend.hpp"

namespace shaker {

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled, double cycle_seconds);
  // t, t_end: simulated seconds; counters: the backend's so far (the rates of core/run_fields' work_rates).
  void update(double t, double t_end, double gamma, const Counters& counters);
  void finish();

 private:
  bool enabled_;
  double cycle_;
  std::chrono::steady_clock::time_point start_, last_;
  double start_t_ = -1;
  Counters start_counters_;
  bool printed_ = false;
};

}  // namespace shaker
