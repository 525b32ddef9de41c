// Cell-linked list neighbour search. The domain box is divided into square cells of side
// >= 2h / reach (2h the kernel support, reach = 1, 2, 3 or 4); particles are binned by a stable
// counting sort on the cell index c = cz * ncx + cx. A particle's neighbours within 2h lie in
// the (2 reach + 1)^2 cells around its own; since cells of one row are contiguous in the sorted
// order, the gather visits 2 reach + 1 contiguous ranges (rows cz - reach .. cz + reach, columns
// cx - reach .. cx + reach). reach 1 is the classic 3 x 3 stencil of 2h cells; finer cells visit
// fewer candidates per neighbour (area (2 reach + 1)^2 (2h / reach)^2 against the support's
// pi (2h)^2: 2.9x at reach 1, 1.6x at reach 4; docs/engine.md "Neighbour search").
// Particles (or ghost nodes) outside the box are clamped to the border cells, which is exact
// for points less than one cell outside (farther ones are caught by the guards).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/types.h"

namespace wcf {

constexpr int kMaxCellReach = 4;  // the CUDA gathers hold 2 kMaxCellReach + 1 row ranges
// The backends' defaults (wcf-engine --cell-reach 0), measured (docs/performance.md "Finer
// cells" and "The ghost sums by entry ... measured"): the CPU step is 28 % faster at reach 4
// than at 1 (test 12, 1 and 2 threads); on an H100 test 3's step is 314 us at reach 4 against
// 388 at 1, the 32 s of test 3 141.5 s against 171.4.
constexpr int kCpuDefaultCellReach = 4;
constexpr int kCudaDefaultCellReach = 4;
inline int cell_reach_or(int requested, int backend_default) {
  return requested > 0 ? requested : backend_default;
}

// Start of cell c in keys sorted ascending (n of them): the first position whose key is >= c, n
// if none (cell c spans [start(c), start(c + 1))). A binary search, so every cell's start is
// computed on its own: the GPU fills all cells in parallel, the empty ones (the air above the
// water: tens of thousands of cells at fine cell reach) included.
WCF_HD inline std::uint32_t sorted_cell_start(const std::uint32_t* sorted_keys, std::uint32_t n,
                                              std::uint32_t c) {
  std::uint32_t lo = 0, hi = n;
  while (lo < hi) {
    const std::uint32_t mid = lo + (hi - lo) / 2;
    if (sorted_keys[mid] < c)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

// Plain view usable on host and device.
struct CellGridView {
  double xmin = 0, zmin = 0;
  double inv_cell = 1;
  int ncx = 1, ncz = 1;
  int reach = 1;                              // stencil half-width in cells
  const std::uint32_t* cell_start = nullptr;  // ncx*ncz + 1 entries
  // sorted slot -> particle index; nullptr when the particles are stored in cell order (the
  // order is the identity: both backends after their reorder), which saves the gathers a
  // dependent load per candidate
  const std::uint32_t* order = nullptr;

  WCF_HD std::uint32_t slot(std::uint32_t k) const { return order ? order[k] : k; }

  WCF_HD void cell_of(double x, double z, int& cx, int& cz) const {
    double fx = (x - xmin) * inv_cell;
    double fz = (z - zmin) * inv_cell;
    // Clamp in floating point first (also maps NaN to 0).
    fx = fx > 0.0 ? fx : 0.0;
    fz = fz > 0.0 ? fz : 0.0;
    cx = fx < static_cast<double>(ncx - 1) ? static_cast<int>(fx) : ncx - 1;
    cz = fz < static_cast<double>(ncz - 1) ? static_cast<int>(fz) : ncz - 1;
  }

  WCF_HD int cell_index(double x, double z) const {
    int cx, cz;
    cell_of(x, z, cx, cz);
    return cz * ncx + cx;
  }

  // The stencil's columns [x0, x1] and rows [z0, z1] around cell (cx, cz), clamped to the grid.
  WCF_HD void stencil_columns(int cx, int& x0, int& x1) const {
    x0 = cx > reach ? cx - reach : 0;
    x1 = cx < ncx - 1 - reach ? cx + reach : ncx - 1;
  }
  WCF_HD void stencil_rows(int cz, int& z0, int& z1) const {
    z0 = cz > reach ? cz - reach : 0;
    z1 = cz < ncz - 1 - reach ? cz + reach : ncz - 1;
  }

  // Calls f(b) for every particle b in the stencil's cells around (x, z) (candidates: the
  // caller tests the distance and excludes itself), row by row.
  template <class F>
  WCF_HD void for_each_candidate(double x, double z, F&& f) const {
    int cx, cz, x0, x1, z0, z1;
    cell_of(x, z, cx, cz);
    stencil_columns(cx, x0, x1);
    stencil_rows(cz, z0, z1);
    for (int row = z0; row <= z1; ++row) {
      const std::uint32_t begin = cell_start[row * ncx + x0];
      const std::uint32_t end = cell_start[row * ncx + x1 + 1];
      for (std::uint32_t k = begin; k < end; ++k) f(slot(k));
    }
  }
};

class CellList {
 public:
  // Cells of side cell_size over [xmin, xmax] x [zmin, zmax], a stencil of reach cells each
  // side: exact for neighbours within reach * cell_size.
  void configure(double xmin, double xmax, double zmin, double zmax, double cell_size, int reach = 1);
  // The solvers' grid: cells of side two_h (1 + 1e-6) / reach (the margin makes the stencil
  // robust to rounding of (x - xmin) / cell), reach in 1..kMaxCellReach.
  void configure_support(double xmin, double xmax, double zmin, double zmax, double two_h, int reach);

  // Bin n particles (counting sort, stable: equal cells keep their index order).
  void build(const double* x, const double* z, std::size_t n);

  // After the caller reordered its arrays by order(): make the order the identity (view() then
  // hands out order = nullptr, until the next build()).
  void set_identity_order();

  CellGridView view() const;
  const std::vector<std::uint32_t>& order() const { return order_; }
  const std::vector<std::uint32_t>& cell_start() const { return start_; }
  int ncx() const { return ncx_; }
  int ncz() const { return ncz_; }
  double cell_size() const { return cell_; }
  int reach() const { return reach_; }
  double xmin() const { return xmin_; }
  double zmin() const { return zmin_; }

 private:
  double xmin_ = 0, zmin_ = 0, cell_ = 1, inv_cell_ = 1;
  int ncx_ = 1, ncz_ = 1, reach_ = 1;
  bool identity_ = false;
  std::vector<std::uint32_t> cell_of_;  // per particle
  std::vector<std::uint32_t> start_;    // per cell, +1
  std::vector<std::uint32_t> fill_;     // scratch
  std::vector<std::uint32_t> order_;    // per slot
};

}  // namespace wcf
