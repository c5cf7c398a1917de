/// Eq. 12 transfer, impulse averaging, contact stiffness at nodes and the Eq. 13 split, on
/// hand-made contact records (no solver).
#include "fedem/coupling/force_transfer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "fedem/core/error.hpp"
#include "fedem/coupling/facet_set.hpp"
#include "fedem/coupling/resistance_split.hpp"
#include "unit/coupling/box_mesh.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using fedem::coupling::test::append_mesh;
using fedem::coupling::test::box_mesh;
namespace fe = fedem::fe;

namespace {

FacetContactRecord record(Index quad, double xi, double eta, const Vec3& force, const Vec3& normal) {
  FacetContactRecord c;
  c.sphere = 0;
  c.quad = quad;
  c.xi = xi;
  c.eta = eta;
  c.force = force;
  c.normal = normal;
  c.normal_force = force.dot(normal);
  c.kn = 1e5;
  c.kt = 3e4;
  return c;
}

/// The top quad (local face 1) of element 0.
Index top_quad(const FacetSet& s) {
  for (Index q = 0; q < s.quad_count(); ++q)
    if (s.quad_element(q) == 0 && s.quad_local_face(q) == 1) return q;
  return -1;
}

}  // namespace

TEST(ForceTransfer, SharesSumToTheReactionAndKeepItsMoment) {
  fe::Mesh m = box_mesh(1, 1, 1, Vec3::Zero(), Vec3(0.4, 0.3, 0.1));
  FacetSet s;
  s.build(m);
  const Index q = top_quad(s);
  ASSERT_GE(q, 0);
  const Vec3 f(0.3, -0.2, -2.0);
  const double xi = 0.3, eta = -0.55;
  const auto c = record(q, xi, eta, f, Vec3::UnitZ());
  Eigen::VectorXd nodal = Eigen::VectorXd::Zero(3 * m.node_count());
  add_nodal_shares(s, std::span(&c, 1), 1.0, nodal);
  Vec3 sum = Vec3::Zero(), moment = Vec3::Zero();
  for (Index n = 0; n < m.node_count(); ++n) {
    sum += nodal.segment<3>(3 * n);
    moment += m.nodes[static_cast<std::size_t>(n)].cross(Vec3(nodal.segment<3>(3 * n)));
  }
  EXPECT_LT((sum + f).norm(), 1e-15 * f.norm());
  // On a flat rectangle x(ξ, η) is affine, so the shares have the moment of −F at x(ξ, η).
  const Vec3 point = quad_interpolate(s.quad_corners(q), xi, eta);
  EXPECT_LT((moment - point.cross(-f)).norm(), 1e-14);
}

TEST(ForceTransfer, ImpulseAveragesOverTheSubsteps) {
  fe::Mesh m = box_mesh(1, 1, 1, Vec3::Zero(), Vec3(1, 1, 1));
  FacetSet s;
  s.build(m);
  const Index q = top_quad(s);
  InterfaceImpulse j;
  j.resize(m.node_count());
  const auto a = record(q, 0.0, 0.0, Vec3(0, 0, -4.0), Vec3::UnitZ());
  const auto b = record(q, 0.0, 0.0, Vec3(0, 0, -1.0), Vec3::UnitZ());
  j.add(s, std::span(&a, 1), 1e-4);
  j.add(s, std::span(&b, 1), 3e-4);
  Eigen::VectorXd avg;
  j.average(avg);
  double fz = 0.0;
  for (Index n = 0; n < m.node_count(); ++n) fz += avg(3 * n + 2);
  EXPECT_NEAR(fz, (4.0 * 1e-4 + 1.0 * 3e-4) / 4e-4, 1e-12);  // time-weighted mean, not the last force
  EXPECT_DOUBLE_EQ(j.duration(), 4e-4);
}

