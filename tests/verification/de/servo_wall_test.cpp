// A servo-controlled top wall (the pullout box's air bag, DESIGN appendix) on a small bed in a
// box of frictionless sides: it must reach and hold its target normal stress within 1 %, and
// the floor must then carry that load plus the bed's weight (statics, sides frictionless).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::de;

namespace {

constexpr double kSide = 0.036;  // box edge [m]

/// The 300-sphere bed of settled_bed_test in its 36 mm box, settled (unbalanced-force ratio
/// < 0.01).
Solver settled_bed() {
  Solver s;
  const int sand = s.materials().add(test::grain("sand", 1e7, 0.54, 0.1, 0.05, 0.1));
  const int smooth = s.materials().add(test::grain("smooth", 1e7, 0.0));
  test::add_open_box(s, kSide, kSide, sand, smooth);
  test::add_lattice_bed(s, 300, kSide, kSide, 0.0025, 0.0035, sand, 42);
  s.initialize();
  for (long k = 0; k < 80 && !(k > 10 && s.unbalanced_force_ratio() < 0.01); ++k) s.run(500);
  EXPECT_LT(s.unbalanced_force_ratio(), 0.01) << "the bed did not settle";
  return s;
}

/// Add a servo wall (frictionless, material 1) just above the bed's top; returns its index.
Index add_servo_top(Solver& s, double target_stress, double max_speed) {
  double top = 0.0;
  for (Index i = 0; i < s.particles().size(); ++i)
    top = std::max(top, s.particles().position[static_cast<std::size_t>(i)].z() + s.particles().radius[static_cast<std::size_t>(i)]);
  Wall w = test::plane("top", Vec3(0.0, 0.0, top + 0.0005), -Vec3::UnitZ(), 1);
  w.control = WallControl::kServo;
  w.target_stress = target_stress;
  w.area = kSide * kSide;
  w.max_speed = max_speed;
  const Index id = s.add_wall(w);
  s.initialize();  // checks the servo wall's settings and rebuilds the lists
  return id;
}

}  // namespace

TEST(ServoWall, HoldsTargetStressWithinOnePercent) {
  test::use_one_thread_for_small_scene();
  const Solver bed = settled_bed();
  for (const double target : {5e3, 49e3}) {  // a light load, and the pullout test's 49 kPa
    Solver s = bed;  // both loads start from the same settled bed
    const Index top = add_servo_top(s, target, 0.05);
    const Wall& w = s.walls()[static_cast<std::size_t>(top)];
    // Approach and convergence: let the wall find the bed and the stress settle.
    long steps = 0;
    while (steps < 40000 && !(w.contact_count > 0 && w.stress_error() < 0.002)) {
      s.run(100);
      steps += 100;
    }
    ASSERT_GT(w.contact_count, 0) << "the servo wall never reached the bed";
    // Hold: every step of the next 5000 must be within 1 % of the target.
    double worst = 0.0;
    for (int k = 0; k < 5000; ++k) {
      s.step();
      worst = std::max(worst, w.stress_error());
    }
    EXPECT_LT(worst, 0.01) << "target " << target << " Pa, converged after " << steps << " steps";
    // Statics: floor force = servo load + weight, up to the unbalanced force N ū.
    const double load = w.normal_stress() * w.area, weight = test::total_weight(s);
    EXPECT_NEAR(-s.walls()[0].force.z(), load + weight, 0.01 * (load + weight)) << "target " << target;
    std::printf("servo %g Pa: converged in %ld steps, worst hold error %.3g, floor/(load+W) - 1 = %.3g\n", target,
                steps, worst, -s.walls()[0].force.z() / (load + weight) - 1.0);
  }
}
