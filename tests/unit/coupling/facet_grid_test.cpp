#include "fedem/coupling/facet_grid.hpp"

#include <gtest/gtest.h>

#include <random>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/coupling/closest_point.hpp"
#include "unit/coupling/box_mesh.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using fedem::coupling::test::box_mesh;

namespace {

struct Spheres {
  std::vector<Vec3> x;
  std::vector<double> r;
};

Spheres random_spheres(int n, const Vec3& lo, const Vec3& hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Spheres s;
  for (int i = 0; i < n; ++i) {
    s.x.push_back(lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng))));
    s.r.push_back(0.02 + 0.08 * u(rng));
  }
  return s;
}

/// A warped, sheared 4 × 3 × 2 block: facets of many sizes and orientations.
std::vector<Vec3> deformed(const std::vector<Vec3>& x0, double amount) {
  std::vector<Vec3> x = x0;
  for (Vec3& p : x)
    p += amount * Vec3(0.3 * p.y() + 0.1 * std::sin(3 * p.z()), 0.2 * p.x() * p.z(), 0.25 * std::cos(2 * p.x() + p.y()));
  return x;
}

/// Brute force over all facets, from the facets' own vertices: the cube x ± (r + skin) against
/// the facet's box grown by the margin; and the physical requirement, every facet truly within
/// r + skin of the centre.
void expect_matches_brute_force(const FacetGrid& grid, const FacetSet& facets, const Spheres& s, double skin,
                                double margin_at_build, const std::vector<Vec3>& box_lo_at_build,
                                const std::vector<Vec3>& box_hi_at_build) {
  std::vector<Index> offset, cand;
  grid.find_candidates(s.x, s.r, skin, offset, cand);
  ASSERT_EQ(offset.size(), s.x.size() + 1);
  long total = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    std::vector<Index> expected;
    const double reach = s.r[i] + skin;
    for (Index f = 0; f < facets.facet_count(); ++f) {
      const Vec3 lo = box_lo_at_build[f].array() - margin_at_build, hi = box_hi_at_build[f].array() + margin_at_build;
      if (((s.x[i].array() - reach) <= hi.array()).all() && (lo.array() <= (s.x[i].array() + reach)).all())
        expected.push_back(f);
    }
    const std::vector<Index> got(cand.begin() + offset[i], cand.begin() + offset[i + 1]);
    EXPECT_EQ(got, expected) << "sphere " << i;
    total += static_cast<long>(got.size());
    for (Index f = 0; f < facets.facet_count(); ++f) {
      const auto cp = closest_point_on_triangle(s.x[i], facets.vertex(f, 0), facets.vertex(f, 1), facets.vertex(f, 2));
      if ((cp.point - s.x[i]).norm() < reach) {
        EXPECT_TRUE(std::binary_search(got.begin(), got.end(), f)) << "facet " << f << " near sphere " << i << " missed";
      }
    }
  }
  EXPECT_GT(total, 0) << "the spheres must meet some facets for the test to mean something";
}

std::vector<Vec3> boxes(const FacetSet& f, bool lo) { return lo ? f.box_mins() : f.box_maxs(); }

}  // namespace

TEST(FacetGrid, CandidatesMatchBruteForceAndFollowTheDeformedMesh) {
  const fedem::fe::Mesh m = box_mesh(4, 3, 2, Vec3(0, 0, 0), Vec3(1.0, 0.75, 0.3));
  FacetSet facets;
  facets.build(m);
  facets.refresh(deformed(m.nodes, 0.5));
  const Spheres s = random_spheres(400, Vec3(-0.3, -0.3, -0.3), Vec3(1.4, 1.1, 0.7), 21);
  const double skin = 0.01, margin = 0.02;
  FacetGrid grid;
  for (double cell : {0.05, 0.2, 3.0}) {  // cells smaller than, like and larger than the facets
    grid.build(facets, cell, margin);
    EXPECT_TRUE(grid.valid(facets));
    expect_matches_brute_force(grid, facets, s, skin, margin, boxes(facets, true), boxes(facets, false));
  }
  // Move the mesh by less than the margin: still valid, and still finds every near facet.
  grid.build(facets, 0.1, margin);
  const auto lo0 = boxes(facets, true), hi0 = boxes(facets, false);
  std::vector<Vec3> x = deformed(m.nodes, 0.5);
  for (Vec3& p : x) p += Vec3(0.008, -0.006, 0.009);
  facets.refresh(x);
  ASSERT_TRUE(grid.valid(facets));
  expect_matches_brute_force(grid, facets, s, skin, margin, lo0, hi0);
  // Move it by more than the margin: invalid until re-binned.
  for (Vec3& p : x) p.z() += 0.05;
  facets.refresh(x);
  EXPECT_FALSE(grid.valid(facets));
  grid.build(facets, 0.1, margin);
  EXPECT_TRUE(grid.valid(facets));
  expect_matches_brute_force(grid, facets, s, skin, margin, boxes(facets, true), boxes(facets, false));
}

TEST(FacetGrid, SameCandidatesForAnyThreadCount) {
  const fedem::fe::Mesh m = box_mesh(4, 3, 2, Vec3(0, 0, 0), Vec3(1.0, 0.75, 0.3));
  FacetSet facets;
  facets.build(m);
  const Spheres s = random_spheres(2000, Vec3(-0.2, -0.2, -0.2), Vec3(1.2, 0.95, 0.5), 5);
  FacetGrid grid;
  grid.build(facets, 0.1, 0.01);
  std::vector<Index> o1, c1, o2, c2;
  const int threads = fedem::thread_count();
  fedem::set_thread_count(1);
  grid.find_candidates(s.x, s.r, 0.01, o1, c1);
  fedem::set_thread_count(2);
  grid.find_candidates(s.x, s.r, 0.01, o2, c2);
  fedem::set_thread_count(threads);
  EXPECT_EQ(o1, o2);
  EXPECT_EQ(c1, c2);
  EXPECT_FALSE(c1.empty());
}

TEST(FacetGrid, NoFacetsNoCandidates) {
  FacetSet none;
  none.build(fedem::fe::Mesh{});
  FacetGrid grid;
  grid.build(none, 0.1, 0.0);
  EXPECT_TRUE(grid.valid(none));
  std::vector<Index> offset, cand;
  grid.find_candidates({Vec3::Zero(), Vec3::Ones()}, {0.1, 0.1}, 0.01, offset, cand);
  EXPECT_EQ(offset, (std::vector<Index>{0, 0, 0}));
  EXPECT_TRUE(cand.empty());
}

TEST(FacetGrid, RejectsBadCellSizeAndMargin) {
  FacetSet facets;
  facets.build(box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 1)));
  FacetGrid grid;
  EXPECT_THROW(grid.build(facets, 0.0, 0.0), fedem::InputError);
  EXPECT_THROW(grid.build(facets, 0.1, -1.0), fedem::InputError);
}
