#pragma once
// Memory checked before a run allocates: a scene that cannot fit is refused up front (exit 2) with the
// estimate and what is available, instead of dying in an allocation hours in, or inside a parallel region.
#include <string>

namespace shaker {

struct MemoryAvailable {
  double bytes;        // the smallest of the limits below that is set
  std::string source;  // which: "MemAvailable", "ulimit -v", "ulimit -d" or "cgroup memory.max"
};
// The free memory (/proc/meminfo MemAvailable), the process limits (RLIMIT_AS, RLIMIT_DATA) and the cgroup's
// (v2 memory.max less memory.current): the smallest. Infinite when none can be read.
MemoryAvailable available_memory();

// Throws InputError when `needed_bytes` exceeds what is available; `what` names the work ("run", "4 sweeps
// at a time").
void refuse_unless_memory_fits(double needed_bytes, const std::string& what);

}  // namespace shaker
