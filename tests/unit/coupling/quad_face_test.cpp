#include "fedem/coupling/quad_face.hpp"

#include <gtest/gtest.h>

#include <random>

#include "fedem/coupling/closest_point.hpp"

using fedem::Vec3;
using namespace fedem::coupling;

namespace {

// A warped (non-planar) quad: corner 2 and 3 lifted differently, so no three corners' plane
// holds the fourth.
const QuadCorners kWarped{Vec3(0.0, 0.0, 0.0), Vec3(2.0, 0.1, 0.3), Vec3(2.2, 1.8, -0.2), Vec3(-0.1, 2.0, 0.5)};
// A planar trapezoid in the tilted plane z = 0.2 x − 0.1 y + 1 (not a parallelogram).
Vec3 on_plane(double x, double y) { return {x, y, 0.2 * x - 0.1 * y + 1.0}; }
const QuadCorners kTrapezoid{on_plane(0.0, 0.0), on_plane(3.0, 0.0), on_plane(2.0, 1.5), on_plane(0.5, 1.5)};

}  // namespace

TEST(QuadFace, ShapeFunctionsAreKroneckerAtCornersAndAPartitionOfUnity) {
  for (int j = 0; j < 4; ++j) {
    const auto n = quad_shape_functions(kQuadXi[j], kQuadEta[j]);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(n[i], i == j ? 1.0 : 0.0);
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int s = 0; s < 100; ++s) {
    const auto n = quad_shape_functions(uni(rng), uni(rng));
    EXPECT_NEAR(n[0] + n[1] + n[2] + n[3], 1.0, 1e-15);
    for (double v : n) EXPECT_GE(v, 0.0);
  }
  // The centre (0, 0) is the centre node of Eq. 11.
  EXPECT_NEAR((quad_interpolate(kWarped, 0.0, 0.0) - 0.25 * (kWarped[0] + kWarped[1] + kWarped[2] + kWarped[3])).norm(),
              0.0, 1e-15);
}

TEST(QuadFace, NaturalCoordinatesOfAPointOnAWarpedQuad) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int s = 0; s < 200; ++s) {
    const double xi = uni(rng), eta = uni(rng);
    const Vec3 p = quad_interpolate(kWarped, xi, eta);
    // Start where a facet estimate would be: off by up to 0.3 in each coordinate.
    const auto nc = quad_natural_coordinates(kWarped, p, xi + 0.3 * uni(rng), eta + 0.3 * uni(rng));
    ASSERT_TRUE(nc.converged);
    EXPECT_NEAR(nc.xi, xi, 1e-12);
    EXPECT_NEAR(nc.eta, eta, 1e-12);
    EXPECT_LE(nc.iterations, 6);
  }
}

TEST(QuadFace, FacetEstimateThenNewtonOnAPlanarTrapezoid) {
  // A point of facet k given by barycentric coordinates lies on the (planar) face: Newton from
  // the sub-triangle estimate must land on a (ξ, η) that maps back to it.
  const Vec3 x0 = 0.25 * (kTrapezoid[0] + kTrapezoid[1] + kTrapezoid[2] + kTrapezoid[3]);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int k = 0; k < 4; ++k)
    for (int s = 0; s < 50; ++s) {
      double u = uni(rng), v = uni(rng);
      if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
      const Vec3 bc(u, v, 1.0 - u - v);
      const Vec3 p = bc[0] * kTrapezoid[k] + bc[1] * kTrapezoid[(k + 1) % 4] + bc[2] * x0;
      double xi0, eta0;
      facet_natural_estimate(k, bc, xi0, eta0);
      const auto nc = quad_natural_coordinates(kTrapezoid, p, xi0, eta0);
      ASSERT_TRUE(nc.converged);
      EXPECT_LT((quad_interpolate(kTrapezoid, nc.xi, nc.eta) - p).norm(), 1e-12);
      EXPECT_LE(std::max(std::abs(nc.xi), std::abs(nc.eta)), 1.0 + 1e-12);
    }
}

TEST(QuadFace, FacetEstimateIsExactForAParallelogram) {
  const QuadCorners par{Vec3(0, 0, 0), Vec3(2, 0.5, 0.1), Vec3(2.5, 2.0, 0.4), Vec3(0.5, 1.5, 0.3)};
  const Vec3 x0 = 0.25 * (par[0] + par[1] + par[2] + par[3]);
  const Vec3 bc(0.2, 0.5, 0.3);
  for (int k = 0; k < 4; ++k) {
    const Vec3 p = bc[0] * par[k] + bc[1] * par[(k + 1) % 4] + bc[2] * x0;
    double xi, eta;
    facet_natural_estimate(k, bc, xi, eta);
    EXPECT_LT((quad_interpolate(par, xi, eta) - p).norm(), 1e-15);
  }
}

