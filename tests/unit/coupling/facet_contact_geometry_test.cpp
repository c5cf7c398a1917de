#include "fedem/coupling/facet_contact_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "unit/coupling/box_mesh.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using fedem::coupling::test::box_mesh;

namespace {

std::vector<Index> all_facets(const FacetSet& s) {
  std::vector<Index> f(static_cast<std::size_t>(s.facet_count()));
  std::iota(f.begin(), f.end(), Index{0});
  return f;
}

}  // namespace

TEST(FacetContactGeometry, NormalStiffnessTakesTheSpheresRadiusEq5) {
  const double r = 0.004;
  // Equal moduli: K_N = E r, as for a rigid wall.
  EXPECT_DOUBLE_EQ(facet_contact_parameters(1e8, 1e8, r, 0.5, 0.3, 0.0, 0.0).kn, 1e8 * r);
  // Different moduli: the series stiffness of Eq. 5 with r_A = r_B = r.
  const double e_p = 1e8, e_i = 3e7;
  const auto p = facet_contact_parameters(e_p, e_i, r, 0.5, 0.3, 0.1, 0.2);
  EXPECT_NEAR(p.kn, 2.0 * r * e_p * e_i / (e_p + e_i), 1e-9 * p.kn);
  EXPECT_NEAR(p.kt, 0.5 * p.kn, 1e-12 * p.kn);
  EXPECT_NEAR(p.kr, 0.1 * r * r * p.kt, 1e-12 * p.kr);  // Eq. 10 with r̄ = r
  EXPECT_NEAR(p.rolling_limit, 0.2 * r, 1e-15);         // Eq. 9 with r̄ = r
}

TEST(FacetContactGeometry, KinematicsOfASphereRollingOnAMovingFacet) {
  FacetContact c;
  c.normal = Vec3::UnitZ();
  c.overlap = 1e-4;
  const double r = 0.01;
  const Vec3 x(0.3, 0.2, 0.5);
  c.facet_point = x - (r - c.overlap) * c.normal;
  const Vec3 belt(0.7, -0.1, 0.0);   // facet velocity at the contact point
  const Vec3 omega(2.0, -3.0, 5.0);  // spin, with a twist about n
  // Rolling without slip on the moving surface: v + ω × (p − x) = belt.
  const Vec3 v = belt - omega.cross(c.facet_point - x);
  const auto g = facet_contact_kinematics(c, x, r, v, omega, belt);
  EXPECT_LT(g.relative_velocity.norm(), 1e-15);
  EXPECT_EQ(g.normal, c.normal);
  EXPECT_EQ(g.overlap, c.overlap);
  EXPECT_EQ(g.relative_spin, omega);
  EXPECT_DOUBLE_EQ(g.mean_spin_normal, 2.5);  // (ω + 0)/2 · n
  EXPECT_EQ(g.mean_radius, r);
  // Sliding: the slip velocity is the difference.
  const auto s = facet_contact_kinematics(c, x, r, v + Vec3(0.1, 0, 0), omega, belt);
  EXPECT_LT((s.relative_velocity - Vec3(0.1, 0, 0)).norm(), 1e-15);
}

TEST(FacetContactGeometry, ResultDoesNotDependOnCandidateOrderOrDuplicates) {
  FacetSet s;
  s.build(box_mesh(2, 2, 1, Vec3(0, 0, 0), Vec3(1, 1, 0.4)));
  std::vector<Index> cand = all_facets(s);
  SphereFacetNarrowPhase np;
  std::vector<FacetContact> a, b;
  std::mt19937 rng(2);
  for (const Vec3& x : {Vec3(0.5, 0.5, 0.55), Vec3(1.05, 0.3, 0.45), Vec3(0.25, 0.25, 0.5), Vec3(1.02, 1.03, 0.42)}) {
    np.find(s, x, 0.2, cand, {}, a);
    std::vector<Index> shuffled = cand;
    shuffled.insert(shuffled.end(), cand.begin(), cand.begin() + 7);  // duplicates
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    np.find(s, x, 0.2, shuffled, {}, b);
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(a[0].facet, b[0].facet);
    EXPECT_EQ(a[0].overlap, b[0].overlap);
    EXPECT_EQ(a[0].normal, b[0].normal);
  }
}

TEST(FacetContactGeometry, CentreAboveAQuadCentreNodeGivesOneContact) {
  // Above the centre node x0 four facets tie at their shared vertex.
  FacetSet s;
  s.build(box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 1)));
  SphereFacetNarrowPhase np;
  std::vector<FacetContact> c;
  np.find(s, Vec3(0.5, 0.5, 1.1), 0.2, all_facets(s), {}, c);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].overlap, 0.1, 1e-15);
  EXPECT_EQ(c[0].normal, Vec3::UnitZ());
  EXPECT_EQ(c[0].region, TriangleRegion::kVertex2);
  EXPECT_NEAR(c[0].xi, 0.0, 1e-15);
  EXPECT_NEAR(c[0].eta, 0.0, 1e-15);
}

TEST(FacetContactGeometry, NoCandidatesOrNoOverlapGivesNoContact) {
  FacetSet s;
  s.build(box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 1)));
  SphereFacetNarrowPhase np;
  std::vector<FacetContact> c(3);
  np.find(s, Vec3(0.5, 0.5, 1.1), 0.2, {}, {}, c);
  EXPECT_TRUE(c.empty());
  np.find(s, Vec3(0.5, 0.5, 1.3), 0.2, all_facets(s), {}, c);
  EXPECT_TRUE(c.empty());
  // A centre deep inside the block (more than r from every face) is not a new contact.
  np.find(s, Vec3(0.5, 0.5, 0.5), 0.2, all_facets(s), {}, c);
  EXPECT_TRUE(c.empty());
}
