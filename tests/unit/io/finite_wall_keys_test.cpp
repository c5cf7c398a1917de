// walls[].axis, .half_u, .half_v, .thickness: a finite wall from a case file, its default servo area, and
// the errors for a missing or out-of-plane axis (file, key path and line).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fedem/core/error.hpp"
#include "fedem/io/case_loader.hpp"

namespace {

using fedem::InputError;
using fedem::io::load_case_text;

// Line numbers below refer to this text.
const std::string kCase =
    "materials:\n"                                                             // 1
    "  particle: {young_modulus: 1.0e8, friction_angle: 30}\n"                 // 2
    "  wall: {young_modulus: 1.0e8, friction_angle: 30}\n"                     // 3
    "sample:\n"                                                                // 4
    "  source: generate\n"                                                     // 5
    "  generate: {box_min: [0, 0, 0], box_max: [0.01, 0.01, 0.01], mean_radius: 1.0e-3}\n"  // 6
    "walls:\n"                                                                 // 7
    "  - name: footing\n"                                                      // 8
    "    point: [0.005, 0.005, 0.012]\n"                                       // 9
    "    normal: [0, 0, -1]\n"                                                 // 10
    "    axis: [1, 0, 0]\n"                                                    // 11
    "    half_u: 0.002\n"                                                      // 12
    "    half_v: 0.005\n"                                                      // 13
    "    control: servo\n"                                                     // 14
    "    stress: 1000\n"                                                       // 15
    "stages:\n"                                                                // 16
    "  - name: press\n";                                                       // 17

std::string error_of(const std::string& text) {
  try {
    load_case_text(text, "case.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return text.replace(p, from.size(), to);
}

}  // namespace

TEST(FiniteWallKeys, FiniteServoWallTakesItsRectangleArea) {
  const auto c = load_case_text(kCase, "case.yaml");
  ASSERT_EQ(c.walls.size(), 1u);
  const fedem::de::Wall& w = c.walls[0].wall;
  EXPECT_TRUE(w.finite());
  EXPECT_DOUBLE_EQ(w.half_u, 0.002);
  EXPECT_DOUBLE_EQ(w.half_v, 0.005);
  EXPECT_DOUBLE_EQ(w.axis.x(), 1.0);
  EXPECT_DOUBLE_EQ(w.area, 4.0 * 0.002 * 0.005);
}

TEST(FiniteWallKeys, WallsWithoutExtentStayInfinite) {
  const auto c = load_case_text(replace(replace(replace(kCase, "    axis: [1, 0, 0]\n", ""), "    half_u: 0.002\n", ""),
                                        "    half_v: 0.005\n", "    area: 1.0e-4\n"),
                                "case.yaml");
  EXPECT_FALSE(c.walls[0].wall.finite());
  EXPECT_TRUE(std::isinf(c.walls[0].wall.half_u));
}

TEST(FiniteWallKeys, MissingAxisNamesPathAndLine) {
  const std::string msg = error_of(replace(kCase, "    axis: [1, 0, 0]\n", ""));
  EXPECT_NE(msg.find("case.yaml:8: walls[0].axis: a finite wall"), std::string::npos) << msg;
}

TEST(FiniteWallKeys, AxisOutOfThePlaneNamesPathAndLine) {
  const std::string msg = error_of(replace(kCase, "axis: [1, 0, 0]", "axis: [0, 0, 1]"));
  EXPECT_NE(msg.find("case.yaml:11: walls[0].axis: must lie in the wall's plane"), std::string::npos) << msg;
}

TEST(FiniteWallKeys, ServoStripWithoutAreaIsRejected) {
  // One half-width infinite: no rectangle area to take, so a servo strip needs area.
  const std::string msg = error_of(replace(kCase, "    half_v: 0.005\n", ""));
  EXPECT_NE(msg.find("case.yaml:8: walls[0].area (default): a servo wall needs area > 0"), std::string::npos) << msg;
}

TEST(FiniteWallKeys, ThicknessMakesABlockAndNeedsAFiniteWall) {
  EXPECT_DOUBLE_EQ(load_case_text(kCase, "case.yaml").walls[0].wall.thickness, 0.0);  // default: a plate
  const auto c = load_case_text(replace(kCase, "    half_v: 0.005\n", "    half_v: 0.005\n    thickness: 0.004\n"), "case.yaml");
  EXPECT_DOUBLE_EQ(c.walls[0].wall.thickness, 0.004);
  // An unbounded wall has no side faces: refused with its path and line (thickness on line 9).
  const std::string unbounded = replace(replace(replace(kCase, "    axis: [1, 0, 0]\n", ""), "    half_u: 0.002\n", ""),
                                        "    half_v: 0.005\n", "");
  const std::string msg = error_of(replace(unbounded, "    point: [0.005, 0.005, 0.012]\n",
                                           "    point: [0.005, 0.005, 0.012]\n    thickness: 0.004\n"));
  EXPECT_NE(msg.find("case.yaml:10: walls[0].thickness: only a finite wall"), std::string::npos) << msg;
  EXPECT_NE(error_of(replace(kCase, "    half_v: 0.005\n", "    half_v: 0.005\n    thickness: -1\n")).find("walls[0].thickness"),
            std::string::npos);
}
