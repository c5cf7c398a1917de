/// A sphere moved along paths over small hex8 meshes: across faces and the internal
/// diagonals of the split quads, over edges and vertices, across the seam between two members,
/// into the corner between two members, and through a thin member. The narrow phase is given
/// every facet as a candidate (the meshes are tiny), and each step's contact normals are fed
/// back as the side history, as the coupled stepper will do.
///
/// Independent answers: the distance from a point outside an axis-aligned box to the box is
/// |x − clamp(x, lo, hi)| with the closest point clamp(x, lo, hi), so for a box mesh the overlap
/// and normal are known exactly at every position whatever the facets are.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <vector>

#include "fedem/coupling/facet_contact_geometry.hpp"
#include "fedem/coupling/facet_set.hpp"
#include "fedem/coupling/quad_face.hpp"
#include "fedem/fe/geogrid.hpp"
#include "unit/coupling/box_mesh.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using fedem::coupling::test::append_mesh;
using fedem::coupling::test::box_mesh;
namespace fe = fedem::fe;

namespace {

/// Steps a sphere along a list of centres, carrying the side history between steps.
class PathRunner {
 public:
  explicit PathRunner(const FacetSet& s) : facets_(s), all_(static_cast<std::size_t>(s.facet_count())) {
    std::iota(all_.begin(), all_.end(), Index{0});
  }
  /// Contacts at centre x; with_history = false forgets the previous step's sides.
  const std::vector<FacetContact>& step(const Vec3& x, double r, bool with_history = true) {
    if (!with_history) sides_.clear();
    narrow_.find(facets_, x, r, all_, sides_, contacts_);
    sides_.clear();
    for (const FacetContact& c : contacts_) sides_.push_back({c.patch, c.normal});
    return contacts_;
  }
  void forget() { sides_.clear(); }

 private:
  const FacetSet& facets_;
  std::vector<Index> all_;
  SphereFacetNarrowPhase narrow_;
  std::vector<PatchSide> sides_;
  std::vector<FacetContact> contacts_;
};

std::vector<Vec3> segment(const Vec3& a, const Vec3& b, int steps) {
  std::vector<Vec3> p;
  for (int i = 0; i <= steps; ++i) p.push_back(a + (b - a) * (double(i) / steps));
  return p;
}

struct BoxAnswer {
  double overlap;
  Vec3 normal;
};
BoxAnswer box_answer(const Vec3& x, const Vec3& lo, const Vec3& hi, double r) {
  const Vec3 c = x.cwiseMax(lo).cwiseMin(hi);
  const double d = (x - c).norm();
  return {r - d, (x - c) / d};
}

/// Walks a path over an axis-aligned box mesh and checks every step against the exact answer:
/// one contact, the exact overlap and normal; and between steps no jump larger than the step
/// allows: |ΔΔ_N| ≤ |Δx| (the distance is 1-Lipschitz) and |Δn| ≤ 2 |Δx| / d_min (the projection
/// onto a convex set is non-expansive). Returns the facets the contact visited.
std::set<Index> walk_box(const FacetSet& s, const std::vector<Vec3>& path, const Vec3& lo, const Vec3& hi, double r) {
  PathRunner run(s);
  std::set<Index> visited;
  FacetContact prev;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& c = run.step(path[i], r);
    const BoxAnswer exact = box_answer(path[i], lo, hi, r);
    if (c.size() != 1u) {
      ADD_FAILURE() << c.size() << " contacts at step " << i << ", centre " << path[i].transpose();
      return visited;
    }
    EXPECT_NEAR(c[0].overlap, exact.overlap, 1e-12) << "step " << i;
    EXPECT_LT((c[0].normal - exact.normal).norm(), 1e-12) << "step " << i;
    EXPECT_FALSE(c[0].behind);
    visited.insert(c[0].facet);
    if (i > 0) {
      const double dx = (path[i] - path[i - 1]).norm();
      const double d_min = r - std::max(c[0].overlap, prev.overlap);
      EXPECT_LE(std::abs(c[0].overlap - prev.overlap), dx * (1 + 1e-9) + 1e-15);
      EXPECT_LE((c[0].normal - prev.normal).norm(), 2.0 * dx / d_min + 1e-12);
    }
    prev = c[0];
  }
  return visited;
}

}  // namespace

