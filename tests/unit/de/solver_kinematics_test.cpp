#include "fedem/de/solver.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fedem/core/parallel.hpp"

using fedem::Vec3;
using namespace fedem::de;

namespace {

/// Two overlapping 5 mm spheres of one material (K_N = E r = 5e5 N/m, α = 0.5, tan φ = 0.9,
/// β_r = 0.1, η_r = 1), centres along a tilted line, no gravity.
Solver loaded_pair() {
  fedem::set_thread_count(1);  // two spheres: parallel regions would only add barrier cost
  SolverSettings st;
  st.gravity = Vec3::Zero();
  st.local_damping = 0.0;
  st.time_step = 1e-6;
  Solver s(st);
  Material m;
  m.name = "grain";
  m.young_modulus = 1e8;
  m.stiffness_ratio = 0.5;
  m.friction = 0.9;
  m.rolling_stiffness = 0.1;
  m.rolling_limit = 1.0;
  const int id = s.materials().add(m);
  const Vec3 axis = Vec3(0.3, -0.2, 1.0).normalized();
  s.particles().add(Vec3(0.01, 0.02, 0.03) + 0.0049 * axis, 0.005, id, s.materials());
  s.particles().add(Vec3(0.01, 0.02, 0.03) - 0.0049 * axis, 0.005, id, s.materials());
  s.initialize();
  return s;
}

}  // namespace

// The Solver assembles the contact kinematics (contact point, relative velocity with ω × arm,
// the frame's tilt and twist) that the law only receives. Drive two loaded spheres through a
// rigid-body motion v = Ω × (x − c), ω = Ω by setting their state each step (no integration):
// no force magnitude may change, and the shear force must turn with the pair.
TEST(SolverKinematics, RigidRotationOfLoadedPairChangesNoForceMagnitude) {
  Solver s = loaded_pair();
  ParticleSet& p = s.particles();
  const double dt = s.time_step();
  // Load the tangential and rolling springs: A slides along t and rolls relative to B.
  const Vec3 n0 = (p.position[0] - p.position[1]).normalized();
  const Vec3 t = n0.unitOrthogonal();
  for (int k = 0; k < 200; ++k) {
    p.velocity[0] = 0.01 * t;
    p.velocity[1] = Vec3::Zero();
    p.angular_velocity[0] = 1.0 * t.cross(n0);  // rolls A: ω × arm adds 0.005 m/s along t
    p.angular_velocity[1] = Vec3::Zero();
    s.begin_step();
    s.compute_forces();
  }
  const ContactList& c = s.pair_contacts();
  ASSERT_EQ(c.active_count(), 1);
  const double fn0 = c.force[0].dot(n0);
  const Vec3 ft0 = c.force[0] - fn0 * n0;
  const Vec3 mr0 = c.history[0].rolling_angle;
  ASSERT_GT(ft0.norm(), 5e-3 * fn0);  // 0.75 N on F_N = 100 N, below the cap
  ASSERT_GT(mr0.norm(), 0.0);

  // Rigid rotation about a general axis through the pair's centre: 0.1 rad in 1000 steps.
  const Vec3 centre = 0.5 * (p.position[0] + p.position[1]);
  const Vec3 omega = 100.0 * Vec3(1.0, 2.0, -0.5).normalized();
  const Vec3 arm0 = p.position[0] - centre, arm1 = p.position[1] - centre;
  const int steps = 1000;
  for (int k = 1; k <= steps; ++k) {
    const Eigen::AngleAxisd rot(omega.norm() * dt * k, omega.normalized());
    p.position[0] = centre + rot * arm0;
    p.position[1] = centre + rot * arm1;
    for (int i = 0; i < 2; ++i) {
      p.velocity[static_cast<std::size_t>(i)] = omega.cross(p.position[static_cast<std::size_t>(i)] - centre);
      p.angular_velocity[static_cast<std::size_t>(i)] = omega;
    }
    s.begin_step();
    s.compute_forces();
    const Vec3 n = (p.position[0] - p.position[1]).normalized();
    const double fn = c.force[0].dot(n);
    // Overlap is unchanged to rounding of the rotated positions (~1e-18 m of 2e-4 m).
    EXPECT_NEAR(fn, fn0, 1e-9 * fn0);
    // The law restores |F_T| after rotating it, so it holds to rounding; any spurious
    // relative velocity (a wrong arm or sign) would load the spring by K_T |v_rel| dt.
    EXPECT_NEAR((c.force[0] - fn * n).norm(), ft0.norm(), 1e-9 * ft0.norm());
  }
  const Eigen::AngleAxisd rot(omega.norm() * dt * steps, omega.normalized());
  const Vec3 n = (p.position[0] - p.position[1]).normalized();
  const Vec3 ft = c.force[0] - c.force[0].dot(n) * n;
  // Direction: each step's rotation is first order in Ω dt = 1e-4 rad, with the length
  // restored; the direction error is O((Ω dt)²) per step, 1000 × 1e-8 = 1e-5 rad in all.
  EXPECT_NEAR((ft - rot * ft0).norm(), 0.0, 1e-4 * ft0.norm());
  EXPECT_NEAR((c.history[0].rolling_angle - rot * mr0).norm(), 0.0, 1e-4 * mr0.norm());
  // The moments balance: F on A at the contact point and −F on B, plus ±M_r.
  EXPECT_NEAR((p.torque[0] + p.torque[1] + (p.position[0] - p.position[1]).cross(p.force[0])).norm(), 0.0,
              1e-9 * ft0.norm() * 0.005);
}

