#include "fedem/fe/relaxation_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fedem/core/error.hpp"
#include "fedem/fe/box_mesh.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

const ElasticMaterial kSteel(210e9, 0.3, 7850.0);

Mesh plate() { return make_box_mesh(4, 2, 1, Vec3(0.04, 0.02, 0.002)); }

}  // namespace

TEST(RelaxationSolver, RejectsBadInput) {
  RelaxationSettings s;
  s.mass_scale = 0.9;
  EXPECT_THROW(RelaxationSolver(plate(), kSteel, s), fedem::InputError);
  s = {};
  s.time_step_safety = 1.5;
  EXPECT_THROW(RelaxationSolver(plate(), kSteel, s), fedem::InputError);
  s = {};
  s.damping_coefficient = -1.0;
  EXPECT_THROW(RelaxationSolver(plate(), kSteel, s), fedem::InputError);
  s = {};
  s.mass = MassKind::kPhysical;
  EXPECT_THROW(RelaxationSolver(plate(), ElasticMaterial(1e9, 0.3, 0.0), s), fedem::InputError);  // no density
  Mesh orphan = plate();
  orphan.nodes.push_back(Vec3(1, 1, 1));
  EXPECT_THROW(RelaxationSolver(orphan, kSteel), fedem::InputError);

  RelaxationSolver solver(plate(), kSteel);
  EXPECT_THROW(solver.constrain("no_such_set"), fedem::InputError);
  EXPECT_THROW(solver.constrain(std::vector<Index>{999}), fedem::InputError);
  solver.constrain("x_min", {true, false, false});
  EXPECT_THROW(solver.constrain("x_min", {true, false, false}), fedem::InputError);  // x twice
  EXPECT_NO_THROW(solver.constrain("x_min", {false, true, true}));                   // other dofs
  EXPECT_THROW(solver.move_constraint(0, Vec3(1e-3, 0, 0), 0.0), fedem::InputError);
  EXPECT_THROW(solver.add_node_stiffness(0, -1.0), fedem::InputError);
  EXPECT_THROW(solver.set_nodal_load(0, Vec3(std::nan(""), 0, 0)), fedem::InputError);
  EXPECT_THROW(solver.run_to_convergence(0.0, 10), fedem::InputError);
}

TEST(RelaxationSolver, FictitiousMassesMakeTheRequestedStepStable) {
  RelaxationSettings s;
  s.time_step = 2.5e-6;
  s.mass_scale = 1.44;
  RelaxationSolver solver(plate(), kSteel, s);
  solver.constrain("x_min");
  const FeTimeStepReport& r = solver.time_step_report();
  EXPECT_DOUBLE_EQ(r.step, 2.5e-6);
  EXPECT_NEAR(r.ratio(), 1.0 / 1.2, 1e-12);  // bound = Δt √s by construction (Eq. 3)
  EXPECT_FALSE(r.automatic);
  // M_ii = s Δt²/4 Σ_j |K_ij|
  const Eigen::VectorXd rows = solver.stiffness().absolute_row_sums();
  EXPECT_NEAR(solver.masses()(5), 1.44 * 0.25 * 2.5e-6 * 2.5e-6 * rows(5), 1e-12 * solver.masses()(5));

  // Interface springs raise the masses of the nodes they touch; the step stays the requested one.
  const double m_before = solver.masses()(0);
  solver.add_node_stiffness(0, rows(0));
  EXPECT_NEAR(solver.masses()(0), 2.0 * m_before, 1e-12 * m_before);
  EXPECT_NEAR(solver.time_step_report().ratio(), 1.0 / 1.2, 1e-12);
}

TEST(RelaxationSolver, NodeStiffnessShortensThePhysicalStep) {
  RelaxationSettings s;
  s.mass = MassKind::kPhysical;
  RelaxationSolver solver(plate(), kSteel, s);
  const FeTimeStepReport before = solver.time_step_report();
  EXPECT_TRUE(before.automatic);
  EXPECT_NEAR(before.ratio(), s.time_step_safety, 1e-15);
  // A spring 3 × the largest row sum on every node: λ_m grows at least 4×, the bound halves.
  const double k = 3.0 * solver.stiffness().absolute_row_sums().maxCoeff();
  for (Index n = 0; n < solver.node_count(); ++n) solver.add_node_stiffness(n, k);
  const FeTimeStepReport after = solver.time_step_report();
  EXPECT_LE(after.bound, 0.5 * before.bound * (1 + 1e-12));
  EXPECT_NEAR(after.step, s.time_step_safety * after.bound, 1e-15 * after.step);
  // The physical masses are ρ V in total per direction.
  EXPECT_NEAR(solver.masses().sum(), 3.0 * 7850.0 * 0.04 * 0.02 * 0.002, 1e-12);
}

