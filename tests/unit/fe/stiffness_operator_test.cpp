#include "fedem/fe/stiffness_operator.hpp"

#include <gtest/gtest.h>

#include <random>

#include "fedem/fe/box_mesh.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

/// A 4 × 3 × 2 box with interior nodes shaken, so elements differ (no sharing possible).
Mesh distorted_box() {
  Mesh m = make_box_mesh(4, 3, 2, Vec3(0.4, 0.3, 0.1));
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> shake(-0.01, 0.01);
  for (auto& x : m.nodes) x += Vec3(shake(rng), shake(rng), 0.2 * shake(rng));
  return m;
}

Eigen::VectorXd random_vector(Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  Eigen::VectorXd v(n);
  for (Index i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

const ElasticMaterial kMaterial(2.8e9, 0.3);

}  // namespace

TEST(StiffnessOperator, BothProductsEqualTheIndependentAssembly) {
  const Mesh m = distorted_box();
  const SparseMatrix k = assemble_stiffness(m, kMaterial);
  const Eigen::VectorXd u = random_vector(3 * m.node_count(), 1);
  const Eigen::VectorXd expected = k * u;  // Eigen's own sparse product as the reference
  for (auto product : {StiffnessProduct::kAssembledSparse, StiffnessProduct::kElementByElement}) {
    StiffnessOperator op(m, kMaterial, Hex8Formulation::kStandard, product, false);
    Eigen::VectorXd f;
    op.apply(u, f);
    EXPECT_LE((f - expected).norm(), 1e-13 * expected.norm());
  }
}

TEST(StiffnessOperator, AssembledMatrixIsSymmetricWithRigidNullSpace) {
  const Mesh m = distorted_box();
  const SparseMatrix k = assemble_stiffness(m, kMaterial, Hex8Formulation::kIncompatibleModes);
  const SparseMatrix kt = k.transpose();
  EXPECT_LE((k - kt).norm(), 1e-13 * k.norm());
  for (int mode = 0; mode < 6; ++mode) {
    Eigen::VectorXd r(3 * m.node_count());
    for (Index n = 0; n < m.node_count(); ++n)
      r.segment<3>(3 * n) =
          mode < 3 ? Vec3(Vec3::Unit(mode)) : Vec3(Vec3::Unit(mode - 3).cross(m.nodes[static_cast<std::size_t>(n)]));
    EXPECT_LE((k * r).norm(), 1e-12 * k.norm() * r.norm()) << mode;
  }
}

TEST(StiffnessOperator, SharingIdenticalElementsKeepsTheProduct) {
  const Mesh m = make_box_mesh(6, 4, 2, Vec3(0.6, 0.4, 0.002), Vec3(0.31, -0.17, 0.05));
  StiffnessOperator shared(m, kMaterial, Hex8Formulation::kStandard, StiffnessProduct::kElementByElement, true);
  StiffnessOperator own(m, kMaterial, Hex8Formulation::kStandard, StiffnessProduct::kElementByElement, false);
  EXPECT_EQ(own.distinct_element_matrices(), m.element_count());
  EXPECT_LT(shared.distinct_element_matrices(), 4);  // translated copies of one brick (round-off may split a bin)
  const Eigen::VectorXd u = random_vector(3 * m.node_count(), 2);
  Eigen::VectorXd a, b;
  shared.apply(u, a);
  own.apply(u, b);
  // Shared matrices come from a copy whose coordinates differ by round-off (~1e-16 m).
  EXPECT_LE((a - b).norm(), 1e-9 * b.norm());
}

TEST(StiffnessOperator, AbsoluteRowSumsBoundTheDiagonal) {
  const Mesh m = distorted_box();
  StiffnessOperator op(m, kMaterial, Hex8Formulation::kStandard, StiffnessProduct::kAssembledSparse, false);
  const Eigen::VectorXd s = op.absolute_row_sums();
  const SparseMatrix& k = op.matrix();
  for (Index i = 0; i < op.dof_count(); ++i) {
    EXPECT_GE(s(i), k.coeff(i, i));
    EXPECT_GT(k.coeff(i, i), 0.0);
  }
}
