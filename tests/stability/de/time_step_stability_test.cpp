// The automatic time step (safety 0.3 × the bound of time_step.hpp) must keep leapfrog stable
// from E = 1 MPa to 70 GPa and for radius ratios up to 10, and a step forced well above the
// bound must stop with InstabilityError naming the time step, before any NaN appears.
//
// Scene: a dense, agitated polydisperse assembly in a closed box under gravity, no local
// damping (damping would hide a growing mode). Spheres start apart with random velocities of
// speed v = 0.3 m/s × √(E / 1 MPa): impact overlaps (∝ v/√E) and steps per flight (∝ gap
// √E / v) are then the same at every modulus, so 3000 steps see many collisions of every
// kind (small-small, small-large, large-large, walls) at every E. Energy check: without
// damping, kinetic + gravitational energy can only fall below its start (elastic energy is
// ≥ 0 and friction dissipates); a growing mode makes it explode.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "fedem/core/error.hpp"
#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::de;

namespace {

constexpr double kBox = 0.008;  // box edge in x and y [m]; height 1.5 kBox

/// Random sequential addition in the box: `n_large` spheres of radius r_large, then up to
/// `n_small` of radii in [r_small, 1.2 r_small], none overlapping; random velocity directions.
void add_agitated_assembly(Solver& s, int mat, double r_large, int n_large, double r_small, int n_small, double speed,
                           unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Vec3> x;
  std::vector<double> r;
  auto try_place = [&](double radius) {
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const Vec3 c(radius + (kBox - 2 * radius) * u(rng), radius + (kBox - 2 * radius) * u(rng),
                   radius + (1.5 * kBox - 2 * radius) * u(rng));
      bool free = true;
      for (std::size_t k = 0; k < x.size() && free; ++k) free = (x[k] - c).norm() > r[k] + radius;
      if (free) {
        x.push_back(c);
        r.push_back(radius);
        return;
      }
    }
  };
  for (int k = 0; k < n_large; ++k) try_place(r_large);
  for (int k = 0; k < n_small; ++k) try_place(r_small * (1.0 + 0.2 * u(rng)));
  for (std::size_t k = 0; k < x.size(); ++k) {
    const Index i = s.particles().add(x[k], r[k], mat, s.materials());
    const Vec3 dir = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    s.particles().velocity[static_cast<std::size_t>(i)] = speed * dir;
  }
}

/// The box: floor, four sides and a lid, all of the particles' material (frictional).
void add_closed_box(Solver& s, int mat) {
  test::add_open_box(s, kBox, kBox, mat, mat);
  s.add_wall(test::plane("lid", Vec3(0.0, 0.0, 1.5 * kBox), -Vec3::UnitZ(), mat));
}

struct Run {
  double max_energy_ratio = 0.0;  ///< max over steps of E_mech(t) / E_mech(0)
  Index max_pair_contacts = 0, max_wall_contacts = 0;
  long pair_contact_steps = 0;    ///< Σ over steps of touching pairs (~5 per collision here)
  long rebuilds = 0;
  double step_over_bound = 0.0;
};

Run agitate(double young, double ratio, long steps) {
  test::use_one_thread_for_small_scene();
  SolverSettings st;
  st.local_damping = 0.0;
  Solver s(st);
  const int mat = s.materials().add(test::grain("grain", young, 0.5, 0.1, 0.05, 0.1));
  add_closed_box(s, mat);
  const double speed = 0.3 * std::sqrt(young / 1e6);
  if (ratio > 1.0)
    add_agitated_assembly(s, mat, 0.002, 6, 0.002 / ratio, 500, speed, 7);  // ~30 % solid
  else
    add_agitated_assembly(s, mat, 0.001, 50, 0.001, 0, speed, 7);
  s.initialize();
  // Zero of potential energy at the floor: E_mech(0) is then kinetic plus a positive m g z.
  const double e0 = test::mechanical_energy(s);
  Run out;
  out.step_over_bound = s.time_step_report().ratio();
  for (long k = 0; k < steps; ++k) {
    s.step();
    out.max_energy_ratio = std::max(out.max_energy_ratio, test::mechanical_energy(s) / e0);
    out.max_pair_contacts = std::max(out.max_pair_contacts, s.contact_statistics().pair_contacts);
    out.max_wall_contacts = std::max(out.max_wall_contacts, s.contact_statistics().wall_contacts);
    out.pair_contact_steps += s.contact_statistics().pair_contacts;
    out.step_over_bound = std::max(out.step_over_bound, s.time_step_report().ratio());
  }
  out.rebuilds = s.rebuild_count();
  return out;
}