TEST(QuadFace, PointOffAWarpedQuadGoesToItsFootOnTheSurface) {
  // A point of a flat facet of a warped face is off the bilinear surface: the answer is the
  // foot of the point, where the residual is normal to both tangents.
  const Vec3 x0 = 0.25 * (kWarped[0] + kWarped[1] + kWarped[2] + kWarped[3]);
  const Vec3 bc(0.3, 0.3, 0.4);
  for (int k = 0; k < 4; ++k) {
    const Vec3 p = bc[0] * kWarped[k] + bc[1] * kWarped[(k + 1) % 4] + bc[2] * x0;
    double xi0, eta0;
    facet_natural_estimate(k, bc, xi0, eta0);
    const auto nc = quad_natural_coordinates(kWarped, p, xi0, eta0);
    ASSERT_TRUE(nc.converged);
    const Vec3 r = p - quad_interpolate(kWarped, nc.xi, nc.eta);
    const double h = 1e-6;
    const Vec3 tx = (quad_interpolate(kWarped, nc.xi + h, nc.eta) - quad_interpolate(kWarped, nc.xi - h, nc.eta)) / (2 * h);
    const Vec3 te = (quad_interpolate(kWarped, nc.xi, nc.eta + h) - quad_interpolate(kWarped, nc.xi, nc.eta - h)) / (2 * h);
    EXPECT_LT(std::abs(r.dot(tx.normalized())), 1e-12);
    EXPECT_LT(std::abs(r.dot(te.normalized())), 1e-12);
    EXPECT_LT(r.norm(), 0.2) << "the foot is near the facet point";
  }
}

TEST(QuadFace, CollapsedQuadFlagsNonConvergenceAndKeepsTheEstimate) {
  // All corners on one line: the Jacobian is singular everywhere.
  const QuadCorners line{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)};
  const auto nc = quad_natural_coordinates(line, Vec3(1.5, 0.2, 0.0), 0.1, -0.2);
  EXPECT_FALSE(nc.converged);
  EXPECT_EQ(nc.xi, 0.1);
  EXPECT_EQ(nc.eta, -0.2);
}

TEST(QuadFace, Eq12SharesSumToTheForceAndKeepItsMoment) {
  const Vec3 f(3.0, -1.5, 12.0);
  const Vec3 centroid = 0.25 * (kTrapezoid[0] + kTrapezoid[1] + kTrapezoid[2] + kTrapezoid[3]);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int s = 0; s < 50; ++s) {
    // A contact point on the planar face, located by its natural coordinates.
    const double xi_c = uni(rng), eta_c = uni(rng);
    const Vec3 c = quad_interpolate(kTrapezoid, xi_c, eta_c);
    const auto nc = quad_natural_coordinates(kTrapezoid, c, 0.0, 0.0);
    ASSERT_TRUE(nc.converged);
    const auto shares = quad_distribute_force(f, nc.xi, nc.eta);
    const auto n = quad_shape_functions(nc.xi, nc.eta);
    Vec3 sum = Vec3::Zero(), moment = Vec3::Zero();
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT((shares[i] - n[i] * f).norm(), 1e-15 * f.norm());
      sum += shares[i];
      moment += (kTrapezoid[i] - centroid).cross(shares[i]);
    }
    // Σ N_i = 1 up to round-off: four products and three sums, a few ulps of |F|.
    EXPECT_LT((sum - f).norm(), 2e-15 * f.norm());
    const Vec3 expected = (c - centroid).cross(f);
    EXPECT_LT((moment - expected).norm(), 1e-12 * f.norm());
  }
}

TEST(QuadFace, VelocityOfARigidMotionIsInterpolatedExactly) {
  // v_i = V + Ω × x_i is linear in x, so Σ N_i v_i = V + Ω × x(ξ, η) on any (warped) face.
  const Vec3 V(0.1, -0.2, 0.05), W(1.0, 2.0, -0.5);
  QuadCorners v;
  for (int i = 0; i < 4; ++i) v[i] = V + W.cross(kWarped[i]);
  for (double xi : {-1.0, -0.3, 0.4, 1.0})
    for (double eta : {-1.0, 0.2, 0.9}) {
      const Vec3 expected = V + W.cross(quad_interpolate(kWarped, xi, eta));
      EXPECT_LT((quad_velocity(v, xi, eta) - expected).norm(), 1e-14);
    }
}
