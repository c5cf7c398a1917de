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

namespace {

/// The contact with one patch by the header's rule, evaluating every candidate (no pruning):
/// p = first argmin of |x − closest point|; the stored side decides between p and the first
/// nearest facet facing the side. The independent answer for the tests below.
struct Reference {
  bool contact = false;
  Index facet = -1;
  Vec3 point = Vec3::Zero();
  double overlap = 0.0;
};

Reference brute_force_contact(const FacetSet& s, const Vec3& x, double r, const Vec3& side) {
  struct Eval {
    TriangleClosestPoint cp;
    double d;
    bool outside;
  };
  std::vector<Eval> e;
  for (Index f = 0; f < s.facet_count(); ++f) {
    const TriangleClosestPoint cp = closest_point_on_triangle(x, s.vertex(f, 0), s.vertex(f, 1), s.vertex(f, 2));
    const Vec3 gap = x - cp.point;
    e.push_back({cp, gap.norm(), cp.region != TriangleRegion::kFace || gap.dot(s.normal(f)) >= 0.0});
  }
  auto first_min = [&](auto&& admit) {
    Index best = -1;
    for (Index f = 0; f < s.facet_count(); ++f)
      if (admit(f) && (best < 0 || e[static_cast<std::size_t>(f)].d < e[static_cast<std::size_t>(best)].d)) best = f;
    return best;
  };
  const Index b = first_min([](Index) { return true; });
  const Eval& eb = e[static_cast<std::size_t>(b)];
  const Vec3 dir_b = eb.d > 0.0 ? Vec3((x - eb.cp.point) / eb.d) : s.normal(b);
  Reference ref;
  auto set = [&](Index f, bool behind) {
    const Eval& ef = e[static_cast<std::size_t>(f)];
    ref.facet = f;
    ref.point = ef.cp.point;
    ref.overlap = behind ? r + ef.d : r - ef.d;
    ref.contact = ref.overlap > 0.0;
  };
  if (side == Vec3::Zero()) {
    if (eb.d < r) set(b, !eb.outside);
  } else if (eb.outside && dir_b.dot(side) > 0.0) {
    set(b, false);
  } else {
    Index f = first_min([&](Index g) { return s.normal(g).dot(side) > 0.0; });
    if (f < 0) f = b;
    set(f, (x - e[static_cast<std::size_t>(f)].cp.point).dot(side) < 0.0);
  }
  return ref;
}

}  // namespace

TEST(FacetContactGeometry, ContactIsTheNearestPointOverAllCandidatesOfThePatch) {
  // One patch of warped quads (nodes jittered), spheres all around and through it, with no
  // stored side, a random side, or the side of the contact found: the narrow phase (which skips
  // facets by their boxes) must give bitwise the facet, point and overlap of evaluating all.
  fedem::fe::Mesh m = box_mesh(3, 2, 1, Vec3(0, 0, 0), Vec3(1.0, 0.8, 0.3));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05), u(0.0, 1.0);
  for (Vec3& n : m.nodes) n += Vec3(jitter(rng), jitter(rng), jitter(rng));
  FacetSet s;
  s.build(m);
  ASSERT_EQ(s.patch_count(), 1);
  const std::vector<Index> cand = all_facets(s);
  const double r = 0.12;
  SphereFacetNarrowPhase np;
  std::vector<FacetContact> out;
  int contacts = 0, behind = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec3 x(-0.2 + 1.4 * u(rng), -0.2 + 1.2 * u(rng), -0.2 + 0.7 * u(rng));
    const Vec3 random_side = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    const Reference none = brute_force_contact(s, x, r, Vec3::Zero());
    for (const Vec3& side : {Vec3(Vec3::Zero()), random_side, none.contact ? Vec3::UnitZ() : random_side}) {
      const Reference ref = brute_force_contact(s, x, r, side);
      std::vector<PatchSide> sides;
      if (side != Vec3::Zero()) sides.push_back({0, side});
      np.find(s, x, r, cand, sides, out);
      ASSERT_EQ(out.size(), ref.contact ? 1u : 0u) << "trial " << trial;
      if (!ref.contact) continue;
      ++contacts;
      behind += out[0].behind;
      EXPECT_EQ(out[0].facet, ref.facet) << "trial " << trial;
      EXPECT_EQ(out[0].facet_point, ref.point) << "trial " << trial;
      EXPECT_EQ(out[0].overlap, ref.overlap) << "trial " << trial;
    }
  }
  EXPECT_GT(contacts, 1000);  // the scene exercises both outside and pushed-back contacts
  EXPECT_GT(behind, 100);
}

TEST(FacetContactGeometry, ExactTieGoesToTheFirstFacetWhateverItsBox) {
  // One hex whose top face is the plane z = 1 + y. Above its centre node x0 along the normal all
  // four top facets have x0 as their closest point, an exact tie (the dot products involved are
  // exact in binary); the first of them must win, although a later facet's box is nearer.
  fedem::fe::Mesh m = box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 1));
  for (Vec3& n : m.nodes)
    if (n.z() == 1.0) n.z() += n.y();
  FacetSet s;
  s.build(m);
  const Vec3 x0(0.5, 0.5, 1.5), x(0.5, 0.375, 1.625);
  std::vector<Index> tied;
  for (Index f = 0; f < s.facet_count(); ++f)
    if (closest_point_on_triangle(x, s.vertex(f, 0), s.vertex(f, 1), s.vertex(f, 2)).point == x0) tied.push_back(f);
  ASSERT_EQ(tied.size(), 4u);
  auto gap2 = [&](Index f) { return (s.box_min(f) - x).cwiseMax(x - s.box_max(f)).cwiseMax(0.0).squaredNorm(); };
  const auto nearest_box = *std::min_element(tied.begin(), tied.end(), [&](Index a, Index b) { return gap2(a) < gap2(b); });
  ASSERT_LT(gap2(nearest_box), gap2(tied[0]));  // the case the rule is about
  SphereFacetNarrowPhase np;
  std::vector<FacetContact> c;
  np.find(s, x, 0.2, all_facets(s), {}, c);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].facet, tied[0]);
  EXPECT_EQ(c[0].facet_point, x0);
  const PatchSide side{0, Vec3(0, -1, 1).normalized()};
  np.find(s, x, 0.2, all_facets(s), {&side, 1}, c);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].facet, tied[0]);
}
