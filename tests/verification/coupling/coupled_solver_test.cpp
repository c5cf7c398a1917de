/// The coupled solver (multi-rate loop, Eq. 12 transfer, Eq. 13 split) against independent
/// answers:
///  - a sphere resting on a fixed FE block: the nodal reactions sum to its weight and split by
///    the bilinear shape functions at the point under its centre (analytic for a rectangle);
///  - a sphere hitting a free FE block (physical masses, no damping, no gravity): total linear
///    momentum of sphere + nodes is conserved to round-off through the multi-rate exchange;
///  - a sphere resting on a simply supported FE plate: the quasi-static deflection equals a
///    direct sparse solve with the converged interface loads, the loads sum to the weight, and
///    n = 1, 2, 5, 10 DE steps per FE step converge to the same deflection;
///  - Eq. 13: a sphere in the corner between a longitudinal plate and a transverse block under a
///    tilted gravity: F_f + F_bt equals the clamp reaction, and the split is all bearing when the
///    interface is frictionless, all friction when the sphere does not touch the block.
#include "fedem/coupling/coupled_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fedem/core/parallel.hpp"
#include "fedem/coupling/quad_face.hpp"
#include "fedem/fe/stiffness_operator.hpp"
#include "verification/coupling/coupled_scene.hpp"
#include "verification/fe/direct_solve.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using namespace fedem::coupling::test;
namespace de = fedem::de;
namespace fe = fedem::fe;

// Single-sphere scenes: one thread (a parallel team costs more than the work; the thread-count
// independence is tested in coupled_threads_test.cpp).
class CoupledSolverTest : public ::testing::Test {
 protected:
  void SetUp() override { fedem::set_thread_count(1); }
};

TEST_F(CoupledSolverTest, SphereOnAFixedBlockLoadsTheNodesWithItsWeightByTheShapeFunctions) {
  // One brick [0, 0.4] × [0, 0.3] × [0, 0.1], every node held: the reactions are the interface
  // loads' opposite.
  fe::Mesh mesh = box_mesh(1, 1, 1, Vec3::Zero(), Vec3(0.4, 0.3, 0.1));
  fe::RelaxationSolver block(mesh, fe::ElasticMaterial(1e8, 0.3));
  std::vector<Index> all(static_cast<std::size_t>(mesh.node_count()));
  for (Index n = 0; n < mesh.node_count(); ++n) all[static_cast<std::size_t>(n)] = n;
  block.constrain(all);

  de::Solver dem;
  const int sand = add_sand(dem);
  const double r = 0.01;
  const Vec3 start(0.29, 0.08, 0.1 + r);
  dem.particles().add(start, r, sand, dem.materials());
  InterfaceMaterial iface;
  iface.young_modulus = 1e8;
  CoupledSolver coupled(dem, block, iface);
  coupled.initialize();
  const auto c = coupled.run_to_convergence(1e-6, 1e-12, 20000);
  ASSERT_TRUE(c.converged) << "unbalanced " << c.de_unbalanced_ratio;
  ASSERT_EQ(coupled.facet_contacts().size(), 1);

  const double weight = dem.particles().mass[0] * 9.81;
  const Vec3 x = dem.particles().position[0];
  EXPECT_LT((x.head<2>() - start.head<2>()).norm(), 1e-9) << "a resting sphere does not drift";
  const Vec3 reaction = total_reaction(block);
  EXPECT_NEAR(reaction.z(), weight, 1e-6 * weight);
  EXPECT_LT(reaction.head<2>().norm(), 1e-9 * weight);
  // Top face {4, 5, 6, 7}: node 4 at (0, 0), ξ along x, η along y.
  const double xi = -1.0 + 2.0 * x.x() / 0.4, eta = -1.0 + 2.0 * x.y() / 0.3;
  const auto n = quad_shape_functions(xi, eta);
  for (int k = 0; k < 4; ++k) {
    const Index node = mesh.elements[0][static_cast<std::size_t>(4 + k)];
    EXPECT_NEAR(block.reactions()(3 * node + 2), n[static_cast<std::size_t>(k)] * weight, 1e-6 * weight)
        << "node " << node;
  }
  for (Index node = 0; node < 4; ++node) EXPECT_EQ(block.reactions()(3 * node + 2), 0.0) << "bottom node " << node;
}

