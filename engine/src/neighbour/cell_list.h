// Cell-linked list neighbour search. The domain box is divided into square cells of side
// >= 2h (the kernel support); particles are binned by a stable counting sort on the cell
// index c = cz * ncx + cx. A particle's neighbours within 2h lie in its own and the 8
// surrounding cells; since cells of one row are contiguous in the sorted order, the gather
// visits three contiguous ranges (rows cz-1, cz, cz+1; columns cx-1..cx+1).
// Particles (or ghost nodes) outside the box are clamped to the border cells, which is exact
// for points less than one cell outside (farther ones are caught by the guards).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/types.h"

namespace wcf {

// Plain view usable on host and device.
struct CellGridView {
  double xmin = 0, zmin = 0;
  double inv_cell = 1;
  int ncx = 1, ncz = 1;
  const std::uint32_t* cell_start = nullptr;  // ncx*ncz + 1 entries
  const std::uint32_t* order = nullptr;       // sorted slot -> particle index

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

  // Calls f(b) for every particle b in the 3x3 cells around (x, z) (candidates: the caller
  // tests the distance and excludes itself).
  template <class F>
  WCF_HD void for_each_candidate(double x, double z, F&& f) const {
    int cx, cz;
    cell_of(x, z, cx, cz);
    const int x0 = cx > 0 ? cx - 1 : 0;
    const int x1 = cx < ncx - 1 ? cx + 1 : ncx - 1;
    const int z0 = cz > 0 ? cz - 1 : 0;
    const int z1 = cz < ncz - 1 ? cz + 1 : ncz - 1;
    for (int row = z0; row <= z1; ++row) {
      const std::uint32_t begin = cell_start[row * ncx + x0];
      const std::uint32_t end = cell_start[row * ncx + x1 + 1];
      for (std::uint32_t k = begin; k < end; ++k) f(order[k]);
    }
  }
};

class CellList {
 public:
  // Cells of side cell_size (the solver uses 2h (1 + 1e-6): the margin makes the 3x3
  // stencil robust to rounding of (x - xmin)/cell) over [xmin, xmax] x [zmin, zmax].
  void configure(double xmin, double xmax, double zmin, double zmax, double cell_size);

  // Bin n particles (counting sort, stable: equal cells keep their index order).
  void build(const double* x, const double* z, std::size_t n);

  // After the caller reordered its arrays by order(): make the order the identity.
  void set_identity_order();

  CellGridView view() const;
  const std::vector<std::uint32_t>& order() const { return order_; }
  const std::vector<std::uint32_t>& cell_start() const { return start_; }
  int ncx() const { return ncx_; }
  int ncz() const { return ncz_; }
  double cell_size() const { return cell_; }
  double xmin() const { return xmin_; }
  double zmin() const { return zmin_; }

 private:
  double xmin_ = 0, zmin_ = 0, cell_ = 1, inv_cell_ = 1;
  int ncx_ = 1, ncz_ = 1;
  std::vector<std::uint32_t> cell_of_;  // per particle
  std::vector<std::uint32_t> start_;    // per cell, +1
  std::vector<std::uint32_t> fill_;     // scratch
  std::vector<std::uint32_t> order_;    // per slot
};

}  // namespace wcf
