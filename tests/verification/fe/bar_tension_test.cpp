/// A prismatic bar in uniaxial tension, relaxed by the dynamic relaxation solver: the end
/// displacement is F L / (E A), the lateral contraction −ν ε, and the support reaction balances
/// the load (force control) or equals E A δ / L (displacement control). The uniform stress state
/// is exactly representable by hex8 bricks, so the only error is the relaxation tolerance.
#include <gtest/gtest.h>

#include "fedem/fe/box_mesh.hpp"
#include "fedem/fe/relaxation_solver.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

constexpr double kL = 0.2, kB = 0.01, kH = 0.002, kE = 2.8e9, kNu = 0.3;
constexpr int kNx = 10, kNy = 2, kNz = 1;

/// Bar with rollers on x = 0: x held on the whole face, y on its y = 0 edge, z on its z = 0
/// edge, which removes the rigid modes without restraining the Poisson contraction.
RelaxationSolver make_bar(MassKind mass, Index& support) {
  RelaxationSettings s;
  s.mass = mass;
  RelaxationSolver solver(make_box_mesh(kNx, kNy, kNz, Vec3(kL, kB, kH)), ElasticMaterial(kE, kNu, 946.0), s);
  const Mesh& m = solver.mesh();
  support = solver.constrain("x_min", {true, false, false});
  std::vector<Index> y_edge, z_edge;
  for (Index n : m.node_sets.at("x_min")) {
    if (m.nodes[static_cast<std::size_t>(n)].y() == 0.0) y_edge.push_back(n);
    if (m.nodes[static_cast<std::size_t>(n)].z() == 0.0) z_edge.push_back(n);
  }
  solver.constrain(y_edge, {false, true, false});
  solver.constrain(z_edge, {false, false, true});
  return solver;
}

}  // namespace

class BarTension : public ::testing::TestWithParam<MassKind> {};

TEST_P(BarTension, ForceControlGivesFLOverEA) {
  Index support = 0;
  RelaxationSolver solver = make_bar(GetParam(), support);
  const double force = 500.0;  // [N]
  // Consistent nodal forces of a uniform traction on the x = L face (bilinear quads).
  const Mesh& m = solver.mesh();
  for (Index n : m.node_sets.at("x_max")) {
    const Vec3& x = m.nodes[static_cast<std::size_t>(n)];
    const double wy = (x.y() == 0.0 || x.y() == kB) ? 0.5 : 1.0;
    const double wz = 0.5;  // kNz = 1: both nodes through the thickness are on an edge
    solver.set_nodal_load(n, Vec3(force * wy * wz / kNy, 0, 0));
  }
  const RelaxationResult r = solver.run_to_convergence(1e-10, 200000);
  ASSERT_TRUE(r.converged) << r.residual_ratio;
  const double strain = force / (kE * kB * kH);
  for (Index n = 0; n < m.node_count(); ++n) {
    const Vec3& x = m.nodes[static_cast<std::size_t>(n)];
    const Vec3 exact(strain * x.x(), -kNu * strain * x.y(), -kNu * strain * x.z());
    EXPECT_NEAR(solver.displacement(n).x(), exact.x(), 1e-6 * strain * kL) << n;
    EXPECT_NEAR(solver.displacement(n).y(), exact.y(), 1e-6 * strain * kL) << n;
    EXPECT_NEAR(solver.displacement(n).z(), exact.z(), 1e-6 * strain * kL) << n;
  }
  EXPECT_NEAR(solver.reaction(support).x(), -force, 1e-6 * force);
}

TEST_P(BarTension, DisplacementControlReactionIsEADeltaOverL) {
  Index support = 0;
  RelaxationSolver solver = make_bar(GetParam(), support);
  const Index clamp = solver.constrain("x_max", {true, false, false});
  const double delta = 1e-4;  // [m]
  solver.move_constraint(clamp, Vec3(delta, 0, 0), delta / (200.0 * solver.time_step()));
  const RelaxationResult r = solver.run_to_convergence(1e-10, 200000);
  ASSERT_TRUE(r.converged) << r.residual_ratio;
  EXPECT_FALSE(solver.constraint_moving(clamp));
  EXPECT_DOUBLE_EQ(solver.constraint_offset(clamp).x(), delta);
  const double ea_over_l = kE * kB * kH / kL;
  EXPECT_NEAR(solver.reaction(clamp).x(), ea_over_l * delta, 1e-6 * ea_over_l * delta);
  EXPECT_NEAR(solver.reaction(support).x(), -ea_over_l * delta, 1e-6 * ea_over_l * delta);
  // Nodes of the clamp sit exactly at the prescribed displacement.
  for (Index n : solver.mesh().node_sets.at("x_max")) EXPECT_DOUBLE_EQ(solver.displacement(n).x(), delta);
}

INSTANTIATE_TEST_SUITE_P(Masses, BarTension, ::testing::Values(MassKind::kPhysical, MassKind::kFictitious));