TEST_F(CoupledSolverTest, SphereHittingAFreeBlockConservesMomentum) {
  // Free block, physical masses, no FE damping; the sphere has no gravity and no local damping.
  fe::Mesh mesh = box_mesh(2, 2, 1, Vec3::Zero(), Vec3(0.1, 0.1, 0.04));
  fe::RelaxationSettings fs;
  fs.mass = fe::MassKind::kPhysical;
  fs.damping = fe::DampingKind::kFixed;
  fs.damping_coefficient = 0.0;
  fe::RelaxationSolver block(mesh, fe::ElasticMaterial(2e7, 0.3, 1000.0), fs);

  de::SolverSettings ds;
  ds.gravity = Vec3::Zero();
  ds.local_damping = 0.0;
  de::Solver dem(ds);
  const int sand = add_sand(dem);
  const double r = 0.01;
  // Oblique hit near a corner of a quad, with spin, so friction and Eq. 12 shares all take part.
  const Index s = dem.particles().add(Vec3(0.032, 0.061, 0.04 + r + 1e-4), r, sand, dem.materials());
  dem.particles().velocity[0] = Vec3(0.3, -0.2, -1.0);
  dem.particles().angular_velocity[0] = Vec3(5.0, 0.0, 3.0);
  InterfaceMaterial iface;
  iface.friction = 0.5;
  iface.stiffness_ratio = 0.5;
  CoupledSolver coupled(dem, block, iface);
  coupled.initialize();

  auto momentum = [&] {
    Vec3 p = dem.particles().mass[static_cast<std::size_t>(s)] * dem.particles().velocity[static_cast<std::size_t>(s)];
    const Eigen::VectorXd& m = block.masses();
    for (Index n = 0; n < block.node_count(); ++n)
      p += m.segment<3>(3 * n).cwiseProduct(block.velocities().segment<3>(3 * n));
    return p;
  };
  const Vec3 p0 = momentum();
  int n_max = 0;
  long touching_steps = 0;
  for (int k = 0; k < 400; ++k) {
    coupled.step();
    n_max = std::max(n_max, coupled.substeps());
    touching_steps += coupled.facet_contacts().size();
    // The FE step has just taken the averaged impulse of the n DE steps: the sum is exact.
    // Round-off only: the FE internal forces sum to zero to ~ε × their size at each step, and
    // that error accumulates over the steps (observed ~1e-12 |p0| after 400 steps).
    EXPECT_LT((momentum() - p0).norm(), 1e-11 * p0.norm()) << "FE step " << k;
  }
  EXPECT_GT(n_max, 1) << "the test should exercise several DE steps per FE step";
  EXPECT_GT(touching_steps, 0);
  EXPECT_GT(dem.particles().velocity[0].z(), 0.0) << "the sphere bounced";
  const Vec3 p_block = momentum() - dem.particles().mass[0] * dem.particles().velocity[0];
  EXPECT_LT(p_block.z(), -0.5 * std::abs(p0.z())) << "the block took a large share of the momentum";
}

