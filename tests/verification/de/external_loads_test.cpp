// Per-particle external loads in the fused DE step (Solver::compute_and_integrate(loads), the
// FE interface's path):
//  - a free sphere under a constant load follows the leapfrog's closed form, with Cundall's
//    damping acting on the load as on any force;
//  - on a bed in contact, the fused step with loads ends bitwise where the separate passes
//    (compute_forces, the loads added to particles().force / torque, integrate) do, with 1, 2
//    and 3 threads; particles without a load carry +0 or −0, which must change nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::de;

namespace {

/// One free 5 mm sphere at rest, no gravity, under a constant force F and moment M for `steps`
/// steps of Δt = 1e-5 s with local damping λ.
struct Lone {
  Vec3 x0, x, v, w;
  double mass, inertia, dt;
};
Lone push_lone_sphere(const Vec3& force, const Vec3& moment, double lambda, int steps) {
  test::use_one_thread_for_small_scene();
  SolverSettings st;
  st.gravity = Vec3::Zero();
  st.local_damping = lambda;
  st.time_step = 1e-5;
  Solver s(st);
  const int sand = s.materials().add(test::grain("sand", 1e8, 0.5));
  s.particles().add(Vec3(0.1, 0.2, 0.3), 0.005, sand, s.materials());
  s.initialize();
  const std::vector<Vec3> f(1, force), m(1, moment);
  Lone out{s.particles().position[0], {}, {}, {}, s.particles().mass[0], s.particles().inertia[0], s.time_step()};
  for (int k = 0; k < steps; ++k) {
    s.begin_step();
    s.compute_and_integrate({f, m});
    s.advance_walls();
  }
  out.x = s.particles().position[0];
  out.v = s.particles().velocity[0];
  out.w = s.particles().angular_velocity[0];
  return out;
}

/// The bed of thread_determinism_test (3456 spheres, rolling resistance, frictional walls,
/// stirred), with a load on about half the particles; the others' entries are +0 or −0.
struct Bed {
  Solver solver;
  std::vector<Vec3> force, moment;
  std::vector<char> loaded;
};
void make_bed(Bed& b) {
  Solver& s = b.solver;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  test::add_small_sand_layer(s, rng, u);
  const auto n = static_cast<std::size_t>(s.particles().size());
  b.force.assign(n, Vec3::Zero());
  b.moment.assign(n, Vec3::Zero());
  b.loaded.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    s.particles().velocity[i] = 0.3 * Vec3(u(rng), u(rng), u(rng));
    s.particles().angular_velocity[i] = 50.0 * Vec3(u(rng), u(rng), u(rng));
    const double pick = u(rng);
    if (pick > 0.0) {
      // Of the order of the contact forces (weight 3e-3 N, contacts up to ~1e-2 N).
      b.loaded[i] = 1;
      b.force[i] = 5e-3 * Vec3(u(rng), u(rng), u(rng));
      b.moment[i] = 1e-5 * Vec3(u(rng), u(rng), u(rng));
    } else if (pick > -0.5) {
      b.force[i] = Vec3(-0.0, 0.0, -0.0);
      b.moment[i] = Vec3(0.0, -0.0, -0.0);
    }
  }
  s.initialize();
}

/// Steps the bed with the fused step (loads passed) or the separate passes (loads added by hand
/// to the particles that have one), returning the particle state's bytes.
std::vector<double> run_bed(int threads, bool fused, long steps) {
  fedem::set_thread_count(threads);
  Bed b;
  make_bed(b);
  Solver& s = b.solver;
  ParticleSet& p = s.particles();
  for (long k = 0; k < steps; ++k) {
    s.begin_step();
    if (fused) {
      s.compute_and_integrate({b.force, b.moment});
    } else {
      s.compute_forces();
      for (std::size_t i = 0; i < b.loaded.size(); ++i)
        if (b.loaded[i]) {
          p.force[i] += b.force[i];
          p.torque[i] += b.moment[i];
        }
      s.integrate();
    }
    s.advance_walls();
  }
  EXPECT_GT(s.contact_statistics().pair_contacts, 500) << "the bed must be in contact for the test to mean anything";
  EXPECT_GT(s.rebuild_count(), 1);
  std::vector<double> state;
  for (const auto* field : {&p.position, &p.velocity, &p.angular_velocity, &p.force, &p.torque})
    for (const Vec3& v : *field) state.insert(state.end(), v.data(), v.data() + 3);
  for (const Wall& w : s.walls()) state.insert(state.end(), w.force.data(), w.force.data() + 3);
  return state;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(ExternalLoads, LoneSphereFollowsTheLeapfrogClosedForm) {
  // v_{k+1} = v_k + Δt F/m, x_{k+1} = x_k + Δt v_{k+1}: after N steps from rest v = N Δt F/m,
  // x − x0 = Δt² (F/m) N (N + 1)/2, ω = N Δt M/I.
  const Vec3 f(2e-3, -1e-3, 4e-3), m(1e-6, 3e-6, -2e-6);
  const int steps = 400;
  const Lone a = push_lone_sphere(f, m, 0.0, steps);
  const double nd = steps * a.dt;
  EXPECT_LT((a.v - nd * f / a.mass).norm(), 1e-12 * (nd * f / a.mass).norm());
  const Vec3 dx = a.dt * a.dt * 0.5 * steps * (steps + 1) * f / a.mass;
  // Each step rounds the position to half an ulp of its coordinates: N eps |x| at most.
  EXPECT_LT(((a.x - a.x0) - dx).norm(), steps * std::numeric_limits<double>::epsilon() * a.x.norm());
  EXPECT_LT((a.w - nd * m / a.inertia).norm(), 1e-12 * (nd * m / a.inertia).norm());
  // With damping λ, from rest every component of the velocity keeps the sign of the load's, so
  // each step's force is (1 − λ) F: the load is damped like a contact force.
  const double lambda = 0.2;
  const Lone d = push_lone_sphere(f, m, lambda, steps);
  EXPECT_LT((d.v - (1.0 - lambda) * nd * f / d.mass).norm(), 1e-12 * (nd * f / d.mass).norm());
  EXPECT_LT((d.w - (1.0 - lambda) * nd * m / d.inertia).norm(), 1e-12 * (nd * m / d.inertia).norm());
}

TEST(ExternalLoads, FusedStepEqualsSeparatePassesWithLoadsAddedBitwise) {
  const long steps = 150;
  const std::vector<double> separate = run_bed(1, false, steps);
  EXPECT_TRUE(same_bits(separate, run_bed(1, true, steps))) << "1 thread";
  EXPECT_TRUE(same_bits(separate, run_bed(2, true, steps))) << "2 threads";
  // Three threads on two cores: the particles left for after the barrier come from two threads.
  EXPECT_TRUE(same_bits(separate, run_bed(3, true, steps))) << "3 threads";
  fedem::set_thread_count(2);
}

TEST(ExternalLoads, LoadsOfTheWrongSizeAreRefused) {
  test::use_one_thread_for_small_scene();
  Solver s;
  const int sand = s.materials().add(test::grain("sand", 1e8, 0.5));
  s.particles().add(Vec3::Zero(), 0.005, sand, s.materials());
  s.particles().add(Vec3(0.02, 0.0, 0.0), 0.005, sand, s.materials());
  s.initialize();
  const std::vector<Vec3> one(1, Vec3::Zero()), two(2, Vec3::Zero());
  s.begin_step();
  EXPECT_THROW(s.compute_and_integrate({one, two}), fedem::Error);
  EXPECT_THROW(s.compute_and_integrate({two, one}), fedem::Error);
}
