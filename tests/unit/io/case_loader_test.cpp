// The case loader: every bad-input rule names the file, the key path and the line; defaults are
// filled from the schema; --set overrides apply before validation.
#include "fedem/io/case_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "fedem/core/error.hpp"

namespace {

using fedem::InputError;
using fedem::io::load_case_text;

// A minimal valid DE-only case; line numbers below refer to this text.
const std::string kCase =
    "materials:\n"                                                        // 1
    "  particle: {young_modulus: 1.0e8, friction_angle: 30}\n"            // 2
    "  wall: {young_modulus: 1.0e8}\n"                                    // 3
    "sample:\n"                                                           // 4
    "  source: generate\n"                                                // 5
    "  generate:\n"                                                       // 6
    "    box_min: [0, 0, 0]\n"                                            // 7
    "    box_max: [0.01, 0.01, 0.01]\n"                                   // 8
    "    mean_radius: 1.0e-3\n"                                           // 9
    "box: {min: [0, 0, 0], max: [0.01, 0.01, 0.02]}\n"                    // 10
    "stages:\n"                                                           // 11
    "  - name: settle\n"                                                  // 12
    "  - name: press\n"                                                   // 13
    "    walls:\n"                                                        // 14
    "      - {wall: z_max, control: servo, stress: 1000}\n"               // 15
    "    limits: {max_steps: 50}\n";                                      // 16

/// The message of the InputError `f` throws ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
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

TEST(CaseLoader, ValidCaseFillsDefaultsFromTheSchema) {
  const auto c = load_case_text(kCase, "case.yaml");
  ASSERT_TRUE(c.sample.has_value());
  EXPECT_FALSE(c.mesh.has_value());
  ASSERT_EQ(c.stages.size(), 2u);
  EXPECT_EQ(c.stages[0].name, "settle");
  EXPECT_EQ(c.stages[0].limits.max_steps, 100000);        // schema default
  EXPECT_DOUBLE_EQ(c.stages[0].tolerances.unbalanced_force, 0.01);
  EXPECT_EQ(c.stages[1].limits.max_steps, 50);
  EXPECT_DOUBLE_EQ(c.run.local_damping, 0.2);
  EXPECT_DOUBLE_EQ(c.run.gravity.z(), -9.81);
  // The friction angle in degrees becomes tan φ.
  EXPECT_NEAR(c.materials.particle->friction, std::tan(30.0 * std::numbers::pi / 180.0), 1e-15);
  EXPECT_DOUBLE_EQ(c.materials.wall->friction, 0.0);
  // Six box walls; z_max faces down with the face area for its servo stress.
  ASSERT_EQ(c.walls.size(), 6u);
  EXPECT_EQ(c.walls[5].wall.name, "z_max");
  EXPECT_DOUBLE_EQ(c.walls[5].wall.normal.z(), -1.0);
  EXPECT_NEAR(c.walls[5].wall.area, 1e-4, 1e-18);
  EXPECT_EQ(c.stages[1].walls.at(0).wall_index, 5);
  // The effective case text has the defaults written out.
  EXPECT_NE(c.effective.find("max_steps: 100000"), std::string::npos);
}

TEST(CaseLoader, UnknownKeyNamesPathAndLine) {
  const std::string msg = error_of([] { load_case_text(replace(kCase, "    limits:", "    limitz:"), "case.yaml"); });
  EXPECT_NE(msg.find("case.yaml:16: stages[1].limitz: unknown key 'limitz'"), std::string::npos) << msg;
}

TEST(CaseLoader, MissingRequiredKeyNamesPathAndLine) {
  const std::string msg = error_of([] { load_case_text(replace(kCase, "    mean_radius: 1.0e-3\n", ""), "case.yaml"); });
  EXPECT_NE(msg.find("case.yaml:7: sample.generate.mean_radius: missing required key"), std::string::npos) << msg;
}

TEST(CaseLoader, WrongTypeNamesPathAndLine) {
  const std::string msg = error_of([] { load_case_text(replace(kCase, "max_steps: 50", "max_steps: many"), "case.yaml"); });
  EXPECT_NE(msg.find("case.yaml:16: stages[1].limits.max_steps: expected an integer"), std::string::npos) << msg;
  const std::string vec = error_of([] { load_case_text(replace(kCase, "box_min: [0, 0, 0]", "box_min: [0, 0]"), "case.yaml"); });
  EXPECT_NE(vec.find("case.yaml:7: sample.generate.box_min: expected a list of three numbers"), std::string::npos) << vec;
}

TEST(CaseLoader, OutOfRangeNamesPathLineAndRange) {
  const std::string msg = error_of([] { load_case_text(replace(kCase, "stress: 1000", "stress: -1000"), "case.yaml"); });
  EXPECT_NE(msg.find("case.yaml:15: stages[1].walls[0].stress: value -1000 is out of range (must be >= 0)"),
            std::string::npos)
      << msg;
  const std::string angle = error_of([] { load_case_text(replace(kCase, "friction_angle: 30", "friction_angle: 90"), "case.yaml"); });
  EXPECT_NE(angle.find("case.yaml:2: materials.particle.friction_angle: value 90 is out of range (must be [0, 90))"),
            std::string::npos)
      << angle;
}

TEST(CaseLoader, BadChoiceAndBadReference) {
  const std::string msg = error_of([] { load_case_text(replace(kCase, "control: servo", "control: hover"), "case.yaml"); });
  EXPECT_NE(msg.find("case.yaml:15: stages[1].walls[0].control: 'hover' is not one of fixed|velocity|servo"),
            std::string::npos)
      << msg;
  const std::string wall = error_of([] { load_case_text(replace(kCase, "wall: z_max", "wall: lid"), "case.yaml"); });
  EXPECT_NE(wall.find("case.yaml:15: stages[1].walls[0].wall: no wall named 'lid'"), std::string::npos) << wall;
}

TEST(CaseLoader, YamlSyntaxErrorNamesLine) {
  const std::string msg = error_of([] { load_case_text(replace(kCase, "  - name: press\n", "  - name: [press\n"), "case.yaml"); });
  EXPECT_NE(msg.find("case.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
}

TEST(CaseLoader, SetOverridesBeforeValidation) {
  const auto c = load_case_text(kCase, "case.yaml", {"stages[0].limits.max_steps=7", "run.local_damping=0.1"});
  EXPECT_EQ(c.stages[0].limits.max_steps, 7);
  EXPECT_DOUBLE_EQ(c.run.local_damping, 0.1);
  // A bad value given by --set is reported as such, with its key path.
  const std::string msg = error_of([] { load_case_text(kCase, "case.yaml", {"stages[1].limits.max_steps=0"}); });
  EXPECT_NE(msg.find("case.yaml: stages[1].limits.max_steps (--set): value 0 is out of range (must be [1, "),
            std::string::npos)
      << msg;
  const std::string unknown = error_of([] { load_case_text(kCase, "case.yaml", {"run.speed=3"}); });
  EXPECT_NE(unknown.find("run.speed (--set): unknown key 'speed'"), std::string::npos) << unknown;
  const std::string index = error_of([] { load_case_text(kCase, "case.yaml", {"stages[5].name=x"}); });
  EXPECT_NE(index.find("stages[5].name (--set): stages has no item 5 (it has 2)"), std::string::npos) << index;
  const std::string syntax = error_of([] { load_case_text(kCase, "case.yaml", {"stages"}); });
  EXPECT_NE(syntax.find("expected key.path=value"), std::string::npos) << syntax;
}

TEST(CaseLoader, MemoryEstimateRefusesAHugeCase) {
  // A 1 m box of 1 mm spheres: about 1e8 particles, far beyond a 1 GB machine.
  const auto c = load_case_text(replace(kCase, "box_max: [0.01, 0.01, 0.01]", "box_max: [1, 1, 1]"), "case.yaml");
  EXPECT_GT(c.sample->particle_count_hint, 100000000L);
  const std::string msg = error_of([&] { fedem::io::check_memory(c, 1e9); });
  EXPECT_NE(msg.find("case.yaml: the case needs about"), std::string::npos) << msg;
  // The small case fits: the lattice count is (0.01 − 2 r)/(2.1 r) + 1 = 4 per axis.
  const auto small = load_case_text(kCase, "case.yaml");
  EXPECT_EQ(small.sample->particle_count_hint, 4 * 4 * 4);
  EXPECT_NO_THROW(fedem::io::check_memory(small, 1e9));
}

TEST(CaseLoader, SceneRulesAreCheckedWithTheirKey) {
  // A servo wall of walls[] needs an area.
  const std::string servo = error_of([] {
    load_case_text(kCase + "walls:\n  - {name: lid, point: [0, 0, 0.01], normal: [0, 0, -1], control: servo}\n", "case.yaml");
  });
  EXPECT_NE(servo.find("case.yaml:18: walls[0].area (default): a servo wall needs area > 0"), std::string::npos) << servo;
  const std::string normal = error_of([] {
    load_case_text(kCase + "walls:\n  - {name: lid, point: [0, 0, 0.01], normal: [0, 0, -2]}\n", "case.yaml");
  });
  EXPECT_NE(normal.find("walls[0].normal: must be a unit vector"), std::string::npos) << normal;
  // A clamp without a mesh.
  const std::string clamp = error_of([] {
    load_case_text(replace(kCase, "    limits: {max_steps: 50}\n", "    clamp: {velocity: 1.0e-3, displacement: 2.5e-3}\n"),
                   "case.yaml");
  });
  EXPECT_NE(clamp.find("case.yaml:16: stages[1].clamp: a clamp action needs an fe mesh"), std::string::npos) << clamp;
  // An unknown series.
  const std::string series = error_of([] { load_case_text(kCase + "outputs: {series: [time, pullout]}\n", "case.yaml"); });
  EXPECT_NE(series.find("case.yaml:17: outputs.series[1]: this case records no series 'pullout'"), std::string::npos)
      << series;
  // No stages.
  const std::string stages = error_of([] { load_case_text(kCase.substr(0, kCase.find("stages:")) + "stages: []\n", "case.yaml"); });
  EXPECT_NE(stages.find("stages: needs at least one stage"), std::string::npos) << stages;
}

}  // namespace
