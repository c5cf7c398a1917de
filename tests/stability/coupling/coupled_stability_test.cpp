/// Stability of the coupled solver with its automatic steps on stiff and extreme inputs:
///  - interface modulus 100 × the particle modulus;
///  - spheres ten times smaller and ten times larger than a facet;
///  - a steel grid (E = 210 GPa, physical masses): the DE step follows the FE bound;
///  - spheres at 5 m/s against a 1 mm thick member, over faces, edges and vertices, do not
///    tunnel through it;
///  - an overlap past the limit (a very soft interface) stops the run with a message naming the
///    sphere, the facet and, where one holds the sphere on the far side, the wall.
/// Each run must stay finite and end in the state an independent argument predicts (the sphere
/// at rest carrying its weight at Δ_N = m g / K_N; the fast spheres back on their side).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/coupling/coupled_solver.hpp"
#include "verification/coupling/coupled_scene.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using namespace fedem::coupling::test;
namespace de = fedem::de;
namespace fe = fedem::fe;

namespace {

/// A sphere of radius r settles on the top of a fixed block [0, 0.4]² × [0, 0.05] meshed with
/// q × q quads on top (facet size ~ 0.4 / (2 q)). Returns the converged contact's overlap
/// divided by m g / K_N (1 when the sphere carries its weight through one contact).
double settle(double r, int q, double e_particle, double e_interface, long max_steps) {
  fe::Mesh mesh = box_mesh(q, q, 1, Vec3::Zero(), Vec3(0.4, 0.4, 0.05));
  fe::RelaxationSolver block(mesh, fe::ElasticMaterial(1e9, 0.3));
  std::vector<Index> all(static_cast<std::size_t>(mesh.node_count()));
  for (Index n = 0; n < mesh.node_count(); ++n) all[static_cast<std::size_t>(n)] = n;
  block.constrain(all);
  de::Solver dem;
  const int sand = add_sand(dem, e_particle);
  dem.particles().add(Vec3(0.2 + 0.013, 0.2 - 0.007, 0.05 + r + 0.05 * r), r, sand, dem.materials());
  InterfaceMaterial iface;
  iface.young_modulus = e_interface;
  CoupledSolver coupled(dem, block, iface);
  coupled.initialize();
  const auto c = coupled.run_to_convergence(1e-6, 1e-10, max_steps);
  EXPECT_TRUE(c.converged) << "r = " << r << ", ratio " << c.de_unbalanced_ratio;
  EXPECT_EQ(coupled.facet_contacts().size(), 1);
  if (coupled.facet_contacts().size() != 1) return 0.0;
  const auto& rec = coupled.facet_contacts().records()[0];
  // The automatic step honours the stiffest contact: Δt √(K_N / m) < 2 (leapfrog bound).
  EXPECT_LT(dem.time_step() * std::sqrt(rec.kn / dem.particles().mass[0]), 2.0);
  const double kn = 2.0 * r * e_particle * e_interface / (e_particle + e_interface);  // Eq. 5, r_f = r
  return rec.overlap / (dem.particles().mass[0] * 9.81 / kn);
}

}  // namespace

// Few-sphere scenes: one thread (a parallel team costs more than the work; thread-count
// independence is tested in verification/coupling/coupled_threads_test.cpp).
class CoupledStability : public ::testing::Test {
 protected:
  void SetUp() override { fedem::set_thread_count(1); }
};

TEST_F(CoupledStability, InterfaceModulusHundredTimesTheParticles) {
  EXPECT_NEAR(settle(0.01, 2, 1e7, 1e9, 20000), 1.0, 1e-5);
}

TEST_F(CoupledStability, SpheresTenTimesSmallerAndLargerThanAFacet) {
  // 8 × 8 quads on 0.4 m: facets of about 0.025 m (half a quad).
  EXPECT_NEAR(settle(0.0025, 8, 1e8, 1e8, 20000), 1.0, 1e-5);
  EXPECT_NEAR(settle(0.25, 8, 1e8, 1e8, 20000), 1.0, 1e-5);
}

