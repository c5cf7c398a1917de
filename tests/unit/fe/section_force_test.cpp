#include "fedem/fe/section_force.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "fedem/core/error.hpp"
#include "fedem/fe/geogrid.hpp"

namespace fedem::fe {
namespace {

/// A small grid, placed off the origin and rotated so that the section axis is not a global axis.
GeogridParams small_grid() {
  GeogridParams p;
  p.length = 0.1;
  p.width = 0.06;
  p.longitudinal_count = 2;
  p.transverse_count = 3;
  p.longitudinal_width = 4e-3;
  p.transverse_width = 5e-3;
  p.longitudinal_thickness = p.transverse_thickness = p.junction_thickness = 1e-3;
  p.elements_across = 2;
  p.elements_along = 4;
  p.origin = Vec3(0.3, -0.1, 0.05);
  p.orientation = (Eigen::AngleAxisd(0.7, Vec3::UnitZ()) * Eigen::AngleAxisd(0.3, Vec3::UnitX())).toRotationMatrix();
  return p;
}

/// Displacement of uniaxial stress σ_xx = E ε along the grid's local x: u = R diag(1, −ν, −ν) Rᵀ ε (X − X₀).
/// Hex8 reproduces a linear field exactly, so every element carries exactly this stress.
Eigen::VectorXd uniaxial_field(const Mesh& m, const GeogridParams& p, double strain, double nu) {
  const Mat3 g = p.orientation * Vec3(1.0, -nu, -nu).asDiagonal() * p.orientation.transpose() * strain;
  Eigen::VectorXd u(3 * m.node_count());
  for (Index n = 0; n < m.node_count(); ++n) u.segment<3>(3 * n) = g * (m.nodes[static_cast<std::size_t>(n)] - p.origin);
  return u;
}

Vec3 local_point(const GeogridParams& p, double x) { return p.origin + p.orientation * Vec3(x, 0, 0); }

TEST(SectionForce, UniaxialStressGivesEATimesStrainWithBothMethods) {
  const GeogridParams p = small_grid();
  const Mesh m = make_geogrid(p);
  const ElasticMaterial material(2.0e9, 0.3);
  const double strain = 0.01;
  const Eigen::VectorXd u = uniaxial_field(m, p, strain, 0.3);
  const double expected = material.young_modulus() * strain * p.longitudinal_width * p.longitudinal_thickness;
  const Vec3 axis = p.orientation.col(0);
  const double pitch = p.length / p.transverse_count;
  for (Hex8Formulation f : {Hex8Formulation::kStandard, Hex8Formulation::kIncompatibleModes}) {
    const SectionModel model{m, material, f};
    // Mid-segment node plane, the front face and the back face of a junction (the back face has no
    // member element behind it: the nodal method uses the elements ahead), an off-node section.
    const double x0 = transverse_member_x(p, 1);
    for (double x : {x0 + 0.5 * pitch, x0 - 0.5 * p.transverse_width, x0 + 0.5 * p.transverse_width}) {
      const SectionPlane s{local_point(p, x), axis};
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(member_section_force(model, u, j, s, SectionForceMethod::kNodalForces), expected, 1e-9 * expected)
            << "x = " << x;
        EXPECT_NEAR(member_section_force(model, u, j, s, SectionForceMethod::kGaussStress), expected, 1e-9 * expected)
            << "x = " << x;
      }
      EXPECT_NEAR(mean_longitudinal_section_force(model, u, s), expected, 1e-9 * expected);
    }
    const SectionPlane inside{local_point(p, x0 + 0.3 * pitch), axis};
    EXPECT_NEAR(member_section_force(model, u, 1, inside, SectionForceMethod::kGaussStress), expected, 1e-9 * expected);
    // The clamp plane (first node plane) and the far-end plane are sections too.
    EXPECT_NEAR(member_section_force(model, u, 0, SectionPlane{local_point(p, 0.0), axis}), expected, 1e-9 * expected);
    EXPECT_NEAR(member_section_force(model, u, 0, SectionPlane{local_point(p, p.length), axis},
                                     SectionForceMethod::kGaussStress),
                expected, 1e-9 * expected);
  }
}

TEST(SectionForce, CompressionIsNegative) {
  const GeogridParams p = small_grid();
  const Mesh m = make_geogrid(p);
  const ElasticMaterial material(2.0e9, 0.3);
  const Eigen::VectorXd u = uniaxial_field(m, p, -0.002, 0.3);
  const SectionModel model{m, material};
  const SectionPlane s{local_point(p, transverse_member_x(p, 0) + 0.5 * p.length / 3), p.orientation.col(0)};
  EXPECT_LT(member_section_force(model, u, 0, s), 0.0);
}

TEST(SectionForce, RefusesSectionsItCannotEvaluate) {
  const GeogridParams p = small_grid();
  const Mesh m = make_geogrid(p);
  const ElasticMaterial material(2.0e9, 0.3);
  const Eigen::VectorXd u = uniaxial_field(m, p, 0.01, 0.3);
  const SectionModel model{m, material};
  const Vec3 axis = p.orientation.col(0);
  const double pitch = p.length / p.transverse_count;
  const SectionPlane inside{local_point(p, transverse_member_x(p, 1) + 0.3 * pitch), axis};
  EXPECT_THROW((void)member_section_force(model, u, 0, inside, SectionForceMethod::kNodalForces), InputError);
  EXPECT_THROW((void)member_section_force(model, u, 2, inside, SectionForceMethod::kGaussStress), InputError);
  const SectionPlane outside{local_point(p, -0.05), axis};
  EXPECT_THROW((void)member_section_force(model, u, 0, outside, SectionForceMethod::kGaussStress), InputError);
  EXPECT_THROW((void)member_section_force(model, u, 0, outside, SectionForceMethod::kNodalForces), InputError);
  EXPECT_THROW((void)member_section_force(model, u.head(30), 0, inside, SectionForceMethod::kGaussStress), InputError);
  EXPECT_THROW((void)member_section_force(model, u, 0, SectionPlane{inside.point, 2.0 * axis},
                                          SectionForceMethod::kGaussStress),
               InputError);
  Mesh untagged = m;
  untagged.member.assign(untagged.member.size(), MemberTag::kNone);
  EXPECT_EQ(longitudinal_member_count(untagged), 0);
  EXPECT_EQ(longitudinal_member_count(m), 2);
  EXPECT_THROW((void)mean_longitudinal_section_force(SectionModel{untagged, material}, u, inside), InputError);
}

TEST(SectionForce, ProfileGroupsNodesIntoStations) {
  Mesh m;
  // Five nodes on two stations s = 0 (three nodes) and s ≈ 1 (two nodes 1e-9 apart), unsorted.
  m.nodes = {Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1 + 1e-9, 2, 0), Vec3(0, 0, 3)};
  Eigen::VectorXd u(15);
  for (int n = 0; n < 5; ++n) u.segment<3>(3 * n) = Vec3(n, 2 * n, 0);
  const auto profile = displacement_profile_along(m, u, {0, 1, 2, 3, 4}, SectionPlane{}, 1e-6);
  ASSERT_EQ(profile.size(), 2u);
  EXPECT_EQ(profile[0].node_count, 3);
  EXPECT_NEAR(profile[0].s, 0.0, 1e-15);
  EXPECT_TRUE(profile[0].displacement.isApprox(Vec3(7.0 / 3.0, 14.0 / 3.0, 0)));  // nodes 1, 2, 4
  EXPECT_EQ(profile[1].node_count, 2);
  EXPECT_NEAR(profile[1].s, 1.0 + 0.5e-9, 1e-15);
  EXPECT_TRUE(profile[1].displacement.isApprox(Vec3(1.5, 3.0, 0)));  // nodes 0, 3
  // With no tolerance the two nodes near s = 1 are stations of their own.
  EXPECT_EQ(displacement_profile_along(m, u, {0, 1, 2, 3, 4}, SectionPlane{}, 0.0).size(), 3u);
  EXPECT_THROW((void)displacement_profile_along(m, u, {7}, SectionPlane{}, 1e-6), InputError);
}

}  // namespace
}  // namespace fedem::fe
