// Beds settled under gravity against statics: what the floor carries, contact by contact in a
// column and in total for a random bed in a box of frictionless side walls; and the
// unbalanced-force ratio (YADE's definition, DESIGN appendix) falling below 0.01 as it settles.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::de;

TEST(SettledColumn, EachContactCarriesTheWeightAboveIt) {
  test::use_one_thread_for_small_scene();
  // Eight spheres of different radii stacked on the z axis (centred exactly, so the column
  // stands without lateral support), dropped a little and settled with damping 0.2.
  SolverSettings st;
  Solver s(st);
  const int mat = s.materials().add(test::grain("sand", 1e8, 0.54, 0.1, 0.05, 0.1));
  s.add_wall(test::plane("floor", Vec3::Zero(), Vec3::UnitZ(), mat));
  const std::vector<double> radii{0.004, 0.0025, 0.005, 0.003, 0.0045, 0.002, 0.0035, 0.004};
  double z = 0.0;
  for (double r : radii) {
    z += r + 1e-4;  // 0.1 mm gaps
    s.particles().add(Vec3(0.0, 0.0, z), r, mat, s.materials());
    z += r;
  }
  s.initialize();
  s.run(60000);
  const double weight = test::total_weight(s);
  // Cundall damping drains the column's vibration geometrically; after 60,000 steps the
  // residual is set by rounding. 1e-9 of the weight is far below any physical effect.
  EXPECT_NEAR(-s.walls()[0].force.z(), weight, 1e-9 * weight);
  EXPECT_NEAR(s.walls()[0].force.head<2>().norm(), 0.0, 1e-12 * weight);
  // Contact between spheres k and k+1 carries the weight of spheres k+1 ... top.
  const ParticleSet& p = s.particles();
  const ContactList& c = s.pair_contacts();
  ASSERT_EQ(c.active_count(), static_cast<Index>(radii.size() - 1));
  for (Index k = 0; k < c.size(); ++k) {
    const auto q = static_cast<std::size_t>(k);
    if (c.normal_stiffness[q] <= 0.0) continue;
    const Index top = std::max(c.a[q], c.b[q]);
    double above = 0.0;
    for (Index i = top; i < p.size(); ++i) above += p.mass[static_cast<std::size_t>(i)] * 9.81;
    EXPECT_NEAR(std::abs(c.force[q].z()), above, 1e-9 * weight) << "contact " << c.a[q] << "-" << c.b[q];
  }
  EXPECT_LT(s.unbalanced_force_ratio(), 1e-9);
}

TEST(SettledBed, FloorCarriesTheWeightAndTheUnbalancedForceFalls) {
  // 300 spheres (radii 2.5-3.5 mm) rained from a lattice into a 36 × 36 mm box: a frictional
  // floor, frictionless sides, so the floor must carry the whole weight once it settles.
  // E = 10 MPa keeps the run short; statics do not depend on E.
  test::use_one_thread_for_small_scene();
  SolverSettings st;
  Solver s(st);
  const int sand = s.materials().add(test::grain("sand", 1e7, 0.54, 0.1, 0.05, 0.1));
  const int smooth = s.materials().add(test::grain("smooth", 1e7, 0.0));
  test::add_open_box(s, 0.036, 0.036, sand, smooth);
  test::add_lattice_bed(s, 300, 0.036, 0.036, 0.0025, 0.0035, sand, 42);
  s.initialize();
  EXPECT_EQ(s.unbalanced_force_ratio(), 0.0);  // nothing touches yet: defined as 0

  const double weight = test::total_weight(s);
  double ratio = 1.0;
  long steps = 0;
  bool touched = false;
  while (steps < 60000) {
    s.run(500);
    steps += 500;
    ratio = s.unbalanced_force_ratio();
    touched = touched || ratio > 0.05;
    if (touched && ratio < 0.005 && steps > 5000) break;
  }
  EXPECT_TRUE(touched) << "the bed never moved";
  EXPECT_LT(ratio, 0.01) << "after " << steps << " steps";
  // Pair forces cancel and the sides push horizontally, so floor force − weight is minus the
  // sum of the particles' resultants: |F_floor − W| ≤ Σ_i |F_i + m_i g| = N ū, which the
  // unbalanced-force ratio bounds as N · ratio · (mean contact force).
  double contact_sum = 0.0;
  Index contact_count = 0;
  for (const ContactList* l : {&s.pair_contacts(), &s.wall_contacts()})
    for (Index k = 0; k < l->size(); ++k)
      if (l->normal_stiffness[static_cast<std::size_t>(k)] > 0.0) {
        contact_sum += l->force[static_cast<std::size_t>(k)].norm();
        ++contact_count;
      }
  const double residual_bound = s.particles().size() * ratio * contact_sum / contact_count;
  const double floor = -s.walls()[0].force.z();
  EXPECT_LE(std::abs(floor - weight), residual_bound * (1.0 + 1e-9) + 1e-12 * weight);
  EXPECT_NEAR(floor, weight, 0.01 * weight);
  // Frictionless sides carry no vertical force at all.
  for (std::size_t w = 1; w < 5; ++w) EXPECT_NEAR(s.walls()[w].force.z(), 0.0, 1e-12 * weight);
  std::printf("settled bed: %ld steps, ratio %.4g, floor/weight - 1 = %.3g, coordination %.2f\n", steps, ratio,
              floor / weight - 1.0, s.coordination_number());
}
