#include "fedem/de/deposition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fedem/core/error.hpp"
#include "fedem/de/size_distribution.hpp"
#include "fedem/de/paper_materials.hpp"
#include "fedem/de/solver.hpp"

using fedem::Vec3;
using namespace fedem::de;

namespace {

/// Table 2's footing sand (η_r 0.1: not given in the paper) and smooth rigid walls.
struct Scene {
  Solver solver;
  int sand = -1, wall = -1;
  Scene() {
    sand = solver.materials().add(footing_sand());
    wall = solver.materials().add(smooth_wall(footing_sand()));
  }
};

}  // namespace

TEST(Deposition, LayersSettleAndTheFloorCarriesTheirWeight) {
  // Two 25 mm layers of the footing sand (mean diameter 10.2 mm = 20 × D50, std 2.0 mm,
  // truncated at ±2 std) rained into a 70 × 70 mm box: about 120 spheres per layer.
  Scene s;
  const auto sizes = SizeDistribution::truncated_normal(10.2e-3, 2.0e-3, 6.2e-3, 14.2e-3);
  const Box box(Vec3::Zero(), Vec3(0.07, 0.07, 0.3));
  DepositionSettings ds;
  ds.layer_thickness = 0.025;
  ds.cloud_solid_fraction = 0.35;
  ds.seed = 5;
  long advanced = 0;  // the scene's own stepper (a coupled scene's) is the one used
  ds.advance = [&](Solver& solver, long n) {
    advanced += n;
    solver.run(n);
  };
  std::vector<LayerReport> seen;
  const auto hook = [&](Solver& solver, const LayerReport& lr) {
    // Between layers the bed is at rest and lies below the reported surface: the place a
    // geogrid would be laid.
    EXPECT_LT(solver.unbalanced_force_ratio(), ds.equilibrium_tolerance);
    for (fedem::Index i = 0; i < solver.particles().size(); ++i)
      EXPECT_LE(solver.particles().position[static_cast<std::size_t>(i)].z() +
                    solver.particles().radius[static_cast<std::size_t>(i)],
                lr.surface);
    seen.push_back(lr);
  };
  const DepositionReport r = deposit_layers(s.solver, box, sizes, s.sand, s.wall, 2, ds, hook);
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].layer, 0);
  EXPECT_EQ(seen[1].layer, 1);
  EXPECT_GT(seen[1].surface, seen[0].surface);
  EXPECT_EQ(seen[1].particles, seen[0].added + seen[1].added);
  EXPECT_EQ(advanced, seen[0].steps + seen[1].steps);
  EXPECT_EQ(advanced, s.solver.step_count());

  // The floor carries the weight: the side walls are frictionless (their force is horizontal,
  // exactly), and at a quasi-static state (unbalanced-force ratio < 0.01) the particles'
  // remaining accelerations are a small random-signed residual, so the floor's upward
  // reaction equals Σ m g to within 1 %.
  const ParticleSet& p = s.solver.particles();
  double weight = 0.0;
  for (fedem::Index i = 0; i < p.size(); ++i) weight += p.mass[static_cast<std::size_t>(i)] * 9.81;
  const auto& walls = s.solver.walls();
  ASSERT_EQ(walls.size(), 5u);  // -x, +x, -y, +y, floor
  for (std::size_t w = 0; w < 4; ++w) EXPECT_EQ(walls[w].force.z(), 0.0) << walls[w].name;
  const double floor_load = -walls[4].force.z();  // force on the wall is downward
  EXPECT_NEAR(floor_load, weight, 0.01 * weight);

  // A poured bed of frictional spheres: not denser than random close packing (0.36); in bulk
  // it would sit near random loose packing (about 0.44 for friction 0.5-0.7), and the looser
  // layers along the smooth walls of a box only 7 diameters wide raise that, but not to 0.50.
  // The bed height matches its porosity (solid volume over plan area and solid fraction)
  // within one largest diameter (the surface is the highest sphere top).
  const double n = seen[1].bed_porosity;
  EXPECT_GT(n, 0.36);
  EXPECT_LT(n, 0.50);
  double solid = 0.0;
  for (fedem::Index i = 0; i < p.size(); ++i) solid += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[static_cast<std::size_t>(i)], 3);
  const double height = solid / (box.sizes().x() * box.sizes().y() * (1.0 - n));
  EXPECT_NEAR(seen[1].surface, height, sizes.max_diameter());
}

TEST(Deposition, ALayerIsNotSettledWhileNothingTouches) {
  // One layer of the footing sand in a 50 × 50 mm plan (about 58 spheres), seed 2: at the first
  // check after the cloud's free-fall time every sphere is in the air, rebounding, and the
  // unbalanced-force ratio, which is 0 while nothing touches, would pass it as settled (it did,
  // before the check asked for a touching contact). Settled, the bed touches, and the floor
  // carries its weight within 1 % as in the test above.
  SolverSettings settings;
  settings.local_damping = 0.2;
  Solver solver(settings);
  const int sand = solver.materials().add(footing_sand());
  const int wall = solver.materials().add(smooth_wall(footing_sand()));
  const auto sizes = SizeDistribution::truncated_normal(10.2e-3, 2.0e-3, 6.2e-3, 14.2e-3);
  DepositionSettings ds;
  ds.seed = 2;
  const DepositionReport r = deposit_layers(solver, Box(Vec3::Zero(), Vec3(0.05, 0.05, 0.3)), sizes, sand, wall, 1, ds);
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(r.layers.size(), 1u);
  EXPECT_GT(r.layers[0].unbalanced_force_ratio, 0.0);
  EXPECT_GT(solver.contact_statistics().wall_contacts, 0);
  const ParticleSet& p = solver.particles();
  double weight = 0.0;
  for (fedem::Index i = 0; i < p.size(); ++i) weight += p.mass[static_cast<std::size_t>(i)] * 9.81;
  EXPECT_NEAR(-solver.walls()[4].force.z(), weight, 0.01 * weight);
}

TEST(Deposition, RejectsACloudAboveTheBox) {
  Scene s;
  const auto sizes = SizeDistribution::truncated_normal(10.2e-3, 2.0e-3, 6.2e-3, 14.2e-3);
  const Box low(Vec3::Zero(), Vec3(0.07, 0.07, 0.05));
  EXPECT_THROW(deposit_layers(s.solver, low, sizes, s.sand, s.wall, 1), fedem::InputError);
  s.solver.settings().gravity = Vec3::Zero();
  const Box box(Vec3::Zero(), Vec3(0.07, 0.07, 0.3));
  EXPECT_THROW(deposit_layers(s.solver, box, sizes, s.sand, s.wall, 1), fedem::InputError);
}
