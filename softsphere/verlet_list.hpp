#pragma once
// The soft backend's Verlet half-list: every pair closer than the cutoff (3D distance) at build time, with
// the periodic image shift of each pair stored, found on the shared horizontal cell grid. The spheres must be
// stored in the grid's cell order (the backend reorders them before a build): the list then comes out in
// cell-row order, which is what the thread bands (thread_bands.hpp) cut it by. Built in row bands on
// several threads and joined in row order, the list is the serial one, pair for pair.
#include <array>
#include <cstdint>
#include <vector>

#include "core/cell_grid.hpp"

namespace shaker {

class VerletList {
 public:
  // Pair p joins slots pair_i[p] < pair_j[p]; sphere j's image nearest i is at x[j] + shift_x(p),
  // y[j] + shift_y(p). The shift is one of nine box translations, kept as a one-byte code: the list is
  // 9 bytes a pair instead of 24, which keeps it and the sphere arrays in the L2 cache together.
  std::vector<int> pair_i, pair_j;
  std::vector<std::uint8_t> image;
  // The translations of codes 0..8 for the box of the last build (code = 3 (sx / L + 1) + sy / L + 1).
  std::array<double, 9> image_x{}, image_y{};

  double shift_x(int p) const { return image_x[image[p]]; }
  double shift_y(int p) const { return image_y[image[p]]; }
  static std::uint8_t image_code(double sx, double sy) {
    return static_cast<std::uint8_t>(3 * ((sx > 0) - (sx < 0) + 1) + (sy > 0) - (sy < 0) + 1);
  }
  void set_box(double box);
  // Where each row of cells begins in the list and in the slots (one past the last row at the end); empty
  // for the all-pairs list of a grid under 3 cells wide.
  std::vector<int> row_pairs, row_slots;

  int size() const { return static_cast<int>(pair_i.size()); }
  // x, y wrapped into the box and binned on `grid` in slot order.
  void build(const double* x, const double* y, const double* z, int n, const CellGrid& grid, double box,
             double cutoff, int threads);

 private:
  struct Piece {  // one thread's rows of the list during a build
    std::vector<int> i, j, row_start;
    std::vector<std::uint8_t> image;
    int count = 0;  // pairs kept; the arrays beyond are scratch
  };
  std::vector<Piece> pieces_;
};

}  // namespace shaker
