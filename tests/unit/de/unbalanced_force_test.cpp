// The unbalanced-force ratio (YADE's definition, DESIGN appendix) on scenes small enough to
// compute by hand: mean |Σ forces| over free particles / mean |F_N + F_T| over contacts.
#include <gtest/gtest.h>

#include <cmath>

#include "fedem/core/parallel.hpp"
#include "fedem/de/solver.hpp"

using fedem::Vec3;
using namespace fedem::de;

namespace {

Material sand() {
  Material m;
  m.name = "sand";
  m.density = 2640.0;
  m.young_modulus = 1e8;
  m.friction = 0.5;
  return m;
}

Wall floor_wall() {
  Wall w;
  w.name = "floor";
  return w;
}

}  // namespace

TEST(UnbalancedForce, SphereOnFloorMatchesHandValue) {
  fedem::set_thread_count(1);
  Solver s;
  const int mat = s.materials().add(sand());
  s.add_wall(floor_wall());
  const double r = 0.005, overlap = 2e-6;
  s.particles().add(Vec3(0.0, 0.0, r - overlap), r, mat, s.materials());
  s.initialize();  // evaluates the forces
  const double m = s.particles().mass[0], fn = 1e8 * r * overlap;  // K_N = E r on a wall
  // One free particle with resultant |F_N − m g|, one contact carrying F_N.
  EXPECT_NEAR(s.unbalanced_force_ratio(), std::abs(fn - m * 9.81) / fn, 1e-12);
}

TEST(UnbalancedForce, FixedParticlesAreLeftOutAndNoContactGivesZero) {
  fedem::set_thread_count(1);
  SolverSettings st;
  st.gravity = Vec3::Zero();
  Solver s(st);
  const int mat = s.materials().add(sand());
  const double r = 0.005;
  s.particles().add(Vec3(0.0, 0.0, 0.0), r, mat, s.materials());
  s.particles().add(Vec3(0.0, 0.0, 2 * r - 1e-6), r, mat, s.materials());
  s.particles().add(Vec3(1.0, 0.0, 0.0), r, mat, s.materials());  // far away, free, no force
  s.particles().flags[0] = kFixed;
  s.initialize();
  // Free: particle 1 (resultant F) and particle 2 (zero); contacts: one with |F|.
  EXPECT_NEAR(s.unbalanced_force_ratio(), 0.5, 1e-12);

  Solver empty(st);
  empty.materials().add(sand());
  empty.particles().add(Vec3::Zero(), r, 0, empty.materials());
  empty.initialize();
  EXPECT_EQ(empty.unbalanced_force_ratio(), 0.0);
}