TEST_F(CoupledStability, SteelGridWithPhysicalMasses) {
  // A 0.1 × 0.1 × 1 mm steel plate clamped on two edges, physical masses: its FE bound is far
  // below the sand's DE step, so the DE step must follow it (n = 1).
  fe::Mesh mesh = box_mesh(4, 4, 1, Vec3::Zero(), Vec3(0.1, 0.1, 1e-3));
  fe::RelaxationSettings fs;
  fs.mass = fe::MassKind::kPhysical;
  fe::RelaxationSolver plate(mesh, fe::ElasticMaterial(210e9, 0.3, 7850.0), fs);
  plate.constrain(nodes_at(mesh, 0, 0.0));
  plate.constrain(nodes_at(mesh, 0, 0.1));
  de::Solver dem;
  const int sand = add_sand(dem);
  const double r = 2.5e-3;
  // Touching the plate and moving down at 5 cm/s: the contacts form in the first steps.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Index k = dem.particles().add(Vec3(0.03 + 0.02 * i, 0.03 + 0.02 * j, 1e-3 + r), r, sand, dem.materials());
      dem.particles().velocity[static_cast<std::size_t>(k)] = Vec3(0.0, 0.0, -0.05);
    }
  CoupledSolver coupled(dem, plate, InterfaceMaterial{});
  coupled.initialize();
  Index most = 0;
  for (int s = 0; s < 2000; ++s) {
    coupled.step();
    most = std::max(most, coupled.facet_contacts().size());
    ASSERT_EQ(coupled.substeps(), 1);
    ASSERT_LE(plate.time_step_report().ratio(), 1.0) << "the FE step within its bound, contacts included";
  }
  EXPECT_EQ(most, 9) << "every sphere touched the plate";
  for (Index i = 0; i < dem.particles().size(); ++i) {
    EXPECT_TRUE(dem.particles().position[static_cast<std::size_t>(i)].allFinite());
    EXPECT_GT(dem.particles().position[static_cast<std::size_t>(i)].z(), 1e-3) << "sphere " << i;
  }
  EXPECT_TRUE(plate.displacements().allFinite());
  EXPECT_GT(plate.displacements().cwiseAbs().maxCoeff(), 0.0);
}

TEST_F(CoupledStability, FastSpheresDoNotTunnelThroughAThinMember) {
  // A fixed 1 mm member, 2 × 2 quads on top: spheres of r = 2.5 mm at 5 m/s, aimed at a face, an
  // internal diagonal, the quads' shared edge, the interior vertex, the outer edge and a corner,
  // some obliquely.
  fe::Mesh mesh = box_mesh(2, 2, 1, Vec3::Zero(), Vec3(0.04, 0.04, 1e-3));
  fe::RelaxationSolver member(mesh, fe::ElasticMaterial(2.8e9, 0.3));
  std::vector<Index> all(static_cast<std::size_t>(mesh.node_count()));
  for (Index n = 0; n < mesh.node_count(); ++n) all[static_cast<std::size_t>(n)] = n;
  member.constrain(all);
  de::SolverSettings ds;
  ds.gravity = Vec3::Zero();
  const double r = 2.5e-3, gap = 0.2e-3, z0 = 1e-3 + r + gap;
  const std::vector<Vec3> aim{{0.007, 0.012, 0}, {0.005, 0.005, 0}, {0.02, 0.01, 0}, {0.02, 0.02, 0},
                              {0.04, 0.03, 0},   {0.0, 0.0, 0},     {0.03, 0.026, 0}};
  const std::vector<Vec3> velocity{{0, 0, -5}, {0, 0, -5}, {1, 0, -4.9}, {0, 0, -5},
                                   {0, 0, -5}, {0, 0, -5}, {-3, 2, -3.6}};
  // One sphere per run, so the shots do not interfere.
  for (std::size_t k = 0; k < aim.size(); ++k) {
    de::Solver one(ds);
    const int m = add_sand(one);
    one.particles().add(Vec3(aim[k].x(), aim[k].y(), z0), r, m, one.materials());
    one.particles().velocity[0] = velocity[k];
    CoupledSolver coupled(one, member, InterfaceMaterial{});
    coupled.initialize();
    bool touched = false;
    for (int s = 0; s < 400; ++s) {
      coupled.step();
      touched |= coupled.facet_contacts().size() > 0;
    }
    const Vec3& x = one.particles().position[0];
    EXPECT_TRUE(touched) << "aim " << k;
    EXPECT_GT(x.z(), 1e-3) << "aim " << k << ": the sphere passed through the member";
    EXPECT_GT(one.particles().velocity[0].z(), 0.0) << "aim " << k << ": the sphere bounced back";
  }
}

