#include "fedem/coupling/facet_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <new>

#include "fedem/core/error.hpp"
#include "unit/coupling/box_mesh.hpp"

// Count heap allocations, to check that refresh() allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using fedem::coupling::test::append_mesh;
using fedem::coupling::test::box_mesh;
namespace fe = fedem::fe;

namespace {

/// Check every facet against the definition: corners from the quad's nodes, centre node of
/// Eq. 11, unit right-hand normal, bounding box of the three corners.
void expect_matches_positions(const FacetSet& s, const std::vector<Vec3>& x) {
  for (Index q = 0; q < s.quad_count(); ++q) {
    const auto& n = s.quad_nodes(q);
    const Vec3 c = 0.25 * (x[n[0]] + x[n[1]] + x[n[2]] + x[n[3]]);
    EXPECT_LT((s.quad_centre(q) - c).norm(), 1e-15);
    for (int k = 0; k < 4; ++k) {
      const Index f = 4 * q + k;
      EXPECT_EQ(FacetSet::facet_quad(f), q);
      EXPECT_EQ(s.vertex(f, 0), x[n[k]]);
      EXPECT_EQ(s.vertex(f, 1), x[n[(k + 1) % 4]]);
      EXPECT_EQ(s.vertex(f, 2), s.quad_centre(q));
      const Vec3 nf = (x[n[(k + 1) % 4]] - x[n[k]]).cross(c - x[n[k]]).normalized();
      EXPECT_LT((s.normal(f) - nf).norm(), 1e-14);
      for (int j = 0; j < 3; ++j) {
        EXPECT_TRUE((s.vertex(f, j).array() >= s.box_min(f).array()).all());
        EXPECT_TRUE((s.vertex(f, j).array() <= s.box_max(f).array()).all());
      }
      for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(s.box_min(f)[d], std::min({s.vertex(f, 0)[d], s.vertex(f, 1)[d], s.vertex(f, 2)[d]}));
        EXPECT_EQ(s.box_max(f)[d], std::max({s.vertex(f, 0)[d], s.vertex(f, 1)[d], s.vertex(f, 2)[d]}));
      }
    }
  }
}

}  // namespace

TEST(FacetSet, NoMeshBuildsNothing) {
  FacetSet s;
  s.build(fe::Mesh{});
  EXPECT_TRUE(s.empty());
  EXPECT_EQ(s.facet_count(), 0);
  EXPECT_EQ(s.patch_count(), 0);
  s.refresh({});  // nothing to do, no error
}

TEST(FacetSet, BoxOfTwoBricksHasTenQuadsOfFourOutwardFacets) {
  const fe::Mesh m = box_mesh(2, 1, 1, Vec3(0, 0, 0), Vec3(2.0, 1.0, 0.5), fe::MemberTag::kLongitudinal, 3);
  FacetSet s;
  s.build(m);
  // 2 × (2·1 + 2·1 + 1·1) = 10 exterior faces (the shared face is interior).
  ASSERT_EQ(s.quad_count(), 10);
  EXPECT_EQ(s.facet_count(), 40);
  EXPECT_EQ(s.patch_count(), 1);
  expect_matches_positions(s, m.nodes);
  const Vec3 body_centre(1.0, 0.5, 0.25);
  for (Index f = 0; f < s.facet_count(); ++f) {
    // Outward: a box face's normal is the axis pointing away from the box centre.
    const Vec3 centroid = (s.vertex(f, 0) + s.vertex(f, 1) + s.vertex(f, 2)) / 3.0;
    const Vec3& n = s.normal(f);
    EXPECT_NEAR(n.norm(), 1.0, 1e-15);
    EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0, 1e-15) << "a box facet's normal is an axis";
    EXPECT_GT(n.dot(centroid - body_centre), 0.0);
    EXPECT_EQ(s.facet_member(f), fe::MemberTag::kLongitudinal);
    EXPECT_EQ(s.facet_member_index(f), 3);
    EXPECT_EQ(s.facet_patch(f), 0);
  }
  // Element and local face: the quad's nodes are that element face's nodes.
  for (Index q = 0; q < s.quad_count(); ++q) {
    const auto& face = fe::kHex8Faces[s.quad_local_face(q)];
    for (int i = 0; i < 4; ++i) EXPECT_EQ(s.quad_nodes(q)[i], m.elements[s.quad_element(q)][face[i]]);
  }
}

TEST(FacetSet, RefreshFollowsTheNodesWithoutAllocating) {
  const fe::Mesh m = box_mesh(2, 2, 1, Vec3(0, 0, 0), Vec3(1.0, 1.0, 0.2));
  FacetSet s;
  s.build(m);
  // A warping deformation: quads become non-planar and the centre node moves off the corners' plane.
  std::vector<Vec3> x = m.nodes;
  for (Vec3& p : x) p += Vec3(0.1 * p.y(), -0.05 * p.z(), 0.2 * p.x() * p.y() + 0.03 * p.x());
  const long before = g_allocations.load();
  s.refresh(x);
  EXPECT_EQ(g_allocations.load(), before) << "refresh must not allocate";
  expect_matches_positions(s, x);
}

