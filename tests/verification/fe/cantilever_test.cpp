/// A thin cantilever with a tip load against Euler-Bernoulli, δ = P L³ / (3 E I): the plain
/// hex8 locks (far too stiff) with one element through the thickness; the incompatible-mode
/// element comes within 3 %. Solved directly (sparse Cholesky) so only the element is tested.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fedem/fe/box_mesh.hpp"
#include "fedem/fe/stiffness_operator.hpp"
#include "verification/fe/direct_solve.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

constexpr double kLength = 0.1, kWidth = 0.01, kThickness = 1.0e-3;  // L/h = 100, a geogrid rib
constexpr double kE = 2.8e9, kLoad = 0.05;                           // [Pa], total tip load [N]

/// Mean tip deflection (−z) of the beam with 25 × 2 × 1 elements (element aspect 4 : 5 : 1).
double tip_deflection(Hex8Formulation f) {
  const Mesh m = make_box_mesh(25, 2, 1, Vec3(kLength, kWidth, kThickness));
  // ν = 0 so that the clamped face adds no Poisson constraint absent from beam theory.
  const SparseMatrix k = assemble_stiffness(m, ElasticMaterial(kE, 0.0), f);
  const Index ndof = 3 * m.node_count();
  std::vector<bool> fixed(static_cast<std::size_t>(ndof), false);
  for (Index n : m.node_sets.at("x_min"))
    for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * n + c)] = true;
  Eigen::VectorXd load = Eigen::VectorXd::Zero(ndof);
  const auto& tip = m.node_sets.at("x_max");
  for (Index n : tip) load(3 * n + 2) = -kLoad / static_cast<double>(tip.size());
  const Eigen::VectorXd u = fedem::fe::testing::direct_solve(k, load, fixed, Eigen::VectorXd::Zero(ndof));
  double w = 0.0;
  for (Index n : tip) w -= u(3 * n + 2);
  return w / static_cast<double>(tip.size());
}

double euler_bernoulli() {
  const double i = kWidth * std::pow(kThickness, 3) / 12.0;
  return kLoad * std::pow(kLength, 3) / (3.0 * kE * i);
}

}  // namespace

TEST(Cantilever, PlainHex8LocksInThinBending) {
  const double ratio = tip_deflection(Hex8Formulation::kStandard) / euler_bernoulli();
  RecordProperty("deflection_ratio", std::to_string(ratio));
  // Parasitic shear of the fully integrated brick: with element aspect 4 it carries a small
  // fraction of the beam deflection. This is the locking the enhanced element exists for.
  EXPECT_LT(ratio, 0.5);
  EXPECT_GT(ratio, 0.0);
}

TEST(Cantilever, IncompatibleModesMatchEulerBernoulliWithinThreePercent) {
  const double ratio = tip_deflection(Hex8Formulation::kIncompatibleModes) / euler_bernoulli();
  RecordProperty("deflection_ratio", std::to_string(ratio));
  EXPECT_NEAR(ratio, 1.0, 0.03);
}