void expect_stable(double ratio) {
  for (const double young : {1e6, 1e8, 1e10, 7e10}) {
    const std::string what = "E = " + std::to_string(young) + " Pa, radius ratio " + std::to_string(ratio);
    Run run;
    ASSERT_NO_THROW(run = agitate(young, ratio, 3000)) << what;
    // The step follows the bound at the requested safety.
    EXPECT_NEAR(run.step_over_bound, 0.3, 1e-12) << what;
    // Kinetic energy is measured at half steps, off the true value by ~ F v Δt per contact in
    // flight (a few % of the energy at ω Δt ≤ 0.6); a growing mode multiplies it many times.
    EXPECT_LT(run.max_energy_ratio, 1.05) << what;
    // A collision lasts π/(ω Δt) ≈ 5 steps: 1000 contact-steps are ~200 collisions.
    EXPECT_GT(run.pair_contact_steps, 1000) << what << ": too few collisions to test anything";
    EXPECT_GE(run.max_pair_contacts, 5) << what << ": no many-body contacts";
    EXPECT_GT(run.max_wall_contacts, 3) << what;
    EXPECT_GT(run.rebuilds, 3) << what;
    std::printf("%s: max E/E0 %.4f, max contacts %d + %d walls, %ld contact-steps, %ld rebuilds\n", what.c_str(),
                run.max_energy_ratio, run.max_pair_contacts, run.max_wall_contacts, run.pair_contact_steps, run.rebuilds);
  }
}

}  // namespace

TEST(TimeStepStability, AutomaticStepIsStableFrom1MPaTo70GPaWithEqualSizes) { expect_stable(1.0); }

TEST(TimeStepStability, AutomaticStepIsStableFrom1MPaTo70GPaWithRadiusRatio10) { expect_stable(10.0); }

TEST(TimeStepStability, StepThreeTimesTheBoundIsCaughtBeforeNaNs) {
  for (const double ratio : {1.0, 10.0}) {
    test::use_one_thread_for_small_scene();
    // The agitated scene at E = 100 MPa with 0.3 m/s: 0.01 radii per step at 3x the step, so
    // only a growing contact mode can trip the travel or overlap checks. First its bound,
    // from an automatic set-up.
    SolverSettings st;
    st.local_damping = 0.0;
    double bound = 0.0;
    {
      Solver probe(st);
      const int mat = probe.materials().add(test::grain("grain", 1e8, 0.5, 0.1, 0.05, 0.1));
      add_closed_box(probe, mat);
      add_agitated_assembly(probe, mat, ratio > 1.0 ? 0.002 : 0.001, ratio > 1.0 ? 6 : 50, 0.0002, ratio > 1.0 ? 500 : 0,
                            0.3, 7);
      probe.initialize();
      bound = probe.time_step_report().bound;
    }
    st.time_step = 3.0 * bound;
    Solver s(st);
    const int mat = s.materials().add(test::grain("grain", 1e8, 0.5, 0.1, 0.05, 0.1));
    add_closed_box(s, mat);
    add_agitated_assembly(s, mat, ratio > 1.0 ? 0.002 : 0.001, ratio > 1.0 ? 6 : 50, 0.0002, ratio > 1.0 ? 500 : 0, 0.3, 7);
    s.initialize();
    std::string message;
    long steps = 0;
    try {
      for (; steps < 20000; ++steps) s.step();
    } catch (const fedem::InstabilityError& e) {
      message = e.what();
    }
    ASSERT_FALSE(message.empty()) << "ratio " << ratio << ": 3x the bound ran " << steps << " steps without instability";
    EXPECT_NE(message.find("time step"), std::string::npos) << message;
    EXPECT_NE(message.find("exceeds the stability bound"), std::string::npos) << message;
    // Caught by the overlap or travel checks, before anything went non-finite.
    EXPECT_EQ(message.find("not finite"), std::string::npos) << message;
    for (Index i = 0; i < s.particles().size(); ++i)
      ASSERT_TRUE(s.particles().position[static_cast<std::size_t>(i)].allFinite());
    std::printf("ratio %g: caught after %ld steps: %s\n", ratio, steps, message.c_str());
  }
}