TEST(FacetSet, RefreshOfListedQuadsEqualsAFullRefreshThereAndLeavesTheRest) {
  const fe::Mesh m = box_mesh(2, 2, 1, Vec3(0, 0, 0), Vec3(1.0, 1.0, 0.2));
  FacetSet partial, full;
  partial.build(m);
  full.build(m);
  std::vector<Vec3> x = m.nodes;
  for (Vec3& p : x) p += Vec3(0.1 * p.y(), -0.05 * p.z(), 0.2 * p.x() * p.y() + 0.03 * p.x());
  const std::array<Index, 3> listed{5, 1, 7};  // any order
  const long before = g_allocations.load();
  partial.refresh_quads(x, listed);
  EXPECT_EQ(g_allocations.load(), before) << "refresh_quads must not allocate";
  full.refresh(x);
  FacetSet reference;
  reference.build(m);  // the reference positions
  for (Index q = 0; q < partial.quad_count(); ++q) {
    const bool in = std::find(listed.begin(), listed.end(), q) != listed.end();
    const FacetSet& expected = in ? full : reference;
    EXPECT_EQ(partial.quad_centre(q), expected.quad_centre(q)) << "quad " << q;
    for (Index f = 4 * q; f < 4 * q + 4; ++f) {
      for (int j = 0; j < 3; ++j) EXPECT_EQ(partial.vertex(f, j), expected.vertex(f, j));
      EXPECT_EQ(partial.normal(f), expected.normal(f));  // bitwise: the same arithmetic
      EXPECT_EQ(partial.box_min(f), expected.box_min(f));
      EXPECT_EQ(partial.box_max(f), expected.box_max(f));
    }
  }
  EXPECT_THROW(partial.refresh_quads(std::vector<Vec3>(3, Vec3::Zero()), listed), fedem::Error);
}

TEST(FacetSet, RefreshRejectsTooFewPositions) {
  FacetSet s;
  s.build(box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 1)));
  EXPECT_THROW(s.refresh(std::vector<Vec3>(3, Vec3::Zero())), fedem::Error);
}

TEST(FacetSet, PatchesAreConnectedSurfacesOfOneMember) {
  // Two members sharing nodes: two patches. The same member in two separate bodies: two
  // patches. The same member, connected: one patch.
  fe::Mesh joined = box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 1), fe::MemberTag::kLongitudinal, 0);
  append_mesh(joined, box_mesh(1, 1, 1, Vec3(1, 0, 0), Vec3(1, 1, 1), fe::MemberTag::kJunction, 0), true);
  FacetSet s;
  s.build(joined);
  EXPECT_EQ(s.quad_count(), 10);
  EXPECT_EQ(s.patch_count(), 2);
  for (Index q = 0; q < s.quad_count(); ++q)
    EXPECT_EQ(s.quad_patch(q), s.quad_member(q) == fe::MemberTag::kLongitudinal ? 0 : 1);

  fe::Mesh apart = box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 1));
  append_mesh(apart, box_mesh(1, 1, 1, Vec3(3, 0, 0), Vec3(1, 1, 1)), true);
  s.build(apart);
  EXPECT_EQ(s.quad_count(), 12);
  EXPECT_EQ(s.patch_count(), 2);

  fe::Mesh one = box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 1));
  append_mesh(one, box_mesh(1, 1, 1, Vec3(1, 0, 0), Vec3(1, 1, 1)), true);
  s.build(one);
  EXPECT_EQ(s.quad_count(), 10);
  EXPECT_EQ(s.patch_count(), 1);
}

TEST(FacetSet, ZeroAreaFacetTakesTheQuadNormal) {
  // A repeated vertex: one facet of a face has zero area and takes the quad's diagonal normal.
  fe::Mesh m = box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 1));
  FacetSet s;
  s.build(m);
  std::vector<Vec3> x = m.nodes;
  // Top face of the brick is {4, 5, 6, 7}; move node 5 onto node 4: facet (x4, x5, x0) collapses.
  x[5] = x[4];
  s.refresh(x);
  for (Index q = 0; q < s.quad_count(); ++q) {
    if (s.quad_local_face(q) != 1) continue;
    for (int k = 0; k < 4; ++k) {
      const Index f = 4 * q + k;
      EXPECT_NEAR(s.normal(f).norm(), 1.0, 1e-15);
      EXPECT_GT(s.normal(f).z(), 0.0) << "the top face still points up";
    }
  }
}
