#include "core/cell_grid.hpp"

#include <algorithm>

namespace shaker {

CellGrid::CellGrid(double box, double min_cell_size, int max_cells_per_side) : box_(box) {
  n_ = std::max(1, std::min(max_cells_per_side, static_cast<int>(std::floor(box / min_cell_size))));
  size_ = box / n_;
  inv_size_ = 1.0 / size_;
  start_.assign(cell_count() + 1, 0);
}

int CellGrid::neighbour_cells(int cell, std::array<int, 9>& out) const {
  int cx = cell % n_, cy = cell / n_, count = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      int c = cell_at(cx + dx, cy + dy);
      if (std::find(out.begin(), out.begin() + count, c) == out.begin() + count) out[count++] = c;
    }
  return count;
}

void CellGrid::build_table() const {
  table_.resize(cell_count());
  table_count_.resize(cell_count());
  for (int c = 0; c < cell_count(); ++c) table_count_[c] = neighbour_cells(c, table_[c]);
}

void CellGrid::bin(const double* x, const double* y, int count) {
  cell_of_particle_.resize(count);
  order_.resize(count);
  std::fill(start_.begin(), start_.end(), 0);
  for (int i = 0; i < count; ++i) {
    int c = cell_of(wrap_periodic(x[i], box_), wrap_periodic(y[i], box_));
    cell_of_particle_[i] = c;
    ++start_[c + 1];
  }
  for (int c = 0; c < cell_count(); ++c) start_[c + 1] += start_[c];
  next_.assign(start_.begin(), start_.end() - 1);
  for (int i = 0; i < count; ++i) order_[next_[cell_of_particle_[i]]++] = i;
}

}  // namespace shaker