TEST(FacetContactPaths, SlidingAcrossAFaceAndTheQuadDiagonals) {
  // 2 × 2 × 1 bricks: the top is four quads, sixteen facets. A straight path at constant height
  // crosses facets of several quads through their diagonals and the element edges.
  const Vec3 lo(0, 0, 0), hi(2, 2, 0.5);
  FacetSet s;
  s.build(box_mesh(2, 2, 1, lo, hi - lo));
  const double r = 0.3;
  const auto visited = walk_box(s, segment(Vec3(0.1, 0.3, 0.75), Vec3(1.9, 1.6, 0.75), 900), lo, hi, r);
  // The path must cross internal diagonals (two facets of one quad) and element edges.
  std::map<Index, int> facets_per_quad;
  for (Index f : visited) ++facets_per_quad[FacetSet::facet_quad(f)];
  int most = 0;
  for (const auto& [q, count] : facets_per_quad) most = std::max(most, count);
  EXPECT_GE(facets_per_quad.size(), 3u);
  EXPECT_GE(most, 3);
}

TEST(FacetContactPaths, OverAnEdge) {
  const Vec3 lo(0, 0, 0), hi(2, 1, 0.5);
  FacetSet s;
  s.build(box_mesh(2, 1, 1, lo, hi - lo));
  const double r = 0.3, rho = 0.27;  // constant overlap 0.03 around the edge
  // Around the top edge x = 2, z = 0.5: along the top, a quarter circle about the edge, down the side.
  std::vector<Vec3> path = segment(Vec3(1.5, 0.37, 0.5 + rho), Vec3(2.0, 0.37, 0.5 + rho), 200);
  for (int i = 1; i <= 300; ++i) {
    const double a = 0.5 * std::numbers::pi * (1.0 - i / 300.0);
    path.push_back(Vec3(2.0 + rho * std::cos(a), 0.37, 0.5 + rho * std::sin(a)));
  }
  for (const Vec3& p : segment(Vec3(2.0 + rho, 0.37, 0.5), Vec3(2.0 + rho, 0.37, 0.1), 200)) path.push_back(p);
  walk_box(s, path, lo, hi, r);
  // A straight pass over the edge at constant height: overlap shrinks as the sphere leaves.
  walk_box(s, segment(Vec3(1.6, 0.61, 0.75), Vec3(2.15, 0.61, 0.75), 600), lo, hi, r);
}

TEST(FacetContactPaths, OverAVertex) {
  const Vec3 lo(0, 0, 0), hi(2, 1, 0.5);
  FacetSet s;
  s.build(box_mesh(2, 1, 1, lo, hi - lo));
  const double r = 0.3;
  // Diagonally over the corner (2, 1, 0.5), through the vertex region (centre in the octant).
  walk_box(s, segment(Vec3(1.8, 0.75, 0.7), Vec3(2.15, 1.12, 0.62), 700), lo, hi, r);
  // On a sphere of radius 0.28 about the corner: from the top-face region over the vertex.
  std::vector<Vec3> path;
  for (int i = 0; i <= 600; ++i) {
    const double t = i / 600.0;
    const Vec3 u = ((1 - t) * Vec3(-0.4, -0.3, 1.0) + t * Vec3(1.0, 0.8, -0.3)).normalized();
    path.push_back(hi + 0.28 * u);
  }
  walk_box(s, path, lo, hi, r);
}

