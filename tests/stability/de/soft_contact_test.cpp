// A contact too soft for its load must stop the run with InstabilityError naming the
// stiffness, not run on with spheres passing through each other (DESIGN §4).
#include <gtest/gtest.h>

#include <string>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/de/solver.hpp"

using fedem::Vec3;
using namespace fedem::de;

TEST(SoftContact, SphereSinkingIntoTheFloorNamesTheStiffness) {
  fedem::set_thread_count(1);
  Solver s;
  Material m;
  m.name = "jelly";
  m.density = 2640.0;
  m.young_modulus = 1e3;  // K_N = E r = 5 N/m: the weight alone, m g = 0.0136 N, needs a 2.7 mm
                           // overlap, 54 % of the 5 mm radius (limit 50 %)
  const int mat = s.materials().add(m);
  Wall floor;
  floor.name = "floor";
  floor.material = mat;
  s.add_wall(floor);
  s.particles().add(Vec3(0.0, 0.0, 0.005), 0.005, mat, s.materials());
  s.initialize();
  std::string message;
  try {
    s.run(200000);
  } catch (const fedem::InstabilityError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "the sphere sank into the floor without an error";
  // Either the overlap check (50 % of r) or the travel check (0.2 r per step) fires first:
  // at ω Δt = 0.6 an oscillation of amplitude A moves 0.6 A per step. Both must point at the
  // stiffness, since the step is within its bound.
  EXPECT_NE(message.find("stiffness (E) too low"), std::string::npos) << message;
  EXPECT_EQ(message.find("exceeds the stability bound"), std::string::npos) << message;
  EXPECT_TRUE(s.particles().position[0].allFinite());
}
