/// The stable-step bound of Eqs. 2-3: the Gershgorin estimate λ_m = max_i (Σ_j |K_ij| + k_i)/M_ii
/// is never below the true largest eigenvalue of M⁻¹K (dense eigen-solve of small meshes, with
/// and without springs at nodes), and the step it gives runs stably (undamped, many steps).
#include <gtest/gtest.h>

#include <random>

#include "fedem/fe/box_mesh.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "verification/fe/dense_modes.hpp"
#include "verification/fe/direct_solve.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

struct Case {
  int nx, ny, nz;
  Vec3 size;
  Hex8Formulation element;
  unsigned seed;
};

Mesh shaken(const Case& c) {
  Mesh m = make_box_mesh(c.nx, c.ny, c.nz, c.size);
  std::mt19937 rng(c.seed);
  std::uniform_real_distribution<double> shake(-0.1, 0.1);
  const Vec3 h(c.size.x() / c.nx, c.size.y() / c.ny, c.size.z() / c.nz);
  for (auto& x : m.nodes) x += Vec3(shake(rng) * h.x(), shake(rng) * h.y(), shake(rng) * h.z());
  m.validate();
  return m;
}

std::vector<bool> fixed_dofs(const Mesh& m) {
  std::vector<bool> fixed(static_cast<std::size_t>(3 * m.node_count()), false);
  for (Index n : m.node_sets.at("x_min"))
    for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * n + c)] = true;
  return fixed;
}

const Case kCases[] = {
    {2, 2, 1, Vec3(0.02, 0.02, 0.002), Hex8Formulation::kStandard, 1},
    {3, 2, 2, Vec3(0.03, 0.01, 0.01), Hex8Formulation::kStandard, 2},
    {4, 1, 1, Vec3(0.04, 0.005, 0.0008), Hex8Formulation::kIncompatibleModes, 3},
    {2, 3, 2, Vec3(0.01, 0.03, 0.005), Hex8Formulation::kIncompatibleModes, 4},
};

}  // namespace

class StepBound : public ::testing::TestWithParam<Case> {};

TEST_P(StepBound, GershgorinIsNeverBelowTheLargestEigenvalue) {
  const Case c = GetParam();
  const Mesh m = shaken(c);
  const ElasticMaterial material(2.8e9, 0.3, 946.0);
  for (auto mass : {MassKind::kPhysical, MassKind::kFictitious}) {
    RelaxationSettings s;
    s.mass = mass;
    s.element = c.element;
    RelaxationSolver solver(m, material, s);
    solver.constrain("x_min");
    const Eigen::VectorXd masses = solver.masses();
    const SparseMatrix& k = solver.stiffness().matrix();
    const double lambda_max = fedem::fe::testing::free_eigenvalues(k, masses, fixed_dofs(m)).maxCoeff();
    EXPECT_LE(lambda_max, solver.time_step_report().lambda_bound * (1.0 + 1e-12));
    EXPECT_GT(lambda_max, 0.0);
  }
}

TEST_P(StepBound, BoundIncludesSpringsAtNodes) {
  // Real springs k_i at some nodes (added to K's diagonal in the reference): the bound given the
  // same k_i through add_node_stiffness still covers the stiffened system.
  const Case c = GetParam();
  const Mesh m = shaken(c);
  RelaxationSettings s;
  s.mass = MassKind::kPhysical;
  s.element = c.element;
  RelaxationSolver solver(m, ElasticMaterial(2.8e9, 0.3, 946.0), s);
  solver.constrain("x_min");
  SparseMatrix k = solver.stiffness().matrix();
  const double k_spring = 5.0 * solver.stiffness().absolute_row_sums().maxCoeff();
  for (Index n : m.node_sets.at("x_max")) {
    solver.add_node_stiffness(n, k_spring);
    for (int d = 0; d < 3; ++d) k.coeffRef(3 * n + d, 3 * n + d) += k_spring;
  }
  const double lambda_max = fedem::fe::testing::free_eigenvalues(k, solver.masses(), fixed_dofs(m)).maxCoeff();
  EXPECT_LE(lambda_max, solver.time_step_report().lambda_bound * (1.0 + 1e-12));
}

TEST_P(StepBound, TheBoundStepIsStableUndamped) {
  // Δt exactly at the Gershgorin bound (safety 1), no damping, a suddenly applied tip load:
  // every mode oscillates with bounded amplitude. For a linear system the modal response to a
  // step load never exceeds twice the static one divided by √(1 − (ωΔt/2)²); we allow 20× the
  // static displacement, far below what an unstable mode reaches in 20,000 steps.
  const Case c = GetParam();
  const Mesh m = shaken(c);
  const ElasticMaterial material(2.8e9, 0.3, 946.0);
  RelaxationSettings s;
  s.mass = MassKind::kPhysical;
  s.element = c.element;
  s.time_step_safety = 1.0;
  s.damping = DampingKind::kFixed;
  s.damping_coefficient = 0.0;
  RelaxationSolver solver(m, material, s);
  solver.constrain("x_min");
  Eigen::VectorXd load = Eigen::VectorXd::Zero(3 * m.node_count());
  for (Index n : m.node_sets.at("x_max")) {
    solver.set_nodal_load(n, Vec3(1.0, 0.5, -2.0));
    load.segment<3>(3 * n) = Vec3(1.0, 0.5, -2.0);
  }
  const Eigen::VectorXd u_static = fedem::fe::testing::direct_solve(solver.stiffness().matrix(), load, fixed_dofs(m),
                                                                    Eigen::VectorXd::Zero(3 * m.node_count()));
  double peak = 0.0;
  for (int step = 0; step < 20000; ++step) {
    solver.step();
    peak = std::max(peak, solver.displacements().cwiseAbs().maxCoeff());
  }
  EXPECT_LE(peak, 20.0 * u_static.cwiseAbs().maxCoeff());
  EXPECT_DOUBLE_EQ(solver.time_step_report().ratio(), 1.0);
}

INSTANTIATE_TEST_SUITE_P(SmallMeshes, StepBound, ::testing::ValuesIn(kCases));
