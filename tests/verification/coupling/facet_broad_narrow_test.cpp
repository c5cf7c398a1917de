/// Broad phase + narrow phase on a generated geogrid with a cloud of spheres: the contacts
/// found from the grid's candidates are exactly those found from every facet, before and after
/// the grid deforms (as long as the grid is re-binned when it reports itself invalid).
#include <gtest/gtest.h>

#include <numbers>
#include <numeric>
#include <random>

#include "fedem/coupling/facet_contact_geometry.hpp"
#include "fedem/coupling/facet_grid.hpp"
#include "fedem/coupling/facet_set.hpp"
#include "fedem/fe/geogrid.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
namespace fe = fedem::fe;

namespace {

void expect_same_contacts(const FacetSet& facets, const FacetGrid& grid, const std::vector<Vec3>& x,
                          const std::vector<double>& r, double skin, long& touching) {
  std::vector<Index> offset, cand;
  grid.find_candidates(x, r, skin, offset, cand);
  std::vector<Index> all(static_cast<std::size_t>(facets.facet_count()));
  std::iota(all.begin(), all.end(), Index{0});
  SphereFacetNarrowPhase np;
  std::vector<FacetContact> from_grid, from_all;
  for (std::size_t i = 0; i < x.size(); ++i) {
    np.find(facets, x[i], r[i], std::span<const Index>(cand.data() + offset[i], cand.data() + offset[i + 1]), {},
            from_grid);
    np.find(facets, x[i], r[i], all, {}, from_all);
    ASSERT_EQ(from_grid.size(), from_all.size()) << "sphere " << i;
    for (std::size_t k = 0; k < from_all.size(); ++k) {
      EXPECT_EQ(from_grid[k].patch, from_all[k].patch);
      EXPECT_EQ(from_grid[k].facet, from_all[k].facet);
      EXPECT_EQ(from_grid[k].overlap, from_all[k].overlap);
      EXPECT_EQ(from_grid[k].normal, from_all[k].normal);
    }
    touching += static_cast<long>(from_all.size());
  }
}

}  // namespace

TEST(FacetBroadNarrow, GridCandidatesGiveTheSameContactsAsAllFacets) {
  fe::GeogridParams g;
  g.length = 0.2;
  g.width = 0.12;
  g.longitudinal_count = 2;
  g.transverse_count = 3;
  g.longitudinal_width = g.transverse_width = 0.012;
  g.longitudinal_thickness = g.transverse_thickness = g.junction_thickness = 0.004;
  g.elements_along = 3;
  const fe::Mesh m = fe::make_geogrid(g);
  FacetSet facets;
  facets.build(m);
  // Spheres of 2-6 mm radius scattered through a slab around the grid.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int i = 0; i < 1500; ++i) {
    x.emplace_back(-0.01 + 0.22 * u(rng), -0.01 + 0.14 * u(rng), -0.01 + 0.02 * u(rng));
    r.push_back(0.002 + 0.004 * u(rng));
  }
  const double skin = 0.001, margin = 0.002;
  FacetGrid grid;
  grid.build(facets, 0.008, margin);
  long touching = 0;
  expect_same_contacts(facets, grid, x, r, skin, touching);
  // Bend the grid (a sag up to 3 mm): re-bin when the grid says so, then compare again.
  std::vector<Vec3> y = m.nodes;
  for (Vec3& p : y) p.z() -= 0.003 * std::sin(std::numbers::pi * p.x() / g.length) * std::sin(std::numbers::pi * p.y() / g.width);
  facets.refresh(y);
  EXPECT_FALSE(grid.valid(facets)) << "a 3 mm sag exceeds the 2 mm margin";
  grid.build(facets, 0.008, margin);
  expect_same_contacts(facets, grid, x, r, skin, touching);
  EXPECT_GT(touching, 200) << "enough spheres must touch the grid for the comparison to mean something";
}