TEST(RelaxationSolver, ClampMovesAtItsSpeedThenHolds) {
  RelaxationSolver solver(plate(), kSteel);
  solver.constrain("x_min");
  const Index clamp = solver.constrain("x_max", {true, false, false});
  const double dt = solver.time_step();
  solver.move_constraint(clamp, Vec3(1e-4, 5e-5, 0), 1e-4 / (10.0 * dt));  // y ignored: not held
  EXPECT_TRUE(solver.constraint_moving(clamp));
  for (int k = 0; k < 5; ++k) solver.step();
  EXPECT_NEAR(solver.constraint_offset(clamp).x(), 0.5e-4, 1e-18);
  EXPECT_EQ(solver.constraint_offset(clamp).y(), 0.0);
  const Index n = solver.mesh().node_sets.at("x_max").front();
  EXPECT_NEAR(solver.velocity(n).x(), 1e-4 / (10.0 * dt), 1e-9 / dt);
  for (int k = 0; k < 10; ++k) solver.step();
  EXPECT_FALSE(solver.constraint_moving(clamp));
  EXPECT_DOUBLE_EQ(solver.displacement(n).x(), 1e-4);
  solver.step();
  EXPECT_EQ(solver.velocity(n).x(), 0.0);
  // Not converged while moving, converges once held.
  const RelaxationResult r = solver.run_to_convergence(1e-8, 100000);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.residual_ratio, 1e-8);
  EXPECT_GT(solver.reaction(clamp).x(), 0.0);  // the clamp pulls in +x
}

TEST(RelaxationSolver, RunToConvergenceReportsALimit) {
  RelaxationSolver solver(plate(), kSteel);
  solver.constrain("x_min");
  for (Index n : solver.mesh().node_sets.at("x_max")) solver.set_nodal_load(n, Vec3(0, 0, -1.0));
  const RelaxationResult r = solver.run_to_convergence(1e-12, 5);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.steps, 5);
  EXPECT_EQ(solver.step_count(), 5);
  EXPECT_GT(r.residual_ratio, 1e-12);
}

TEST(RelaxationSolver, NonFiniteExternalForceStopsWithAClearMessage) {
  RelaxationSolver solver(plate(), kSteel);
  solver.constrain("x_min");
  solver.external_forces()(7) = std::numeric_limits<double>::quiet_NaN();
  try {
    solver.step();
    FAIL() << "no InstabilityError";
  } catch (const fedem::InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("external forces"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(solver.displacements().allFinite());  // the NaN never entered the state
}

TEST(RelaxationSolver, ExternalForcesAreLoads) {
  // The coupling's force array acts exactly like nodal loads.
  RelaxationSolver a(plate(), kSteel), b(plate(), kSteel);
  a.constrain("x_min");
  b.constrain("x_min");
  for (Index n : a.mesh().node_sets.at("x_max")) {
    a.set_nodal_load(n, Vec3(3.0, 0, -1.0));
    b.external_forces().segment<3>(3 * n) = Vec3(3.0, 0, -1.0);
  }
  for (int k = 0; k < 50; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.displacements(), b.displacements());
}

TEST(RelaxationSolver, DisplacementProfileSelectsAndSortsTheLine) {
  RelaxationSolver solver(plate(), kSteel);
  solver.constrain("x_min");
  const Index clamp = solver.constrain("x_max");
  solver.move_constraint(clamp, Vec3(1e-5, 0, 0), std::numeric_limits<double>::infinity());
  solver.run_to_convergence(1e-10, 100000);
  // The line y = 0.01, z = 0 along −x: 5 nodes, sorted by s = −x.
  const auto p = solver.displacement_profile(Vec3(0.04, 0.01, 0.0), Vec3(-1, 0, 0), 1e-9);
  ASSERT_EQ(p.size(), 5u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p[i].s, 0.01 * static_cast<double>(i), 1e-15);
    EXPECT_NEAR(p[i].position.x(), 0.04 - 0.01 * static_cast<double>(i), 1e-15);
    EXPECT_EQ(p[i].displacement, solver.displacement(p[i].node));
  }
  EXPECT_DOUBLE_EQ(p.front().displacement.x(), 1e-5);
  EXPECT_EQ(p.back().displacement.x(), 0.0);
  // A bar pulled at one end, held at the other: u_x decreases monotonically along the profile.
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_LT(p[i].displacement.x(), p[i - 1].displacement.x());
}

TEST(RelaxationSolver, GaussStressesOfAUniformStretch) {
  // Both ends held in x only (rollers elsewhere), end pulled: uniform σ_xx = E δ / L with ν free.
  RelaxationSolver solver(plate(), kSteel);
  solver.constrain("x_min", {true, false, false});
  solver.constrain(std::vector<Index>{0}, {false, true, true});
  solver.constrain(std::vector<Index>{10}, {false, false, true});  // node (0, 0.02, 0): no rotation about x
  const Index clamp = solver.constrain("x_max", {true, false, false});
  solver.move_constraint(clamp, Vec3(4e-6, 0, 0), std::numeric_limits<double>::infinity());
  ASSERT_TRUE(solver.run_to_convergence(1e-11, 200000).converged);
  const auto s = solver.gauss_stresses();
  const double sigma = 210e9 * 4e-6 / 0.04;
  for (const auto& e : s)
    for (int g = 0; g < 8; ++g) {
      EXPECT_NEAR(e(0, g), sigma, 1e-6 * sigma);
      for (int k = 1; k < 6; ++k) EXPECT_NEAR(e(k, g), 0.0, 1e-6 * sigma);
    }
}
