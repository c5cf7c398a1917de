#include "fedem/de/neighbor_search.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"

using fedem::Index;
using fedem::Vec3;
using fedem::de::CellGrid;

namespace {

struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> r;
};

/// n spheres with radii in [r_lo, r_hi] at uniform random centres in a box of edge `edge`;
/// overlaps are allowed (the search is geometric only).
Cloud random_cloud(int n, double edge, double r_lo, double r_hi, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cloud c;
  for (int i = 0; i < n; ++i) {
    c.x.emplace_back(edge * u(rng), edge * u(rng), 0.5 * edge * u(rng));
    c.r.push_back(r_lo + (r_hi - r_lo) * u(rng));
  }
  return c;
}

/// The O(n²) answer: every (i < j) with |x_i − x_j| < r_i + r_j + skin, in (i, j) order.
std::vector<std::pair<Index, Index>> brute_force(const Cloud& c, double skin, Index first_ghost) {
  std::vector<std::pair<Index, Index>> out;
  const auto n = static_cast<Index>(c.x.size());
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 1; j < n; ++j) {
      if (i >= first_ghost && j >= first_ghost) continue;
      const double reach = c.r[static_cast<std::size_t>(i)] + c.r[static_cast<std::size_t>(j)] + skin;
      if ((c.x[static_cast<std::size_t>(i)] - c.x[static_cast<std::size_t>(j)]).squaredNorm() < reach * reach)
        out.emplace_back(i, j);
    }
  return out;
}

std::vector<std::pair<Index, Index>> zip(const std::vector<Index>& a, const std::vector<Index>& b) {
  std::vector<std::pair<Index, Index>> out;
  for (std::size_t k = 0; k < a.size(); ++k) out.emplace_back(a[k], b[k]);
  return out;
}

}  // namespace

TEST(CellGrid, FindsExactlyTheBruteForcePairsInOrder) {
  // Polydisperse (radius ratio 10) and dense enough that many pairs are found.
  const Cloud c = random_cloud(1500, 0.1, 0.0005, 0.005, 7);
  const double skin = 0.0004;
  CellGrid grid;
  std::vector<Index> a, b;
  grid.find_pairs(c.x, c.r, skin, a, b);
  const auto expected = brute_force(c, skin, static_cast<Index>(c.x.size()));
  ASSERT_GT(expected.size(), 1000u);
  EXPECT_EQ(zip(a, b), expected);  // same set and sorted by (i, j)
}

TEST(CellGrid, SparseSceneWithEnlargedCellsStillFindsAllPairs) {
  // Two clusters far apart: the grid enlarges its cells to bound the cell count.
  Cloud c = random_cloud(300, 0.02, 0.001, 0.002, 11);
  const Cloud far = random_cloud(300, 0.02, 0.001, 0.002, 12);
  for (std::size_t i = 0; i < far.x.size(); ++i) {
    c.x.push_back(far.x[i] + Vec3(50.0, -20.0, 30.0));
    c.r.push_back(far.r[i]);
  }
  CellGrid grid;
  std::vector<Index> a, b;
  grid.find_pairs(c.x, c.r, 0.0, a, b);
  EXPECT_GT(grid.cell_size(), 2.0 * 0.002);  // the enlargement did happen
  EXPECT_EQ(zip(a, b), brute_force(c, 0.0, static_cast<Index>(c.x.size())));
}

TEST(CellGrid, GhostPairsAreLeftOut) {
  const Cloud c = random_cloud(800, 0.05, 0.001, 0.003, 3);
  const Index first_ghost = 500;
  CellGrid grid;
  std::vector<Index> a, b;
  grid.find_pairs(c.x, c.r, 0.0005, a, b, first_ghost);
  const auto expected = brute_force(c, 0.0005, first_ghost);
  EXPECT_EQ(zip(a, b), expected);
  // The scene does have ghost-ghost pairs that were dropped.
  EXPECT_LT(expected.size(), brute_force(c, 0.0005, static_cast<Index>(c.x.size())).size());
}

TEST(CellGrid, SameListForOneAndTwoThreads) {
  const Cloud c = random_cloud(2000, 0.1, 0.001, 0.004, 5);
  CellGrid grid;
  std::vector<Index> a1, b1, a2, b2;
  fedem::set_thread_count(1);
  grid.find_pairs(c.x, c.r, 0.0003, a1, b1);
  fedem::set_thread_count(2);
  grid.find_pairs(c.x, c.r, 0.0003, a2, b2);
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(b1, b2);
}

TEST(CellGrid, NonFiniteInputIsAnInstability) {
  Cloud c = random_cloud(10, 0.01, 0.001, 0.002, 1);
  c.x[4].y() = std::numeric_limits<double>::quiet_NaN();
  CellGrid grid;
  std::vector<Index> a, b;
  EXPECT_THROW(grid.find_pairs(c.x, c.r, 0.0, a, b), fedem::InstabilityError);
}
