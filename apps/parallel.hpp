#pragma once
// Independent units of work (seeds, scene variants) on a fixed number of threads. A unit that throws is
// reported with its label and does not stop the others.
#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace shaker {

struct ThreadTask {
  std::string label;
  std::function<void()> work;
  std::string error;  // empty when it succeeded
};

inline void run_on_threads(std::vector<ThreadTask>& tasks, int jobs) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t k; (k = next++) < tasks.size();) {
      try {
        tasks[k].work();
      } catch (const std::exception& e) {
        tasks[k].error = e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, jobs); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

inline int default_jobs() {
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace shaker
