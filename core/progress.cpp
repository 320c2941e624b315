#include "core/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

#include "core/run_fields.hpp"

namespace shaker {

ProgressLine::ProgressLine(bool enabled, double cycle_seconds, double plain_every)
    : terminal_(isatty(STDERR_FILENO)), cycle_(cycle_seconds), plain_every_(plain_every) {
  enabled_ = enabled && (terminal_ || plain_every_ > 0);
  start_ = last_ = std::chrono::steady_clock::now();
}

void ProgressLine::update(double t, double t_end, double gamma, const Counters& counters) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (start_t_ < 0) {  // rates are measured from the first update, not from the construction before setup
    start_t_ = t, start_counters_ = counters, start_ = now;
    return;
  }
  if (std::chrono::duration<double>(now - last_).count() < (terminal_ ? 0.5 : plain_every_)) return;
  if (t <= start_t_) return;  // nothing to measure a rate over yet ("0 particle-steps/s  ETA 0 s")
  last_ = now;
  double wall = std::max(std::chrono::duration<double>(now - start_).count(), 1e-9);
  std::string rates;
  for (const WorkRate& rate : work_rates()) {
    const auto it = counters.find(rate.counter);
    const auto was = start_counters_.find(rate.counter);
    if (it == counters.end() || was == start_counters_.end()) continue;
    char text[64];
    std::snprintf(text, sizeof text, "  %.3g %s", (it->second - was->second) / wall, rate.unit);
    rates += text;
  }
  double sim_rate = (t - start_t_) / wall;
  double eta = sim_rate > 0 ? (t_end - t) / sim_rate : 0;
  if (terminal_)
    std::fprintf(stderr, "\r  t = %.4f s  cycle %.0f/%.0f  Gamma = %.3f%s  ETA %.0f s   ", t, t / cycle_,
                 t_end / cycle_, gamma, rates.c_str(), eta);
  else
    std::fprintf(stderr, "progress: cycle %.0f/%.0f  t = %.4f s  Gamma = %.3f%s  ETA %.0f s\n", t / cycle_,
                 t_end / cycle_, t, gamma, rates.c_str(), eta);
  std::fflush(stderr);
  printed_ = true;
}

void ProgressLine::finish() {
  if (printed_ && terminal_) std::fprintf(stderr, "\r%100s\r", "");
  printed_ = false;
}

}  // namespace shaker
