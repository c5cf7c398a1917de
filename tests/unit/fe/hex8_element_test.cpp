#include "fedem/fe/hex8_element.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "fedem/core/error.hpp"

using fedem::Mat3;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

/// A brick 2 × 1 × 0.5 m with every corner moved by up to 15 % of the smallest edge.
Hex8Coordinates distorted_brick(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> shake(-0.075, 0.075);
  Hex8Coordinates x;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c = hex8_corner(i);
    x.col(i) = Vec3(1.0 + c.x(), 0.5 + 0.5 * c.y(), 0.25 * (1.0 + c.z())) + Vec3(shake(rng), shake(rng), shake(rng));
  }
  return x;
}

Vec3 random_natural_point(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {u(rng), u(rng), u(rng)};
}

const ElasticMaterial kMaterial(2.8e9, 0.3);

}  // namespace

TEST(Hex8Shape, KroneckerPropertyAtCorners) {
  for (int j = 0; j < 8; ++j) {
    const Hex8ShapeValues n = hex8_shape_functions(hex8_corner(j));
    for (int i = 0; i < 8; ++i) EXPECT_DOUBLE_EQ(n(i), i == j ? 1.0 : 0.0);
  }
}

TEST(Hex8Shape, PartitionOfUnityAndZeroSumGradients) {
  std::mt19937 rng(7);
  for (int t = 0; t < 50; ++t) {
    const Vec3 xi = random_natural_point(rng);
    EXPECT_NEAR(hex8_shape_functions(xi).sum(), 1.0, 1e-15);
    const Hex8ShapeGradients dn = hex8_shape_derivatives(xi);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(dn.col(j).sum(), 0.0, 1e-15);
  }
}

TEST(Hex8Shape, DerivativesMatchCentralFiniteDifferences) {
  std::mt19937 rng(11);
  const double h = 1e-6;  // central difference: truncation O(h²) ~1e-12, round-off ~1e-10
  for (int t = 0; t < 20; ++t) {
    const Vec3 xi = random_natural_point(rng);
    const Hex8ShapeGradients dn = hex8_shape_derivatives(xi);
    for (int j = 0; j < 3; ++j) {
      const Vec3 step = h * Vec3::Unit(j);
      const Hex8ShapeValues fd = (hex8_shape_functions(xi + step) - hex8_shape_functions(xi - step)) / (2.0 * h);
      for (int i = 0; i < 8; ++i) EXPECT_NEAR(dn(i, j), fd(i), 1e-9);
    }
  }
}

TEST(Hex8Shape, JacobianMatchesFiniteDifferenceOfTheMap) {
  const Hex8Coordinates x = distorted_brick(3);
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (int t = 0; t < 20; ++t) {
    const Vec3 xi = random_natural_point(rng);
    const Mat3 j = hex8_jacobian(x, xi);
    for (int c = 0; c < 3; ++c) {
      const Vec3 step = h * Vec3::Unit(c);
      const Vec3 fd = (x * hex8_shape_functions(xi + step) - x * hex8_shape_functions(xi - step)) / (2.0 * h);
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(j(r, c), fd(r), 1e-9);
    }
  }
}

TEST(Hex8Element, StrainOfALinearFieldIsExact) {
  const Hex8Coordinates x = distorted_brick(9);
  Mat3 a;
  a << 1e-3, 2e-4, -3e-4, 5e-4, -2e-3, 1e-4, 7e-4, 3e-4, 4e-4;  // u = a x
  Hex8Vector u;
  for (int i = 0; i < 8; ++i) u.segment<3>(3 * i) = a * x.col(i);
  const Voigt6 expected =
      (Voigt6() << a(0, 0), a(1, 1), a(2, 2), a(0, 1) + a(1, 0), a(1, 2) + a(2, 1), a(2, 0) + a(0, 2)).finished();
  for (int g = 0; g < 8; ++g) {
    const Vec3 xi = hex8_gauss_point(g);
    const Mat3 j = hex8_jacobian(x, xi);
    const Hex8ShapeGradients dn_dx = hex8_shape_derivatives(xi) * j.inverse();
    const Voigt6 strain = hex8_strain_displacement(dn_dx) * u;
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(strain(k), expected(k), 1e-15);
  }
}

class Hex8Formulations : public ::testing::TestWithParam<Hex8Formulation> {};

TEST_P(Hex8Formulations, StiffnessIsSymmetric) {
  const Hex8Matrix k = hex8_stiffness(distorted_brick(1), kMaterial.elasticity_matrix(), GetParam());
  EXPECT_LE((k - k.transpose()).cwiseAbs().maxCoeff(), 1e-13 * k.cwiseAbs().maxCoeff());
}

TEST_P(Hex8Formulations, SixRigidBodyModesAreInTheNullSpace) {
  const Hex8Coordinates x = distorted_brick(2);
  const Hex8Matrix k = hex8_stiffness(x, kMaterial.elasticity_matrix(), GetParam());
  const double scale = k.cwiseAbs().maxCoeff();
  for (int m = 0; m < 6; ++m) {
    Hex8Vector u;
    for (int i = 0; i < 8; ++i)
      u.segment<3>(3 * i) = m < 3 ? Vec3(Vec3::Unit(m)) : Vec3(Vec3::Unit(m - 3).cross(x.col(i)));
    EXPECT_LE((k * u).cwiseAbs().maxCoeff(), 1e-12 * scale * u.cwiseAbs().maxCoeff()) << "mode " << m;
  }
}

