#include "fedem/de/sample_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fedem/de/particles.hpp"
#include "fedem/de/solver.hpp"

using fedem::Vec3;
using namespace fedem::de;

namespace {

double ball(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// Slice quadrature (edges and corners) is documented to 1e-6 relative; single caps are exact.
constexpr double kQuadrature = 1e-6;

}  // namespace

TEST(SphereBoxVolume, WhollyInsideOrOutside) {
  const Box box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_DOUBLE_EQ(sphere_box_volume(Vec3(0.5, 0.5, 0.5), 0.2, box), ball(0.2));
  EXPECT_EQ(sphere_box_volume(Vec3(1.5, 0.5, 0.5), 0.2, box), 0.0);
  // Touching from outside; 1.25 and 0.25 are exact in binary, so the sphere is exactly tangent
  // (with 1.2 and 0.2 it overlaps the box by a round-off sliver).
  EXPECT_EQ(sphere_box_volume(Vec3(1.25, 0.5, 0.5), 0.25, box), 0.0);
}

TEST(SphereBoxVolume, HalvesQuartersAndEighthsBySymmetry) {
  const Box box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const double r = 0.1;
  EXPECT_NEAR(sphere_box_volume(Vec3(0.0, 0.5, 0.5), r, box), ball(r) / 2, 1e-14);                // on a face
  EXPECT_NEAR(sphere_box_volume(Vec3(0.0, 0.0, 0.5), r, box), ball(r) / 4, kQuadrature * ball(r));  // on an edge
  EXPECT_NEAR(sphere_box_volume(Vec3(0.0, 0.5, 1.0), r, box), ball(r) / 4, kQuadrature * ball(r));  // z edge
  EXPECT_NEAR(sphere_box_volume(Vec3(1.0, 1.0, 1.0), r, box), ball(r) / 8, kQuadrature * ball(r));  // corner
}

TEST(SphereBoxVolume, PiecesOfAPartitionSumToTheSphere) {
  // Eight boxes meeting at a point off the centre cut the sphere by one, two and three faces
  // in every combination; their volumes must add up to the whole sphere.
  const Vec3 c(0.3, -0.2, 0.1);
  const double r = 0.5;
  const Vec3 p(0.45, -0.05, -0.15);  // the common corner, inside the sphere
  const double big = 10.0;
  double sum = 0.0;
  for (int i = 0; i < 8; ++i) {
    Vec3 lo, hi;
    for (int k = 0; k < 3; ++k) {
      const bool upper = (i >> k) & 1;
      lo[k] = upper ? p[k] : -big;
      hi[k] = upper ? big : p[k];
    }
    sum += sphere_box_volume(c, r, Box(lo, hi));
  }
  EXPECT_NEAR(sum, ball(r), kQuadrature * ball(r));
  // Two slabs split by one plane: a cap and its complement, both exact.
  const Box below(Vec3(-big, -big, -big), Vec3(big, big, 0.3)), above(Vec3(-big, -big, 0.3), Vec3(big, big, big));
  EXPECT_NEAR(sphere_box_volume(c, r, below) + sphere_box_volume(c, r, above), ball(r), 1e-14);
  const double h = c.z() + r - 0.3;  // cap height above z = 0.3
  EXPECT_NEAR(sphere_box_volume(c, r, above), std::numbers::pi * h * h * (3 * r - h) / 3, 1e-15);
}

TEST(Porosity, SimpleCubicLatticeIsOneMinusPiOverSix) {
  // Touching spheres on a cubic lattice of spacing 2r: solid fraction π/6 in any box spanning
  // whole periods, whether the spheres sit inside it or are cut by its faces.
  const MaterialTable mats = [] {
    MaterialTable m;
    m.add(Material{});
    return m;
  }();
  const double r = 0.01, a = 2 * r;
  const int n = 5;
  ParticleSet inside, shifted;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        inside.add(Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), r, 0, mats);
        shifted.add(Vec3(i * a, j * a, k * a), r, 0, mats);  // centres on faces, edges, corners
      }
  const Box box(Vec3::Zero(), Vec3::Constant(n * a));
  EXPECT_NEAR(porosity(inside, box), 1.0 - std::numbers::pi / 6.0, 1e-13);
  // Shifted by half a period, the lattice points 0..n in each direction sit on the box's faces,
  // edges and corners: halves, quarters and eighths inside add up to n³ whole spheres.
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k)
        if (i == n || j == n || k == n) shifted.add(Vec3(i * a, j * a, k * a), r, 0, mats);
  EXPECT_NEAR(porosity(shifted, box), 1.0 - std::numbers::pi / 6.0, kQuadrature);
}

TEST(Coordination, CountsContactsAndPeelsRattlers) {
  Solver solver;
  solver.settings().gravity = Vec3::Zero();
  const int m = solver.materials().add(Material{});
  const double r = 0.005, d = 2 * r - 1e-5;  // small overlap
  ParticleSet& p = solver.particles();
  p.add(Vec3::Zero(), r, m, solver.materials());  // hub with four spokes
  p.add(Vec3(d, 0, 0), r, m, solver.materials());
  p.add(Vec3(-d, 0, 0), r, m, solver.materials());
  p.add(Vec3(0, d, 0), r, m, solver.materials());
  p.add(Vec3(0, -d, 0), r, m, solver.materials());
  p.add(Vec3(1, 1, 1), r, m, solver.materials());  // a loner
  solver.initialize();  // evaluates the contact forces once

  const auto all = coordination_statistics(solver, 1);
  EXPECT_EQ(all.pair_contacts, 4);
  EXPECT_EQ(all.particles, 6);
  EXPECT_DOUBLE_EQ(all.coordination, 8.0 / 6.0);
  EXPECT_DOUBLE_EQ(all.coordination, solver.coordination_number());
  EXPECT_EQ(all.rattlers, 1);                           // only the loner has < 1 contact
  EXPECT_DOUBLE_EQ(all.mechanical_coordination, 8.0 / 5.0);

  // With the 3D frictional threshold of 4 contacts the spokes (1 contact) are rattlers, and
  // removing them leaves the hub with none: everything is peeled.
  const auto four = coordination_statistics(solver, 4);
  EXPECT_EQ(four.rattlers, 6);
  EXPECT_EQ(four.mechanical_coordination, 0.0);
}
