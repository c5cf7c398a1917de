/// The corotational hex8 (fedem/fe/corotation.hpp) against exact properties: the polar rotation
/// of R U is R; rigid motions of any size give no force; forces are objective (rotating a
/// deformed state rotates its forces); the small-displacement limit is K u to second order; the
/// rotation-invariant row bounds bound the spectrum of every rotated assembly.
#include "fedem/fe/corotation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "fedem/core/error.hpp"
#include "fedem/fe/box_mesh.hpp"
#include "fedem/fe/stiffness_operator.hpp"

using fedem::Index;
using fedem::Mat3;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

const ElasticMaterial kMaterial(2.8e9, 0.3);

/// A 4 × 2 × 2 box with its nodes shaken, so that every element differs.
Mesh distorted_box() {
  Mesh m = make_box_mesh(4, 2, 2, Vec3(0.4, 0.1, 0.05));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> shake(-0.008, 0.008);
  for (auto& x : m.nodes) x += Vec3(shake(rng), shake(rng), 0.3 * shake(rng));
  return m;
}

Eigen::VectorXd random_field(Index ndof, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Eigen::VectorXd v(ndof);
  for (Index i = 0; i < ndof; ++i) v(i) = u(rng);
  return v;
}

/// Displacements that take every node X to Q X + t.
Eigen::VectorXd rigid_motion(const Mesh& m, const Mat3& q, const Vec3& t) {
  Eigen::VectorXd u(3 * m.node_count());
  for (Index n = 0; n < m.node_count(); ++n) {
    const Vec3& x = m.nodes[static_cast<std::size_t>(n)];
    u.segment<3>(3 * n) = q * x + t - x;
  }
  return u;
}

/// Displacements that take the deformed positions X + u to Q (X + u) + t.
Eigen::VectorXd rotated_state(const Mesh& m, const Eigen::VectorXd& u, const Mat3& q, const Vec3& t) {
  Eigen::VectorXd r(u.size());
  for (Index n = 0; n < m.node_count(); ++n) {
    const Vec3& x = m.nodes[static_cast<std::size_t>(n)];
    r.segment<3>(3 * n) = q * (x + u.segment<3>(3 * n)) + t - x;
  }
  return r;
}

Mat3 rotation(double angle, const Vec3& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

StiffnessOperator corotational(const Mesh& m, bool share = false) {
  return StiffnessOperator(m, kMaterial, Hex8Formulation::kIncompatibleModes, StiffnessProduct::kElementByElement,
                           share, Kinematics::kCorotational);
}

}  // namespace

TEST(PolarRotation, RecoversTheRotationOfAStretchedRotation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Mat3 r = rotation(3.0 * unit(rng), Vec3(unit(rng), unit(rng), unit(rng)));
    Mat3 a = Mat3::Identity() + 0.3 * Mat3::NullaryExpr([&] { return unit(rng); });
    const Mat3 u = 0.5 * (a * a.transpose() + Mat3::Identity());  // symmetric positive definite
    EXPECT_LT((polar_rotation(r * u) - r).cwiseAbs().maxCoeff(), 1e-12) << "sample " << k;
  }
}

TEST(PolarRotation, AnInvertedGradientHasNoRotation) {
  EXPECT_FALSE(polar_rotation(Vec3(1.0, 1.0, -0.5).asDiagonal()).allFinite());
  EXPECT_FALSE(polar_rotation(Mat3::Zero()).allFinite());
}