namespace {

/// Runs the spheres (and walls) of `dem` against a fixed 0.04 × 0.04 × 0.01 m block whose
/// interface modulus is 10^-5 of the sand's, for at most `max_steps` FE steps; returns the
/// message of the instability that stopped the run ("" when none did).
std::string overlap_failure_on_soft_block(de::Solver& dem, int max_steps) {
  fe::Mesh mesh = box_mesh(2, 2, 1, Vec3::Zero(), Vec3(0.04, 0.04, 0.01));
  fe::RelaxationSolver block(mesh, fe::ElasticMaterial(2.8e9, 0.3));
  std::vector<Index> all(static_cast<std::size_t>(mesh.node_count()));
  for (Index n = 0; n < mesh.node_count(); ++n) all[static_cast<std::size_t>(n)] = n;
  block.constrain(all);
  InterfaceMaterial soft;
  soft.young_modulus = 1e3;
  CoupledSolver coupled(dem, block, soft);
  coupled.initialize();
  try {
    for (int s = 0; s < max_steps; ++s) coupled.step();
  } catch (const fedem::InstabilityError& e) {
    return e.what();
  }
  return "";
}

de::Solver weightless_solver() {
  de::SolverSettings ds;
  ds.gravity = Vec3::Zero();
  return de::Solver(ds);
}

}  // namespace

TEST_F(CoupledStability, AnOverlapPastTheLimitStopsTheRunNamingTheSphereAndFacet) {
  // A sphere at 20 m/s onto the soft block: K_N = 2 r E_s E_i / (E_s + E_i) ≈ 5 N/m would need
  // Δ_N = v √(m / K_N) ≈ 0.1 m ≫ r to stop m = 1.7e-4 kg, so the 50 % limit must trip within the
  // first millimetres. The run must stop with the sphere's id, radius and the facet it presses
  // on, instead of carrying on or passing the sphere through the block.
  de::Solver one = weightless_solver();
  const int m = add_sand(one);
  const double r = 2.5e-3;
  one.particles().add(Vec3(0.013, 0.011, 0.01 + 1.05 * r), r, m, one.materials());
  one.particles().velocity[0] = Vec3(0, 0, -20);
  const std::string message = overlap_failure_on_soft_block(one, 20000);
  ASSERT_FALSE(message.empty()) << "the overlap limit never tripped";
  EXPECT_NE(message.find("% of the radius (limit 50 %)"), std::string::npos) << message;
  EXPECT_NE(message.find("Sphere id 0 (radius 2.5 mm"), std::string::npos) << message;
  EXPECT_NE(message.find("N on element "), std::string::npos) << message;
  EXPECT_NE(message.find("face normal ["), std::string::npos) << message;
  EXPECT_NE(message.find("interface modulus"), std::string::npos) << message;
  EXPECT_EQ(message.find("pressed against wall"), std::string::npos) << message;
  EXPECT_TRUE(one.particles().position[0].allFinite());
}

TEST_F(CoupledStability, AnOverlapFailureNamesTheWallThatSqueezesTheSphere) {
  // A lid moving down at 1 mm/s presses a sphere (moving with it, just touching it) into the
  // soft block: the soft facet spring pushes the sphere back against the lid all the way, so
  // the facet overlap passes 50 % of the radius while the sphere touches the lid; the message
  // must name the lid.
  de::Solver one = weightless_solver();
  const int m = add_sand(one);
  const double r = 2.5e-3;
  one.particles().add(Vec3(0.013, 0.011, 0.01 + r), r, m, one.materials());
  one.particles().velocity[0] = Vec3(0, 0, -1e-3);
  de::Wall lid;
  lid.name = "lid";
  lid.point = Vec3(0, 0, 0.01 + 2.0 * r - 1e-7);
  lid.normal = -Vec3::UnitZ();
  lid.material = m;
  lid.control = de::WallControl::kVelocity;
  lid.velocity = Vec3(0, 0, -1e-3);
  one.add_wall(lid);
  const std::string message = overlap_failure_on_soft_block(one, 400000);
  ASSERT_FALSE(message.empty()) << "the overlap limit never tripped";
  EXPECT_NE(message.find("Sphere id 0"), std::string::npos) << message;
  EXPECT_NE(message.find("pressed against wall 'lid'"), std::string::npos) << message;
}
