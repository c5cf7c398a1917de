// Head-on impact of two free spheres (no gravity, centre of mass at rest) against the linear
// spring's closed-form answer (Eqs. 4a, 5): the overlap δ obeys m* δ'' = −K_N δ while touching,
// so the contact lasts π √(m*/K_N) and the spheres leave with their approach speed. With
// Cundall local damping λ (DESIGN appendix) the spring force is (1 + λ) K_N δ while the spheres
// approach and (1 − λ) K_N δ while they separate (each sphere's force opposes, then follows,
// its velocity), so
//   duration = (π/2) √(m*/K_N) (1/√(1 + λ) + 1/√(1 − λ)),  restitution e = √((1 − λ)/(1 + λ)).
#include <gtest/gtest.h>

#include <cmath>

#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Vec3;
using namespace fedem::de;

namespace {

struct Impact {
  double duration = 0.0;       ///< time with overlap > 0, zero crossings interpolated [s]
  double speed_ratio = 0.0;    ///< relative separation speed / approach speed
  double momentum = 0.0;       ///< |Σ m v| after the impact [kg m/s]
  double omega = 0.0;          ///< √(K_N/m*) [rad/s]
  double reduced_mass = 0.0;   ///< m* [kg]
  double kn = 0.0;             ///< K_N of Eq. 5 [N/m]
  double dt = 0.0;             ///< time step used [s]
};

/// Spheres A (r_a, E_a) and B (r_b, E_b) approach along x at relative speed `speed`, with the
/// step chosen so that ω dt = omega_dt.
/// `phase` in [0, 1) shifts the initial gap by that fraction of one step's travel, which sets
/// where within a step the contact begins.
Impact collide(double r_a, double e_a, double r_b, double e_b, double damping, double omega_dt, double phase = 0.0) {
  const double kn = 2.0 * e_a * r_a * e_b * r_b / (e_a * r_a + e_b * r_b);  // Eq. 5
  test::use_one_thread_for_small_scene();
  SolverSettings st;
  st.gravity = Vec3::Zero();
  st.local_damping = damping;
  Solver probe(st);  // masses first, to choose the step from ω
  const int ma = probe.materials().add(test::grain("a", e_a, 0.5));
  const int mb = probe.materials().add(test::grain("b", e_b, 0.5));
  probe.particles().add(Vec3::Zero(), r_a, ma, probe.materials());
  probe.particles().add(Vec3::Zero(), r_b, mb, probe.materials());
  const double m_a = probe.particles().mass[0], m_b = probe.particles().mass[1];
  const double m_star = m_a * m_b / (m_a + m_b);
  const double omega = std::sqrt(kn / m_star);

  st.time_step = omega_dt / omega;
  Solver s(st);
  s.materials().add(test::grain("a", e_a, 0.5));
  s.materials().add(test::grain("b", e_b, 0.5));
  const double speed = 0.1;  // approach speed [m/s]
  const double gap = 1e-7 + phase * speed * st.time_step;
  s.particles().add(Vec3(r_a + 0.5 * gap, 0.0, 0.0), r_a, ma, s.materials());
  s.particles().add(Vec3(-r_b - 0.5 * gap, 0.0, 0.0), r_b, mb, s.materials());
  s.particles().velocity[0] = Vec3(-speed * m_b / (m_a + m_b), 0.0, 0.0);  // centre of mass at rest
  s.particles().velocity[1] = Vec3(speed * m_a / (m_a + m_b), 0.0, 0.0);
  s.initialize();

  auto overlap = [&] { return r_a + r_b - (s.particles().position[0] - s.particles().position[1]).norm(); };
  Impact out;
  out.omega = omega;
  out.reduced_mass = m_star;
  out.kn = kn;
  out.dt = s.time_step();
  double t_in = -1.0, t_out = -1.0;
  double prev = overlap();
  const long max_steps = static_cast<long>(20.0 / omega_dt);  // the whole impact is ~π/(ω dt) steps
  for (long k = 0; k < max_steps && t_out < 0.0; ++k) {
    const double t0 = s.time();
    s.step();
    const double now = overlap();
    // Positions are exact at whole steps; the overlap is linear in t near its zeros (the
    // force vanishes there), so interpolating the crossing costs O((ω dt)² dt).
    if (prev <= 0.0 && now > 0.0) t_in = t0 + s.time_step() * (-prev / (now - prev));
    if (prev > 0.0 && now <= 0.0) t_out = t0 + s.time_step() * (prev / (prev - now));
    prev = now;
  }
  EXPECT_GT(t_in, 0.0);
  EXPECT_GT(t_out, t_in);
  out.duration = t_out - t_in;
  const ParticleSet& p = s.particles();
  out.speed_ratio = (p.velocity[0] - p.velocity[1]).x() / speed;
  out.momentum = (m_a * p.velocity[0] + m_b * p.velocity[1]).norm();
  return out;
}

}  // namespace

