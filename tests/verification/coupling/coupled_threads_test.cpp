/// Race freedom and pay-for-what-you-use of the coupled solver:
///  - a bed of spheres dropped on a clamped geogrid strip gives bitwise identical particle
///    positions, FE displacements and facet contact forces with 1 and 2 threads;
///  - a scene without a mesh builds no facets and runs no facet search, and steps exactly like
///    the bare DE solver.
#include <gtest/gtest.h>

#include <cstring>

#include "fedem/core/parallel.hpp"
#include "fedem/coupling/coupled_solver.hpp"
#include "fedem/fe/geogrid.hpp"
#include "verification/coupling/coupled_scene.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using namespace fedem::coupling::test;
namespace de = fedem::de;
namespace fe = fedem::fe;

namespace {

/// A strip of the pullout grid (3 longitudinal × 4 transverse members on 0.1 × 0.06 m) clamped at
/// x = 0, with a lattice of spheres of radius 2.5 mm above it, run for `steps` FE steps.
struct Outcome {
  std::vector<Vec3> positions;
  Eigen::VectorXd displacements;
  std::vector<Vec3> contact_forces;
  long searches = 0;
  bool facets_current = false;  // facets() equals a full refresh at the current node positions
};

Outcome run_strip(int threads, int steps) {
  fedem::set_thread_count(threads);
  fe::GeogridParams g = fe::pullout_ss1_geogrid();
  g.length = 0.1;
  g.width = 0.06;
  g.longitudinal_count = 3;
  g.transverse_count = 4;
  g.elements_along = 2;
  fe::RelaxationSolver grid(fe::make_geogrid(g), fe::ElasticMaterial(2.8e9, 0.3));
  grid.constrain("clamp");
  de::Solver dem;
  const int sand = add_sand(dem);
  const double r = 2.5e-3;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 2; ++k)
        dem.particles().add(Vec3(0.004 + 0.0061 * i + 0.0005 * k, 0.004 + 0.0055 * j, 0.00288 + 0.0052 * k), r,
                            sand, dem.materials());
  CouplingSettings cs;
  cs.substeps = 3;
  CoupledSolver coupled(dem, grid, InterfaceMaterial{}, cs);
  coupled.initialize();
  coupled.run(steps);
  fedem::set_thread_count(2);
  Outcome out;
  out.positions = dem.particles().position;
  out.displacements = grid.displacements();
  for (const auto& c : coupled.facet_contacts().records()) out.contact_forces.push_back(c.force);
  out.searches = coupled.facet_searches();
  // Between broad-phase searches only the quads spheres can touch follow the nodes; facets()
  // must still give every quad at the current positions, bitwise as a full refresh.
  FacetSet full;
  full.build(grid.mesh());
  full.refresh(coupled.node_positions());
  const FacetSet& f = coupled.facets();
  out.facets_current = f.facet_count() == full.facet_count();
  for (Index k = 0; out.facets_current && k < f.facet_count(); ++k)
    for (int j = 0; j < 3; ++j) out.facets_current &= f.vertex(k, j) == full.vertex(k, j) && f.normal(k) == full.normal(k);
  return out;
}

bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }

}  // namespace

TEST(CoupledThreads, OneAndTwoThreadsGiveBitwiseIdenticalResults) {
  const Outcome one = run_strip(1, 120);
  const Outcome two = run_strip(2, 120);
  ASSERT_GT(one.contact_forces.size(), 10u) << "the spheres must be resting on the grid";
  ASSERT_EQ(one.positions.size(), two.positions.size());
  ASSERT_EQ(one.contact_forces.size(), two.contact_forces.size());
  EXPECT_TRUE(same_bits(one.positions[0].data(), two.positions[0].data(), 3 * one.positions.size()));
  EXPECT_TRUE(same_bits(one.displacements.data(), two.displacements.data(),
                        static_cast<std::size_t>(one.displacements.size())));
  EXPECT_TRUE(same_bits(one.contact_forces[0].data(), two.contact_forces[0].data(), 3 * one.contact_forces.size()));
  EXPECT_GT(one.displacements.cwiseAbs().maxCoeff(), 0.0) << "the grid must have been loaded";
  EXPECT_TRUE(one.facets_current);
  EXPECT_TRUE(two.facets_current);
}

TEST(CoupledThreads, ASceneWithoutAMeshRunsNoFacetSearch) {
  auto make = [](de::Solver& s) {
    const int sand = add_sand(s);
    de::Wall floor;
    floor.name = "floor";
    floor.point = Vec3::Zero();
    floor.normal = Vec3::UnitZ();
    floor.material = sand;
    s.add_wall(floor);
    for (int i = 0; i < 5; ++i)
      s.particles().add(Vec3(0.01 * i, 0.003 * i, 0.005 + 0.011 * i), 0.005, sand, s.materials());
  };
  de::Solver bare, wrapped;
  make(bare);
  make(wrapped);
  bare.initialize();
  CoupledSolver coupled(wrapped);
  coupled.initialize();
  for (int k = 0; k < 600; ++k) {
    bare.step();
    coupled.step();
  }
  EXPECT_FALSE(coupled.has_fe());
  EXPECT_TRUE(coupled.facets().empty());
  EXPECT_EQ(coupled.facet_searches(), 0);
  EXPECT_EQ(coupled.narrow_phase_passes(), 0);
  EXPECT_EQ(coupled.facet_contacts().size(), 0);
  EXPECT_EQ(bare.state_checksum(), wrapped.state_checksum()) << "the wrapper must step exactly like the DE solver";
  EXPECT_GT(bare.contact_statistics().wall_contacts, 0) << "the spheres reached the floor";
}
