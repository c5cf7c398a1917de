#include "fedem/coupling/closest_point.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <set>

using fedem::Vec3;
using namespace fedem::coupling;

namespace {

const Vec3 kV0(0.0, 0.0, 0.0), kV1(1.0, 0.0, 0.0), kV2(0.0, 1.0, 0.0);

/// Brute force: min over a barycentric grid of spacing 1/n. Every point of the triangle is
/// within (longest edge)/n of a grid point and the distance is 1-Lipschitz, so
/// exact ≤ brute ≤ exact + (longest edge)/n.
double brute_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int n) {
  double best = INFINITY;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const double u = double(i) / n, v = double(j) / n;
      best = std::min(best, (p - (u * a + v * b + (1.0 - u - v) * c)).norm());
    }
  return best;
}

void expect_consistent(const TriangleClosestPoint& r, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3& w = r.barycentric;
  EXPECT_GE(w.minCoeff(), 0.0);
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
  EXPECT_LT((w[0] * a + w[1] * b + w[2] * c - r.point).norm(), 1e-14 * (1.0 + r.point.norm()));
  if (r.region == TriangleRegion::kFace) {
    EXPECT_GT(w.minCoeff(), 0.0);
  }
  if (is_edge(r.region)) {
    const int k = static_cast<int>(r.region) - 1;
    EXPECT_EQ(w[(k + 2) % 3], 0.0) << "edge " << k << " must have zero weight on the opposite vertex";
    EXPECT_GT(w[k], 0.0);
    EXPECT_GT(w[(k + 1) % 3], 0.0);
  }
  if (is_vertex(r.region)) {
    EXPECT_EQ(w[static_cast<int>(r.region) - 4], 1.0);
  }
}

}  // namespace