TEST(TwoSphereImpact, UndampedContactLastsPiSqrtMOverKAndRestoresTheSpeed) {
  // Unequal spheres and moduli exercise Eq. 5 and m*. ω dt = 0.01: leapfrog's frequency is
  // off by (ω dt)²/24 ≈ 4e-6 and the kinks at first and last touch cost O((ω dt)²) of the
  // impulse, so both errors must stay below (ω dt)² = 1e-4.
  // The bound must hold wherever within a step the contact begins: five entry phases.
  const double omega_dt = 0.01;
  for (int phase = 0; phase < 5; ++phase) {
    const Impact i = collide(0.005, 1e8, 0.003, 2e8, 0.0, omega_dt, 0.2 * phase);
    const double expected = M_PI * std::sqrt(i.reduced_mass / i.kn);
    EXPECT_NEAR(i.duration / expected, 1.0, omega_dt * omega_dt) << "phase " << phase;
    EXPECT_NEAR(i.speed_ratio, 1.0, omega_dt * omega_dt) << "phase " << phase;
    EXPECT_LT(i.momentum, 1e-12 * i.reduced_mass * 0.1);  // pair forces are equal and opposite
  }
}

TEST(TwoSphereImpact, UndampedErrorsShrinkWithTheStep) {
  // The same impact with a 4× larger step: the speed error must stay within its (ω dt)²
  // bound there too, which at ω dt = 0.04 is 16× wider; the duration stays within it as well.
  const Impact coarse = collide(0.005, 1e8, 0.005, 1e8, 0.0, 0.04);
  const double expected = M_PI * std::sqrt(coarse.reduced_mass / coarse.kn);
  EXPECT_NEAR(coarse.duration / expected, 1.0, 0.04 * 0.04);
  EXPECT_NEAR(coarse.speed_ratio, 1.0, 0.04 * 0.04);
}

TEST(TwoSphereImpact, LocalDampingRemovesTheEnergyItShould) {
  const double lambda = 0.2, omega_dt = 0.01;
  for (const double r_b : {0.005, 0.0025}) {
    const Impact i = collide(0.005, 1e8, r_b, 1e8, lambda, omega_dt);
    const double e = std::sqrt((1.0 - lambda) / (1.0 + lambda));  // 0.8165
    const double duration =
        0.5 * M_PI * std::sqrt(i.reduced_mass / i.kn) * (1.0 / std::sqrt(1.0 + lambda) + 1.0 / std::sqrt(1.0 - lambda));
    // The damping switches sign at the step where the velocity turns, not at the exact
    // instant: at most one step of λ F_max dt misassigned out of an impulse ~ F_max T_c, a
    // relative error ≲ λ ω dt / π ≈ 6e-4 on the speed; allow 2e-3.
    EXPECT_NEAR(i.speed_ratio, e, 2e-3) << "r_b = " << r_b;
    EXPECT_NEAR(i.speed_ratio * i.speed_ratio, (1.0 - lambda) / (1.0 + lambda), 4e-3) << "kinetic energy ratio";
    EXPECT_NEAR(i.duration / duration, 1.0, 2e-3) << "r_b = " << r_b;
    EXPECT_LT(i.speed_ratio, 0.9);  // far from elastic: damping did act
  }
}
