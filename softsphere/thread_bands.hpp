#pragma once
// How several threads share the soft pair forces without changing a bit: thread t owns the spheres of a band
// of cell rows and the list's pairs generated from that band, and also visits the other bands' pairs that
// reach one of its spheres, those from before its own and those from after (the periodic wrap), so that every
// sphere sees its pairs in the list order. A pair straddling two bands is evaluated by both and counted by
// the band that generated it.
#include <vector>

#include "softsphere/verlet_list.hpp"

namespace shaker {

struct ThreadBand {
  int slot_begin = 0, slot_end = 0, pair_begin = 0, pair_end = 0;
  std::vector<int> before, after;  // pairs of other bands with a sphere here, before and after the own
};

// One band per thread, cut from a list built in cell-row order (list.row_pairs not empty).
void assign_thread_bands(const VerletList& list, int threads, std::vector<ThreadBand>& bands);

}  // namespace shaker