namespace {

/// A sphere of density rho resting on a plate [0, 0.2]² × [0, 0.01] of 4 × 4 × 1 bricks whose
/// bottom edges are held vertically (simply supported; two corner nodes also hold the in-plane
/// rigid motions). Runs to convergence with n DE steps per FE step.
struct PlateRun {
  Eigen::VectorXd displacement, interface_force;
  double weight = 0.0;
  bool converged = false;
  fe::Mesh mesh;
  std::vector<bool> fixed;
};

PlateRun run_plate(int substeps) {
  PlateRun out;
  out.mesh = box_mesh(4, 4, 1, Vec3::Zero(), Vec3(0.2, 0.2, 0.01));
  fe::RelaxationSolver plate(out.mesh, fe::ElasticMaterial(5e7, 0.3));
  out.fixed.assign(static_cast<std::size_t>(3 * out.mesh.node_count()), false);
  std::vector<Index> supported;
  for (Index n = 0; n < out.mesh.node_count(); ++n) {
    const Vec3& x = out.mesh.nodes[static_cast<std::size_t>(n)];
    const bool edge = x.x() < 1e-12 || x.x() > 0.2 - 1e-12 || x.y() < 1e-12 || x.y() > 0.2 - 1e-12;
    if (edge && x.z() < 1e-12) supported.push_back(n);
  }
  plate.constrain(supported, {false, false, true});
  plate.constrain(std::vector<Index>{0}, {true, true, false});
  plate.constrain(std::vector<Index>{4}, {false, true, false});  // node (0.2, 0, 0)
  for (Index n : supported) out.fixed[static_cast<std::size_t>(3 * n + 2)] = true;
  out.fixed[0] = out.fixed[1] = out.fixed[3 * 4 + 1] = true;

  de::Solver dem;
  const int heavy = add_sand(dem, 1e8, 2.0e5);  // a dense sphere for a measurable deflection
  dem.particles().add(Vec3(0.11, 0.085, 0.01 + 0.01), 0.01, heavy, dem.materials());
  CouplingSettings cs;
  cs.substeps = substeps;
  // Rolling resistance holds the sphere where it is on the sagging plate (whose slope is ~1 %);
  // without it the sphere would roll towards the plate's centre.
  InterfaceMaterial iface;
  iface.rolling_stiffness = 1.0;
  iface.rolling_limit = 0.1;
  CoupledSolver coupled(dem, plate, iface, cs);
  coupled.initialize();
  const auto c = coupled.run_to_convergence(1e-7, 1e-8, 100000 / substeps);
  out.converged = c.converged;
  out.displacement = plate.displacements();
  out.interface_force = coupled.interface_force();
  out.weight = dem.particles().mass[0] * 9.81;
  return out;
}

}  // namespace

TEST_F(CoupledSolverTest, PlateDeflectionMatchesADirectSolveForEverySubstepCount) {
  std::vector<PlateRun> runs;
  for (int n : {1, 2, 5, 10}) {
    runs.push_back(run_plate(n));
    const PlateRun& p = runs.back();
    ASSERT_TRUE(p.converged) << "n = " << n;
    double fz = 0.0;
    for (Index node = 0; node < p.mesh.node_count(); ++node) fz += p.interface_force(3 * node + 2);
    EXPECT_NEAR(fz, -p.weight, 1e-6 * p.weight) << "n = " << n << ": the loads carry the weight";
    // Direct solve with the converged interface loads (an independent linear solve).
    const auto k = fe::assemble_stiffness(p.mesh, fe::ElasticMaterial(5e7, 0.3));
    const Eigen::VectorXd u =
        fe::testing::direct_solve(k, p.interface_force, p.fixed, Eigen::VectorXd::Zero(p.interface_force.size()));
    const double scale = u.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 1e-7) << "the plate must deflect measurably";
    // The residual ratio 1e-8 bounds the relative error of u by about cond(K) × 1e-8.
    EXPECT_LT((p.displacement - u).cwiseAbs().maxCoeff(), 1e-4 * scale) << "n = " << n;
  }
  // The same quasi-static answer for every n.
  for (std::size_t i = 1; i < runs.size(); ++i) {
    const double scale = runs[0].displacement.cwiseAbs().maxCoeff();
    EXPECT_LT((runs[i].displacement - runs[0].displacement).cwiseAbs().maxCoeff(), 1e-4 * scale) << "run " << i;
  }
}

