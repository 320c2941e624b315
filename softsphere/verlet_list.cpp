#include "softsphere/verlet_list.hpp"

#include <cmath>
#include <exception>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace shaker {

void VerletList::set_box(double box) {
  for (int c = 0; c < 9; ++c) image_x[c] = box * (c / 3 - 1), image_y[c] = box * (c % 3 - 1);
}

void VerletList::build(const double* x, const double* y, const double* z, int count, const CellGrid& grid,
                       double box, double cutoff, int threads) {
  const double rc2 = cutoff * cutoff;
  set_box(box);
  // Candidates are written unconditionally and kept by advancing the count (no branch per candidate: about a
  // quarter pass, at random). Within one pair of cells the orientation i < j is fixed: a cell's slots are all
  // below or all above another's. The list is the one a test per candidate builds, pair for pair.
  auto search = [&](Piece& out, int a_begin, int a_end, int b_begin, int b_end, double sx, double sy,
                    bool same) {
    const bool swapped = !same && b_begin < a_begin;  // fixed orientation keeps the force sums reproducible
    const std::uint8_t code = swapped ? image_code(-sx, -sy) : image_code(sx, sy);
    int k = out.count;
    const int need = k + (a_end - a_begin) * (b_end - b_begin);
    if (need > static_cast<int>(out.i.size())) {
      // A sixteenth of slack: what a build leaves beyond the list is resident but unused.
      const size_t grown = std::max<size_t>(need, out.i.size() + out.i.size() / 16 + 256);
      out.i.resize(grown), out.j.resize(grown), out.image.resize(grown);
    }
    int* __restrict pi = out.i.data(), * __restrict pj = out.j.data();
    std::uint8_t* __restrict pc = out.image.data();
    // Locals, not the captured references: a byte store may alias anything, so through a reference the
    // positions' pointers and the cutoff would be reloaded after every candidate.
    const double* __restrict px = x, * __restrict py = y, * __restrict pz = z;
    const double cut2 = rc2;
    for (int a = a_begin; a < a_end; ++a) {
      const double xa = px[a] - sx, ya = py[a] - sy, za = pz[a];
      for (int b = same ? a + 1 : b_begin; b < b_end; ++b) {
        double rx = px[b] - xa, ry = py[b] - ya, rz = pz[b] - za;
        pi[k] = swapped ? b : a, pj[k] = swapped ? a : b, pc[k] = code;
        k += rx * rx + ry * ry + rz * rz < cut2;
      }
    }
    out.count = k;
  };
  const int n = grid.cells_per_side();
  pieces_.resize(threads);
  // One thread builds in the list's own buffers (lent to its piece and given back): the list is held once,
  // not twice (54 bytes a sphere less), and a build allocates only when the list grows.
  if (threads == 1)
    std::swap(pair_i, pieces_[0].i), std::swap(pair_j, pieces_[0].j), std::swap(image, pieces_[0].image);
  for (auto& piece : pieces_) piece.count = 0, piece.row_start.clear();
  row_pairs.clear(), row_slots.clear();
  if (n >= 3) {
    // Half stencil: the cell itself and its E, NE, N, NW neighbours visit every close pair once. The periodic
    // image shift is a property of the neighbouring cell, not of the pair. With threads, each takes a band
    // of cell rows and the bands are joined in row order: the list is the serial one.
    static constexpr int offsets[4][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}};
    // An exception may not leave a parallel region (std::terminate): the first is kept and thrown after it.
    std::exception_ptr failure;
#pragma omp parallel num_threads(threads) if (threads > 1)
    try {
#ifdef _OPENMP
      const int t = threads > 1 ? omp_get_thread_num() : 0, bands = threads > 1 ? omp_get_num_threads() : 1;
#else
      const int t = 0, bands = 1;
#endif
      Piece& out = pieces_[t];
      for (int cy = n * t / bands; cy < n * (t + 1) / bands; ++cy) {
        out.row_start.push_back(out.count);
        for (int cx = 0; cx < n; ++cx) {
          const int c = cy * n + cx, begin = grid.start(c), end = grid.start(c + 1);
          if (begin == end) continue;
          search(out, begin, end, begin, end, 0, 0, true);
          for (const auto& o : offsets) {
            int ox = cx + o[0], oy = cy + o[1];
            double sx = 0, sy = 0;
            if (ox == n) ox = 0, sx = box;
            if (ox < 0) ox = n - 1, sx = -box;
            if (oy == n) oy = 0, sy = box;
            const int other = oy * n + ox;
            search(out, begin, end, grid.start(other), grid.start(other + 1), sx, sy, false);
          }
        }
      }
    } catch (...) {
#pragma omp critical(shaker_list_failure)
      if (!failure) failure = std::current_exception();
    }
    if (failure) std::rethrow_exception(failure);
    int offset = 0;
    for (const auto& piece : pieces_) {
      for (int start : piece.row_start) row_pairs.push_back(offset + start);
      offset += piece.count;
    }
    row_pairs.push_back(offset);
    for (int row = 0; row <= n; ++row) row_slots.push_back(grid.start(row * n));
  } else {
    // Two cells per side (the backend refuses fewer): compare all pairs with the minimum image.
    Piece& out = pieces_[0];
    out.i.clear(), out.j.clear(), out.image.clear();
    for (int a = 0; a < count; ++a)
      for (int b = a + 1; b < count; ++b) {
        double rx = x[b] - x[a], ry = y[b] - y[a];
        double sx = -box * std::round(rx / box), sy = -box * std::round(ry / box);
        rx += sx, ry += sy;
        double rz = z[b] - z[a];
        if (rx * rx + ry * ry + rz * rz < rc2) {
          out.i.push_back(a), out.j.push_back(b), out.image.push_back(image_code(sx, sy));
          ++out.count;
        }
      }
  }
  for (auto& piece : pieces_)
    piece.i.resize(piece.count), piece.j.resize(piece.count), piece.image.resize(piece.count);
  if (threads == 1) {
    std::swap(pair_i, pieces_[0].i), std::swap(pair_j, pieces_[0].j), std::swap(image, pieces_[0].image);
    // Empty already, unless the last build ran on several threads: then its buffers are released here.
    std::vector<int>().swap(pieces_[0].i), std::vector<int>().swap(pieces_[0].j);
    std::vector<std::uint8_t>().swap(pieces_[0].image);
  } else {
    pair_i.clear(), pair_j.clear(), image.clear();
    for (const auto& piece : pieces_) {
      pair_i.insert(pair_i.end(), piece.i.begin(), piece.i.end());
      pair_j.insert(pair_j.end(), piece.j.begin(), piece.j.end());
      image.insert(image.end(), piece.image.begin(), piece.image.end());
    }
  }
}

}  // namespace shaker
