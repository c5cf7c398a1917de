// A sphere on a frictional plane wall inclined at θ (gravity tilted instead of the wall), no
// local damping, against rigid-body mechanics. With the paper's law a sphere does not simply
// "stick below tan φ": a free sphere rolls. The answers, for tan φ the pair friction and
// η_r the rolling limit (Eq. 9, lever r̄ = r for a wall), N = m g cos θ:
//  - rolling locked (η_r > tan θ, tan φ): sticks if tan θ < tan φ; slides above it with
//    a = g (sin θ − tan φ cos θ) and no rotation, since the friction torque r tan φ N stays
//    below the rolling limit η_r N r;
//  - no rolling resistance: rolls without slip, a = (5/7) g sin θ (tan θ < 3.5 tan φ);
//  - rolling resistance η_r < tan θ: rolls with the capped moment η_r N r opposing,
//    a = g (sin θ − η_r cos θ)/(1 + I/(m r²)) = g (sin θ − η_r cos θ)/1.4; holds if tan θ < η_r.
// The slope is ramped from 0 over many periods of the contact's tangential vibration so the
// sphere is loaded quasi-statically (a sudden load would overshoot the static friction
// twofold in an undamped spring), then held.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Vec3;
using namespace fedem::de;

namespace {

constexpr double kG = 9.81, kR = 0.005;

struct Motion {
  double acceleration = 0.0;  ///< least-squares slope of v_x(t) over the hold [m/s²]
  double travel = 0.0;        ///< x displacement during the hold [m]
  double max_spin = 0.0;      ///< max |ω| during the hold [rad/s]
  double start_speed = 0.0;   ///< |v_x| when the hold begins [m/s]
};

/// Ramp tan θ from 0 to `tan_theta` over `ramp` seconds, then hold it for `hold` seconds.
Motion on_incline(double tan_theta, double friction, double beta_r, double eta_r, double ramp, double hold) {
  test::use_one_thread_for_small_scene();
  SolverSettings st;
  st.local_damping = 0.0;
  st.gravity = Vec3(0.0, 0.0, -kG);
  Solver s(st);
  const int mat = s.materials().add(test::grain("sand", 1e8, friction, 0.1, beta_r, eta_r));
  s.add_wall(test::plane("slope", Vec3::Zero(), Vec3::UnitZ(), mat));
  const double m = sphere_mass(kR, 2640.0);
  const double kn = 1e8 * kR;  // Eq. 5 with the wall taking the sphere's radius: K_N = E r
  s.particles().add(Vec3(0.0, 0.0, kR - m * kG / kn), kR, mat, s.materials());  // at rest on the floor
  s.initialize();

  const double theta = std::atan(tan_theta);
  const double dt = s.time_step();
  const auto ramp_steps = static_cast<long>(ramp / dt), hold_steps = static_cast<long>(hold / dt);
  for (long k = 1; k <= ramp_steps; ++k) {
    const double a = theta * static_cast<double>(k) / static_cast<double>(ramp_steps);
    s.settings().gravity = kG * Vec3(std::sin(a), 0.0, -std::cos(a));
    s.step();
  }
  Motion out;
  const ParticleSet& p = s.particles();
  const double x0 = p.position[0].x();
  out.start_speed = std::abs(p.velocity[0].x());
  // Least squares v = v0 + a t over the hold.
  double st_ = 0, sv = 0, stt = 0, stv = 0;
  for (long k = 0; k < hold_steps; ++k) {
    s.step();
    const double t = s.time(), v = p.velocity[0].x();
    st_ += t; sv += v; stt += t * t; stv += t * v;
    out.max_spin = std::max(out.max_spin, p.angular_velocity[0].norm());
  }
  const auto n = static_cast<double>(hold_steps);
  out.acceleration = (n * stv - st_ * sv) / (n * stt - st_ * st_);
  out.travel = p.position[0].x() - x0;
  return out;
}

}  // namespace

// Stiffness scales for the bounds below: m = 1.38e-3 kg, K_N = 5e5 N/m, K_T = 5e4 N/m.

