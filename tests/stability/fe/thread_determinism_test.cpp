/// FE results are bitwise identical for 1 and 2 threads: the same relaxation run twice with
/// different thread counts gives the same bits in displacements, velocities and reactions, for
/// both stiffness products and both mass kinds. The mesh is large enough (≈ 7,000 nodes,
/// ≈ 21,000 dofs) that every parallel loop and the blocked reductions really split.
#include <gtest/gtest.h>

#include <cstring>

#include "fedem/core/parallel.hpp"
#include "fedem/fe/geogrid.hpp"
#include "fedem/fe/relaxation_solver.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

struct Snapshot {
  Eigen::VectorXd u, v, r;
  std::vector<Hex8GaussStress> stress;
};

Snapshot run(int threads, StiffnessProduct product, MassKind mass) {
  fedem::set_thread_count(threads);
  GeogridParams p = pullout_ss1_geogrid();
  p.elements_along = 8;  // ≈ 2,700 elements
  RelaxationSettings s;
  s.product = product;
  s.mass = mass;
  RelaxationSolver solver(make_geogrid(p), ElasticMaterial(2.8e9, 0.3, 946.0), s);
  solver.constrain("far_end");
  const Index clamp = solver.constrain("clamp");
  solver.move_constraint(clamp, Vec3(2.5e-3, 0, 0), 2.5e-3 / (30.0 * solver.time_step()));
  for (int k = 0; k < 60; ++k) solver.step();
  return {solver.displacements(), solver.velocities(), solver.reactions(), solver.gauss_stresses()};
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

class ThreadDeterminism : public ::testing::TestWithParam<std::tuple<StiffnessProduct, MassKind>> {};

TEST_P(ThreadDeterminism, OneAndTwoThreadsGiveIdenticalBits) {
  const auto [product, mass] = GetParam();
  const int saved = fedem::thread_count();
  const Snapshot one = run(1, product, mass);
  const Snapshot two = run(2, product, mass);
  fedem::set_thread_count(saved);
  ASSERT_GT(one.u.size(), 16384);  // above every serial threshold of src/fe
  EXPECT_GT(one.u.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(same_bits(one.u, two.u));
  EXPECT_TRUE(same_bits(one.v, two.v));
  EXPECT_TRUE(same_bits(one.r, two.r));
  ASSERT_EQ(one.stress.size(), two.stress.size());
  for (std::size_t e = 0; e < one.stress.size(); ++e)
    ASSERT_EQ(std::memcmp(one.stress[e].data(), two.stress[e].data(), sizeof(double) * 48), 0) << e;
}

INSTANTIATE_TEST_SUITE_P(ProductsAndMasses, ThreadDeterminism,
                         ::testing::Combine(::testing::Values(StiffnessProduct::kAssembledSparse,
                                                              StiffnessProduct::kElementByElement),
                                            ::testing::Values(MassKind::kPhysical, MassKind::kFictitious)));
