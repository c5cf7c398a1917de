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

// ---- Branches of the law, one at a time ------------------------------------------------------

namespace {

/// Parameters of two equal 5 mm spheres of the pullout sand's modulus with the given α, tan φ,
/// β_r and η_r: K_N = E r = 5e5 N/m (Eq. 5).
ContactParameters sand_pair(double alpha, double friction, double beta_r, double eta_r) {
  return make_contact_parameters(1e8, 0.005, 1e8, 0.005, alpha, friction, beta_r, eta_r);
}

}  // namespace

TEST(ContactLaw, NormalStiffnessOfUnequalSpheresEq5) {
  // Eq. 5 is the series combination of the two "springs" E r: 1/K_N = (1/(E_A r_A) + 1/(E_B r_B)) / 2.
  const double ka = 2e8 * 0.004, kb = 5e7 * 0.010;
  const ContactParameters p = make_contact_parameters(2e8, 0.004, 5e7, 0.010, 0.2, 0.3, 0.5, 0.1);
  EXPECT_NEAR(p.kn, 2.0 / (1.0 / ka + 1.0 / kb), 1e-9 * p.kn);
  EXPECT_NEAR(p.kt, 0.2 * p.kn, 1e-12 * p.kn);                       // Eq. 6
  EXPECT_NEAR(p.kr, 0.5 * 0.007 * 0.007 * p.kt, 1e-12 * p.kr);       // Eq. 10, r̄ = 7 mm
  EXPECT_NEAR(p.rolling_limit, 0.1 * 0.007, 1e-15);                  // Eq. 9's lever η_r r̄
  // Symmetric in A and B.
  EXPECT_DOUBLE_EQ(normal_stiffness(2e8, 0.004, 5e7, 0.010), normal_stiffness(5e7, 0.010, 2e8, 0.004));
}

TEST(ContactLaw, TangentialSpringIsElasticBelowTheCoulombLimitEq4b) {
  const ContactParameters p = sand_pair(0.1, 0.5, 0.0, 0.0);
  const double dt = 1e-6, overlap = 1e-5;  // F_N = 5 N, cap 2.5 N
  auto g = at_rest(Vec3::UnitZ(), overlap);
  g.relative_velocity = Vec3(0.03, -0.04, 0.2);  // the normal part (0.2) must not load the spring
  ContactHistory h;
  ContactResponse out{};
  const int steps = 20;
  for (int s = 0; s < steps; ++s) out = contact_law<Rolling::kOff>(g, p, h, dt);
  // δF_T = −K_T δΔ_T with δΔ_T = v_t dt each step: F_T = −K_T v_t (steps dt); |F_T| = 5e4·0.05·2e-5 = 0.05 N.
  const Vec3 expected = -p.kt * steps * dt * Vec3(0.03, -0.04, 0.0);
  ASSERT_LT(expected.norm(), p.friction * p.kn * overlap);  // the scene is below the cap
  EXPECT_NEAR((out.force - p.kn * overlap * Vec3::UnitZ() - expected).norm(), 0.0, 1e-12 * expected.norm());
  EXPECT_NEAR((h.shear_force - expected).norm(), 0.0, 1e-12 * expected.norm());
  EXPECT_DOUBLE_EQ(out.normal_force, p.kn * overlap);

  // Reversing the motion for as many steps unloads the spring exactly: elastic, no loss.
  g.relative_velocity = -g.relative_velocity;
  for (int s = 0; s < steps; ++s) out = contact_law<Rolling::kOff>(g, p, h, dt);
  EXPECT_NEAR(h.shear_force.norm(), 0.0, 1e-12 * expected.norm());
}

TEST(ContactLaw, SlidingCapsTheShearForceAndItsHistoryEq7) {
  const ContactParameters p = sand_pair(0.1, 0.5, 0.0, 0.0);
  const double dt = 1e-6, overlap = 1e-5;
  const double fn = p.kn * overlap, cap = p.friction * fn;  // 5 N and 2.5 N
  auto g = at_rest(Vec3::UnitZ(), overlap);
  g.relative_velocity = Vec3(0.0, 1.0, 0.0);  // K_T v dt = 0.05 N per step: the cap after 50 steps
  ContactHistory h;
  ContactResponse out{};
  for (int s = 0; s < 200; ++s) out = contact_law<Rolling::kOff>(g, p, h, dt);
  // Sliding: |F_T| = tan φ |F_N|, opposite to the motion of A relative to B.
  EXPECT_NEAR(out.force.y(), -cap, 1e-12 * cap);
  EXPECT_NEAR(out.force.x(), 0.0, 1e-15);
  EXPECT_NEAR(h.shear_force.norm(), cap, 1e-12 * cap);  // the stored history is the capped value
  // One step of reversed motion: the force falls from the cap by K_T v dt. Had the history kept
  // the uncapped 10 N, the force would still sit at the cap.
  g.relative_velocity = -g.relative_velocity;
  out = contact_law<Rolling::kOff>(g, p, h, dt);
  EXPECT_NEAR(out.force.y(), -cap + p.kt * dt * 1.0, 1e-12 * cap);
  // The cap follows the current normal force: halving the overlap halves the admissible shear.
  g.relative_velocity = Vec3(0.0, 1.0, 0.0);
  g.overlap = 0.5 * overlap;
  out = contact_law<Rolling::kOff>(g, p, h, dt);
  EXPECT_NEAR(out.force.y(), -0.5 * cap, 1e-12 * cap);
}

