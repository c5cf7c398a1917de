// In-air tensile index test of the paper's two geogrids (FE only, no particles): the clamp at
// x = 0 is pulled out along −x with its other components held, the far end x = length is held,
// and the secant stiffness J = (pull force / width) / strain, strain = |clamp displacement| / length,
// is compared with the product figures the paper quotes (§3.1: SS-1 285.6 kN/m at 3 %; §4.1:
// SS-0 182 kN/m at 2 %) for the paper's moduli (Tables 1-2: 2.8 GPa and 1.4 GPa, ν = 0.3).
// The linear static problem is solved directly: the assembled K of fedem/fe/stiffness_operator.hpp,
// reduced to the free dofs, factorised by Eigen's sparse LDLᵀ.
#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "fedem/core/error.hpp"
#include "fedem/fe/elastic_material.hpp"
#include "fedem/fe/geogrid.hpp"
#include "fedem/fe/hex8_element.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "fedem/fe/section_force.hpp"
#include "fedem/fe/stiffness_operator.hpp"

namespace fedem::fe {
namespace {

struct TensileResult {
  Mesh mesh;
  Eigen::VectorXd u;     ///< displacements [m], node-major
  Eigen::VectorXd f;     ///< K u [N]: the reactions at constrained dofs, ~0 at free dofs
  double clamp_force;    ///< pull force: −(x reaction summed over the clamp) [N], > 0 in tension
  double far_force;      ///< x reaction summed over the far end [N]
  double stiffness;      ///< J [N/m]
};

TensileResult pull(const GeogridParams& params, const ElasticMaterial& material, double strain,
                   Hex8Formulation formulation = Hex8Formulation::kStandard) {
  TensileResult r{make_geogrid(params), {}, {}, 0.0, 0.0, 0.0};
  const Mesh& m = r.mesh;
  const Eigen::Index n = 3 * static_cast<Eigen::Index>(m.node_count());
  const SparseMatrix k = assemble_stiffness(m, material, formulation);  // fe-core's assembled K (row-major)

  // Clamp: u = (−U, 0, 0), pulled away from the grid; far end: u = 0.
  const double clamp_u = -strain * params.length;
  std::vector<char> fixed(static_cast<std::size_t>(n), 0);
  r.u = Eigen::VectorXd::Zero(n);
  for (Index a : m.node_sets.at("clamp")) {
    for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * a + c)] = 1;
    r.u(3 * a) = clamp_u;
  }
  for (Index a : m.node_sets.at("far_end"))
    for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * a + c)] = 1;
  std::vector<Eigen::Index> free_of(static_cast<std::size_t>(n), -1);
  Eigen::Index nf = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!fixed[static_cast<std::size_t>(i)]) free_of[static_cast<std::size_t>(i)] = nf++;
  std::vector<Eigen::Triplet<double>> free_triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
  for (Eigen::Index row = 0; row < k.outerSize(); ++row)
    for (SparseMatrix::InnerIterator it(k, row); it; ++it) {
      const Eigen::Index fr = free_of[static_cast<std::size_t>(it.row())];
      const Eigen::Index fc = free_of[static_cast<std::size_t>(it.col())];
      if (fr < 0) continue;
      if (fc >= 0)
        free_triplets.emplace_back(fr, fc, it.value());
      else
        rhs(fr) -= it.value() * r.u(it.col());
    }
  Eigen::SparseMatrix<double> kff(nf, nf);
  kff.setFromTriplets(free_triplets.begin(), free_triplets.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(kff);
  EXPECT_EQ(solver.info(), Eigen::Success);
  const Eigen::VectorXd uf = solver.solve(rhs);
  for (Eigen::Index i = 0; i < n; ++i)
    if (free_of[static_cast<std::size_t>(i)] >= 0) r.u(i) = uf(free_of[static_cast<std::size_t>(i)]);
  r.f = k * r.u;
  for (Index a : m.node_sets.at("clamp")) r.clamp_force -= r.f(3 * a);
  for (Index a : m.node_sets.at("far_end")) r.far_force += r.f(3 * a);
  r.stiffness = r.clamp_force / params.width / strain;
  return r;
}

