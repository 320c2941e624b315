#include "core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace shaker {

ProgressLine::ProgressLine(bool enabled, double cycle_seconds, std::string unit)
    : enabled_(enabled && isatty(STDERR_FILENO)), cycle_(cycle_seconds), unit_(std::move(unit)) {
  start_ = last_ = std::chrono::steady_clock::now();
}

void ProgressLine::update(double t, double t_end, double gamma, double work) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (start_t_ < 0) start_t_ = t, start_work_ = work;
  if (std::chrono::duration<double>(now - last_).count() < 0.5) return;
  last_ = now;
  double wall = std::chrono::duration<double>(now - start_).count();
  double rate = (work - start_work_) / std::max(wall, 1e-9);
  double sim_rate = (t - start_t_) / std::max(wall, 1e-9);
  double eta = sim_rate > 0 ? (t_end - t) / sim_rate : 0;
  std::fprintf(stderr, "\r  t = %.4f s  cycle %.0f/%.0f  Gamma = %.3f  %.3g %s/s  ETA %.0f s   ", t,
               t / cycle_, t_end / cycle_, gamma, rate, unit_.c_str(), eta);
  std::fflush(stderr);
  printed_ = true;
}

void ProgressLine::finish() {
  if (printed_) std::fprintf(stderr, "\r%100s\r", "");
  printed_ = false;
}

}  // namespace shaker
