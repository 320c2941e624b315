#pragma once
// Which spheres sit in which cell of the shared horizontal grid: a doubly linked list per cell, so a cell
// crossing is O(1). The visiting order (the 3x3 block in the grid's table order, each cell's list from its
// head) decides ties between equal event times, so every neighbour search goes through for_each_in.
#include <vector>

#include "core/cell_grid.hpp"

namespace shaker {

struct CellLists {
  std::vector<int> cell, head, next, prev;  // per sphere: its cell and its neighbours in that cell's list

  void reset(int spheres, int cells) {
    cell.assign(spheres, -1), next.assign(spheres, -1), prev.assign(spheres, -1);
    head.assign(cells, -1);
  }
  void link(int i, int c) {
    cell[i] = c;
    prev[i] = -1;
    next[i] = head[c];
    if (head[c] >= 0) prev[head[c]] = i;
    head[c] = i;
  }
  void unlink(int i) {
    int c = cell[i];
    if (prev[i] >= 0)
      next[prev[i]] = next[i];
    else
      head[c] = next[i];
    if (next[i] >= 0) prev[next[i]] = prev[i];
    cell[i] = -1;
  }
  // f(j) for every sphere j in cells[0 .. count), cell by cell, each cell's list from its head.
  template <class Cells, class F>
  void for_each_in(const Cells& cells, int count, F&& f) const {
    for (int k = 0; k < count; ++k)
      for (int j = head[cells[k]]; j >= 0; j = next[j]) f(j);
  }
  // f(j) for every sphere j in the 3x3 block of cells around sphere i's cell, i itself included.
  template <class F>
  void for_each_neighbour(const CellGrid& grid, int i, F&& f) const {
    int count;
    const auto& cells = grid.neighbour_table(cell[i], count);
    for_each_in(cells, count, f);
  }
};

}  // namespace shaker
