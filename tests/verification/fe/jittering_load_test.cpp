/// Adaptive damping under loads that jitter every step, as sphere contacts make them in a
/// coupled stage (RelaxationSettings::damping_smoothing). The cantilever carries a steady tip
/// load plus a zero-mean load that flips sign every step. The static answer to the mean load is
/// a direct sparse solve; the lowest mode ω₁ comes from a dense eigen-solve of M⁻¹K_ff.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fedem/core/error.hpp"
#include "fedem/fe/box_mesh.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "verification/fe/dense_modes.hpp"
#include "verification/fe/direct_solve.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

struct JitterRun {
  double mean_damping = 0.0;  ///< c averaged over the last quarter of the steps [1/s]
  double error = 0.0;         ///< ‖ū − u_static‖ / ‖u_static‖, ū the mean of the last quarter
  double cap = 0.0;           ///< 2/Δt [1/s]
  double omega1 = 0.0;        ///< lowest free mode [rad/s]
};

JitterRun run_jittered(double smoothing) {
  const Mesh mesh = make_box_mesh(10, 2, 2, Vec3(0.02, 0.004, 0.002));
  const ElasticMaterial material(2.8e9, 0.3);
  RelaxationSettings s;  // fictitious masses, adaptive damping
  s.damping_smoothing = smoothing;
  RelaxationSolver solver(mesh, material, s);
  const auto& root = mesh.node_sets.at("x_min");
  solver.constrain(root);
  const Index ndof = 3 * mesh.node_count();
  Eigen::VectorXd steady = Eigen::VectorXd::Zero(ndof), jitter = Eigen::VectorXd::Zero(ndof);
  for (Index n : mesh.node_sets.at("x_max")) steady.segment<3>(3 * n) = Vec3(0.0, 0.0, -1.0);
  // A fixed pattern over every node, of 20 % of the steady load's norm, sign flipped each step.
  for (Index i = 0; i < ndof; ++i) jitter(i) = std::sin(1.7 * static_cast<double>(i) + 0.3);
  jitter *= 0.2 * steady.norm() / jitter.norm();
  for (Index n = 0; n < mesh.node_count(); ++n) solver.set_nodal_load(n, steady.segment<3>(3 * n));

  std::vector<bool> fixed(static_cast<std::size_t>(ndof), false);
  for (Index n : root)
    for (int d = 0; d < 3; ++d) fixed[static_cast<std::size_t>(3 * n + d)] = true;
  const SparseMatrix k = assemble_stiffness(mesh, material);
  const Eigen::VectorXd u_static = fedem::fe::testing::direct_solve(k, steady, fixed, Eigen::VectorXd::Zero(ndof));

  const long steps = 40000, tail = steps / 4;
  Eigen::VectorXd mean_u = Eigen::VectorXd::Zero(ndof);
  JitterRun r;
  for (long k_step = 0; k_step < steps; ++k_step) {
    solver.external_forces() = (k_step % 2 == 0 ? 1.0 : -1.0) * jitter;
    solver.step();
    if (k_step >= steps - tail) {
      mean_u += solver.displacements();
      r.mean_damping += solver.damping_coefficient();
    }
  }
  mean_u /= static_cast<double>(tail);
  r.mean_damping /= static_cast<double>(tail);
  r.error = (mean_u - u_static).norm() / u_static.norm();
  r.cap = 2.0 / solver.time_step();
  r.omega1 = std::sqrt(fedem::fe::testing::free_eigenvalues(k, solver.masses(), fixed)(0));
  return r;
}

}  // namespace

TEST(JitteringLoad, RawIncrementPinsTheAdaptiveDampingNearItsCap) {
  const JitterRun raw = run_jittered(0.0);
  // The flipping load drives the highest modes; their Rayleigh quotient sets c, far above the
  // critical damping 2 ω₁ of the lowest mode that still has to relax.
  EXPECT_GT(raw.mean_damping, 0.1 * raw.cap) << "c " << raw.mean_damping << " 1/s, cap " << raw.cap;
  EXPECT_GT(raw.mean_damping, 20.0 * 2.0 * raw.omega1) << "critical damping of the lowest mode " << 2.0 * raw.omega1;
}

TEST(JitteringLoad, SmoothedIncrementDampsTheSlowModesAndReachesTheStaticAnswer) {
  const JitterRun raw = run_jittered(0.0), smooth = run_jittered(0.99);
  // While the slow modes relax, the averaged increment is theirs and c damps them near
  // critically; the raw one is the jitter's and over-damps them by two orders of magnitude. After the same
  // 40,000 steps the mean state is the static solution of the mean load with the average
  // (measured 5e-4; β 0.9: 1e-2) and still 26 % off without it. (Once the slow modes have
  // settled nothing slow is left in the increment, and c returns towards the cap either way.)
  EXPECT_LT(smooth.error, 1e-3) << "raw " << raw.error;
  EXPECT_LT(smooth.error, 0.1 * raw.error) << "smoothed " << smooth.error << ", raw " << raw.error;
}

TEST(JitteringLoad, SmoothingOutsideItsRangeIsRejected) {
  const Mesh mesh = make_box_mesh(2, 1, 1, Vec3(0.02, 0.004, 0.002));
  RelaxationSettings s;
  s.damping_smoothing = 1.0;
  EXPECT_THROW(RelaxationSolver(mesh, ElasticMaterial(2.8e9, 0.3), s), fedem::InputError);
  s.damping_smoothing = -0.1;
  EXPECT_THROW(RelaxationSolver(mesh, ElasticMaterial(2.8e9, 0.3), s), fedem::InputError);
}
