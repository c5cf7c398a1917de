// Race-free parallel kernels (DESIGN §1.1, STYLE §7): a few-thousand-particle bed stepped
// with 1 and with 2 OpenMP threads must end in bitwise the same state, and every global
// measure (wall forces, unbalanced-force ratio, kinetic energy) must agree bit for bit.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "fedem/core/parallel.hpp"
#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::de;

namespace {

struct State {
  std::uint64_t checksum = 0;
  std::vector<Vec3> wall_forces;
  double unbalanced = 0.0, kinetic = 0.0;
  Index contacts = 0;
  long rebuilds = 0;
};

/// 3456 spheres (radii 2.95-3.05 mm, rolling resistance on, frictional walls) on a 6 mm cubic
/// lattice, 48 × 24 × 3, in the benchmark's 0.30 × 0.15 m box: about half the neighbours
/// overlap from the start. Stirred with random velocities and spins, stepped `steps` times on
/// `threads` threads. E = 1 MPa gives a long step, so contacts form, slide, roll and break
/// within the run.
State run_bed(int threads, long steps) {
  fedem::set_thread_count(threads);
  SolverSettings st;
  Solver s(st);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  test::add_small_sand_layer(s, rng, u);
  for (Index i = 0; i < s.particles().size(); ++i) {
    s.particles().velocity[static_cast<std::size_t>(i)] = 0.3 * Vec3(u(rng), u(rng), u(rng));
    s.particles().angular_velocity[static_cast<std::size_t>(i)] = 50.0 * Vec3(u(rng), u(rng), u(rng));
  }
  s.initialize();
  s.run(steps);
  State out;
  out.checksum = s.state_checksum();
  for (const Wall& w : s.walls()) out.wall_forces.push_back(w.force);
  out.unbalanced = s.unbalanced_force_ratio();
  out.kinetic = s.kinetic_energy();
  out.contacts = s.contact_statistics().pair_contacts;
  out.rebuilds = s.rebuild_count();
  return out;
}

}  // namespace

TEST(ThreadDeterminism, OneAndTwoThreadsGiveBitwiseIdenticalResults) {
  const State one = run_bed(1, 200);
  const State two = run_bed(2, 200);
#ifdef _OPENMP
  EXPECT_EQ(fedem::thread_count(), 2);  // the second run really was parallel
#endif
  ASSERT_GT(one.contacts, 500) << "the bed must be in contact for the test to mean anything";
  EXPECT_GT(one.rebuilds, 1);
  EXPECT_EQ(one.checksum, two.checksum);
  ASSERT_EQ(one.wall_forces.size(), two.wall_forces.size());
  for (std::size_t w = 0; w < one.wall_forces.size(); ++w) EXPECT_EQ(one.wall_forces[w], two.wall_forces[w]) << "wall " << w;
  EXPECT_EQ(one.unbalanced, two.unbalanced);
  EXPECT_EQ(one.kinetic, two.kinetic);
  EXPECT_EQ(one.contacts, two.contacts);
  EXPECT_EQ(one.rebuilds, two.rebuilds);
  std::printf("%d contacts, %ld rebuilds\n", one.contacts, one.rebuilds);
}

TEST(ThreadDeterminism, ThreeThreadsGiveTheOneThreadResults) {
  // More threads than cores: each thread past the first leaves the particles that an earlier
  // thread's contacts reach for after the step's barrier, and those are shared out over all
  // threads; the result must still be the one-thread one, bit for bit.
  const State one = run_bed(1, 100);
  const State three = run_bed(3, 100);
  ASSERT_GT(one.contacts, 500);
  EXPECT_EQ(one.checksum, three.checksum);
  ASSERT_EQ(one.wall_forces.size(), three.wall_forces.size());
  for (std::size_t w = 0; w < one.wall_forces.size(); ++w) EXPECT_EQ(one.wall_forces[w], three.wall_forces[w]) << "wall " << w;
  EXPECT_EQ(one.kinetic, three.kinetic);
  EXPECT_EQ(one.contacts, three.contacts);
}