/// Largest |K u| over the free dofs relative to the clamp force: the direct solve's equilibrium.
double free_residual(const TensileResult& r) {
  std::vector<char> fixed(static_cast<std::size_t>(r.f.size()), 0);
  for (const char* set : {"clamp", "far_end"})
    for (Index a : r.mesh.node_sets.at(set))
      for (int c = 0; c < 3; ++c) fixed[static_cast<std::size_t>(3 * a + c)] = 1;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < r.f.size(); ++i)
    if (!fixed[static_cast<std::size_t>(i)]) worst = std::max(worst, std::abs(r.f(i)));
  return worst / std::abs(r.clamp_force);
}

TEST(TensileIndex, PulloutGridSS1MatchesProductStiffnessAt3Percent) {
  const GeogridParams p = pullout_ss1_geogrid();
  const ElasticMaterial material(2.8e9, 0.3);
  const TensileResult r = pull(p, material, 0.03);
  EXPECT_LT(free_residual(r), 1e-9);
  EXPECT_NEAR(r.far_force, r.clamp_force, 1e-9 * r.clamp_force);  // global equilibrium in x
  // The product figure, §3.1; 2 % is the acceptance band.
  EXPECT_NEAR(r.stiffness, 285.6e3, 0.02 * 285.6e3);
  // Transverse ribs and junctions can only add stiffness to the longitudinal ribs in series.
  EXPECT_GT(r.stiffness, tensile_stiffness_estimate(p, material.young_modulus()));
  std::printf("SS-1: J_FE = %.2f kN/m, analytic (ribs only) = %.2f kN/m, clamp force = %.2f N\n",
              r.stiffness / 1e3, tensile_stiffness_estimate(p, material.young_modulus()) / 1e3, r.clamp_force);
}

TEST(TensileIndex, FootingGridSS0MatchesProductStiffnessAt2Percent) {
  const GeogridParams p = footing_ss0_geogrid();
  const ElasticMaterial material(1.4e9, 0.3);
  const TensileResult r = pull(p, material, 0.02);
  EXPECT_LT(free_residual(r), 1e-9);
  EXPECT_NEAR(r.far_force, r.clamp_force, 1e-9 * r.clamp_force);
  EXPECT_NEAR(r.stiffness, 182.0e3, 0.02 * 182.0e3);  // §4.1 product figure, 2 % band
  EXPECT_GT(r.stiffness, tensile_stiffness_estimate(p, material.young_modulus()));
  std::printf("SS-0: J_FE = %.2f kN/m, analytic (ribs only) = %.2f kN/m, clamp force = %.2f N\n",
              r.stiffness / 1e3, tensile_stiffness_estimate(p, material.young_modulus()) / 1e3, r.clamp_force);
}

// The rib widths hold for either element: the incompatible-modes element (which a footing case
// may choose for bending) gives the product figures within the same band on the same mesh
// (measured: 283.9 and 181.1 kN/m, against 285.8 and 182.2 for the plain element).
TEST(TensileIndex, EnhancedElementGivesTheSameStiffness) {
  const TensileResult ss1 =
      pull(pullout_ss1_geogrid(), ElasticMaterial(2.8e9, 0.3), 0.03, Hex8Formulation::kIncompatibleModes);
  EXPECT_NEAR(ss1.stiffness, 285.6e3, 0.02 * 285.6e3);
  const TensileResult ss0 =
      pull(footing_ss0_geogrid(), ElasticMaterial(1.4e9, 0.3), 0.02, Hex8Formulation::kIncompatibleModes);
  EXPECT_NEAR(ss0.stiffness, 182.0e3, 0.02 * 182.0e3);
  std::printf("incompatible modes: SS-1 J_FE = %.2f kN/m, SS-0 J_FE = %.2f kN/m\n", ss1.stiffness / 1e3,
              ss0.stiffness / 1e3);
}

