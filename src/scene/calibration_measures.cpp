#include "fedem/scene/calibration_measures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fedem::scene {
namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;
const de::Wall& at(const std::vector<de::Wall>& walls, int k) { return walls[static_cast<std::size_t>(k)]; }
}  // namespace

double TriaxialState::friction_angle_deg() const {
  const double sum = sigma1 + sigma3;
  if (!(sum > 0.0)) return 0.0;
  return std::asin(std::clamp(deviator() / sum, -1.0, 1.0)) * kDeg;
}

TriaxialCell::TriaxialCell(const TriaxialSpec& spec) {
  for (int k = 0; k < 6; ++k) w_[k] = spec.walls[k];
}

Vec3 TriaxialCell::extent(const std::vector<de::Wall>& walls) const {
  Vec3 e;
  for (int a = 0; a < 3; ++a) e[a] = at(walls, w_[2 * a + 1]).point[a] - at(walls, w_[2 * a]).point[a];
  return e;
}

void TriaxialCell::update_areas(std::vector<de::Wall>& walls) const {
  const Vec3 e = extent(walls);
  for (int a = 0; a < 3; ++a) {
    const double area = e[(a + 1) % 3] * e[(a + 2) % 3];
    walls[static_cast<std::size_t>(w_[2 * a])].area = area;
    walls[static_cast<std::size_t>(w_[2 * a + 1])].area = area;
  }
}

void TriaxialCell::set_reference(const std::vector<de::Wall>& walls) {
  const Vec3 e = extent(walls);
  h0_ = e.z();
  v0_ = e.prod();
}

TriaxialState TriaxialCell::measure(const std::vector<de::Wall>& walls) const {
  const Vec3 e = extent(walls);
  TriaxialState s;
  s.axial_strain = h0_ > 0.0 ? (h0_ - e.z()) / h0_ : 0.0;
  s.volumetric_strain = v0_ > 0.0 ? (v0_ - e.prod()) / v0_ : 0.0;
  s.sigma1 = 0.5 * (at(walls, w_[4]).normal_stress() + at(walls, w_[5]).normal_stress());
  s.sigma3 = 0.25 * (at(walls, w_[0]).normal_stress() + at(walls, w_[1]).normal_stress() + at(walls, w_[2]).normal_stress() +
                     at(walls, w_[3]).normal_stress());
  return s;
}

double ShearState::friction_angle_deg() const {
  return normal_stress > 0.0 ? std::atan(shear_stress / normal_stress) * kDeg : 0.0;
}

void ShearBox::set_reference(const std::vector<de::Wall>& walls) {
  reference_ = at(walls, spec_.upper_indices.front()).displacement.dot(spec_.direction);
}

ShearState ShearBox::measure(const std::vector<de::Wall>& walls) const {
  ShearState s;
  s.displacement = at(walls, spec_.upper_indices.front()).displacement.dot(spec_.direction) - reference_;
  double f = 0.0;
  for (int k : spec_.upper_indices) f -= at(walls, k).force.dot(spec_.direction);
  s.shear_stress = f / spec_.area;
  s.normal_stress = at(walls, spec_.normal_index).normal_stress();
  return s;
}

}  // namespace fedem::scene
