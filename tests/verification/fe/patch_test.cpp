/// The hex8 patch test: on a distorted mesh whose boundary nodes carry a linear displacement
/// field, the interior nodes must reproduce that field and every Gauss point the constant
/// stress D ε, to round-off, for both element formulations.
#include <gtest/gtest.h>

#include <random>

#include "fedem/fe/box_mesh.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "fedem/fe/stiffness_operator.hpp"
#include "verification/fe/direct_solve.hpp"

using fedem::Index;
using fedem::Mat3;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

/// 3 × 3 × 3 bricks of a 1 × 0.8 × 0.6 m box, every node shaken by up to 12 % of an edge.
Mesh distorted_patch() {
  Mesh m = make_box_mesh(3, 3, 3, Vec3(1.0, 0.8, 0.6));
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> shake(-0.024, 0.024);
  for (auto& x : m.nodes) x += Vec3(shake(rng), shake(rng), shake(rng));
  m.validate();
  return m;
}

bool on_boundary(Index n) {
  const int i = n % 4, j = (n / 4) % 4, k = n / 16;  // node id layout of make_box_mesh(3, 3, 3)
  return i == 0 || i == 3 || j == 0 || j == 3 || k == 0 || k == 3;
}

const Mat3 kGradient = (Mat3() << 1e-3, 4e-4, -2e-4, -3e-4, 2e-3, 5e-4, 6e-4, -1e-4, -1.5e-3).finished();
const Vec3 kTranslation(1e-4, -2e-4, 3e-4);

}  // namespace

class PatchTest : public ::testing::TestWithParam<Hex8Formulation> {};

TEST_P(PatchTest, LinearFieldIsReproducedExactly) {
  const Mesh m = distorted_patch();
  const ElasticMaterial material(2.8e9, 0.3);
  const SparseMatrix k = assemble_stiffness(m, material, GetParam());
  const Index ndof = 3 * m.node_count();
  std::vector<bool> fixed(static_cast<std::size_t>(ndof), false);
  Eigen::VectorXd exact(ndof), prescribed = Eigen::VectorXd::Zero(ndof);
  int interior = 0;
  for (Index n = 0; n < m.node_count(); ++n) {
    const Vec3 u = kTranslation + kGradient * m.nodes[static_cast<std::size_t>(n)];
    exact.segment<3>(3 * n) = u;
    if (on_boundary(n)) {
      prescribed.segment<3>(3 * n) = u;
      for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * n + c)] = true;
    } else {
      ++interior;
    }
  }
  ASSERT_EQ(interior, 8);
  const Eigen::VectorXd u = fedem::fe::testing::direct_solve(k, Eigen::VectorXd::Zero(ndof), fixed, prescribed);
  // Round-off of a factorisation with condition ~1e3: 1e-12 of the field's magnitude.
  EXPECT_LE((u - exact).cwiseAbs().maxCoeff(), 1e-12 * exact.cwiseAbs().maxCoeff());

  // Every Gauss point carries σ = D ε of the imposed gradient.
  const Mat3 sym = 0.5 * (kGradient + kGradient.transpose());
  Voigt6 strain;
  strain << sym(0, 0), sym(1, 1), sym(2, 2), 2 * sym(0, 1), 2 * sym(1, 2), 2 * sym(2, 0);
  const Voigt6 sigma = material.elasticity_matrix() * strain;
  for (Index e = 0; e < m.element_count(); ++e) {
    Hex8Vector ue;
    for (int a = 0; a < 8; ++a)
      ue.segment<3>(3 * a) = u.segment<3>(3 * m.elements[static_cast<std::size_t>(e)][static_cast<std::size_t>(a)]);
    const Hex8GaussStress s =
        hex8_gauss_stress(element_coordinates(m, e), material.elasticity_matrix(), ue, GetParam());
    for (int g = 0; g < 8; ++g) EXPECT_LE((s.col(g) - sigma).cwiseAbs().maxCoeff(), 1e-9 * sigma.cwiseAbs().maxCoeff());
  }
}

TEST_P(PatchTest, InternalForcesOfTheLinearFieldVanishAtInteriorNodes) {
  // The same statement through the solver's own operator: K u_exact has zero interior rows.
  const Mesh m = distorted_patch();
  const ElasticMaterial material(2.8e9, 0.3);
  for (auto product : {StiffnessProduct::kAssembledSparse, StiffnessProduct::kElementByElement}) {
    StiffnessOperator op(m, material, GetParam(), product);
    Eigen::VectorXd u(op.dof_count()), f;
    for (Index n = 0; n < m.node_count(); ++n)
      u.segment<3>(3 * n) = kTranslation + kGradient * m.nodes[static_cast<std::size_t>(n)];
    op.apply(u, f);
    const double scale = f.cwiseAbs().maxCoeff();
    for (Index n = 0; n < m.node_count(); ++n)
      if (!on_boundary(n)) {
        EXPECT_LE(f.segment<3>(3 * n).cwiseAbs().maxCoeff(), 1e-12 * scale) << n;
      }
  }
}

INSTANTIATE_TEST_SUITE_P(Both, PatchTest,
                         ::testing::Values(Hex8Formulation::kStandard, Hex8Formulation::kIncompatibleModes));