// fe-core's dynamic relaxation (Eq. 1) of the same test converges to the direct solve: the same
// stiffness, and the members' mean section force equals the clamp reaction / n_L. Tolerances: the
// relaxed state's free-dof residual is 1e-6 of the reaction norm, which bounds both errors well
// below 1e-4 (measured: 2e-5 on J, 1e-5 on the section force).
TEST(TensileIndex, RelaxationOfThePulloutGridReachesTheDirectSolution) {
  const GeogridParams p = pullout_ss1_geogrid();
  const ElasticMaterial material(2.8e9, 0.3);
  const double strain = 0.03;
  const TensileResult direct = pull(p, material, strain);
  RelaxationSolver solver(make_geogrid(p), material);
  const Index clamp = solver.constrain("clamp");
  solver.constrain("far_end");
  solver.move_constraint(clamp, Vec3(-strain * p.length, 0, 0), std::numeric_limits<double>::infinity());
  const RelaxationResult result = solver.run_to_convergence(1e-6, 200000);
  ASSERT_TRUE(result.converged) << "residual ratio " << result.residual_ratio << " after " << result.steps;
  const double pull_force = -solver.reaction(clamp).x();
  EXPECT_NEAR(pull_force / p.width / strain, direct.stiffness, 1e-4 * direct.stiffness);
  const SectionModel model{solver.mesh(), material};
  const SectionPlane section{Vec3(transverse_member_x(p, 5) + 0.5 * p.length / p.transverse_count, 0, 0),
                             Vec3::UnitX()};
  const double per_member = pull_force / p.longitudinal_count;
  EXPECT_NEAR(mean_longitudinal_section_force(model, solver.displacements(), section), per_member, 1e-4 * per_member);
  std::printf("relaxation: %ld steps, J = %.3f kN/m (direct %.3f)\n", result.steps, pull_force / p.width / strain / 1e3,
              direct.stiffness / 1e3);
}

// At equilibrium in air the members carry the whole clamp force: at any section through the rib
// segments the member forces sum to the clamp reaction, so their mean is reaction / n_L (Fig. 7).
TEST(TensileIndex, SectionForcesCarryTheClampReaction) {
  const GeogridParams p = pullout_ss1_geogrid();
  const ElasticMaterial material(2.8e9, 0.3);
  const TensileResult r = pull(p, material, 0.03);
  const SectionModel model{r.mesh, material};
  const int n_l = p.longitudinal_count;
  ASSERT_EQ(longitudinal_member_count(r.mesh), n_l);
  const double per_member = r.clamp_force / n_l;
  const double pitch = p.length / p.transverse_count;
  for (int i : {0, 5, 17}) {
    // Mid-way between transverse members i and i+1, on the node plane between the 2nd and 3rd
    // of the 4 elements along the segment.
    const SectionPlane section{Vec3(transverse_member_x(p, i) + 0.5 * pitch, 0, 0), Vec3::UnitX()};
    double total = 0.0;
    for (int j = 0; j < n_l; ++j) {
      const double nodal = member_section_force(model, r.u, j, section, SectionForceMethod::kNodalForces);
      const double gauss = member_section_force(model, r.u, j, section, SectionForceMethod::kGaussStress);
      total += nodal;
      // Members share the load nearly equally (parallel members, equal strain); the outer ones
      // differ by their free transverse stubs (measured 5e-4), so a 0.2 % band.
      EXPECT_NEAR(nodal, per_member, 2e-3 * per_member) << "member " << j << " at section " << i;
      // For a rectangular brick the two definitions coincide: the x-derivatives of the shape
      // functions of one face's nodes sum to 1/ℓ, the others to zero, so the face's nodal force is
      // ∫ σ_xx dV / ℓ. Round-off only.
      EXPECT_NEAR(gauss, nodal, 1e-9 * per_member) << "member " << j << " at section " << i;
    }
    EXPECT_NEAR(total, r.clamp_force, 1e-8 * r.clamp_force);
    EXPECT_NEAR(mean_longitudinal_section_force(model, r.u, section), per_member, 1e-8 * per_member);
  }
  // A section inside an element is not a node plane: the nodal method refuses it.
  const SectionPlane off_plane{Vec3(transverse_member_x(p, 3) + 0.4 * pitch, 0, 0), Vec3::UnitX()};
  EXPECT_THROW((void)member_section_force(model, r.u, 0, off_plane, SectionForceMethod::kNodalForces), InputError);
  EXPECT_NO_THROW((void)member_section_force(model, r.u, 0, off_plane, SectionForceMethod::kGaussStress));
}

