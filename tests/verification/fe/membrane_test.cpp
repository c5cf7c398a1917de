/// A thin strip clamped at both ends under a central point load, large deflection: with the
/// corotational element it carries the load as a membrane, each half a straight chord of length
/// L / cos θ under tension T = E A (1 / cos θ − 1), P = 2 T sin θ, δ = L tan θ; the horizontal
/// support reaction is T cos θ. The strip's bending stiffens it in boundary layers of length
/// √(E I / T) at the clamps and the load (2 mm for t = 1 mm), so the deflection approaches the
/// membrane's as the thickness t → 0, the gap about proportional to t. The small-strain element carries the same load by bending alone, a deflection
/// fifty times the membrane's (solved directly), the error the corotational option removes
/// from a geogrid sagging under a footing. Relaxed by the dynamic relaxation solver.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fedem/fe/box_mesh.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "verification/fe/direct_solve.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::fe;

namespace {

constexpr double kSpan = 0.2, kWidth = 4e-3, kThickness = 1e-3;  // a geogrid rib between clamps [m]
constexpr double kE = 1.0e9, kLoad = 32.0;                       // [Pa], total central load [N]
constexpr int kElementsAlong = 40;

/// θ of the membrane solution: P = 2 E A (1/cos θ − 1) sin θ, by bisection on (0, π/2).
double membrane_angle(double thickness = kThickness) {
  const double ea = kE * kWidth * thickness;
  double lo = 0.0, hi = 1.5;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (2.0 * ea * (1.0 / std::cos(mid) - 1.0) * std::sin(mid) < kLoad ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<Index> centre_nodes(const Mesh& m) {
  std::vector<Index> c;
  for (Index n = 0; n < m.node_count(); ++n)
    if (std::abs(m.nodes[static_cast<std::size_t>(n)].x() - 0.5 * kSpan) < 1e-9) c.push_back(n);
  return c;
}

Mesh strip(double thickness = kThickness) {
  return make_box_mesh(kElementsAlong, 1, 1, Vec3(kSpan, kWidth, thickness));
}

struct StripResult {
  double deflection_ratio;  ///< relaxed central deflection / the membrane's δ
  double reaction_ratio;    ///< horizontal reaction at a clamp / T cos θ
  double vertical_share;    ///< vertical reaction at a clamp / P
};

StripResult corotational_strip(double thickness) {
  RelaxationSettings s;
  s.element = Hex8Formulation::kIncompatibleModes;
  s.kinematics = Kinematics::kCorotational;
  RelaxationSolver solver(strip(thickness), ElasticMaterial(kE, 0.0), s);  // ν = 0: A stays b t
  const Index left = solver.constrain("x_min");
  solver.constrain("x_max");
  const std::vector<Index> centre = centre_nodes(solver.mesh());
  EXPECT_EQ(centre.size(), 4u);
  for (Index n : centre) solver.set_nodal_load(n, Vec3(0.0, 0.0, -kLoad / 4.0));
  const RelaxationResult r = solver.run_to_convergence(1e-9, 4000000);
  EXPECT_TRUE(r.converged) << "residual " << r.residual_ratio << " after " << r.steps << " steps";
  double deflection = 0.0;
  for (Index n : centre) deflection -= solver.displacement(n).z() / static_cast<double>(centre.size());
  const double theta = membrane_angle(thickness);
  const double tension = kE * kWidth * thickness * (1.0 / std::cos(theta) - 1.0);
  const Vec3 reaction = solver.reaction(left);  // the strip pulls the left clamp towards +x
  return {deflection / (0.5 * kSpan * std::tan(theta)), -reaction.x() / (tension * std::cos(theta)),
          reaction.z() / kLoad};
}

}  // namespace

TEST(Membrane, CorotationalStripConvergesToTheMembraneAsItThins) {
  double previous_gap = 0.0;
  for (const double t : {2e-3, 1e-3, 0.5e-3}) {
    const StripResult r = corotational_strip(t);
    RecordProperty("deflection_ratio_t" + std::to_string(static_cast<int>(t * 1e4)), std::to_string(r.deflection_ratio));
    const double gap = 1.0 - r.deflection_ratio;
    EXPECT_GT(gap, 0.0) << "t = " << t << ": bending can only stiffen the membrane";
    EXPECT_NEAR(r.reaction_ratio, 1.0, 2.0 * gap + 0.01) << "t = " << t;
    EXPECT_NEAR(r.vertical_share, 0.5, 1e-6) << "t = " << t;  // each clamp carries half the load
    // Measured gaps 5.2, 2.1, 0.96 %: halving t halves the gap (boundary layers ∝ t).
    if (previous_gap > 0.0) {
      EXPECT_GT(previous_gap / gap, 1.8) << "t = " << t;
    }
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 0.015);  // t = 0.5 mm: within 1.5 % of the membrane
}

TEST(Membrane, SmallStrainStripCarriesTheLoadByBendingAlone) {
  const Mesh m = strip();
  const SparseMatrix k = assemble_stiffness(m, ElasticMaterial(kE, 0.0), Hex8Formulation::kIncompatibleModes);
  const Index ndof = 3 * m.node_count();
  std::vector<bool> fixed(static_cast<std::size_t>(ndof), false);
  for (const char* set : {"x_min", "x_max"})
    for (Index n : m.node_sets.at(set))
      for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * n + c)] = true;
  Eigen::VectorXd load = Eigen::VectorXd::Zero(ndof);
  const std::vector<Index> centre = centre_nodes(m);
  for (Index n : centre) load(3 * n + 2) = -kLoad / 4.0;
  const Eigen::VectorXd u = fedem::fe::testing::direct_solve(k, load, fixed, Eigen::VectorXd::Zero(ndof));
  double deflection = 0.0;
  for (Index n : centre) deflection -= u(3 * n + 2) / 4.0;
  // Clamped-clamped beam, central load: P S³ / (192 E I), S the span.
  const double i = kWidth * std::pow(kThickness, 3) / 12.0;
  EXPECT_NEAR(deflection, kLoad * std::pow(kSpan, 3) / (192.0 * kE * i), 0.05 * deflection);
  EXPECT_GT(deflection, 50.0 * 0.5 * kSpan * std::tan(membrane_angle()));
}