TEST(ForceTransfer, NodeStiffnessBoundsTheContactSpringsRowSums) {
  fe::Mesh m = box_mesh(1, 1, 1, Vec3::Zero(), Vec3(1, 1, 1));
  FacetSet s;
  s.build(m);
  const Index q = top_quad(s);
  const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
  const auto c = record(q, 0.2, -0.4, -n, n);
  std::vector<double> per_node(static_cast<std::size_t>(m.node_count()));
  contact_node_stiffness(s, std::span(&c, 1), per_node);
  // The spring the contact adds: N_i N_j (K_N n nᵀ + K_T (I − n nᵀ)) between corner nodes.
  const Eigen::Matrix3d k = c.kn * n * n.transpose() + c.kt * (Eigen::Matrix3d::Identity() - n * n.transpose());
  const auto shape = quad_shape_functions(c.xi, c.eta);
  const auto& nodes = s.quad_nodes(q);
  for (std::size_t i = 0; i < 4; ++i) {
    double max_row = 0.0;
    for (int a = 0; a < 3; ++a) {
      double row = 0.0;
      for (std::size_t j2 = 0; j2 < 4; ++j2)
        for (int b = 0; b < 3; ++b) row += std::abs(shape[i] * shape[j2] * k(a, b));
      max_row = std::max(max_row, row);
    }
    EXPECT_GE(per_node[static_cast<std::size_t>(nodes[i])], max_row * (1 - 1e-14));
    EXPECT_LE(per_node[static_cast<std::size_t>(nodes[i])], 1.37 * c.kn * shape[i]);
  }
}

TEST(ResistanceSplit, BearingIsTheNormalForceOnTransverseFacesFacingThePull) {
  // A transverse brick and a longitudinal brick side by side.
  fe::Mesh m = box_mesh(1, 1, 1, Vec3::Zero(), Vec3(0.01, 0.1, 0.01), fe::MemberTag::kTransverse, 2);
  append_mesh(m, box_mesh(1, 1, 1, Vec3(0.01, 0, 0), Vec3(0.1, 0.01, 0.01), fe::MemberTag::kLongitudinal, 0), true);
  FacetSet s;
  s.build(m);
  auto find = [&](fe::MemberTag tag, int face) {
    for (Index q = 0; q < s.quad_count(); ++q)
      if (s.quad_member(q) == tag && s.quad_local_face(q) == face) return q;
    return Index{-1};
  };
  const Index front = find(fe::MemberTag::kTransverse, 5);  // ξ = −1: outward normal −x
  const Index top_t = find(fe::MemberTag::kTransverse, 1);
  const Index top_l = find(fe::MemberTag::kLongitudinal, 1);
  ASSERT_GE(front, 0);
  // A sphere pressing on the −x face with F_N = 3 N and a shear of 0.5 N along z; two spheres on
  // the tops with shear along x.
  std::vector<FacetContactRecord> c{record(front, 0, 0, Vec3(-3.0, 0.0, 0.5), -Vec3::UnitX()),
                                    record(top_t, 0, 0, Vec3(0.4, 0.0, 2.0), Vec3::UnitZ()),
                                    record(top_l, 0, 0, Vec3(-0.7, 0.1, 2.0), Vec3::UnitZ())};
  c[0].normal_force = 3.0;
  c[1].normal_force = c[2].normal_force = 2.0;
  const ResistanceSplit r = split_resistance(s, c, Vec3::UnitX());
  EXPECT_DOUBLE_EQ(r.bearing, 3.0);          // −F_N n · x on the grid = +3
  EXPECT_DOUBLE_EQ(r.friction, -0.4 + 0.7);  // shear on both tops (the front's shear is along z)
  EXPECT_NEAR(r.friction + r.bearing, r.total.x(), 1e-15);
  ASSERT_EQ(r.members.size(), 2u);
  EXPECT_EQ(r.members[0].tag, fe::MemberTag::kLongitudinal);
  EXPECT_EQ(r.members[1].tag, fe::MemberTag::kTransverse);
  EXPECT_EQ(r.members[1].index, 2);
  EXPECT_EQ(r.members[1].contacts, 2);
  EXPECT_THROW(split_resistance(s, c, Vec3::Zero()), fedem::InputError);
}