TEST(Corotation, RigidMotionsOfAnySizeGiveNoForce) {
  const Mesh m = distorted_box();
  StiffnessOperator op = corotational(m);
  StiffnessOperator linear(m, kMaterial, Hex8Formulation::kIncompatibleModes, StiffnessProduct::kElementByElement, false);
  // The force scale: the largest nodal force of a uniform stretch by a strain of 1e-6.
  Eigen::VectorXd stretch(3 * m.node_count()), f_stretch;
  for (Index n = 0; n < m.node_count(); ++n)
    stretch.segment<3>(3 * n) = 1e-6 * Vec3(m.nodes[static_cast<std::size_t>(n)].x(), 0.0, 0.0);
  linear.apply(stretch, f_stretch);
  const double scale = f_stretch.cwiseAbs().maxCoeff();
  for (const double angle : {1e-3, 0.3, 1.5707963267948966, 3.0}) {
    const Eigen::VectorXd u = rigid_motion(m, rotation(angle, Vec3(1.0, 2.0, -0.5)), Vec3(0.3, -1.0, 2.0));
    Eigen::VectorXd f, f_linear;
    op.internal_force(u, f);
    linear.internal_force(u, f_linear);
    // Below the force of a strain of 1e-9 (round-off of metre-sized displacements), where the
    // small-strain element takes the rotation for a strain of order angle²/2.
    EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-3 * scale) << "rotation " << angle << " rad";
    EXPECT_GT(f_linear.cwiseAbs().maxCoeff(), 0.1 * angle * angle / 2.0 / 1e-6 * scale) << "rotation " << angle;
  }
}

TEST(Corotation, ForcesAreObjective) {
  // f(Q(X + u) + t − X) = Q f(u) node by node, for a deformation with strains of ~1 %.
  const Mesh m = distorted_box();
  StiffnessOperator op = corotational(m);
  const Eigen::VectorXd u = random_field(3 * m.node_count(), 5e-4, 11);
  const Mat3 q = rotation(2.2, Vec3(-1.0, 0.4, 0.7));
  Eigen::VectorXd f, fq;
  op.internal_force(u, f);
  op.internal_force(rotated_state(m, u, q, Vec3(1.0, 0.0, -3.0)), fq);
  double worst = 0.0;
  for (Index n = 0; n < m.node_count(); ++n)
    worst = std::max(worst, (fq.segment<3>(3 * n) - q * f.segment<3>(3 * n)).norm());
  EXPECT_LT(worst, 1e-9 * f.cwiseAbs().maxCoeff());
}

TEST(Corotation, SmallDisplacementsGiveTheLinearForceToSecondOrder) {
  const Mesh m = distorted_box();
  StiffnessOperator op = corotational(m);
  const Eigen::VectorXd shape = random_field(3 * m.node_count(), 1.0, 5);
  double previous = 0.0;
  for (const double amplitude : {1e-5, 5e-6, 2.5e-6}) {
    const Eigen::VectorXd u = amplitude * shape;
    Eigen::VectorXd f, ku;
    op.internal_force(u, f);
    op.apply(u, ku);
    const double error = (f - ku).norm();
    EXPECT_LT(error, 1e-3 * ku.norm()) << amplitude;
    // The difference is O(|u|²): halving u quarters it.
    if (previous > 0.0) {
      EXPECT_NEAR(previous / error, 4.0, 0.2) << amplitude;
    }
    previous = error;
  }
}

TEST(Corotation, SharedElementMatricesGiveTheSameForces) {
  const Mesh m = make_box_mesh(6, 2, 1, Vec3(0.3, 0.02, 0.002));  // all elements alike
  StiffnessOperator shared = corotational(m, true), own = corotational(m, false);
  EXPECT_EQ(shared.distinct_element_matrices(), 1);
  const Eigen::VectorXd u = rotated_state(m, random_field(3 * m.node_count(), 2e-5, 9),
                                          rotation(0.8, Vec3(0.0, 1.0, 0.2)), Vec3::Zero());
  Eigen::VectorXd a, b;
  shared.internal_force(u, a);
  own.internal_force(u, b);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12 * b.cwiseAbs().maxCoeff());
}

