#pragma once
// One updating progress line on stderr, only when stderr is a terminal and not --quiet.
#include <chrono>
#include <string>

namespace shaker {

class ProgressLine {
 public:
  ProgressLine(bool enabled, double cycle_seconds, std::string unit);
  // t, t_end: simulated seconds; work: steps or events done so far.
  void update(double t, double t_end, double gamma, double work);
  void finish();

 private:
  bool enabled_;
  double cycle_;
  std::string unit_;
  std::chrono::steady_clock::time_point start_, last_;
  double start_t_ = -1, start_work_ = 0;
  bool printed_ = false;
};

}  // namespace shaker
