// Walls of finite extent (fedem/de/wall.hpp): a particle touches the rectangle's nearest point,
// so one beside the rectangle by more than its radius does not touch it. Checked against free
// fall, statics, rim geometry, the neighbour-list skin under in-plane wall motion, and the servo
// stress of a rigid footing narrower than its bed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "fedem/core/error.hpp"
#include "fedem/de/solver.hpp"
#include "verification/de/de_scenes.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::de;

namespace {

constexpr double kR = 1e-3;   // sphere radius [m]
constexpr double kG = 9.81;   // [m/s²]

/// A horizontal floor at z = 0 of half-widths (half_u, half_v) about the origin, u along x.
Wall finite_floor(double half_u, double half_v, int material) {
  Wall w = test::plane("floor", Vec3::Zero(), Vec3::UnitZ(), material);
  w.axis = Vec3::UnitX();
  w.half_u = half_u;
  w.half_v = half_v;
  return w;
}

Solver one_sphere_over(const Wall& w, const Vec3& x, double damping) {
  SolverSettings st;
  st.local_damping = damping;
  Solver s(st);
  s.materials().add(test::grain("sand", 1e7, 0.5));
  s.add_wall(w);
  s.particles().add(x, kR, 0, s.materials());
  s.initialize();
  return s;
}

}  // namespace

TEST(FiniteWall, SphereBesideTheRectangleFallsPastIt) {
  test::use_one_thread_for_small_scene();
  // Centre 1.2 r beyond the +u edge, within the list margin (r + skin = 1.4 r) so the contact
  // loop itself must leave it out; undamped free fall.
  Solver s = one_sphere_over(finite_floor(5 * kR, 10 * kR, 0), Vec3(6.2 * kR, 0.0, 0.9 * kR), 0.0);
  const double z0 = s.particles().position[0].z();
  s.run(20000);
  const double t = s.time();
  // Leapfrog free fall from rest: z0 − g t (t + Δt) / 2 exactly; the wall must exert nothing.
  EXPECT_NEAR(s.particles().position[0].z(), z0 - 0.5 * kG * t * (t + s.time_step()), 1e-9);
  EXPECT_EQ(s.walls()[0].contact_count, 0);
  EXPECT_LT(s.particles().position[0].z(), -10 * kR);
}

TEST(FiniteWall, SphereInsideTheRectangleIsHeldAtItsWeight) {
  test::use_one_thread_for_small_scene();
  Solver s = one_sphere_over(finite_floor(5 * kR, 10 * kR, 0), Vec3(4.5 * kR, 0.0, 0.999 * kR), 0.2);
  s.run(40000);
  const auto& p = s.particles();
  const double weight = p.mass[0] * kG;
  // At rest on the floor: overlap m g / K_N with K_N = E r (wall.hpp), wall force = weight.
  EXPECT_NEAR(s.walls()[0].force.z(), -weight, 1e-3 * weight);
  EXPECT_NEAR(p.position[0].z(), kR - weight / (1e7 * kR), 1e-3 * weight / (1e7 * kR));
  EXPECT_EQ(s.walls()[0].contact_count, 1);
}