TEST(ClosestPoint, FaceRegionProjectsOntoThePlane) {
  const auto r = closest_point_on_triangle(Vec3(0.2, 0.3, 0.7), kV0, kV1, kV2);
  EXPECT_EQ(r.region, TriangleRegion::kFace);
  EXPECT_NEAR((r.point - Vec3(0.2, 0.3, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.barycentric - Vec3(0.5, 0.2, 0.3)).norm(), 0.0, 1e-15);
}

TEST(ClosestPoint, EachEdgeRegion) {
  // Beyond edge 0 (y < 0), edge 1 (x + y > 1) and edge 2 (x < 0), off the plane.
  auto r = closest_point_on_triangle(Vec3(0.4, -0.5, 0.3), kV0, kV1, kV2);
  EXPECT_EQ(r.region, TriangleRegion::kEdge0);
  EXPECT_NEAR((r.point - Vec3(0.4, 0.0, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.barycentric - Vec3(0.6, 0.4, 0.0)).norm(), 0.0, 1e-15);
  r = closest_point_on_triangle(Vec3(1.0, 1.0, 0.5), kV0, kV1, kV2);
  EXPECT_EQ(r.region, TriangleRegion::kEdge1);
  EXPECT_NEAR((r.point - Vec3(0.5, 0.5, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.barycentric - Vec3(0.0, 0.5, 0.5)).norm(), 0.0, 1e-15);
  r = closest_point_on_triangle(Vec3(-0.3, 0.6, -0.2), kV0, kV1, kV2);
  EXPECT_EQ(r.region, TriangleRegion::kEdge2);
  EXPECT_NEAR((r.point - Vec3(0.0, 0.6, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.barycentric - Vec3(0.4, 0.0, 0.6)).norm(), 0.0, 1e-15);
}

TEST(ClosestPoint, EachVertexRegion) {
  const std::array<Vec3, 3> p{Vec3(-1.0, -1.0, 0.2), Vec3(2.0, -0.5, 0.0), Vec3(-0.2, 2.0, 1.0)};
  const std::array<Vec3, 3> v{kV0, kV1, kV2};
  for (int k = 0; k < 3; ++k) {
    const auto r = closest_point_on_triangle(p[k], kV0, kV1, kV2);
    EXPECT_EQ(r.region, vertex_region(k));
    EXPECT_EQ(r.point, v[k]);
    expect_consistent(r, kV0, kV1, kV2);
  }
}

TEST(ClosestPoint, CentreExactlyOnAnEdge) {
  // Binary-exact coordinates: the sign tests see exact zeros.
  const std::array<Vec3, 3> on{Vec3(0.5, 0.0, 0.0), Vec3(0.25, 0.75, 0.0), Vec3(0.0, 0.625, 0.0)};
  for (int k = 0; k < 3; ++k) {
    const auto r = closest_point_on_triangle(on[k], kV0, kV1, kV2);
    EXPECT_EQ(r.region, edge_region(k)) << "edge " << k;
    EXPECT_EQ((r.point - on[k]).norm(), 0.0);
    expect_consistent(r, kV0, kV1, kV2);
  }
  // On the edge's line, lifted along the face normal: still that edge, distance = the lift.
  const auto r = closest_point_on_triangle(Vec3(0.5, 0.0, 0.25), kV0, kV1, kV2);
  EXPECT_EQ(r.region, TriangleRegion::kEdge0);
  EXPECT_EQ((r.point - Vec3(0.5, 0.0, 0.0)).norm(), 0.0);
}

TEST(ClosestPoint, CentreExactlyOnAVertex) {
  const std::array<Vec3, 3> v{Vec3(0.3, -0.2, 1.0), Vec3(1.7, 0.4, 0.9), Vec3(0.1, 1.3, 1.4)};
  for (int k = 0; k < 3; ++k) {
    const auto r = closest_point_on_triangle(v[k], v[0], v[1], v[2]);
    EXPECT_EQ(r.region, vertex_region(k));
    EXPECT_EQ(r.point, v[k]);
  }
}

TEST(ClosestPoint, DegenerateTrianglesAreTheirEdges) {
  // Collinear: the closest point of the segment [0, 2] on the x axis.
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
  auto r = closest_point_on_triangle(Vec3(1.5, 1.0, 0.0), a, b, c);
  EXPECT_NEAR((r.point - Vec3(1.5, 0.0, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_TRUE(is_edge(r.region));
  expect_consistent(r, a, b, c);
  r = closest_point_on_triangle(Vec3(3.0, 1.0, 0.0), a, b, c);
  EXPECT_EQ(r.point, c);
  EXPECT_EQ(r.region, TriangleRegion::kVertex2);
  // Two repeated vertices: the segment from the origin to (1, 1, 0).
  r = closest_point_on_triangle(Vec3(0.0, 1.0, 0.3), a, a, Vec3(1, 1, 0));
  EXPECT_NEAR((r.point - Vec3(0.5, 0.5, 0.0)).norm(), 0.0, 1e-15);
  expect_consistent(r, a, a, Vec3(1, 1, 0));
  // All three coincide: that point.
  const Vec3 q(0.2, 0.3, 0.4);
  r = closest_point_on_triangle(Vec3(1.0, 1.0, 1.0), q, q, q);
  EXPECT_EQ(r.point, q);
  EXPECT_TRUE(std::isfinite(r.barycentric.sum()));
  // A point on the degenerate triangle itself.
  r = closest_point_on_triangle(Vec3(0.5, 0.0, 0.0), a, b, c);
  EXPECT_EQ((r.point - Vec3(0.5, 0.0, 0.0)).norm(), 0.0);
}

TEST(ClosestPoint, MatchesBruteForceInEveryRegion) {
  // Regular, obtuse, skinny, tilted and degenerate triangles; random points around each.
  const std::array<std::array<Vec3, 3>, 7> tris{{
      {kV0, kV1, kV2},
      {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(2.6, 0.4, 0)},             // obtuse
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0.02, 0)},            // skinny
      {Vec3(0.1, 0.2, 0.3), Vec3(1.2, -0.4, 0.9), Vec3(-0.3, 0.8, 1.6)},  // tilted
      {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)},                  // collinear
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1e-14, 0)},            // sliver below the threshold
      {Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(2, 2, 4)},                  // repeated vertex
  }};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  constexpr int kGrid = 200;
  std::set<TriangleRegion> seen;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto& [a, b, c] = tris[t];
    const Vec3 centroid = (a + b + c) / 3.0;
    const double lmax = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    for (int s = 0; s < 60; ++s) {
      const Vec3 p = centroid + 1.5 * lmax * Vec3(uni(rng), uni(rng), uni(rng));
      const auto r = closest_point_on_triangle(p, a, b, c);
      expect_consistent(r, a, b, c);
      const double exact = (p - r.point).norm();
      const double brute = brute_distance(p, a, b, c, kGrid);
      EXPECT_LE(exact, brute + 1e-12) << "triangle " << t << ": a grid point is closer than the answer";
      EXPECT_LE(brute, exact + lmax / kGrid + 1e-12) << "triangle " << t;
      if (t < 4) seen.insert(r.region);
    }
  }
  EXPECT_EQ(seen.size(), 7u) << "the random points must visit the face, every edge and every vertex region";
}