TEST(ContactLaw, FrictionlessContactCarriesNoShear) {
  const ContactParameters p = sand_pair(0.1, 0.0, 0.0, 0.0);
  ContactHistory h;
  auto g = at_rest(Vec3::UnitX(), 2e-5);
  g.relative_velocity = Vec3(0.0, 0.3, -0.2);
  ContactResponse out{};
  for (int s = 0; s < 5; ++s) out = contact_law<Rolling::kOff>(g, p, h, 1e-6);
  EXPECT_EQ(out.force.y(), 0.0);
  EXPECT_EQ(out.force.z(), 0.0);
  EXPECT_DOUBLE_EQ(out.force.x(), p.kn * 2e-5);
}

TEST(ContactLaw, RollingMomentIsElasticThenCappedEqs8To10) {
  const double beta_r = 0.05, eta_r = 0.1;
  const ContactParameters p = sand_pair(0.1, 0.5, beta_r, eta_r);
  const double dt = 1e-6, overlap = 1e-5;
  const double fn = p.kn * overlap;
  const double m_lim = eta_r * fn * 0.005;  // Eq. 9: η_r |F_N| (r_A + r_B)/2 = 2.5e-3 N m
  auto g = at_rest(Vec3::UnitZ(), overlap);
  g.relative_spin = Vec3(3.0, 0.0, 7.0);  // the twist part (7 about n) is not rolling
  ContactHistory h;
  ContactResponse out{};

  // Elastic: M_r = −K_r θ_r, θ_r = (ω_A − ω_B)_t × steps × dt.
  for (int s = 0; s < 10; ++s) out = contact_law<Rolling::kOn>(g, p, h, dt);
  const Vec3 theta = 10 * dt * Vec3(3.0, 0.0, 0.0);
  ASSERT_LT(p.kr * theta.norm(), m_lim);
  EXPECT_NEAR((h.rolling_angle - theta).norm(), 0.0, 1e-12 * theta.norm());
  EXPECT_NEAR((out.moment + p.kr * theta).norm(), 0.0, 1e-12 * p.kr * theta.norm());

  // Past the limit (K_r θ = 3.125e-2·3e-6·steps reaches 2.5e-3 after ~27,000 steps): capped.
  for (int s = 0; s < 40000; ++s) out = contact_law<Rolling::kOn>(g, p, h, dt);
  EXPECT_NEAR(out.moment.norm(), m_lim, 1e-12 * m_lim);
  EXPECT_NEAR(out.moment.x(), -m_lim, 1e-12 * m_lim);  // opposes the relative rolling
  // θ_r is reset to the capped moment (elastic-perfectly plastic), so reversing the rolling
  // unloads at once by K_r |δθ|.
  EXPECT_NEAR(h.rolling_angle.norm(), m_lim / p.kr, 1e-12 * m_lim / p.kr);
  g.relative_spin = -g.relative_spin;
  out = contact_law<Rolling::kOn>(g, p, h, dt);
  EXPECT_NEAR(out.moment.x(), -m_lim + p.kr * 3.0 * dt, 1e-12 * m_lim);
  // The rolling branch leaves the force untouched.
  EXPECT_DOUBLE_EQ(out.force.z(), fn);
  EXPECT_NEAR(out.force.head<2>().norm(), 0.0, 1e-15);
}

TEST(ContactLaw, LawWithoutRollingBranchReturnsNoMoment) {
  const ContactParameters p = sand_pair(0.1, 0.5, 0.05, 0.1);
  auto g = at_rest(Vec3::UnitZ(), 1e-5);
  g.relative_spin = Vec3(3.0, 1.0, 0.0);
  ContactHistory h_off, h_on;
  ContactResponse off{}, on{};
  for (int s = 0; s < 10; ++s) {
    off = contact_law<Rolling::kOff>(g, p, h_off, 1e-6);
    on = contact_law<Rolling::kOn>(g, p, h_on, 1e-6);
  }
  EXPECT_EQ(off.moment.norm(), 0.0);
  EXPECT_EQ(h_off.rolling_angle.norm(), 0.0);
  EXPECT_GT(on.moment.norm(), 0.0);
  EXPECT_EQ(off.force, on.force);  // the branches differ only in the moment
}

TEST(ContactLaw, TwistAboutTheNormalRotatesTheStoredShearForce) {
  // Both bodies spin about n at Ω (a rigid twist): no relative tangential motion, and the
  // stored force turns with the pair by Ω t while keeping its magnitude.
  const ContactParameters p = sand_pair(0.5, 0.9, 0.1, 1.0);
  ContactHistory h;
  const double dt = 1e-6, omega = 100.0;
  auto g = at_rest(Vec3::UnitZ(), 1e-5);
  g.relative_velocity = Vec3(0.02, 0.0, 0.0);
  for (int s = 0; s < 10; ++s) contact_law<Rolling::kOn>(g, p, h, dt);
  const Vec3 f0 = h.shear_force;
  const double f0n = f0.norm();
  ASSERT_GT(f0n, 0.0);
  g.relative_velocity.setZero();
  g.mean_spin_normal = omega;
  const int steps = 5000;  // 0.5 rad
  for (int s = 0; s < steps; ++s) contact_law<Rolling::kOn>(g, p, h, dt);
  const double angle = omega * dt * steps;
  const Vec3 expected = Eigen::AngleAxisd(angle, Vec3::UnitZ()) * f0;
  EXPECT_NEAR(h.shear_force.norm(), f0n, 1e-12 * f0n);
  // Each step turns by atan(Ω dt) instead of Ω dt (first-order rotation, length restored):
  // the angle lags by steps·(Ω dt)³/3 ≈ 2e-9 rad; allow 1e-8 relative.
  EXPECT_NEAR((h.shear_force - expected).norm(), 0.0, 1e-8 * f0n);
}