TEST_P(Hex8Formulations, ExactlySixZeroEigenvalues) {
  const Hex8Matrix k = hex8_stiffness(distorted_brick(4), kMaterial.elasticity_matrix(), GetParam());
  Eigen::SelfAdjointEigenSolver<Hex8Matrix> es(k);
  const auto& ev = es.eigenvalues();  // ascending
  const double lmax = ev(23);
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(ev(i)), 1e-11 * lmax) << i;
  // No spurious (hourglass) mode: the seventh eigenvalue is a genuine deformation mode.
  EXPECT_GT(ev(6), 1e-3 * lmax);
}

TEST_P(Hex8Formulations, RejectsAnInvertedElement) {
  Hex8Coordinates x = distorted_brick(6);
  x.col(0).swap(x.col(1));
  x.col(3).swap(x.col(2));
  x.col(4).swap(x.col(5));
  x.col(7).swap(x.col(6));  // mirror: det J < 0 everywhere
  EXPECT_THROW(hex8_stiffness(x, kMaterial.elasticity_matrix(), GetParam()), fedem::InputError);
}

INSTANTIATE_TEST_SUITE_P(Both, Hex8Formulations,
                         ::testing::Values(Hex8Formulation::kStandard, Hex8Formulation::kIncompatibleModes));

TEST(Hex8Element, IncompatibleModesAreStifferNowhereAndSofterInBending) {
  // Condensation only removes stiffness: uᵀ K_im u ≤ uᵀ K_std u for every u. Check in bending.
  Hex8Coordinates x;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c = hex8_corner(i);
    x.col(i) = Vec3(5.0 * c.x(), c.y(), 0.5 * c.z());
  }
  const Mat6& d = kMaterial.elasticity_matrix();
  Hex8Vector u = Hex8Vector::Zero();
  for (int i = 0; i < 8; ++i) u(3 * i) = x(0, i) * x(2, i);  // u_x = x z: pure bending about y
  const double e_std = u.dot(hex8_stiffness(x, d) * u);
  const double e_im = u.dot(hex8_stiffness(x, d, Hex8Formulation::kIncompatibleModes) * u);
  EXPECT_LT(e_im, 0.5 * e_std);  // parasitic shear dominates the plain element at aspect 5
}

TEST(Hex8Element, LumpedMassOfAParallelepipedIsRhoVOverEight) {
  const Vec3 a(0.3, 0.0, 0.0), b(0.05, 0.2, 0.0), c(0.02, 0.03, 0.01), o(1.0, 2.0, 3.0);
  Hex8Coordinates x;
  for (int i = 0; i < 8; ++i) {
    const Vec3 s = 0.5 * (hex8_corner(i) + Vec3::Ones());  // 0 or 1 per direction
    x.col(i) = o + s.x() * a + s.y() * b + s.z() * c;
  }
  const double rho = 946.0, volume = a.dot(b.cross(c));  // independent: triple product
  const Hex8ShapeValues m = hex8_lumped_mass(x, rho);
  EXPECT_NEAR(m.sum(), rho * volume, 1e-13 * rho * volume);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(m(i), rho * volume / 8.0, 1e-13 * rho * volume);
  EXPECT_NEAR(hex8_volume(x), volume, 1e-15);
}

TEST(Hex8Element, LumpedMassOfADistortedBrickSumsToRhoV) {
  const Hex8Coordinates x = distorted_brick(8);
  const Hex8ShapeValues m = hex8_lumped_mass(x, 1000.0);
  EXPECT_NEAR(m.sum(), 1000.0 * hex8_volume(x), 1e-12 * m.sum());
  EXPECT_GT(m.minCoeff(), 0.0);
}

TEST(Hex8Element, GaussStressOfALinearFieldIsDEpsilon) {
  const Hex8Coordinates x = distorted_brick(10);
  Mat3 a;
  a << 1e-3, 2e-4, 0, 0, -2e-3, 1e-4, 0, 3e-4, 4e-4;
  Hex8Vector u;
  for (int i = 0; i < 8; ++i) u.segment<3>(3 * i) = a * x.col(i);
  const Voigt6 strain =
      (Voigt6() << a(0, 0), a(1, 1), a(2, 2), a(0, 1) + a(1, 0), a(1, 2) + a(2, 1), a(2, 0) + a(0, 2)).finished();
  const Voigt6 expected = kMaterial.elasticity_matrix() * strain;
  for (auto f : {Hex8Formulation::kStandard, Hex8Formulation::kIncompatibleModes}) {
    const Hex8GaussStress s = hex8_gauss_stress(x, kMaterial.elasticity_matrix(), u, f);
    for (int g = 0; g < 8; ++g)
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(s(k, g), expected(k), 1e-9 * expected.cwiseAbs().maxCoeff());
  }
}