TEST(FacetContactPaths, WarpedFacesStayContinuous) {
  // Raise the middle node of the top of a 2 × 2 block: the four top quads are non-planar and
  // their facets meet at creases, convex along some half-diagonals, concave along others.
  fe::Mesh m = box_mesh(2, 2, 1, Vec3(0, 0, 0), Vec3(2, 2, 0.5));
  const Index middle_top = 1 + 3 * (1 + 3 * 1);  // node (1, 1, 1)
  ASSERT_NEAR((m.nodes[middle_top] - Vec3(1, 1, 0.5)).norm(), 0.0, 1e-15);
  m.nodes[middle_top].z() += 0.12;
  FacetSet s;
  s.build(m);
  // Largest angle between the normals of two facets of the top (bounds any normal jump at a crease).
  double crease = 0.0;
  for (Index f = 0; f < s.facet_count(); ++f)
    for (Index g = 0; g < s.facet_count(); ++g)
      if (s.normal(f).z() > 0.5 && s.normal(g).z() > 0.5)
        crease = std::max(crease, (s.normal(f) - s.normal(g)).norm());
  PathRunner run(s);
  const double r = 0.3;
  const auto path = segment(Vec3(0.15, 0.4, 0.8), Vec3(1.85, 1.3, 0.8), 1000);
  FacetContact prev;
  std::set<Index> visited;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& c = run.step(path[i], r);
    ASSERT_EQ(c.size(), 1u) << "step " << i;
    visited.insert(c[0].facet);
    // Independent overlap: r − the distance to the facets sampled on a barycentric grid.
    double brute = INFINITY, lmax = 0.0;
    for (Index f = 0; f < s.facet_count(); ++f) {
      const Vec3 &a = s.vertex(f, 0), &b = s.vertex(f, 1), &cc = s.vertex(f, 2);
      lmax = std::max({lmax, (b - a).norm(), (cc - b).norm(), (a - cc).norm()});
      constexpr int n = 60;
      for (int u = 0; u <= n; ++u)
        for (int v = 0; u + v <= n; ++v)
          brute = std::min(brute, (path[i] - (a * u + b * v + cc * (n - u - v)) / n).norm());
    }
    EXPECT_LE(r - brute, c[0].overlap + 1e-12);
    EXPECT_LE(c[0].overlap, r - brute + lmax / 60 + 1e-12);
    if (i > 0) {
      const double dx = (path[i] - path[i - 1]).norm();
      const double d_min = r - std::max(c[0].overlap, prev.overlap);
      EXPECT_LE(std::abs(c[0].overlap - prev.overlap), dx * (1 + 1e-9));
      // Convex creases: non-expansive; a concave crease may turn n by at most its crease angle.
      EXPECT_LE((c[0].normal - prev.normal).norm(), 2.0 * dx / d_min + crease + 1e-12);
    }
    EXPECT_TRUE(c[0].natural_converged);
    prev = c[0];
  }
  EXPECT_GE(visited.size(), 6u);
}

TEST(FacetContactPaths, FlushSeamBetweenTwoMembersGivesOneContact) {
  // A longitudinal rib element and a junction element side by side, tops flush: the sphere
  // slides across the seam and feels one flat surface, attributed to the member under it.
  fe::Mesh m = box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 0.2), fe::MemberTag::kLongitudinal, 0);
  append_mesh(m, box_mesh(1, 1, 1, Vec3(1, 0, 0), Vec3(1, 1, 0.2), fe::MemberTag::kJunction, 0), true);
  FacetSet s;
  s.build(m);
  ASSERT_EQ(s.patch_count(), 2);
  const double r = 0.3;
  PathRunner run(s);
  const auto path = segment(Vec3(0.5, 0.45, 0.45), Vec3(1.5, 0.55, 0.45), 1000);
  Index previous_patch = -1;
  int handovers = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& c = run.step(path[i], r);
    ASSERT_EQ(c.size(), 1u) << "step " << i << " x = " << path[i].x();
    // The contact that takes over at the seam names the one it replaces (history handover).
    if (previous_patch >= 0 && c[0].patch != previous_patch) {
      EXPECT_EQ(c[0].inherits_from, previous_patch);
      ++handovers;
    } else {
      EXPECT_EQ(c[0].inherits_from, -1);
    }
    previous_patch = c[0].patch;
    EXPECT_NEAR(c[0].overlap, 0.05, 1e-12);
    EXPECT_LT((c[0].normal - Vec3::UnitZ()).norm(), 1e-12);
    const fe::MemberTag under = s.facet_member(c[0].facet);
    if (path[i].x() < 1.0 - 1e-9) {
      EXPECT_EQ(under, fe::MemberTag::kLongitudinal);
    }
    if (path[i].x() > 1.0 + 1e-9) {
      EXPECT_EQ(under, fe::MemberTag::kJunction);
    }
  }
  EXPECT_EQ(handovers, 1);
}

