// Triaxial cell and shear box measurements (fedem/scene/calibration_measures.hpp) on walls with
// set positions and forces, against hand-computed strains, stresses and friction angles.
#include "fedem/scene/calibration_measures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using fedem::Vec3;
using fedem::de::Wall;
using namespace fedem::scene;

namespace {

/// Six inward walls of the box [0, e] (order x_min, x_max, y_min, y_max, z_min, z_max).
std::vector<Wall> cell(const Vec3& e) {
  std::vector<Wall> w(6);
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      Wall& x = w[static_cast<std::size_t>(2 * a + s)];
      x.normal = Vec3::Zero();
      x.normal[a] = s == 0 ? 1.0 : -1.0;
      x.point = s == 0 ? Vec3::Zero() : e;
    }
  return w;
}

TriaxialSpec spec() {
  TriaxialSpec s;
  for (int k = 0; k < 6; ++k) s.walls[k] = k;
  return s;
}

/// Set each wall's force so its compressive stress over its current area is sigma[axis].
void load(std::vector<Wall>& w, const Vec3& sigma) {
  for (std::size_t k = 0; k < 6; ++k) w[k].force = -sigma[static_cast<int>(k / 2)] * w[k].area * w[k].normal;
}

}  // namespace

TEST(TriaxialCell, AreasFollowTheCellAndStressesGiveTheFrictionAngle) {
  std::vector<Wall> w = cell(Vec3(0.05, 0.05, 0.1));
  TriaxialCell t(spec());
  t.update_areas(w);
  EXPECT_DOUBLE_EQ(w[0].area, 0.05 * 0.1);
  EXPECT_DOUBLE_EQ(w[5].area, 0.05 * 0.05);
  t.set_reference(w);
  // Compress 10 % axially, bulge 2 % in x and 1 % in y.
  w[5].point.z() = 0.09;
  w[1].point.x() = 0.051;
  w[3].point.y() = 0.0505;
  t.update_areas(w);
  EXPECT_DOUBLE_EQ(w[4].area, 0.051 * 0.0505);
  EXPECT_DOUBLE_EQ(w[2].area, 0.051 * 0.09);
  // σ1 = 3 σ3: sin φ = 2/4, φ = 30°.
  load(w, Vec3(49e3, 49e3, 147e3));
  const TriaxialState s = t.measure(w);
  EXPECT_NEAR(s.axial_strain, 0.1, 1e-14);
  EXPECT_NEAR(s.volumetric_strain, 1.0 - 0.051 * 0.0505 * 0.09 / (0.05 * 0.05 * 0.1), 1e-14);
  EXPECT_NEAR(s.sigma1, 147e3, 1e-9);
  EXPECT_NEAR(s.sigma3, 49e3, 1e-9);
  EXPECT_NEAR(s.deviator(), 98e3, 1e-9);
  EXPECT_NEAR(s.friction_angle_deg(), 30.0, 1e-12);
}

TEST(TriaxialCell, NoStressNoAngle) {
  std::vector<Wall> w = cell(Vec3(1, 1, 1));
  TriaxialCell t(spec());
  t.update_areas(w);
  t.set_reference(w);
  EXPECT_EQ(t.measure(w).friction_angle_deg(), 0.0);
}

TEST(ShearBox, ShearStressIsTheResistanceOfTheUpperWallsOverTheArea) {
  std::vector<Wall> w(3);
  w[0].normal = Vec3::UnitX();   // upper x_min, pushes the sample along +x
  w[1].normal = -Vec3::UnitX();  // upper x_max
  w[2].normal = -Vec3::UnitZ();  // top
  w[2].area = 0.01;
  DirectShearSpec d;
  d.upper_indices = {0, 1};
  d.normal_index = 2;
  d.area = 0.01;
  ShearBox box(d);
  w[0].displacement = Vec3(0.001, 0, 0);
  box.set_reference(w);
  w[0].displacement = Vec3(0.004, 0, 0);
  // The sample pushes back on the trailing wall with 800 N and on the leading one with 100 N.
  w[0].force = Vec3(-800.0, 0, 0);
  w[1].force = Vec3(100.0, 0, 0);
  w[2].force = Vec3(0, 0, 700.0);  // 70 kPa
  const ShearState s = box.measure(w);
  EXPECT_NEAR(s.displacement, 0.003, 1e-15);
  EXPECT_NEAR(s.shear_stress, 70e3, 1e-9);
  EXPECT_NEAR(s.normal_stress, 70e3, 1e-9);
  EXPECT_NEAR(s.friction_angle_deg(), 45.0, 1e-12);
}
