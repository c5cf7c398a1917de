/// The narrow phase joined to the DE contact law (Eqs. 4-7) and the force split (Eq. 12) on a
/// fixed block, without the FE solver: the parts of the coupled step that depend only on
/// geometry.
///  - A sphere settles under gravity on the top face of a fixed block: the contact force
///    balances its weight, and the nodal shares sum to the weight and split by the bilinear
///    shape functions of the face at the point under the centre (analytic for a rectangle).
///  - A sphere dragged across the top at constant height, over the quads' diagonals and the
///    seam between two members: one contact throughout, F_N = K_N Δ_N, and once sliding the
///    tangential force stays at the Coulomb limit μ F_N, with no drop where the contact changes
///    facet (the history follows the sphere) or member (the history is handed over).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <vector>

#include "fedem/coupling/facet_contact_geometry.hpp"
#include "fedem/coupling/facet_set.hpp"
#include "fedem/coupling/quad_face.hpp"
#include "fedem/de/contact_law.hpp"
#include "unit/coupling/box_mesh.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using fedem::coupling::test::append_mesh;
using fedem::coupling::test::box_mesh;
namespace de = fedem::de;
namespace fe = fedem::fe;

namespace {

/// One sphere against a fixed FE surface, stepping the contact law with per-patch history.
class SphereOnSurface {
 public:
  SphereOnSurface(const FacetSet& s, const de::ContactParameters& p) : facets_(s), params_(p) {
    all_.resize(static_cast<std::size_t>(s.facet_count()));
    std::iota(all_.begin(), all_.end(), Index{0});
  }
  /// Contact forces on the sphere at centre x moving at v (no spin) over dt.
  const std::vector<FacetContact>& contacts(const Vec3& x, double r, const Vec3& v, double dt,
                                            std::vector<Vec3>& forces) {
    std::vector<PatchSide> sides;
    for (const auto& [patch, h] : history_) sides.push_back({patch, h.normal});
    narrow_.find(facets_, x, r, all_, sides, contacts_);
    std::map<Index, de::ContactHistory> next;
    forces.clear();
    for (const FacetContact& c : contacts_) {
      de::ContactHistory h;
      if (auto it = history_.find(c.patch); it != history_.end()) h = it->second;
      else if (auto from = history_.find(c.inherits_from); from != history_.end()) h = from->second;  // seam
      const auto g = facet_contact_kinematics(c, x, r, v, Vec3::Zero(), Vec3::Zero());
      forces.push_back(de::contact_law<de::Rolling::kOff>(g, params_, h, dt).force);
      next[c.patch] = h;
    }
    history_ = std::move(next);
    return contacts_;
  }

 private:
  const FacetSet& facets_;
  de::ContactParameters params_;
  std::vector<Index> all_;
  SphereFacetNarrowPhase narrow_;
  std::vector<FacetContact> contacts_;
  std::map<Index, de::ContactHistory> history_;
};

}  // namespace

