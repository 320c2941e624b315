#pragma once
// One uniform horizontal grid over the periodic square (a monolayer needs no vertical cells), shared by the
// soft-sphere neighbour lists and the event-driven cell crossings. Binning is a counting sort: O(N).
#include <array>
#include <cmath>
#include <vector>

namespace shaker {

// Horizontal separation folded into (-L/2, L/2].
inline double minimum_image(double d, double box) {
  return d - box * std::round(d / box);
}
inline double wrap_periodic(double x, double box) {
  double w = x - box * std::floor(x / box);
  return w < box ? w : 0.0;  // floor rounding can give exactly box
}

class CellGrid {
 public:
  // Cells at least min_cell_size wide (>= the interaction range), at most max_cells_per_side per side.
  CellGrid(double box, double min_cell_size, int max_cells_per_side = 1 << 14);

  int cells_per_side() const { return n_; }
  int cell_count() const { return n_ * n_; }
  double cell_size() const { return size_; }
  double box() const { return box_; }
  int column_of(double x) const {
    int c = static_cast<int>(x * inv_size_);
    return c < 0 ? 0 : (c >= n_ ? n_ - 1 : c);
  }
  int cell_of(double x, double y) const { return column_of(y) * n_ + column_of(x); }
  int cell_at(int cx, int cy) const { return ((cy % n_ + n_) % n_) * n_ + (cx % n_ + n_) % n_; }
  // The distinct cells of the 3x3 block around `cell` (fewer than 9 when the grid is under 3 cells wide).
  int neighbour_cells(int cell, std::array<int, 9>& out) const;
  // The same, from a table built on first use (for callers that ask per event).
  const std::array<int, 9>& neighbour_table(int cell, int& count) const {
    if (table_.empty()) build_table();
    count = table_count_[cell];
    return table_[cell];
  }
  // f(j) for every particle j binned (by bin()) in the 3x3 block of cells around `cell`, cell
  // by cell in neighbour_cells' order and within a cell in the grid's order: the one neighbour
  // walk over binned particles.
  template <class F>
  void for_each_in_block(int cell, F&& f) const {
    int count;
    const std::array<int, 9>& cells = neighbour_table(cell, count);
    for (int k = 0; k < count; ++k)
      for (int p = start_[cells[k]]; p < start_[cells[k] + 1]; ++p) f(order_[p]);
  }

  // Bins wrapped positions; afterwards particles of cell c are order()[start(c) .. start(c+1)).
  void bin(const double* x, const double* y, int count);
  int start(int cell) const { return start_[cell]; }
  const std::vector<int>& order() const { return order_; }
  const std::vector<int>& cell_of_particle() const { return cell_of_particle_; }

 private:
  double box_, size_, inv_size_;
  int n_;
  void build_table() const;
  std::vector<int> start_, order_, cell_of_particle_, next_;
  mutable std::vector<std::array<int, 9>> table_;
  mutable std::vector<int> table_count_;
};

}  // namespace shaker
