/// The automatic FE step stays stable and the relaxation converges over the range of inputs a
/// case may bring: E from 1 MPa to 210 GPa, member thickness 0.2 mm to 20 mm, physical and
/// fictitious masses. A step forced above the true limit 2/√λ_max diverges and is stopped with a
/// message naming the step and its bound.
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "fedem/core/error.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "verification/fe/dense_modes.hpp"
#include "verification/fe/direct_solve.hpp"
#include "verification/fe/small_geogrid.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

/// Clamp pulled by 0.5 % of the grid length, far end held: relax, then compare with the direct
/// solution of the same problem.
void pull_and_check(double e, double thickness, MassKind mass) {
  const Mesh mesh = make_geogrid(fedem::fe::testing::small_geogrid_params(thickness));
  const ElasticMaterial material(e, 0.3, 946.0);
  RelaxationSettings s;
  s.mass = mass;
  RelaxationSolver solver(mesh, material, s);
  solver.constrain("far_end");
  const Index clamp = solver.constrain("clamp");
  const Vec3 pull(3e-4, 0.0, 0.0);
  solver.move_constraint(clamp, pull, pull.norm() / (200.0 * solver.time_step()));
  const FeTimeStepReport report = solver.time_step_report();
  EXPECT_LE(report.ratio(), 1.0);
  const RelaxationResult r = solver.run_to_convergence(1e-8, 300000);
  ASSERT_TRUE(r.converged) << "residual ratio " << r.residual_ratio << " after " << r.steps << " steps";

  const Index ndof = 3 * mesh.node_count();
  std::vector<bool> fixed(static_cast<std::size_t>(ndof), false);
  Eigen::VectorXd prescribed = Eigen::VectorXd::Zero(ndof);
  for (const char* set : {"far_end", "clamp"})
    for (Index n : mesh.node_sets.at(set))
      for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * n + c)] = true;
  for (Index n : mesh.node_sets.at("clamp")) prescribed.segment<3>(3 * n) = pull;
  const Eigen::VectorXd u =
      fedem::fe::testing::direct_solve(solver.stiffness().matrix(), Eigen::VectorXd::Zero(ndof), fixed, prescribed);
  // Residual ratio 1e-8 with condition numbers up to ~1e5 (20 mm ribs 5 mm wide): 1e-4 relative.
  EXPECT_LT((solver.displacements() - u).norm() / u.norm(), 1e-4);
}

}  // namespace

class StepStability : public ::testing::TestWithParam<std::tuple<double, double, MassKind>> {};

TEST_P(StepStability, AutomaticStepIsStableAndConverges) {
  const auto [e, thickness, mass] = GetParam();
  pull_and_check(e, thickness, mass);
}

INSTANTIATE_TEST_SUITE_P(ModulusThicknessMass, StepStability,
                         ::testing::Combine(::testing::Values(1e6, 2.8e9, 210e9),
                                            ::testing::Values(0.2e-3, 2e-3, 20e-3),
                                            ::testing::Values(MassKind::kPhysical, MassKind::kFictitious)));

TEST(StepStability, StepAboveTheTrueLimitDivergesAndIsCaught) {
  const Mesh mesh = make_geogrid(fedem::fe::testing::small_geogrid_params(0.76e-3));
  const ElasticMaterial material(2.8e9, 0.3, 946.0);
  RelaxationSettings probe;
  probe.mass = MassKind::kPhysical;
  RelaxationSolver p(mesh, material, probe);
  p.constrain("far_end");
  std::vector<bool> fixed(static_cast<std::size_t>(3 * mesh.node_count()), false);
  for (Index n : mesh.node_sets.at("far_end"))
    for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * n + c)] = true;
  const double lambda_max = fedem::fe::testing::free_eigenvalues(p.stiffness().matrix(), p.masses(), fixed).maxCoeff();
  const double limit = 2.0 / std::sqrt(lambda_max);  // Eq. 2 with the true λ_max

  RelaxationSettings s = probe;
  s.time_step = 1.05 * limit;
  RelaxationSolver solver(mesh, material, s);
  solver.constrain("far_end");
  for (Index n : mesh.node_sets.at("clamp")) solver.set_nodal_load(n, Vec3(1.0, 0.0, 0.0));
  try {
    solver.run_to_convergence(1e-8, 100000);
    FAIL() << "a step 5 % above the stability limit did not diverge";
  } catch (const fedem::InstabilityError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("exceeds the Gershgorin stability bound"), std::string::npos) << what;
    EXPECT_NE(what.find("reduce the step"), std::string::npos) << what;
  }
  EXPECT_GT(solver.time_step_report().ratio(), 1.05);  // the Gershgorin bound lies below the limit
  EXPECT_TRUE(solver.displacements().allFinite());
}

TEST(StepStability, SameProblemJustBelowTheLimitDoesNotDiverge) {
  // Companion of the test above: at 0.95 × the true limit the same undamped run stays bounded,
  // so it is the step, not the load, that the divergence comes from.
  const Mesh mesh = make_geogrid(fedem::fe::testing::small_geogrid_params(0.76e-3));
  const ElasticMaterial material(2.8e9, 0.3, 946.0);
  RelaxationSettings s;
  s.mass = MassKind::kPhysical;
  RelaxationSolver p(mesh, material, s);
  p.constrain("far_end");
  std::vector<bool> fixed(static_cast<std::size_t>(3 * mesh.node_count()), false);
  for (Index n : mesh.node_sets.at("far_end"))
    for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * n + c)] = true;
  const double lambda_max = fedem::fe::testing::free_eigenvalues(p.stiffness().matrix(), p.masses(), fixed).maxCoeff();
  s.time_step = 0.95 * 2.0 / std::sqrt(lambda_max);
  RelaxationSolver solver(mesh, material, s);
  solver.constrain("far_end");
  for (Index n : mesh.node_sets.at("clamp")) solver.set_nodal_load(n, Vec3(1.0, 0.0, 0.0));
  EXPECT_NO_THROW(solver.run_to_convergence(1e-8, 100000));
  EXPECT_TRUE(solver.displacements().allFinite());
}
