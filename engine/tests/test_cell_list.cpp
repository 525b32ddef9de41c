// Cell-linked list: the 3x3-cell gather finds exactly the brute-force neighbours within 2h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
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
                                double h, double xmin, double xmax, double zmin, double zmax,
                                int reach = 1) {
  CellList cl;
  cl.configure_support(xmin, xmax, zmin, zmax, 2.0 * h, reach);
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
  for (int reach = 1; reach <= kMaxCellReach; ++reach) {
    SCOPED_TRACE("cell reach " + std::to_string(reach));
    expect_matches_brute_force(x, z, h, -0.3, 1.7, -0.2, 0.6, reach);
  }
}

TEST(CellList, ReachOutsideOneToFourIsRefused) {
  CellList cl;
  EXPECT_THROW(cl.configure_support(0, 1, 0, 1, 0.1, 0), std::invalid_argument);
  EXPECT_THROW(cl.configure_support(0, 1, 0, 1, 0.1, kMaxCellReach + 1), std::invalid_argument);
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
  for (int reach = 1; reach <= kMaxCellReach; ++reach) {
    SCOPED_TRACE("cell reach " + std::to_string(reach));
    expect_matches_brute_force(x, z, h, xmin, xmin + 12 * cs, zmin, zmin + 6 * cs, reach);
  }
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

// After the reorder by cell the view hands out no order array (order = nullptr: slot k is particle
// k); the gathers then visit the same candidates, in the same sequence, as through an explicit
// identity array, and build() brings the array back.
TEST(CellList, IdentityOrderViewVisitsTheSameCandidates) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 2.0), uz(0.0, 0.8);
  std::vector<double> x(600), z(600);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = ux(rng), z[i] = uz(rng);
  for (int reach = 1; reach <= kMaxCellReach; ++reach) {
    SCOPED_TRACE("cell reach " + std::to_string(reach));
    CellList cl;
    cl.configure_support(-0.1, 2.1, -0.1, 0.9, 0.1, reach);
    cl.build(x.data(), z.data(), x.size());
    ASSERT_NE(cl.view().order, nullptr);
    std::vector<double> xs(x.size()), zs(z.size());
    for (std::size_t k = 0; k < x.size(); ++k) xs[k] = x[cl.order()[k]], zs[k] = z[cl.order()[k]];
    cl.build(xs.data(), zs.data(), xs.size());
    CellGridView explicit_view = cl.view();  // the sorted state's order: the identity, as an array
    std::vector<std::uint32_t> ident(xs.size());
    for (std::size_t k = 0; k < ident.size(); ++k) ident[k] = static_cast<std::uint32_t>(k);
    ASSERT_EQ(cl.order(), ident);
    cl.set_identity_order();
    const CellGridView v = cl.view();
    EXPECT_EQ(v.order, nullptr);
    EXPECT_EQ(v.slot(5), 5u);
    explicit_view.order = ident.data();
    std::size_t visits = 0;
    for (std::size_t a = 0; a < xs.size(); a += 7) {
      std::vector<std::uint32_t> seq_null, seq_arr;
      v.for_each_candidate(xs[a], zs[a], [&](std::uint32_t b) { seq_null.push_back(b); });
      explicit_view.for_each_candidate(xs[a], zs[a], [&](std::uint32_t b) { seq_arr.push_back(b); });
      EXPECT_EQ(seq_null, seq_arr);
      visits += seq_null.size();
    }
    EXPECT_GT(visits, 1000u);
    cl.build(xs.data(), zs.data(), xs.size());
    EXPECT_NE(cl.view().order, nullptr);
  }
}

