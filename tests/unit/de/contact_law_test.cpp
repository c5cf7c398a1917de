#include "fedem/de/contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

using fedem::Vec3;
using namespace fedem::de;

namespace {

ContactGeometry at_rest(const Vec3& n, double overlap) {
  return {n, overlap, Vec3::Zero(), Vec3::Zero(), 0.0, 0.005};
}

}  // namespace

TEST(ContactLaw, NormalForceIsLinearInOverlapEq4a) {
  const ContactParameters p = make_contact_parameters(1e8, 0.005, 1e8, 0.005, 0.1, 0.5, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(p.kn, 1e8 * 0.005);  // Eq. 5 with equal E and r: K_N = E r
  ContactHistory h;
  const auto out = contact_law<Rolling::kOff>(at_rest(Vec3::UnitZ(), 1e-5), p, h, 1e-6);
  EXPECT_DOUBLE_EQ(out.normal_force, p.kn * 1e-5);
  EXPECT_DOUBLE_EQ(out.force.z(), p.kn * 1e-5);
  EXPECT_DOUBLE_EQ(out.force.x(), 0.0);
}

TEST(ContactLaw, TouchingSpheresCarryNoForce) {
  const ContactParameters p = make_contact_parameters(1e8, 0.005, 1e8, 0.003, 0.1, 0.5, 0.05, 0.1);
  ContactHistory h;
  auto g = at_rest(Vec3::UnitX(), 0.0);
  g.relative_velocity = Vec3(0.0, 1.0, 0.0);  // sliding while just touching: the cap is zero
  const auto out = contact_law<Rolling::kOn>(g, p, h, 1e-6);
  EXPECT_EQ(out.force.norm(), 0.0);
  EXPECT_EQ(out.moment.norm(), 0.0);
}

TEST(ContactLaw, RigidRotationOfLoadedPairKeepsForceMagnitudes) {
  const ContactParameters p = make_contact_parameters(1e8, 0.005, 1e8, 0.005, 0.5, 0.9, 0.1, 1.0);
  ContactHistory h;
  const double dt = 1e-6;
  auto g = at_rest(Vec3::UnitZ(), 1e-5);
  g.relative_velocity = Vec3(0.01, 0.0, 0.0);  // load the tangential spring
  g.relative_spin = Vec3(0.0, 2.0, 0.0);       // and the rolling spring
  for (int s = 0; s < 10; ++s) contact_law<Rolling::kOn>(g, p, h, dt);
  const double ft0 = h.shear_force.norm(), th0 = h.rolling_angle.norm();
  ASSERT_GT(ft0, 0.0);
  ASSERT_GT(th0, 0.0);
  // Rotate the whole pair rigidly about y at ω: normal turns, no relative motion.
  const double omega = 50.0;
  Vec3 n = Vec3::UnitZ();
  for (int s = 0; s < 2000; ++s) {
    const double a = omega * dt * (s + 1);
    n = Vec3(std::sin(a), 0.0, std::cos(a));
    ContactGeometry gr{n, 1e-5, Vec3::Zero(), Vec3::Zero(), 0.0, 0.005};
    const auto out = contact_law<Rolling::kOn>(gr, p, h, dt);
    EXPECT_NEAR(out.normal_force, p.kn * 1e-5, 1e-12);
  }
  EXPECT_NEAR(h.shear_force.norm(), ft0, 1e-12 * ft0);
  EXPECT_NEAR(h.rolling_angle.norm(), th0, 1e-12 * th0);
  EXPECT_NEAR(h.shear_force.dot(n), 0.0, 1e-12 * ft0);  // stays in the tangent plane
}
