#include "core/memory_budget.hpp"

#include <sys/resource.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace shaker {

namespace {
double read_number(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max") return INFINITY;
  try {
    return std::stod(word);
  } catch (const std::exception&) {
    return INFINITY;
  }
}
}  // namespace

MemoryAvailable available_memory() {
  MemoryAvailable best{INFINITY, ""};
  auto consider = [&](double bytes, const char* source) {
    if (bytes < best.bytes) best = {bytes, source};
  };
  {
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    double kib = 0;
    std::string unit;
    while (meminfo >> key >> kib >> unit)
      if (key == "MemAvailable:") consider(kib * 1024, "MemAvailable");
  }
  for (auto [resource, name] : {std::pair{RLIMIT_AS, "ulimit -v"}, std::pair{RLIMIT_DATA, "ulimit -d"}}) {
    rlimit limit{};
    if (getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
      consider(static_cast<double>(limit.rlim_cur), name);
  }
  const double cgroup_max = read_number("/sys/fs/cgroup/memory.max");
  if (std::isfinite(cgroup_max)) {
    const double current = read_number("/sys/fs/cgroup/memory.current");
    consider(cgroup_max - (std::isfinite(current) ? current : 0.0), "cgroup memory.max");
  }
  return best;
}

void refuse_unless_memory_fits(double needed_bytes, const std::string& what) {
  const MemoryAvailable free = available_memory();
  if (needed_bytes <= free.bytes) return;
  std::ostringstream msg;
  msg.precision(3);
  msg << what << " needs about " << needed_bytes / (1 << 30) << " GiB, more than the "
      << free.bytes / (1 << 30) << " GiB available (" << free.source
      << "); lower N or the averaged cycles (every averaged sample is kept), or run where more memory is "
         "free";
  throw InputError(msg.str());
}

}  // namespace shaker
