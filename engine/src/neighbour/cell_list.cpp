#include "neighbour/cell_list.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wcf {

void CellList::configure(double xmin, double xmax, double zmin, double zmax, double cell_size,
                         int reach) {
  if (!(cell_size > 0) || !(xmax > xmin) || !(zmax > zmin))
    throw std::invalid_argument("CellList::configure: empty box or non-positive cell size");
  if (reach < 1 || reach > kMaxCellReach)
    throw std::invalid_argument("CellList::configure: cell reach " + std::to_string(reach) +
                                " (expected 1 to " + std::to_string(kMaxCellReach) + ")");
  reach_ = reach;
  xmin_ = xmin;
  zmin_ = zmin;
  cell_ = cell_size;
  inv_cell_ = 1.0 / cell_size;
  const double nx = std::ceil((xmax - xmin) / cell_size);
  const double nz = std::ceil((zmax - zmin) / cell_size);
  if (nx * nz > 2.0e8)
    throw std::invalid_argument("CellList::configure: too many cells (" + std::to_string(nx) +
                                " x " + std::to_string(nz) + ")");
  ncx_ = std::max(1, static_cast<int>(nx));
  ncz_ = std::max(1, static_cast<int>(nz));
  start_.assign(static_cast<std::size_t>(ncx_) * ncz_ + 1, 0);
  fill_.assign(start_.size(), 0);
}

void CellList::configure_support(double xmin, double xmax, double zmin, double zmax, double two_h,
                                 int reach) {
  configure(xmin, xmax, zmin, zmax, two_h * (1.0 + 1e-6) / reach, reach);
}

CellGridView CellList::view() const {
  CellGridView v;
  v.xmin = xmin_;
  v.zmin = zmin_;
  v.inv_cell = inv_cell_;
  v.ncx = ncx_;
  v.ncz = ncz_;
  v.reach = reach_;
  v.cell_start = start_.data();
  v.order = identity_ ? nullptr : order_.data();
  return v;
}

void CellList::build(const double* x, const double* z, std::size_t n) {
  cell_of_.resize(n);
  order_.resize(n);
  identity_ = false;
  const CellGridView v = view();
  const long long nn = static_cast<long long>(n);
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < nn; ++i)
    cell_of_[i] = static_cast<std::uint32_t>(v.cell_index(x[i], z[i]));

  const std::size_t ncells = start_.size() - 1;
  std::fill(start_.begin(), start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) ++start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  std::copy(start_.begin(), start_.end(), fill_.begin());
  for (std::size_t i = 0; i < n; ++i) order_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void CellList::set_identity_order() {
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<std::uint32_t>(i);
  identity_ = true;
}

}  // namespace wcf
