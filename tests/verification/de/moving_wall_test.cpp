// A wall moving at a prescribed velocity (a conveyor belt) under a sphere at rest, no local
// damping, no rolling resistance. Friction tan φ N drags the contact point towards the belt's
// speed V: m dv/dt = F, I dω/dt = −r F (about the horizontal axis), until the contact point
// moves with the belt, v + r |ω| = V, after which the sphere rolls at constant speed. Angular
// momentum about the contact line is conserved (friction and the normal force act on it), so
//   v_final = V / (1 + m r²/I) = 2V/7,   reached after t = v_final / (tan φ g).
#include <gtest/gtest.h>

#include <cmath>

#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Vec3;
using namespace fedem::de;

TEST(MovingWall, SphereOnABeltEndsRollingAtTwoSeventhsOfItsSpeed) {
  test::use_one_thread_for_small_scene();
  const double g = 9.81, r = 0.005, mu = 0.3, belt = 0.2;
  SolverSettings st;
  st.local_damping = 0.0;
  st.gravity = Vec3(0.0, 0.0, -g);
  Solver s(st);
  const int mat = s.materials().add(test::grain("sand", 1e8, mu));
  Wall w = test::plane("belt", Vec3::Zero(), Vec3::UnitZ(), mat);
  w.control = WallControl::kVelocity;
  w.velocity = Vec3(belt, 0.0, 0.0);
  s.add_wall(w);
  const double m = sphere_mass(r, 2640.0);
  s.particles().add(Vec3(0.0, 0.0, r - m * g / (1e8 * r)), r, mat, s.materials());
  s.initialize();

  const double v_final = 2.0 * belt / 7.0;           // 0.0571 m/s
  const double t_slip = v_final / (mu * g);          // 19.4 ms
  const ParticleSet& p = s.particles();
  // Sliding phase: the sphere accelerates at tan φ g (the friction is at its cap).
  while (s.time() < 0.5 * t_slip) s.step();
  // At half the slip time the speed is half the final one. The friction is at its cap from
  // the first step (K_T V Δt ≈ 0.3 N ≫ tan φ N ≈ 4e-3 N), so only the time resolution, one
  // step of tan φ g Δt ≈ 1e-4 m/s, separates it from the analytical value: allow 3e-4 m/s.
  EXPECT_NEAR(p.velocity[0].x(), 0.5 * v_final, 3e-4);
  std::printf("v(t_slip/2) = %.6g m/s (analytical %.6g)\n", p.velocity[0].x(), 0.5 * v_final);
  // Rolling phase: well after t_slip the speed stays at 2V/7 and the contact point moves
  // with the belt. When slip stops, the tangential spring drops from the cap to zero and,
  // undamped, vibrates: ±(tan φ N / K_T) ω_T ≈ ±1e-3 m/s on the velocity at a 0.6 ms period.
  // Averaged over 20 ms that ripple falls to ~1e-5 m/s; allow 1e-4 m/s.
  while (s.time() < 2.0 * t_slip) s.step();
  double v_sum = 0.0, u_sum = 0.0;
  long n = 0;
  while (s.time() < 3.0 * t_slip) {
    s.step();
    v_sum += p.velocity[0].x();
    u_sum += (p.velocity[0] + p.angular_velocity[0].cross(Vec3(0.0, 0.0, -r))).x();  // contact point
    ++n;
  }
  EXPECT_NEAR(v_sum / static_cast<double>(n), v_final, 1e-4);
  EXPECT_NEAR(u_sum / static_cast<double>(n), belt, 1e-4);
  std::printf("mean v over (2, 3) t_slip = %.6g m/s (analytical 2V/7 = %.6g)\n", v_sum / static_cast<double>(n), v_final);
  // The belt is a plane moving in its own plane: it never moves the sphere vertically.
  EXPECT_NEAR(p.velocity[0].z(), 0.0, 1e-3);
}