TEST(FiniteWall, SlidingSphereDropsWhenItsCentreCrossesTheEdge) {
  test::use_one_thread_for_small_scene();
  // Frictionless floor: a sphere sliding at 0.05 m/s along +x keeps its height until its
  // centre passes the edge at x = 5 r, then tips over the rim and falls.
  Solver s;
  s.materials().add(test::grain("smooth", 1e7, 0.0));
  s.add_wall(finite_floor(5 * kR, 10 * kR, 0));
  s.particles().add(Vec3(0.0, 0.0, kR), kR, 0, s.materials());
  s.initialize();
  for (int k = 0; k < 5000; ++k) s.step();  // settle the overlap
  s.particles().velocity[0] = Vec3(0.05, 0.0, 0.0);
  const double z_rest = s.particles().position[0].z();
  bool fell_early = false;
  double x_at_drop = -1.0;
  while (s.particles().position[0].x() < 8 * kR) {
    s.step();
    const Vec3& x = s.particles().position[0];
    const bool dropped = x.z() < z_rest - 0.02 * kR;
    if (dropped && x_at_drop < 0.0) x_at_drop = x.x();
    if (dropped && x.x() < 5 * kR) fell_early = true;
  }
  EXPECT_FALSE(fell_early) << "the sphere lost its support before its centre left the rectangle";
  // On the rim the centre stays at distance r from the edge: z = sqrt(r² − e²), e = x − 5 r, so
  // it has sunk 0.02 r by e = 0.2 r if it follows the rim; it leaves the rim earlier, falling
  // faster than the rim curves away, so it drops 0.02 r between e = 0 and e = 0.2 r.
  EXPECT_GT(x_at_drop, 5 * kR);
  EXPECT_LT(x_at_drop, 5.2 * kR);
  EXPECT_EQ(s.walls()[0].contact_count, 0);  // off the rim by now (centre at 8 r)
}

TEST(FiniteWall, WallSlidingInItsPlaneReachesASphereOutsideItsListMargin) {
  test::use_one_thread_for_small_scene();
  // No gravity. A wall with normal +x, its rectangle |z − z_c| ≤ r, slides down along −z onto a
  // sphere whose centre is 0.99 r in front of its plane. It starts 4 r away (beyond the skin
  // of 0.4 r): the lists must pick the sphere up as the wall travels (wall.hpp, solver.cpp).
  SolverSettings st;
  st.gravity = Vec3::Zero();
  Solver s(st);
  s.materials().add(test::grain("smooth", 1e7, 0.0));
  Wall w = test::plane("slider", Vec3(-0.99 * kR, 0.0, 5 * kR), Vec3::UnitX(), 0);
  w.axis = Vec3::UnitZ();
  w.half_u = kR;
  w.control = WallControl::kVelocity;
  w.velocity = Vec3(0.0, 0.0, -0.1);
  s.add_wall(w);
  s.particles().add(Vec3::Zero(), kR, 0, s.materials());
  s.initialize();
  double first_push_z = 1.0;
  while (s.walls()[0].point.z() > -2 * kR) {
    s.step();
    if (first_push_z > 0.5 && s.particles().velocity[0].x() > 0.0) first_push_z = s.walls()[0].point.z();
  }
  // The lower rim (z = z_c − r) first touches the sphere (centre 0.99 r from the plane) when
  // it is sqrt(1 − 0.99²) r = 0.1411 r above the centre: z_c = 1.1411 r.
  ASSERT_LT(first_push_z, 0.5) << "the sliding wall never touched the sphere";
  const double z_touch = kR * (1.0 + std::sqrt(1.0 - 0.99 * 0.99));
  EXPECT_LE(first_push_z, z_touch);
  EXPECT_GT(first_push_z, z_touch - 2.5 * 0.1 * s.time_step());  // within two steps of it
  EXPECT_GT(s.particles().velocity[0].x(), 0.0);
}