TEST(FacetContactPaths, ConcaveCornerBetweenTwoMembersGivesTwoContacts) {
  // An L: member A (two bricks, z ∈ [0, 0.2]) with member B standing on its second brick
  // (x ∈ [1, 2], z ∈ [0.2, 1.2]). A sphere in the corner touches A's top and B's side.
  fe::Mesh m = box_mesh(2, 1, 1, Vec3(0, 0, 0), Vec3(2, 1, 0.2), fe::MemberTag::kLongitudinal, 0);
  append_mesh(m, box_mesh(1, 1, 1, Vec3(1, 0, 0.2), Vec3(1, 1, 1), fe::MemberTag::kTransverse, 0), true);
  FacetSet s;
  s.build(m);
  const double r = 0.3;
  PathRunner run(s);
  // Approach the corner horizontally at 0.25 above A: B's contact must appear from zero overlap.
  const auto path = segment(Vec3(0.3, 0.5, 0.45), Vec3(0.75, 0.5, 0.45), 450);
  bool two_seen = false;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& c = run.step(path[i], r);
    const double gap_b = 1.0 - path[i].x();  // distance to B's side face x = 1
    ASSERT_EQ(c.size(), gap_b < r ? 2u : 1u) << "step " << i;
    EXPECT_EQ(s.facet_member(c[0].facet), fe::MemberTag::kLongitudinal);
    EXPECT_NEAR(c[0].overlap, 0.05, 1e-12);
    EXPECT_LT((c[0].normal - Vec3::UnitZ()).norm(), 1e-12);
    if (c.size() == 2) {
      EXPECT_EQ(s.facet_member(c[1].facet), fe::MemberTag::kTransverse);
      EXPECT_NEAR(c[1].overlap, r - gap_b, 1e-12);
      EXPECT_LT((c[1].normal + Vec3::UnitX()).norm(), 1e-12);
      if (!two_seen) {
        EXPECT_LE(c[1].overlap, 1e-3 + 1e-12) << "B's contact starts from (near) zero overlap";
      }
      two_seen = true;
    }
  }
  EXPECT_TRUE(two_seen);
}

TEST(FacetContactPaths, ThinMemberPushesBackTheWayTheSphereCame) {
  // A plate 0.02 thick, a sphere of radius 0.1 driven down through it. With the side history
  // the sphere is always pushed back up through the top face: Δ_N = r + (0.02 − z) grows
  // steadily. Forgetting the history, the normal flips once the centre is past the mid-plane.
  const double t = 0.02, r = 0.1;
  FacetSet s;
  s.build(box_mesh(2, 2, 1, Vec3(0, 0, 0), Vec3(1, 1, t)));
  PathRunner run(s);
  const auto path = segment(Vec3(0.43, 0.58, t + 0.095), Vec3(0.43, 0.58, -0.09), 370);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const auto& c = run.step(path[i], r);
    ASSERT_EQ(c.size(), 1u) << "step " << i;
    EXPECT_LT((c[0].normal - Vec3::UnitZ()).norm(), 1e-12) << "step " << i << " z = " << path[i].z();
    EXPECT_NEAR(c[0].overlap, r - (path[i].z() - t), 1e-12);
    EXPECT_EQ(c[0].behind, path[i].z() < t);
  }
  // A single step that jumps from above the plate to below it (tunnelling), here above a mesh
  // node so the closest points are vertices: still pushed up.
  PathRunner jump(s);
  ASSERT_EQ(jump.step(Vec3(0.5, 0.5, t + 0.09), r).size(), 1u);
  const auto& c = jump.step(Vec3(0.5, 0.5, -0.05), r);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_GT(c[0].normal.z(), 0.99);
  EXPECT_NEAR(c[0].overlap, r + t + 0.05, 1e-12);
  // Control: without history, a centre just below the mid-plane is pushed out of the bottom.
  PathRunner fresh(s);
  const auto& f = fresh.step(Vec3(0.43, 0.58, 0.4 * t), r, false);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_LT(f[0].normal.z(), -0.99);
}