// A clamp lead (GeogridParams::clamp_length) is part of the rigid clamp: its nodes are all held,
// so it neither stretches nor changes the grid's response. Against the same pull without a lead
// (a separate direct solve on a mesh with 32 fewer elements), every node at x ≥ 0 moves the same
// to round-off, the lead moves as one body with the clamp, and J is unchanged.
TEST(TensileIndex, ClampLeadIsRigidAndLeavesTheResponseUnchanged) {
  const GeogridParams plain = pullout_ss1_geogrid();
  GeogridParams lead = plain;
  lead.clamp_length = 0.03;
  const ElasticMaterial material(2.8e9, 0.3);
  const TensileResult a = pull(plain, material, 0.03);
  const TensileResult b = pull(lead, material, 0.03);
  ASSERT_GT(b.mesh.element_count(), a.mesh.element_count());
  EXPECT_NEAR(b.stiffness, a.stiffness, 1e-9 * a.stiffness);
  EXPECT_LT(free_residual(b), 1e-9);
  EXPECT_NEAR(b.far_force, b.clamp_force, 1e-9 * b.clamp_force);
  // Nodes at x ≥ 0 in both meshes, matched by position (the x ≥ 0 part is the same mesh).
  const double clamp_u = -0.03 * plain.length;
  std::size_t matched = 0, in_lead = 0;
  for (Index nb = 0; nb < b.mesh.node_count(); ++nb) {
    const Vec3& xb = b.mesh.nodes[static_cast<std::size_t>(nb)];
    if (xb.x() < -1e-12) {
      ++in_lead;
      EXPECT_NEAR(b.u(3 * nb), clamp_u, 1e-15);
      EXPECT_EQ(b.u.segment<2>(3 * nb + 1).norm(), 0.0);
      continue;
    }
    for (Index na = 0; na < a.mesh.node_count(); ++na) {
      if ((a.mesh.nodes[static_cast<std::size_t>(na)] - xb).norm() > 1e-12) continue;
      EXPECT_LT((b.u.segment<3>(3 * nb) - a.u.segment<3>(3 * na)).norm(), 1e-9 * std::abs(clamp_u));
      ++matched;
      break;
    }
  }
  EXPECT_EQ(matched, static_cast<std::size_t>(a.mesh.node_count()));
  EXPECT_GT(in_lead, 0u);
}

// The profile of u_x along a member runs from the clamp displacement to zero, monotonically, and
// is close to the uniform-strain line U (1 − x / L): the junctions stiffen it locally, and the
// largest departure measured is 0.32 % of U, so a 0.5 % band.
TEST(TensileIndex, DisplacementProfileAlongAMember) {
  const GeogridParams p = pullout_ss1_geogrid();
  const ElasticMaterial material(2.8e9, 0.3);
  const TensileResult r = pull(p, material, 0.03);
  const double clamp_u = -0.03 * p.length;
  const auto profile = displacement_profile_along(r.mesh, r.u, r.mesh.node_sets.at("longitudinal_3"),
                                                  SectionPlane{Vec3::Zero(), Vec3::UnitX()}, 1e-7);
  ASSERT_GT(profile.size(), 19u * 2u);
  EXPECT_NEAR(profile.front().s, 0.0, 1e-12);
  EXPECT_NEAR(profile.front().displacement.x(), clamp_u, 1e-12);
  EXPECT_NEAR(profile.back().s, p.length, 1e-12);
  EXPECT_NEAR(profile.back().displacement.x(), 0.0, 1e-12);
  for (std::size_t k = 1; k < profile.size(); ++k) {
    EXPECT_GT(profile[k].displacement.x(), profile[k - 1].displacement.x());
    EXPECT_NEAR(profile[k].displacement.x(), clamp_u * (1.0 - profile[k].s / p.length), 5e-3 * std::abs(clamp_u));
    EXPECT_EQ(profile[k].node_count, 4);  // 2 across × 2 through the thickness
  }
}

}  // namespace
}  // namespace fedem::fe
