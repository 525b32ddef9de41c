// Cell-linked list: the 3x3-cell gather finds exactly the brute-force neighbours within 2h.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "neighbour/cell_list.h"

using namespace wcf;

namespace {

std::vector<std::vector<std::uint32_t>> brute_force(const std::vector<double>& x,
                                                    const std::vector<double>& z, double radius) {
  std::vector<std::vector<std::uint32_t>> nb(x.size());
  for (std::size_t a = 0; a < x.size(); ++a)
    for (std::size_t b = 0; b < x.size(); ++b) {
      const double dx = x[a] - x[b], dz = z[a] - z[b];
      if (a != b && dx * dx + dz * dz < radius * radius) nb[a].push_back(std::uint32_t(b));
    }
  return nb;
}

void expect_matches_brute_force(const std::vector<double>& x, const std::vector<double>& z,
                                double h, double xmin, double xmax, double zmin, double zmax) {
  CellList cl;
  cl.configure(xmin, xmax, zmin, zmax, 2.0 * h * (1.0 + 1e-6));
  cl.build(x.data(), z.data(), x.size());
  const auto ref = brute_force(x, z, 2.0 * h);
  const CellGridView v = cl.view();
  // every particle appears exactly once in the order
  std::vector<std::uint32_t> sorted = cl.order();
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
  std::size_t total = 0;
  for (std::size_t a = 0; a < x.size(); ++a) {
    std::vector<std::uint32_t> got;
    v.for_each_candidate(x[a], z[a], [&](std::uint32_t b) {
      const double dx = x[a] - x[b], dz = z[a] - z[b];
      if (b != a && dx * dx + dz * dz < 4.0 * h * h) got.push_back(b);
    });
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, ref[a]) << "particle " << a << " at (" << x[a] << ", " << z[a] << ")";
    total += got.size();
  }
  EXPECT_GT(total, x.size());  // the test is not vacuous
}

}  // namespace

TEST(CellList, RandomParticlesMatchBruteForce) {
  std::mt19937 rng(12345);
  const double h = 0.05;
  std::uniform_real_distribution<double> ux(-0.3, 1.7), uz(-0.2, 0.6);
  std::vector<double> x, z;
  for (int i = 0; i < 1500; ++i) {
    x.push_back(ux(rng));
    z.push_back(uz(rng));
  }
  expect_matches_brute_force(x, z, h, -0.3, 1.7, -0.2, 0.6);
}

TEST(CellList, ParticlesExactlyOnCellEdgesAndCorners) {
  const double h = 0.05, xmin = -0.25, zmin = -0.1;
  const double cs = 2.0 * h * (1.0 + 1e-6);
  std::vector<double> x, z;
  // lattice of cell corners and edge midpoints, plus points at exactly 2h spacing
  for (int i = 0; i <= 12; ++i)
    for (int j = 0; j <= 6; ++j) {
      x.push_back(xmin + i * cs);
      z.push_back(zmin + j * cs);
      x.push_back(xmin + i * cs);
      z.push_back(zmin + (j + 0.5) * cs);
      x.push_back(xmin + i * 2.0 * h);
      z.push_back(zmin + j * 2.0 * h + 0.3 * h);
    }
  // the upper border of the box (clamped into the last cell) and points just outside it
  x.push_back(xmin + 12 * cs);
  z.push_back(zmin + 6 * cs);
  x.push_back(xmin - 0.5 * h);
  z.push_back(zmin + 0.7 * h);
  x.push_back(xmin + 12 * cs + 0.4 * h);
  z.push_back(zmin + 6 * cs + 0.9 * h);
  expect_matches_brute_force(x, z, h, xmin, xmin + 12 * cs, zmin, zmin + 6 * cs);
}

TEST(CellList, StableCountingSortKeepsOrderWithinCells) {
  std::vector<double> x = {0.1, 2.5, 0.2, 2.6, 0.3};
  std::vector<double> z = {0.1, 0.1, 0.1, 0.1, 0.1};
  CellList cl;
  cl.configure(0, 4, 0, 1, 1.0);
  cl.build(x.data(), z.data(), x.size());
  const std::vector<std::uint32_t> expect = {0, 2, 4, 1, 3};
  EXPECT_EQ(cl.order(), expect);
  EXPECT_EQ(cl.cell_start()[1], 3u);  // cell 0 holds 3 particles
}
