/// Dynamic relaxation must converge to the static solution K u = P: compared here with a direct
/// sparse Cholesky solve (Eigen SimplicialLDLT) of the same problem, to 1e-6 relative, for loads
/// and prescribed displacements, physical and fictitious masses, adaptive and fixed damping.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "fedem/fe/box_mesh.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "verification/fe/direct_solve.hpp"
#include "verification/fe/small_geogrid.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;
using fedem::fe::testing::direct_solve;

namespace {

/// Reference: the direct solution with the solver's own constraints, loads and prescribed values.
Eigen::VectorXd reference(const RelaxationSolver& s, const SparseMatrix& k, const Eigen::VectorXd& loads,
                          const std::vector<Index>& fixed_nodes, const std::vector<Index>& moved_nodes,
                          const Vec3& moved_by) {
  const Index ndof = 3 * s.node_count();
  std::vector<bool> fixed(static_cast<std::size_t>(ndof), false);
  Eigen::VectorXd prescribed = Eigen::VectorXd::Zero(ndof);
  for (Index n : fixed_nodes)
    for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * n + c)] = true;
  for (Index n : moved_nodes)
    for (int c = 0; c < 3; ++c) {
      fixed[static_cast<std::size_t>(3 * n + c)] = true;
      prescribed(3 * n + c) = moved_by(c);
    }
  return direct_solve(k, loads, fixed, prescribed);
}

double relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

/// Short cantilever (L/h = 10) with a tip load in −z and a side load in +y.
struct Cantilever {
  Mesh mesh = make_box_mesh(10, 2, 2, Vec3(0.02, 0.004, 0.002));
  Eigen::VectorXd loads = Eigen::VectorXd::Zero(3 * mesh.node_count());
  Cantilever() {
    for (Index n : mesh.node_sets.at("x_max")) loads.segment<3>(3 * n) = Vec3(0.0, 0.2, -1.0);
  }
};

}  // namespace

class RelaxationVsDirect : public ::testing::TestWithParam<std::tuple<Hex8Formulation, MassKind>> {};

TEST_P(RelaxationVsDirect, CantileverUnderNodalLoads) {
  const auto [element, mass] = GetParam();
  Cantilever c;
  RelaxationSettings s;
  s.element = element;
  s.mass = mass;
  const ElasticMaterial material(2.8e9, 0.3, 946.0);
  RelaxationSolver solver(c.mesh, material, s);
  const auto& root = c.mesh.node_sets.at("x_min");
  solver.constrain(root);
  for (Index n = 0; n < c.mesh.node_count(); ++n) solver.set_nodal_load(n, c.loads.segment<3>(3 * n));
  const RelaxationResult r = solver.run_to_convergence(1e-11, 400000);
  ASSERT_TRUE(r.converged) << r.residual_ratio;
  const Eigen::VectorXd u =
      reference(solver, assemble_stiffness(c.mesh, material, element), c.loads, root, {}, Vec3::Zero());
  EXPECT_LT(relative_error(solver.displacements(), u), 1e-6);
}

TEST_P(RelaxationVsDirect, GeogridPulledByItsClamp) {
  const auto [element, mass] = GetParam();
  const Mesh mesh = make_geogrid(fedem::fe::testing::small_geogrid_params());
  RelaxationSettings s;
  s.element = element;
  s.mass = mass;
  const ElasticMaterial material(2.8e9, 0.3, 946.0);
  RelaxationSolver solver(mesh, material, s);
  const Index far = solver.constrain("far_end");
  const Index clamp = solver.constrain("clamp");
  const Vec3 pull(5e-4, 0.0, 0.0);
  solver.move_constraint(clamp, pull, pull.norm() / (500.0 * solver.time_step()));
  const RelaxationResult r = solver.run_to_convergence(1e-11, 400000);
  ASSERT_TRUE(r.converged) << r.residual_ratio;
  const SparseMatrix k = assemble_stiffness(mesh, material, element);
  const Eigen::VectorXd u = reference(solver, k, Eigen::VectorXd::Zero(3 * mesh.node_count()),
                                      mesh.node_sets.at("far_end"), mesh.node_sets.at("clamp"), pull);
  EXPECT_LT(relative_error(solver.displacements(), u), 1e-6);
  // The clamp force is the reaction K u summed over the clamp nodes, balanced by the far end.
  const Eigen::VectorXd f = k * u;
  Vec3 clamp_force = Vec3::Zero();
  for (Index n : mesh.node_sets.at("clamp")) clamp_force += f.segment<3>(3 * n);
  EXPECT_NEAR(solver.reaction(clamp).x(), clamp_force.x(), 1e-6 * clamp_force.x());
  EXPECT_NEAR(solver.reaction(far).x(), -clamp_force.x(), 1e-6 * clamp_force.x());
}

INSTANTIATE_TEST_SUITE_P(ElementsAndMasses, RelaxationVsDirect,
                         ::testing::Combine(::testing::Values(Hex8Formulation::kStandard,
                                                              Hex8Formulation::kIncompatibleModes),
                                            ::testing::Values(MassKind::kPhysical, MassKind::kFictitious)));

TEST(RelaxationVsDirect, FixedDampingAtTheLowestModeConverges) {
  // Fixed c = 2 ω₁ (critical damping of the lowest mode), ω₁² the smallest eigenvalue of
  // M⁻¹K_ff from a dense eigen-solve: the classic choice that adaptive damping approximates.
  Cantilever c;
  const ElasticMaterial material(2.8e9, 0.3);
  RelaxationSettings probe;
  RelaxationSolver solver0(c.mesh, material, probe);
  solver0.constrain("x_min");
  const Eigen::VectorXd m = solver0.masses();
  const Eigen::MatrixXd k = Eigen::MatrixXd(assemble_stiffness(c.mesh, material));
  std::vector<Index> free;
  std::vector<bool> fixed(static_cast<std::size_t>(k.rows()), false);
  for (Index n : c.mesh.node_sets.at("x_min"))
    for (int d = 0; d < 3; ++d) fixed[static_cast<std::size_t>(3 * n + d)] = true;
  for (Index i = 0; i < k.rows(); ++i)
    if (!fixed[static_cast<std::size_t>(i)]) free.push_back(i);
  Eigen::MatrixXd a(free.size(), free.size());
  for (std::size_t i = 0; i < free.size(); ++i)
    for (std::size_t j = 0; j < free.size(); ++j)
      a(static_cast<Index>(i), static_cast<Index>(j)) = k(free[i], free[j]) / std::sqrt(m(free[i]) * m(free[j]));
  const double omega1 = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues()(0));

  RelaxationSettings s;
  s.damping = DampingKind::kFixed;
  s.damping_coefficient = 2.0 * omega1;
  RelaxationSolver solver(c.mesh, material, s);
  solver.constrain("x_min");
  for (Index n = 0; n < c.mesh.node_count(); ++n) solver.set_nodal_load(n, c.loads.segment<3>(3 * n));
  const RelaxationResult r = solver.run_to_convergence(1e-11, 400000);
  ASSERT_TRUE(r.converged) << r.residual_ratio;
  const Eigen::VectorXd u =
      reference(solver, assemble_stiffness(c.mesh, material), c.loads, c.mesh.node_sets.at("x_min"), {}, Vec3::Zero());
  EXPECT_LT(relative_error(solver.displacements(), u), 1e-6);
  EXPECT_DOUBLE_EQ(solver.damping_coefficient(), 2.0 * omega1);
}
