// The overlap check must say where the largest overlap is: which particles, or which wall and
// whether at a finite wall's rim, so that a geometric trap (a sphere pinched by a moving rim)
// can be told from a stiffness or time-step problem. Each scene starts with one contact already
// deeper than the limit (50 % of the radius), so the first step trips the check.
#include <gtest/gtest.h>

#include <string>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/de/paper_materials.hpp"
#include "fedem/de/solver.hpp"

using fedem::Vec3;
using namespace fedem::de;

namespace {

std::string first_step_failure(Solver& s) {
  s.initialize();
  try {
    s.run(1);
  } catch (const fedem::InstabilityError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OverlapSite, PairOfParticles) {
  fedem::set_thread_count(1);
  Solver s;
  s.settings().gravity = Vec3::Zero();
  const int mat = s.materials().add(pullout_sand());
  s.particles().add(Vec3(0.0, 0.0, 0.0), 0.005, mat, s.materials());
  s.particles().add(Vec3(0.003, 0.0, 0.0), 0.005, mat, s.materials());  // overlap 7 mm: 140 %
  const std::string message = first_step_failure(s);
  ASSERT_FALSE(message.empty()) << "a 140 % overlap passed the check";
  EXPECT_NE(message.find("between particles 0 at"), std::string::npos) << message;
  EXPECT_NE(message.find(") m and 1."), std::string::npos) << message;
  EXPECT_EQ(message.find("wall '"), std::string::npos) << message;  // no wall named
}

TEST(OverlapSite, RimOfAFiniteWall) {
  fedem::set_thread_count(1);
  Solver s;
  s.settings().gravity = Vec3::Zero();
  const int mat = s.materials().add(pullout_sand());
  Wall blade;  // the plate z = 0, x in [-10, 10] mm, facing +z
  blade.name = "blade";
  blade.material = mat;
  blade.axis = Vec3::UnitX();
  blade.half_u = 0.01;
  s.add_wall(blade);
  Wall floor;  // an infinite wall far below, touched by nothing
  floor.name = "floor";
  floor.material = mat;
  floor.point = Vec3(0, 0, -1.0);
  s.add_wall(floor);
  // Centre 2 mm beyond the rim and 0.5 mm in front: 2.06 mm from the rim, overlap 59 % of 5 mm.
  s.particles().add(Vec3(0.012, 0.0, 0.0005), 0.005, mat, s.materials());
  const std::string message = first_step_failure(s);
  ASSERT_FALSE(message.empty()) << "a 59 % overlap with the rim passed the check";
  EXPECT_NE(message.find("between particle 0 at"), std::string::npos) << message;
  EXPECT_NE(message.find("the rim of wall 'blade'"), std::string::npos) << message;
  EXPECT_NE(message.find("reached 58.7"), std::string::npos) << message;  // 1 − 2.0616/5 = 58.77 %
}
