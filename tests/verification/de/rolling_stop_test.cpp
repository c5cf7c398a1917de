// A sphere rolling on a flat frictional wall with rolling resistance (Eqs. 8-10), no local
// damping. Rolling without slip with the moment at its cap M = η_r N r (Eq. 9, r̄ = r on a
// wall, N = m g) opposing, the friction force F and the moment give
//   m dv/dt = F,  I dω/dt = −r F − M,  v = r ω  ⇒  a = −M / (m r (1 + I/(m r²))) = −η_r g / 1.4,
// so it stops after t = 1.4 v0/(η_r g) having travelled 1.4 v0² / (2 η_r g). Rolling without
// slip needs |F|/N = η_r/1.4 ≤ tan φ.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Vec3;
using namespace fedem::de;

TEST(RollingResistance, RollingSphereStopsWithItsMomentCappedAtEq9) {
  test::use_one_thread_for_small_scene();
  const double g = 9.81, r = 0.005, eta_r = 0.1, beta_r = 0.05, friction = 0.54, alpha = 0.1;  // Table 1
  SolverSettings st;
  st.local_damping = 0.0;
  st.gravity = Vec3(0.0, 0.0, -g);
  Solver s(st);
  const int mat = s.materials().add(test::grain("sand", 1e8, friction, alpha, beta_r, eta_r));
  s.add_wall(test::plane("floor", Vec3::Zero(), Vec3::UnitZ(), mat));
  const double m = sphere_mass(r, 2640.0), kn = 1e8 * r;
  const double v0 = 0.1;
  s.particles().add(Vec3(0.0, 0.0, r - m * g / kn), r, mat, s.materials());
  s.particles().velocity[0] = Vec3(v0, 0.0, 0.0);
  s.particles().angular_velocity[0] = Vec3(0.0, v0 / r, 0.0);  // rolling: contact point at rest
  s.initialize();

  const double kr = beta_r * r * r * alpha * kn;  // Eq. 10
  const double t_stop = 1.4 * v0 / (eta_r * g);   // 0.143 s
  const double x_stop = 1.4 * v0 * v0 / (2.0 * eta_r * g);  // 7.1 mm
  const ParticleSet& p = s.particles();
  double worst_excess = 0.0, min_ratio_rolling = 1.0, max_slip_ratio = 0.0;
  while (s.time() < 0.9 * t_stop) {
    s.step();
    const ContactList& c = s.wall_contacts();
    ASSERT_EQ(c.active_count(), 1);
    const double fn = c.force[0].z();
    const double limit = eta_r * fn * r;  // Eq. 9
    const double moment = kr * c.history[0].rolling_angle.norm();
    worst_excess = std::max(worst_excess, moment / limit - 1.0);
    if (s.time() > 0.01 * t_stop) min_ratio_rolling = std::min(min_ratio_rolling, moment / limit);
    max_slip_ratio = std::max(max_slip_ratio, std::abs(c.force[0].x()) / (friction * fn));
  }
  EXPECT_LE(worst_excess, 1e-12);           // never above the cap
  EXPECT_GT(min_ratio_rolling, 1.0 - 1e-9); // and at the cap while rolling (perfectly plastic)
  EXPECT_LT(max_slip_ratio, 0.5);           // F/N ≈ η_r/1.4 = 0.071 of tan φ = 0.54: no slip

  // The velocity falls linearly: at 0.9 t_stop it is 0.1 v0. The contact vibrates elastically
  // (tangential and rolling springs) by ~1e-4 m/s; allow 1e-3 m/s = 1 % of v0.
  EXPECT_NEAR(p.velocity[0].x(), 0.1 * v0, 1e-3);
  std::printf("v(0.9 t_stop) = %.6g m/s (analytical %.6g)\n", p.velocity[0].x(), 0.1 * v0);

  // After the stop the sphere rocks on the rolling spring, unloaded from the cap: amplitude
  // r θ_cap with θ_cap = η_r m g r / K_r ≈ 1.1e-4 rad, i.e. ~0.5 µm of the centre.
  double x_lo = 1e9, x_hi = -1e9;
  while (s.time() < 2.0 * t_stop) s.step();
  while (s.time() < 3.0 * t_stop) {
    s.step();
    x_lo = std::min(x_lo, p.position[0].x());
    x_hi = std::max(x_hi, p.position[0].x());
  }
  const double rock = r * eta_r * m * g * r / kr;
  EXPECT_LT(x_hi - x_lo, 4.0 * rock) << "it keeps moving";
  // Stopping distance: analytical up to the elastic rocking and one step of travel.
  EXPECT_NEAR(0.5 * (x_lo + x_hi), x_stop, 4.0 * rock + v0 * s.time_step());
  std::printf("stop at %.6g m (analytical %.6g m), rocking range %.3g m, worst moment excess %.3g\n",
              0.5 * (x_lo + x_hi), x_stop, x_hi - x_lo, worst_excess);
}
