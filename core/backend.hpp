#pragma once
// The smallest interface both dynamics backends implement. Drivers (run, sweep, compare) only see this.
#include <cstdint>
#include <map>
#include <string>

#include "core/archive.hpp"
#include "core/error.hpp"
#include "core/state.hpp"
#include "core/time_averages.hpp"

namespace shaker {

// Work done so far, whole numbers: steps, events by kind, remedies fired, list rebuilds...
using Counters = std::map<std::string, std::uint64_t>;
// Numbers that are no counts: diagnostics (each remedy's share, the deepest overlap) and the collision law
// the backend resolved (restitutions, the TC window, dt), each named with its unit or ratio.
using Measures = std::map<std::string, double>;

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Advances the dynamics exactly to simulated time t >= time().
  virtual void advance_to(double t) = 0;
  virtual double time() const = 0;
  // Positions and velocities synchronised at time().
  virtual const State& state() = 0;
  // The exact time integrals since construction, at time() (core/time_averages.hpp).
  virtual KineticIntegrals kinetic_integrals() const = 0;
  // The grid of times the backend can stop at without changing its trajectory (its step), 0 for any time.
  virtual double stop_grid() const { return 0; }
  virtual Counters counters() const = 0;
  virtual Measures diagnostics() const { return {}; }
  virtual Measures law_parameters() const { return {}; }
  // The main work counter ("steps" or "events"), for progress lines and benchmarks.
  virtual std::string work_unit() const = 0;
  // Everything that affects the future (including list orders and counters), bit for bit; load() follows
  // construction from the same scene and replaces all of it, so a resumed run continues identically.
  virtual void save(ArchiveWriter& archive) const = 0;
  virtual void load(ArchiveReader& archive) = 0;
  // Threads for this one run; a backend that can share a run overrides this (any count must give the same
  // numbers). The default runs serially and refuses more than one thread.
  virtual void set_threads(int threads) {
    check_thread_count(threads);
    if (threads > 1)
      throw InputError("--threads " + std::to_string(threads) + ": the " + name() +
                       " backend runs serially (run many of them: shaker sweep --seeds, --jobs, mpirun)");
  }

 protected:
  static void check_thread_count(int threads) {
    if (threads < 1 || threads > 1024)
      throw InputError("--threads " + std::to_string(threads) + ": allowed range [1, 1024]");
  }
};

}  // namespace shaker
