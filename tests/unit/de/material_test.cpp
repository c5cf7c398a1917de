#include "fedem/de/material.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "fedem/core/error.hpp"

using namespace fedem::de;

namespace {

Material sand() {
  Material m;
  m.name = "sand";
  m.density = 2640.0;
  m.young_modulus = 1e8;
  m.stiffness_ratio = 0.1;
  m.friction = 0.54;
  m.rolling_stiffness = 0.05;
  m.rolling_limit = 0.1;
  return m;
}

/// The InputError message of adding `m`, or "" if it was accepted.
std::string rejection(const Material& m) {
  MaterialTable t;
  try {
    t.add(m);
  } catch (const fedem::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MaterialTable, RejectsOutOfRangeParametersNamingMaterialAndField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    void (*edit)(Material&);
    const char* field;
  };
  const Case cases[] = {
      {[](Material& m) { m.density = 0.0; }, "density"},
      {[](Material& m) { m.density = -1.0; }, "density"},
      {[](Material& m) { m.young_modulus = 0.0; }, "young_modulus"},
      {[](Material& m) { m.young_modulus = std::numeric_limits<double>::infinity(); }, "young_modulus"},
      {[](Material& m) { m.stiffness_ratio = -0.1; }, "stiffness_ratio"},
      {[](Material& m) { m.stiffness_ratio = 1.5; }, "stiffness_ratio"},
      {[](Material& m) { m.friction = -0.2; }, "friction"},
      {[](Material& m) { m.rolling_stiffness = -1.0; }, "rolling_stiffness"},
      {[](Material& m) { m.rolling_limit = -1.0; }, "rolling_limit"},
  };
  for (const Case& c : cases) {
    Material m = sand();
    c.edit(m);
    const std::string msg = rejection(m);
    EXPECT_NE(msg.find("'sand'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.field), std::string::npos) << msg;
  }
  Material m = sand();
  m.density = nan;
  EXPECT_NE(rejection(m), "");
  m = sand();
  m.friction = nan;
  EXPECT_NE(rejection(m), "");
  EXPECT_EQ(rejection(sand()), "");
}

TEST(MaterialTable, MixingRuleTakesTheSmallerResistanceAndTheMeanRatio) {
  MaterialTable t;
  Material wall;
  wall.name = "steel";
  wall.young_modulus = 2e11;
  wall.stiffness_ratio = 0.3;
  wall.friction = 0.2;
  wall.rolling_stiffness = 0.5;
  wall.rolling_limit = 0.01;
  const int s = t.add(sand());
  const int w = t.add(wall);
  EXPECT_EQ(s, 0);
  EXPECT_EQ(w, 1);
  const PairParameters& p = t.pair(s, w);
  EXPECT_DOUBLE_EQ(p.friction, 0.2);             // Eq. 7: the smaller friction of the two
  EXPECT_DOUBLE_EQ(p.rolling_stiffness, 0.05);   // the smaller β_r
  EXPECT_DOUBLE_EQ(p.rolling_limit, 0.01);       // the smaller η_r
  EXPECT_DOUBLE_EQ(p.stiffness_ratio, 0.2);      // mean α
  // Symmetric, and a material with itself keeps its own values.
  EXPECT_EQ(t.pair(w, s).friction, p.friction);
  EXPECT_DOUBLE_EQ(t.pair(s, s).friction, 0.54);
  EXPECT_DOUBLE_EQ(t.pair(w, w).rolling_stiffness, 0.5);
  EXPECT_EQ(t.find("steel"), 1);
  EXPECT_EQ(t.find("clay"), -1);
  EXPECT_TRUE(t.any_rolling());
}

TEST(MaterialTable, PairOverrideSurvivesAddingMaterials) {
  MaterialTable t;
  const int s = t.add(sand());
  Material grid = sand();
  grid.name = "geogrid";
  const int g = t.add(grid);
  PairParameters interface;
  interface.stiffness_ratio = 0.1;
  interface.friction = 0.95;  // the paper's particle-interface friction (§3.2)
  t.set_pair(s, g, interface);
  Material box = sand();
  box.name = "box";
  box.friction = 0.0;
  const int b = t.add(box);  // the pair table grows; the override must stay
  EXPECT_DOUBLE_EQ(t.pair(g, s).friction, 0.95);
  EXPECT_DOUBLE_EQ(t.pair(s, b).friction, 0.0);
  EXPECT_DOUBLE_EQ(t.pair(b, b).friction, 0.0);
  EXPECT_THROW(t.set_pair(0, 7, interface), fedem::InputError);
  interface.friction = -1.0;
  EXPECT_THROW(t.set_pair(0, 1, interface), fedem::InputError);
}

TEST(MaterialTable, NoRollingWhenEveryPairHasZeroBeta) {
  MaterialTable t;
  Material a = sand();
  a.rolling_stiffness = 0.0;
  t.add(a);
  Material b = sand();
  b.name = "rolling";
  t.add(b);  // β_r > 0 alone, but the mixed pair takes the smaller β_r = 0
  EXPECT_TRUE(t.any_rolling());  // (b, b) pairs still roll
  MaterialTable only_a;
  only_a.add(a);
  EXPECT_FALSE(only_a.any_rolling());
}