// One neighbour list per step (docs/engine.md "Step structure"): the corrector gathers over the
// list of t^n at the half-step positions. A pair that list misses came from beyond the stencil
// (r^n >= the cell side 2h(1 + 1e-6)) to within 2h, so r >= 2h - 2 delta with delta the largest
// displacement: its kernel weight is at most 5 (delta/h)^4 of W(0) (Wendland: (1 - q/2)^4 (2q + 1)).
// Checked at delta/h = 1e-3 (CFL 0.3, |v| 0.7 m/s, c0 109.6 m/s: the half step moves 1e-3 h) and,
// so that the check can fail, at delta/h = 0.3, where the stale list misses pairs of real weight.
namespace {

struct StaleListMisses {
  std::size_t pairs = 0, missed = 0;
  double max_missed_w = 0;  // of W(0)
};

StaleListMisses stale_list_misses(double delta_over_h, unsigned seed, int reach = 1) {
  const double h = 0.05;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, 2.0), uz(0.0, 0.8), ud(-1.0, 1.0);
  std::vector<double> x, z;
  for (int i = 0; i < 4000; ++i) {
    x.push_back(ux(rng));
    z.push_back(uz(rng));
  }
  CellList cl;
  cl.configure_support(-0.2, 2.2, -0.2, 1.0, 2.0 * h, reach);
  cl.build(x.data(), z.data(), x.size());
  // reordered by cell as between steps (manage_particles), then the list of t^n
  std::vector<double> xs(x.size()), zs(z.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    xs[k] = x[cl.order()[k]];
    zs[k] = z[cl.order()[k]];
  }
  cl.build(xs.data(), zs.data(), xs.size());
  cl.set_identity_order();
  // the half step: every particle moves by at most delta (a random direction and length)
  std::vector<double> xn = xs, zn = zs;
  for (std::size_t k = 0; k < xn.size(); ++k) {
    double dx = ud(rng), dz = ud(rng);
    const double len = std::sqrt(dx * dx + dz * dz);
    const double s = delta_over_h * h * std::fabs(ud(rng)) / std::max(len, 1e-12);
    xn[k] += dx * s;
    zn[k] += dz * s;
  }
  const CellGridView v = cl.view();
  StaleListMisses m;
  for (std::size_t a = 0; a < xn.size(); ++a) {
    std::vector<char> seen(xn.size(), 0);
    v.for_each_candidate(xn[a], zn[a], [&](std::uint32_t b) { seen[b] = 1; });
    for (std::size_t b = 0; b < xn.size(); ++b) {
      const double dx = xn[a] - xn[b], dz = zn[a] - zn[b];
      const double r = std::sqrt(dx * dx + dz * dz);
      if (b == a || r >= 2.0 * h) continue;
      ++m.pairs;
      if (seen[b]) continue;
      ++m.missed;
      const double t = 1.0 - 0.5 * r / h;
      m.max_missed_w = std::max(m.max_missed_w, t * t * t * t * (2.0 * r / h + 1.0));
    }
  }
  return m;
}

}  // namespace

TEST(CellList, ListOfTnMissesOnlyNegligiblePairsAtTheHalfStep) {
  const double d = 1e-3;
  for (int reach : {1, kCpuDefaultCellReach}) {
    const StaleListMisses m = stale_list_misses(d, 777, reach);
    EXPECT_GT(m.pairs, 50000u);
    EXPECT_LE(m.max_missed_w, 5.0 * d * d * d * d) << m.missed << " pairs missed, reach " << reach;
    EXPECT_LT(double(m.missed), 1e-3 * double(m.pairs));
  }
  // far larger moves than a half step: the stale list misses pairs of real weight
  const StaleListMisses big = stale_list_misses(0.3, 777);
  EXPECT_GT(big.missed, 0u);
  EXPECT_GT(big.max_missed_w, 1e-4);
}

// The GPU's cell starts (sorted_cell_start: a binary search per cell over the sorted keys) equal
// the CPU's counting sort, on a flume-like cloud: water up to z = 0.4 under empty cells up to
// z = 1.0 (the air, the runs of empty cells the search must fill), at every cell reach, with the
// reservoir (key ncells) and dead slots (key ncells + 1) that the GPU sorts behind the active
// particles, whose starts are the active and the live counts.
TEST(CellList, BinarySearchStartsEqualCountingSortStarts) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> ux(0.0, 3.0), uz(0.0, 0.4);
  std::vector<double> x(5000), z(5000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = ux(rng);
    z[i] = uz(rng);
  }
  for (int reach = 1; reach <= kMaxCellReach; ++reach) {
    CellList cl;
    cl.configure_support(0.0, 3.0, 0.0, 1.0, 0.1, reach);
    cl.build(x.data(), z.data(), x.size());
    const CellGridView v = cl.view();
    const auto ncells = static_cast<std::uint32_t>(v.ncx * v.ncz);
    std::vector<std::uint32_t> keys;
    for (std::size_t i = 0; i < x.size(); ++i)
      keys.push_back(static_cast<std::uint32_t>(v.cell_index(x[i], z[i])));
    const std::size_t n_act = keys.size(), n_reservoir = 37, n_dead = 11;
    keys.insert(keys.end(), n_reservoir, ncells);
    keys.insert(keys.end(), n_dead, ncells + 1);
    std::sort(keys.begin(), keys.end());
    const auto n = static_cast<std::uint32_t>(keys.size());
    std::size_t empty = 0;
    for (std::uint32_t c = 0; c <= ncells; ++c) {
      ASSERT_EQ(sorted_cell_start(keys.data(), n, c), cl.cell_start()[c]) << "reach " << reach << " cell " << c;
      if (c < ncells && cl.cell_start()[c] == cl.cell_start()[c + 1]) ++empty;
    }
    EXPECT_GT(empty, ncells / 2u) << "the air band: most cells empty";  // not vacuous
    EXPECT_EQ(sorted_cell_start(keys.data(), n, ncells), n_act);
    EXPECT_EQ(sorted_cell_start(keys.data(), n, ncells + 1), n_act + n_reservoir);
    EXPECT_EQ(sorted_cell_start(keys.data(), n, ncells + 2), n);
  }
}
