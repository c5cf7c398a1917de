#include "fedem/de/packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/de/size_distribution.hpp"
#include "fedem/de/paper_materials.hpp"
#include "fedem/de/solver.hpp"

using fedem::Vec3;
using namespace fedem::de;

namespace {

/// Table 1's pullout sand (η_r 0.1, the project's choice) and a smooth rigid wall.
struct Scene {
  Solver solver;
  int sand = -1, wall = -1;
  Scene() {
    sand = solver.materials().add(pullout_sand());
    wall = solver.materials().add(smooth_wall(pullout_sand()));
  }
};

std::vector<double> radii_for(const Box& box, double porosity, std::uint64_t seed) {
  const auto sizes = SizeDistribution::truncated_normal(5.1e-3, 1.0e-3, 3.1e-3, 7.1e-3);
  std::vector<double> r = sizes.sample_volume((1.0 - porosity) * box.volume(), seed);
  for (double& x : r) x *= 0.5;
  return r;
}

}  // namespace

TEST(Packing, ReachesTargetPorosityInSmoothBoxAndEndsInEquilibrium) {
  // About 800 spheres of the pullout sand in a 45 mm cube (9 mean diameters), porosity
  // measured over the whole box. The target 0.44 lies above this small box's frictionless
  // jamming porosity (about 0.42: walls loosen the layer next to them; the paper's 0.39 is a
  // bulk value, reached in the core of the larger box of fedem-run --demo pullout-sand).
  // Growth starts at a quarter of the friction so that the test needs one friction reduction
  // instead of three (a shorter run, the same algorithm).
  Scene s;
  const Box box(Vec3::Zero(), Vec3::Constant(0.045));
  const double target = 0.44;
  const auto radii = radii_for(box, target, 3);
  PackingSettings ps;
  ps.target_porosity = target;
  ps.initial_friction_factor = 0.25;
  ps.seed = 3;
  const PackingReport r = pack_box(s.solver, box, radii, s.sand, s.wall, ps);
  ASSERT_TRUE(r.converged) << r.message;

  // Issue requirement: the target porosity within 0.01 in a box with smooth walls.
  EXPECT_NEAR(r.porosity, target, 0.01);
  // Independently: every sphere is in the box and the sphere volumes over the box volume
  // (wall overlaps are a tiny fraction of a radius) give the same porosity.
  const ParticleSet& p = s.solver.particles();
  ASSERT_EQ(p.size(), static_cast<fedem::Index>(radii.size()));
  double solid = 0.0;
  for (fedem::Index i = 0; i < p.size(); ++i) {
    ASSERT_TRUE(box.contains(p.position[static_cast<std::size_t>(i)]));
    solid += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[static_cast<std::size_t>(i)], 3);
  }
  EXPECT_NEAR(1.0 - solid / box.volume(), target, 0.01);
  EXPECT_NEAR(1.0 - solid / box.volume(), r.porosity, 1e-3);

  // Equilibrium: the solver's unbalanced-force ratio, and, independently, Newton's third law
  // on the box: with no gravity the six wall forces must cancel pairwise (each opposing pair
  // within 5 % of the force on one of them: the residual is the sum of the particles' small
  // unbalanced forces).
  EXPECT_LT(r.unbalanced_force_ratio, ps.equilibrium_tolerance);
  const auto& w = s.solver.walls();
  ASSERT_EQ(w.size(), 6u);
  for (int k = 0; k < 3; ++k) {
    const Vec3 f_lo = w[static_cast<std::size_t>(2 * k)].force, f_hi = w[static_cast<std::size_t>(2 * k + 1)].force;
    EXPECT_GT(w[static_cast<std::size_t>(2 * k)].normal_stress(), 0.0) << "the packing must load its walls";
    EXPECT_NEAR(f_lo[k] + f_hi[k], 0.0, 0.05 * std::abs(f_lo[k])) << "axis " << k;
  }
  // A jammed frictional packing at low stress: the mechanical coordination of its load-bearing
  // particles lies between the isostatic limits of frictional (d + 1 = 4) and frictionless
  // (2d = 6) spheres (Silbert et al. 2002 find about 4.5 for friction 0.5), with a minority
  // of rattlers.
  EXPECT_GT(r.coordination.mechanical_coordination, 4.0);
  EXPECT_LT(r.coordination.mechanical_coordination, 6.0);
  EXPECT_LT(r.coordination.rattlers, p.size() / 4);
  EXPECT_NEAR(r.radius_factor, 1.0, 0.01);  // the radii asked for fill the box at the target

  // Friction and gravity are given back.
  EXPECT_EQ(s.solver.materials().pair(s.sand, s.sand).friction, 0.54);
  EXPECT_EQ(s.solver.materials().pair(s.sand, s.sand).rolling_limit, 0.1);
  EXPECT_EQ(s.solver.settings().gravity, Vec3(0.0, 0.0, -9.81));
}

TEST(Packing, ReportsATargetBelowTheFrictionlessJammingPorosity) {
  // Porosity 0.30 is below random close packing: even frictionless spheres jam first. The
  // packing must stop and say so instead of running to max_steps or pretending success.
  Scene s;
  const Box box(Vec3::Zero(), Vec3::Constant(0.03));
  const auto radii = radii_for(box, 0.30, 2);
  PackingSettings ps;
  ps.target_porosity = 0.30;
  ps.initial_friction_factor = 0.0;
  const PackingReport r = pack_box(s.solver, box, radii, s.sand, s.wall, ps);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("jammed without friction"), std::string::npos) << r.message;
  EXPECT_GT(r.porosity, 0.34);  // where it jammed: no denser than random close packing allows
  EXPECT_LT(r.radius_factor, 1.0);
}

TEST(Packing, IsBitwiseIdenticalForOneAndTwoThreads) {
  auto run = [](int threads) {
    fedem::set_thread_count(threads);
    Scene s;
    const Box box(Vec3::Zero(), Vec3::Constant(0.03));
    PackingSettings ps;
    ps.target_porosity = 0.46;
    ps.initial_friction_factor = 0.25;
    const PackingReport r = pack_box(s.solver, box, radii_for(box, 0.46, 4), s.sand, s.wall, ps);
    EXPECT_TRUE(r.converged) << r.message;
    return std::make_pair(s.solver.state_checksum(), s.solver.step_count());
  };
  const int before = fedem::thread_count();
  const auto one = run(1);
  const auto two = run(2);
  fedem::set_thread_count(before);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
}

TEST(Packing, RejectsBadInput) {
  Scene s;
  const Box box(Vec3::Zero(), Vec3::Constant(0.03));
  const auto radii = radii_for(box, 0.4, 1);
  PackingSettings ps;
  ps.target_porosity = 1.2;
  EXPECT_THROW(pack_box(s.solver, box, radii, s.sand, s.wall, ps), fedem::InputError);
  // Radii that fill less of the box than the loose placement would: growth cannot densify.
  EXPECT_THROW(pack_box(s.solver, box, {1e-3, 1e-3}, s.sand, s.wall), fedem::InputError);
  s.solver.particles().add(Vec3::Constant(0.01), 1e-3, s.sand, s.solver.materials());
  EXPECT_THROW(pack_box(s.solver, box, radii, s.sand, s.wall), fedem::InputError);  // not empty
}