TEST(SolverKinematics, PairForcesAreEqualAndOpposite) {
  Solver s = loaded_pair();
  ParticleSet& p = s.particles();
  p.velocity[0] = Vec3(0.02, -0.01, 0.0);
  p.angular_velocity[1] = Vec3(0.0, 3.0, 1.0);
  for (int k = 0; k < 10; ++k) {
    s.begin_step();
    s.compute_forces();
  }
  EXPECT_NEAR((p.force[0] + p.force[1]).norm(), 0.0, 1e-12 * p.force[0].norm());
  // Separated spheres carry nothing and forget their history.
  p.position[0] += 0.01 * (p.position[0] - p.position[1]).normalized();
  s.invalidate_neighbors();
  s.begin_step();
  s.compute_forces();
  EXPECT_EQ(p.force[0].norm(), 0.0);
  EXPECT_EQ(s.contact_statistics().pair_contacts, 0);
  EXPECT_EQ(s.unbalanced_force_ratio(), 0.0);  // no contacts: defined as 0
}

TEST(SolverKinematics, ContactEndingAtARebuildForgetsItsShearHistory) {
  // Load the shear spring, separate the spheres by a hair (the pair stays in the list, within
  // the skin) in the very step the neighbour lists are rebuilt, then bring them back at rest:
  // the new contact must start without shear, not resume the old one.
  Solver s = loaded_pair();
  ParticleSet& p = s.particles();
  const Vec3 n0 = (p.position[0] - p.position[1]).normalized();
  const Vec3 t = n0.unitOrthogonal();
  const Vec3 x0 = p.position[0];
  p.velocity[0] = 0.01 * t;
  for (int k = 0; k < 100; ++k) {
    s.begin_step();
    s.compute_forces();
  }
  ASSERT_GT(s.pair_contacts().history[0].shear_force.norm(), 0.0);
  p.position[0] = x0 + 0.0003 * n0;  // 0.1 mm apart: not touching, well within the skin
  p.velocity[0].setZero();
  s.invalidate_neighbors();
  s.begin_step();
  s.compute_forces();
  ASSERT_EQ(s.contact_statistics().pair_contacts, 0);
  ASSERT_EQ(s.pair_contacts().size(), 1);  // still a candidate pair
  p.position[0] = x0;  // back into contact, at rest
  s.begin_step();
  s.compute_forces();
  ASSERT_EQ(s.contact_statistics().pair_contacts, 1);
  const Vec3 f = s.pair_contacts().force[0];
  // Zero up to the rounding of the projection on n (the old shear force was 0.25 N).
  EXPECT_LT((f - f.dot(n0) * n0).norm(), 1e-12 * f.norm()) << "the new contact inherited the old shear force";
}