TEST(Corotation, StressOfARotatedStretchedBarIsTheRotatedUniaxialStress) {
  // One brick stretched by ε along x (ν = 0: σ' = E ε e_x e_x), then turned 90° about z.
  const double e = 1.0e9, strain = 2.0e-3;
  const Mesh m = make_box_mesh(1, 1, 1, Vec3(0.02, 0.004, 0.001));
  Eigen::VectorXd stretch = Eigen::VectorXd::Zero(3 * m.node_count());
  for (Index n = 0; n < m.node_count(); ++n) stretch(3 * n) = strain * m.nodes[static_cast<std::size_t>(n)].x();
  const Eigen::VectorXd u = rotated_state(m, stretch, rotation(1.5707963267948966, Vec3::UnitZ()), Vec3::Zero());
  Hex8Coordinates x;
  Hex8Vector ue;
  for (int a = 0; a < 8; ++a) {
    const Index n = m.elements[0][static_cast<std::size_t>(a)];
    x.col(a) = m.nodes[static_cast<std::size_t>(n)];
    ue.segment<3>(3 * a) = u.segment<3>(3 * n);
  }
  const ElasticMaterial material(e, 0.0);
  const Hex8GaussStress s = hex8_gauss_stress(x, material.elasticity_matrix(), ue, Hex8Formulation::kStandard,
                                              Kinematics::kCorotational);
  for (int g = 0; g < 8; ++g) {
    EXPECT_NEAR(s(1, g), e * strain, 1e-9 * e * strain);  // σ_yy: the bar now lies along y
    for (int c : {0, 2, 3, 4, 5}) EXPECT_NEAR(s(c, g), 0.0, 1e-9 * e * strain) << "component " << c;
  }
  // The small-strain stress of the same displacements is the rotation's spurious strain.
  const Hex8GaussStress small = hex8_gauss_stress(x, material.elasticity_matrix(), ue, Hex8Formulation::kStandard);
  EXPECT_GT(std::abs(small(0, 0)), 100.0 * e * strain);
}

TEST(Corotation, RotationInvariantBoundsBoundEveryRotatedAssembly) {
  const Mesh m = make_box_mesh(3, 1, 1, Vec3(0.06, 0.004, 0.001));
  const StiffnessOperator op = corotational(m);
  const Eigen::VectorXd bound = op.rotation_invariant_row_bounds();
  const Index ndof = 3 * m.node_count();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int sample = 0; sample < 20; ++sample) {
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(ndof, ndof);
    for (Index e = 0; e < m.element_count(); ++e) {
      Hex8Coordinates x;
      const Hex8& c = m.elements[static_cast<std::size_t>(e)];
      for (int a = 0; a < 8; ++a) x.col(a) = m.nodes[static_cast<std::size_t>(c[static_cast<std::size_t>(a)])];
      Hex8Matrix q = Hex8Matrix::Zero();
      const Mat3 r = rotation(3.0 * unit(rng), Vec3(unit(rng), unit(rng), unit(rng)));
      for (int a = 0; a < 8; ++a) q.block<3, 3>(3 * a, 3 * a) = r;
      const Hex8Matrix ke = q * hex8_stiffness(x, kMaterial.elasticity_matrix(), Hex8Formulation::kIncompatibleModes) *
                            q.transpose();
      for (int a = 0; a < 8; ++a)
        for (int b = 0; b < 8; ++b)
          k.block<3, 3>(3 * c[static_cast<std::size_t>(a)], 3 * c[static_cast<std::size_t>(b)]) +=
              ke.block<3, 3>(3 * a, 3 * b);
    }
    const double lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k).eigenvalues().maxCoeff();
    EXPECT_LE(lambda, bound.maxCoeff()) << "sample " << sample;
  }
}

TEST(Corotation, NeedsTheElementByElementProduct) {
  const Mesh m = make_box_mesh(2, 1, 1, Vec3(0.02, 0.01, 0.01));
  EXPECT_THROW(StiffnessOperator(m, kMaterial, Hex8Formulation::kStandard, StiffnessProduct::kAssembledSparse, true,
                                 Kinematics::kCorotational),
               fedem::InputError);
}

TEST(Corotation, AnInvertedElementStopsWithItsId) {
  const Mesh m = make_box_mesh(2, 1, 1, Vec3(0.02, 0.01, 0.01));
  StiffnessOperator op = corotational(m);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(3 * m.node_count());
  for (Index n = 0; n < m.node_count(); ++n)  // fold element 1 (x in [0.01, 0.02]) through itself
    if (m.nodes[static_cast<std::size_t>(n)].x() > 0.015) u(3 * n) = -0.02;
  Eigen::VectorXd f;
  try {
    op.internal_force(u, f);
    FAIL() << "no error for an inverted element";
  } catch (const fedem::InstabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("element 1 is inverted"), std::string::npos) << e.what();
  }
}