TEST(FiniteWall, ServoFootingTakesItsRectangleAreaAndHoldsItsStress) {
  test::use_one_thread_for_small_scene();
  // A 300-sphere bed in a 36 mm box; a rough footing of 12 mm × 36 mm (half-widths 6, 18 mm)
  // over the middle, servo-held at 20 kPa with area 0 given: it must take A = 4.32e-4 m² and
  // carry σ A, and every sphere it touches must lie under it or at its rim.
  constexpr double side = 0.036;
  Solver s;
  const int sand = s.materials().add(test::grain("sand", 1e7, 0.54, 0.1, 0.05, 0.1));
  const int smooth = s.materials().add(test::grain("smooth", 1e7, 0.0));
  test::add_open_box(s, side, side, sand, smooth);
  test::add_lattice_bed(s, 300, side, side, 0.0025, 0.0035, sand, 42);
  s.initialize();
  for (long k = 0; k < 80 && !(k > 10 && s.unbalanced_force_ratio() < 0.01); ++k) s.run(500);
  double top = 0.0;
  for (Index i = 0; i < s.particles().size(); ++i)
    top = std::max(top, s.particles().position[static_cast<std::size_t>(i)].z() + s.particles().radius[static_cast<std::size_t>(i)]);
  Wall f = test::plane("footing", Vec3(side / 2, side / 2, top + 0.0005), -Vec3::UnitZ(), sand);
  f.axis = Vec3::UnitX();
  f.half_u = 0.006;
  f.half_v = side / 2;
  f.control = WallControl::kServo;
  f.target_stress = 20e3;
  f.max_speed = 0.05;
  const Index id = s.add_wall(f);
  s.initialize();
  const Wall& w = s.walls()[static_cast<std::size_t>(id)];
  EXPECT_DOUBLE_EQ(w.area, 4.0 * 0.006 * side / 2);
  long steps = 0;
  while (steps < 60000 && !(w.contact_count > 0 && w.stress_error() < 0.005)) {
    s.run(100);
    steps += 100;
  }
  ASSERT_GT(w.contact_count, 0);
  EXPECT_LT(w.stress_error(), 0.01);
  EXPECT_NEAR(w.force.z(), 20e3 * w.area, 0.01 * 20e3 * w.area);  // the bed pushes up on it
  const ContactList& wc = s.wall_contacts();
  for (Index c = 0; c < wc.size(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (wc.b[k] != id || wc.normal_stiffness[k] <= 0.0) continue;
    const Vec3& x = s.particles().position[static_cast<std::size_t>(wc.a[k])];
    const double r = s.particles().radius[static_cast<std::size_t>(wc.a[k])];
    EXPECT_LE(std::abs(x.x() - side / 2), 0.006 + r) << "a sphere beyond the footing's rim touches it";
  }
}

TEST(FiniteWall, BadExtentIsRejected) {
  Solver s;
  s.materials().add(test::grain("sand", 1e7, 0.5));
  Wall w = finite_floor(1e-3, 1e-3, 0);
  w.axis = Vec3::UnitZ();  // along the normal: not in the plane
  s.add_wall(w);
  s.particles().add(Vec3(0.0, 0.0, 2 * kR), kR, 0, s.materials());
  EXPECT_THROW(s.initialize(), fedem::InputError);
}

TEST(FiniteWall, RimContactPushesAlongTheLineFromTheEdge) {
  // A weightless sphere beside the +u edge, its centre 0.6 r out and 0.6 r above the plane:
  // distance 0.849 r from the rim, so it touches it, pushed along (0.6, 0, 0.6)/|.|.
  SolverSettings st;
  st.gravity = Vec3::Zero();
  Solver s(st);
  s.materials().add(test::grain("smooth", 1e7, 0.0));
  s.add_wall(finite_floor(5 * kR, 10 * kR, 0));
  s.particles().add(Vec3(5.6 * kR, 0.0, 0.6 * kR), kR, 0, s.materials());
  s.initialize();
  const Vec3 f = -s.walls()[0].force;  // force on the sphere
  const double overlap = kR - std::sqrt(0.72) * kR;
  EXPECT_NEAR(f.norm(), 1e7 * kR * overlap, 1e-9 * 1e7 * kR * overlap);  // K_N = E r (wall.hpp)
  EXPECT_NEAR(f.x(), f.z(), 1e-12 * f.norm());
  EXPECT_NEAR(f.y(), 0.0, 1e-12 * f.norm());
  EXPECT_GT(f.x(), 0.0);
}

namespace {
/// Force on a weightless sphere of radius r with centre x by the finite floor (±5 r along x,
/// ±10 r along y) of the given thickness; and the wall's contact count.
std::pair<Vec3, int> floor_force_on(const Vec3& x, double thickness) {
  SolverSettings st;
  st.gravity = Vec3::Zero();
  Solver s(st);
  s.materials().add(test::grain("smooth", 1e7, 0.0));
  Wall w = finite_floor(5 * kR, 10 * kR, 0);
  w.thickness = thickness;
  s.add_wall(w);
  s.particles().add(x, kR, 0, s.materials());
  s.initialize();
  return {-s.walls()[0].force, s.walls()[0].contact_count};
}
}  // namespace

TEST(FiniteWall, BlockSideFacePushesASphereBesideIt) {
  test::use_one_thread_for_small_scene();
  // The floor as a block 4 r deep (below z = 0). A sphere beside its +u side face, centre 0.4 r
  // out and 2 r below the face's plane: overlap 0.6 r on the side face, pushed along +x with
  // K_N Δ = E r · 0.6 r. A plate of the same extent does not touch it (behind its plane).
  const Vec3 beside(5.4 * kR, 0.0, -2.0 * kR);
  const auto [f_block, n_block] = floor_force_on(beside, 4 * kR);
  EXPECT_EQ(n_block, 1);
  EXPECT_NEAR(f_block.x(), 1e7 * kR * 0.6 * kR, 1e-9 * 1e7 * kR * kR);
  EXPECT_NEAR(f_block.y(), 0.0, 1e-12 * f_block.norm());
  EXPECT_NEAR(f_block.z(), 0.0, 1e-12 * f_block.norm());
  const auto [f_plate, n_plate] = floor_force_on(beside, 0.0);
  EXPECT_EQ(n_plate, 0);
  EXPECT_EQ(f_plate.norm(), 0.0);
  // Below the block's bottom face (4 r down), beside its edge: the bottom rim's contact, as
  // a plate's rim from the other side.
  const auto [f_bottom, n_bottom] = floor_force_on(Vec3(5.6 * kR, 0.0, -4.6 * kR), 4 * kR);
  EXPECT_EQ(n_bottom, 1);
  EXPECT_NEAR(f_bottom.x(), -f_bottom.z(), 1e-12 * f_bottom.norm());
  EXPECT_NEAR(f_bottom.norm(), 1e7 * kR * (kR - std::sqrt(0.72) * kR), 1e-9 * 1e7 * kR * kR);
}

TEST(FiniteWall, BlockContactIsContinuousWhereAPlatesRimContactEnds) {
  test::use_one_thread_for_small_scene();
  // A sphere 0.4 r beside the edge, its centre just in front of the face's plane and just
  // behind it. In front, both the plate and the block push it along +x with overlap 0.6 r (the
  // rim at its centre's height). Behind, the plate's contact vanishes (a jump of 0.6 r of
  // overlap that a sphere crossing back meets at once); the block's continues unchanged.
  const double eps = 1e-9 * kR;
  const double f_expected = 1e7 * kR * 0.6 * kR;
  for (double thickness : {0.0, 4 * kR}) {
    const auto [f_front, n_front] = floor_force_on(Vec3(5.4 * kR, 0.0, eps), thickness);
    EXPECT_EQ(n_front, 1);
    EXPECT_NEAR(f_front.x(), f_expected, 1e-6 * f_expected) << "thickness " << thickness;
  }
  const auto [f_plate, n_plate] = floor_force_on(Vec3(5.4 * kR, 0.0, -eps), 0.0);
  EXPECT_EQ(n_plate, 0);
  const auto [f_block, n_block] = floor_force_on(Vec3(5.4 * kR, 0.0, -eps), 4 * kR);
  EXPECT_EQ(n_block, 1);
  EXPECT_NEAR(f_block.x(), f_expected, 1e-6 * f_expected);
  EXPECT_NEAR(f_block.z(), 0.0, 1e-6 * f_expected);
  // A centre inside the block (a sphere more than its radius into it) does not touch.
  EXPECT_EQ(floor_force_on(Vec3(4.0 * kR, 0.0, -2.0 * kR), 4 * kR).second, 0);
}