TEST(FacetContactLaw, SphereRestingOnAFixedBlockSplitsItsWeightByTheShapeFunctions) {
  // Two bricks of unequal length: the top faces are rectangles [0, 0.6] × [0, 0.5] and
  // [0.6, 1.0] × [0, 0.5] at z = 0.3.
  fe::Mesh m = box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(0.6, 0.5, 0.3));
  append_mesh(m, box_mesh(1, 1, 1, Vec3(0.6, 0, 0), Vec3(0.4, 0.5, 0.3)), true);
  FacetSet s;
  s.build(m);
  const double r = 0.01, rho = 2650.0, e = 1e8, g = 9.81;
  const double mass = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const auto p = facet_contact_parameters(e, e, r, 0.5, 0.5, 0.0, 0.0);
  SphereOnSurface sim(s, p);
  // Leapfrog with Cundall local damping (λ = 0.2), from just touching, off the face centre.
  Vec3 x(0.83, 0.17, 0.3 + r), v = Vec3::Zero();
  const double dt = 0.1 * std::sqrt(mass / p.kn);
  std::vector<Vec3> forces;
  for (int step = 0; step < 20000; ++step) {
    sim.contacts(x, r, v, dt, forces);
    Vec3 f(0.0, 0.0, -mass * g);
    for (const Vec3& fc : forces) f += fc;
    for (int d = 0; d < 3; ++d) f[d] -= 0.2 * std::abs(f[d]) * (v[d] > 0 ? 1.0 : v[d] < 0 ? -1.0 : 0.0);
    v += dt * f / mass;
    x += dt * v;
  }
  const auto& c = sim.contacts(x, r, v, dt, forces);
  ASSERT_EQ(c.size(), 1u);
  const Vec3 weight(0.0, 0.0, mass * g);
  EXPECT_LT((forces[0] - weight).norm(), 1e-6 * weight.norm()) << "at rest the contact carries the weight";
  EXPECT_NEAR(c[0].overlap, mass * g / p.kn, 1e-6 * mass * g / p.kn);  // Δ_N = m g / K_N, K_N = E r
  // Eq. 12 on the second top face: for a rectangle x ∈ [0.6, 1.0], y ∈ [0, 0.5] the natural
  // coordinates are affine in x and y.
  const auto corners = s.quad_corners(c[0].quad);
  ASSERT_EQ(s.quad_local_face(c[0].quad), 1);  // ζ = +1: the top
  const double xi_exact = -1.0 + 2.0 * (x.x() - 0.6) / 0.4;
  const double eta_exact = -1.0 + 2.0 * x.y() / 0.5;
  // Corner 0 of the top face {4, 5, 6, 7} is the brick's node 4, at (0.6, 0, 0.3): ξ runs
  // along x and η along y.
  EXPECT_LT((corners[0] - Vec3(0.6, 0.0, 0.3)).norm(), 1e-15);
  EXPECT_NEAR(c[0].xi, xi_exact, 1e-12);
  EXPECT_NEAR(c[0].eta, eta_exact, 1e-12);
  const auto shares = quad_distribute_force(-forces[0], c[0].xi, c[0].eta);  // reaction on the nodes
  const auto n = quad_shape_functions(xi_exact, eta_exact);
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(shares[i].z(), -n[i] * forces[0].z(), 1e-12 * weight.norm());
    sum += shares[i];
  }
  EXPECT_LT((sum + forces[0]).norm(), 1e-14 * weight.norm());  // Σ N_i = 1 up to round-off
  EXPECT_LT((sum + weight).norm(), 1e-6 * weight.norm());
}

TEST(FacetContactLaw, DraggedSphereKeepsItsFrictionAcrossFacetsAndMembers) {
  // A rib element and a junction element, tops flush at z = 0.2, each top split into four
  // facets: the path crosses diagonals of both quads and the seam between them.
  fe::Mesh m = box_mesh(1, 1, 1, Vec3(0, 0, 0), Vec3(1, 1, 0.2), fe::MemberTag::kLongitudinal, 0);
  append_mesh(m, box_mesh(1, 1, 1, Vec3(1, 0, 0), Vec3(1, 1, 0.2), fe::MemberTag::kJunction, 0), true);
  FacetSet s;
  s.build(m);
  const double r = 0.05, delta = 1e-4, mu = 0.4;
  const auto p = facet_contact_parameters(1e8, 1e8, r, 0.5, mu, 0.0, 0.0);
  SphereOnSurface sim(s, p);
  const Vec3 v(0.5, 0.12, 0.0);
  const double dt = 1e-4;
  Vec3 x(0.2, 0.3, 0.2 + r - delta);
  std::vector<Vec3> forces;
  std::map<Index, int> facets_seen;
  Index last_facet = -1, last_patch = -1;
  int facet_changes = 0, patch_changes = 0;
  bool sliding = false;
  for (int step = 0; x.x() < 1.8; ++step, x += v * dt) {
    const auto& c = sim.contacts(x, r, v, dt, forces);
    ASSERT_EQ(c.size(), 1u) << "step " << step;
    const double fn = forces[0].dot(c[0].normal);
    const Vec3 ft = forces[0] - fn * c[0].normal;
    EXPECT_NEAR(fn, p.kn * delta, 1e-9 * p.kn * delta);
    if (ft.norm() >= mu * fn * (1 - 1e-12)) sliding = true;
    if (sliding) {
      // At the Coulomb limit and opposing the motion, every step, whatever facet is under it.
      EXPECT_NEAR(ft.norm(), mu * fn, 1e-9 * mu * fn) << "step " << step;
      EXPECT_LT((ft.normalized() + v.normalized()).norm(), 1e-9) << "step " << step;
    }
    if (last_facet >= 0 && c[0].facet != last_facet) ++facet_changes;
    if (last_patch >= 0 && c[0].patch != last_patch) ++patch_changes;
    last_facet = c[0].facet;
    last_patch = c[0].patch;
  }
  EXPECT_TRUE(sliding);
  EXPECT_GE(facet_changes, 3);
  EXPECT_EQ(patch_changes, 1);
}