TEST(Incline, LockedRollingSticksBelowTheFrictionAngle) {
  // tan θ = 0.9 tan φ, rolling locked by η_r = 1. Stuck, the sphere only vibrates about its
  // elastic equilibrium: tangential deflection F/K_T (1 + 1/β_r) = 2 F/K_T ≈ 2.2e-7 m for
  // β_r = 1. Sliding at the smallest possible rate would instead travel ≥ mm in 0.2 s.
  const Motion mo = on_incline(0.9 * 0.5, 0.5, 1.0, 1.0, 0.02, 0.2);
  const double f = sphere_mass(kR, 2640.0) * kG * std::sin(std::atan(0.45));
  EXPECT_LT(std::abs(mo.travel), 2.0 * 2.0 * f / 5e4);  // twice the deflection: the vibration's reach
  EXPECT_NEAR(mo.acceleration, 0.0, 1e-3);
}

TEST(Incline, LockedRollingSlidesAboveTheFrictionAngleAtTheCoulombAcceleration) {
  for (const double ratio : {1.05, 1.2}) {
    const double tan_theta = ratio * 0.5, theta = std::atan(tan_theta);
    const Motion mo = on_incline(tan_theta, 0.5, 1.0, 1.0, 0.02, 0.2);
    const double a = kG * (std::sin(theta) - 0.5 * std::cos(theta));  // 0.21 and 0.84 m/s²
    // The friction sits at its cap while sliding, so the acceleration is exact up to the
    // adiabatic ripple of the ramp (the normal and rotational springs vibrate by ≲1e-4 of
    // their load): 1e-3 of a. (Measured: 4e-9.)
    EXPECT_NEAR(mo.acceleration, a, 1e-3 * a) << "tan θ / tan φ = " << ratio;
    // It slides rather than rolls: the spin stays at the vibration level, far below the
    // a t / r ≈ 10 rad/s that rolling would reach by the end.
    EXPECT_LT(mo.max_spin, 1.0) << "tan θ / tan φ = " << ratio;
  }
}

TEST(Incline, FreeSphereRollsAtFiveSeventhsGSinTheta) {
  // No rolling resistance: a sphere never sticks, whatever the friction (tan θ = 0.3 < 3.5 tan φ).
  const double tan_theta = 0.3, theta = std::atan(tan_theta);
  const Motion mo = on_incline(tan_theta, 0.5, 0.0, 0.0, 0.02, 0.1);
  const double a = 5.0 / 7.0 * kG * std::sin(theta);
  // Rolling without slip needs only the friction 2/7 tan θ = 0.086 ≤ 0.5; the tangential
  // vibration (~3e-4 m/s against a a t ≈ 0.2 m/s rise) averages out of the least-squares fit
  // to well below 1e-3 of a. (Measured: 1.5e-6.)
  EXPECT_NEAR(mo.acceleration, a, 1e-3 * a);
}

TEST(Incline, RollingResistanceHoldsBelowEtaAndRollsAboveIt) {
  const double eta_r = 0.1, beta_r = 0.05;
  // tan θ = 0.08 < η_r: the rolling moment needed, r m g sin θ, is below η_r N r: it holds.
  const Motion hold = on_incline(0.08, 0.5, beta_r, eta_r, 0.02, 0.1);
  // Held, it only rocks on the rolling spring: θ_r = r F / K_r with K_r = β_r r² K_T,
  // travel of the centre ~ r θ_r (1 + ...) ≈ 2e-6 m; sliding or rolling would go ≥ 0.1 mm.
  EXPECT_LT(std::abs(hold.travel), 1e-5);
  // tan θ = 0.2 > η_r: rolls with the capped moment opposing.
  const double theta = std::atan(0.2);
  const Motion roll = on_incline(0.2, 0.5, beta_r, eta_r, 0.02, 0.1);
  const double a = kG * (std::sin(theta) - eta_r * std::cos(theta)) / 1.4;
  // As for free rolling, plus the rolling spring's vibration: 1e-3 of a. (Measured: 4e-6.)
  EXPECT_NEAR(roll.acceleration, a, 1e-3 * a);
}
