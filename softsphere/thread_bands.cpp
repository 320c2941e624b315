#include "softsphere/thread_bands.hpp"

#include <exception>

namespace shaker {

void assign_thread_bands(const VerletList& list, int threads, std::vector<ThreadBand>& bands) {
  const int rows = static_cast<int>(list.row_pairs.size()) - 1;
  bands.resize(threads);
  std::exception_ptr failure;  // kept and thrown after the region, which an exception may not leave
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    try {
      ThreadBand& band = bands[t];
      const int row_lo = rows * t / threads, row_hi = rows * (t + 1) / threads;
      band.slot_begin = list.row_slots[row_lo], band.slot_end = list.row_slots[row_hi];
      band.pair_begin = list.row_pairs[row_lo], band.pair_end = list.row_pairs[row_hi];
      band.before.clear(), band.after.clear();
      auto mine = [&](int slot) { return slot >= band.slot_begin && slot < band.slot_end; };
      const int pairs = list.size();
      for (int p = 0; p < band.pair_begin; ++p)
        if (mine(list.pair_i[p]) || mine(list.pair_j[p])) band.before.push_back(p);
      for (int p = band.pair_end; p < pairs; ++p)
        if (mine(list.pair_i[p]) || mine(list.pair_j[p])) band.after.push_back(p);
    } catch (...) {
#pragma omp critical(shaker_band_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace shaker