namespace {

/// A longitudinal plate [0, 0.2] × [0, 0.1] × [0, 0.01] (10 × 2 × 1 bricks) clamped at x = 0,
/// with a transverse block [0.1, 0.12] × [0, 0.1] × [0.01, 0.03] standing on it.
struct CornerScene {
  fe::Mesh mesh;
  CornerScene() {
    mesh = box_mesh(10, 2, 1, Vec3::Zero(), Vec3(0.2, 0.1, 0.01), fe::MemberTag::kLongitudinal, 0);
    append_mesh(mesh, box_mesh(1, 2, 1, Vec3(0.1, 0, 0.01), Vec3(0.02, 0.1, 0.02), fe::MemberTag::kTransverse, 0),
                true);
  }
};

struct SplitResult {
  ResistanceSplit split;
  Vec3 clamp_reaction;
  double weight_x = 0.0;
  Index contacts = 0;
};

SplitResult run_corner(double sphere_x, double friction) {
  CornerScene scene;
  // Stiff (E = 100 GPa) so the clamped plate hardly tilts: a tilted floor's normal force has an
  // x part, which Eq. 13 counts as friction.
  fe::RelaxationSolver grid(scene.mesh, fe::ElasticMaterial(1e11, 0.3));
  const Index clamp = grid.constrain(nodes_at(scene.mesh, 0, 0.0));
  de::SolverSettings ds;
  ds.gravity = Vec3(-3.0, 0.0, -9.0);  // tilted: the sphere presses against the block's +x face
  de::Solver dem(ds);
  const int sand = add_sand(dem);
  const double r = 0.005;
  dem.particles().add(Vec3(sphere_x, 0.05, 0.01 + r), r, sand, dem.materials());
  InterfaceMaterial iface;
  iface.friction = friction;
  // Rolling resistance: without it the sphere would roll down the tilted gravity (η_r must
  // exceed g_x / g_z = 1/3 to hold it).
  iface.rolling_stiffness = 1.0;
  iface.rolling_limit = 0.6;
  CoupledSolver coupled(dem, grid, iface);
  coupled.initialize();
  const auto c = coupled.run_to_convergence(1e-7, 1e-8, 100000);
  EXPECT_TRUE(c.converged) << "ratios " << c.de_unbalanced_ratio << " " << c.fe_residual_ratio;
  SplitResult out;
  out.split = coupled.resistance(Vec3::UnitX());
  out.clamp_reaction = grid.reaction(clamp);
  out.weight_x = dem.particles().mass[0] * ds.gravity.x();
  out.contacts = coupled.facet_contacts().size();
  return out;
}

}  // namespace

TEST_F(CoupledSolverTest, PulloutSplitSumsToTheClampReaction) {
  // Frictionless, in the corner: the plate cannot carry the x load, the block's face bears it.
  const SplitResult corner = run_corner(0.12 + 0.005, 0.0);
  EXPECT_EQ(corner.contacts, 2);
  EXPECT_NEAR(corner.split.bearing, corner.weight_x, 1e-5 * std::abs(corner.weight_x));
  EXPECT_NEAR(corner.split.friction, 0.0, 1e-5 * std::abs(corner.weight_x));
  EXPECT_NEAR(corner.split.friction + corner.split.bearing, -corner.clamp_reaction.x(),
              1e-5 * std::abs(corner.weight_x));
  // Rough, away from the block: friction on the plate holds the sphere.
  const SplitResult flat = run_corner(0.16, 0.95);
  EXPECT_EQ(flat.contacts, 1);
  EXPECT_NEAR(flat.split.friction, flat.weight_x, 1e-5 * std::abs(flat.weight_x));
  EXPECT_EQ(flat.split.bearing, 0.0);
  EXPECT_NEAR(flat.split.friction + flat.split.bearing, -flat.clamp_reaction.x(), 1e-5 * std::abs(flat.weight_x));
  // Per member: the block carries the corner's bearing.
  ASSERT_EQ(corner.split.members.size(), 2u);
  EXPECT_EQ(corner.split.members[1].tag, fe::MemberTag::kTransverse);
  EXPECT_NEAR(corner.split.members[1].force.x(), corner.weight_x, 1e-5 * std::abs(corner.weight_x));
}