TEST(FacetContactPaths, GeogridRibIntoJunctionAndApertureCorner) {
  // A generated 2 × 2 geogrid (fe::make_geogrid), scaled up so a test sphere spans a rib.
  fe::GeogridParams g;
  g.length = 0.4;
  g.width = 0.4;
  g.longitudinal_count = 2;
  g.transverse_count = 2;
  g.longitudinal_width = 0.04;
  g.transverse_width = 0.04;
  g.longitudinal_thickness = g.transverse_thickness = g.junction_thickness = 0.02;
  g.elements_along = 3;
  const fe::Mesh m = fe::make_geogrid(g);
  FacetSet s;
  s.build(m);
  const double r = 0.015, top = 0.01;
  // Along the top of longitudinal member 0 (y = 0.1), through the junction at x = 0.1.
  {
    PathRunner run(s);
    std::set<fe::MemberTag> met;
    Index previous_patch = -1;
    int handovers = 0;
    for (const Vec3& x : segment(Vec3(0.03, 0.1, top + 0.012), Vec3(0.17, 0.1, top + 0.012), 700)) {
      const auto& c = run.step(x, r);
      ASSERT_EQ(c.size(), 1u) << "x = " << x.x();
      if (previous_patch >= 0 && c[0].patch != previous_patch) {
        EXPECT_EQ(c[0].inherits_from, previous_patch);
        ++handovers;
      }
      previous_patch = c[0].patch;
      EXPECT_NEAR(c[0].overlap, 0.003, 1e-12);
      EXPECT_LT((c[0].normal - Vec3::UnitZ()).norm(), 1e-12);
      met.insert(s.facet_member(c[0].facet));
    }
    EXPECT_EQ(met, (std::set<fe::MemberTag>{fe::MemberTag::kLongitudinal, fe::MemberTag::kJunction}));
    EXPECT_EQ(handovers, 2) << "rib segment -> junction -> next rib segment";
  }
  // In the aperture corner at (0.12, 0.12): 0.012 from the longitudinal rib's side (y = 0.12)
  // and 0.014 from the transverse rib's side (x = 0.12), at mid-thickness.
  {
    PathRunner run(s);
    const auto& c = run.step(Vec3(0.12 + 0.014, 0.12 + 0.012, 0.0), r);
    ASSERT_EQ(c.size(), 2u);
    std::set<fe::MemberTag> tags{s.facet_member(c[0].facet), s.facet_member(c[1].facet)};
    EXPECT_EQ(tags, (std::set<fe::MemberTag>{fe::MemberTag::kLongitudinal, fe::MemberTag::kTransverse}));
    for (const FacetContact& k : c) {
      const bool lon = s.facet_member(k.facet) == fe::MemberTag::kLongitudinal;
      EXPECT_NEAR(k.overlap, lon ? r - 0.012 : r - 0.014, 1e-12);
      EXPECT_LT((k.normal - (lon ? Vec3::UnitY() : Vec3::UnitX())).norm(), 1e-12);
    }
  }
  // A sphere larger than the thickness in the same corner also reaches the junction's top and
  // bottom corners (0.021 away), which lie on the ribs' surfaces: still two contacts.
  {
    PathRunner run(s);
    const double big = 0.03;
    const auto& c = run.step(Vec3(0.12 + 0.014, 0.12 + 0.012, 0.0), big);
    ASSERT_EQ(c.size(), 2u);
    for (const FacetContact& k : c) {
      const bool lon = s.facet_member(k.facet) == fe::MemberTag::kLongitudinal;
      EXPECT_NE(s.facet_member(k.facet), fe::MemberTag::kJunction);
      EXPECT_NEAR(k.overlap, lon ? big - 0.012 : big - 0.014, 1e-12);
    }
  }
}

TEST(FacetContactPaths, NaturalCoordinatesSplitTheForceLikeTheShapeFunctions) {
  // On a flat top face, the contact point's (ξ, η) maps back to the point, and Eq. 12's shares
  // reproduce the contact force and its moment about the quad's centre.
  const Vec3 lo(0, 0, 0), hi(2, 2, 0.5);
  FacetSet s;
  s.build(box_mesh(2, 2, 1, lo, hi - lo));
  PathRunner run(s);
  for (const Vec3& x : segment(Vec3(0.2, 0.3, 0.7), Vec3(1.7, 1.9, 0.7), 50)) {
    const auto& c = run.step(x, 0.3);
    ASSERT_EQ(c.size(), 1u);
    ASSERT_TRUE(c[0].natural_converged);
    const QuadCorners q = s.quad_corners(c[0].quad);
    EXPECT_LT((quad_interpolate(q, c[0].xi, c[0].eta) - c[0].facet_point).norm(), 1e-12);
    EXPECT_LT((c[0].facet_point - Vec3(x.x(), x.y(), 0.5)).norm(), 1e-12);
    const Vec3 f = 1e3 * c[0].normal + Vec3(30.0, -20.0, 0.0);
    const auto shares = quad_distribute_force(f, c[0].xi, c[0].eta);
    Vec3 sum = Vec3::Zero(), moment = Vec3::Zero();
    const Vec3 centre = s.quad_centre(c[0].quad);
    for (int i = 0; i < 4; ++i) {
      sum += shares[i];
      moment += (q[i] - centre).cross(shares[i]);
    }
    EXPECT_LT((sum - f).norm(), 1e-12 * f.norm());
    EXPECT_LT((moment - (c[0].facet_point - centre).cross(f)).norm(), 1e-12 * f.norm());
  }
}
