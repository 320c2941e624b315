#pragma once
// Progress on stderr unless --quiet: on a terminal one updating line; elsewhere (a batch job's log) a plain
// line every `plain_every` seconds (0: none), so that a long job is not a black box.
#include <chrono>
#include <string>

#include "core/backend.hpp"

namespace shaker {

class ProgressLine {
 public:
  ProgressLine(bool enabled, double cycle_seconds, double plain_every = 0);
  // t, t_end: simulated seconds; counters: the backend's so far (the rates of core/run_fields' work_rates).
  void update(double t, double t_end, double gamma, const Counters& counters);
  void finish();

 private:
  bool enabled_, terminal_;
  double cycle_, plain_every_;
  std::chrono::steady_clock::time_point start_, last_;
  double start_t_ = -1;
  Counters start_counters_;
  bool printed_ = false;
};

}  // namespace shaker
