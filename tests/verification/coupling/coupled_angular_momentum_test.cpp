/// Angular momentum of a sphere hitting a free FE block off-centre (physical masses, no damping,
/// no gravity), about the origin:
///
///     L = m x_s × v_s + I ω_s + Σ_i m_i x_i × v_i      (x at the end of a step, v at its half step)
///
/// Central differences (leapfrog) on both sides change this L over a step by exactly
/// Δt Σ x^n × F^n (x^{n+1} × v^{n+½} = x^n × v^{n+½}). The sphere gets the contact force F with
/// the lever to the facet point p (facet_contact_kinematics), the nodes get −N_i(ξ, η) F (Eq. 12)
/// at their positions x_i, so one FE step with n = 1 changes L by exactly
///
///     D = −Δt_FE Σ_i x_i × (K u)_i            the moment of the FE internal forces: a linear
///                                             (small-strain) element is not rotation invariant;
///   + G = Δt Σ_c (p_c − Σ_i N_i x_i) × F_c    p off the bilinear face at (ξ, η): the facets are
///                                             flat triangles around the centre node (Eq. 11), the
///                                             face warps as the block deforms (Eq. 12 keeps the
///                                             moment to the interpolation's order).
///
/// Both are summed in the test from the solver's internal forces and the contact records and
/// subtracted; what is left must be round-off. With n > 1 DE steps per FE step the facets move
/// between FE steps while the FE step applies the averaged impulse at the nodes' positions of its
/// start; the lever then differs by at most the nodes' travel within the step,
/// (n − 1) Δt_DE max_i |v_i|, plus the warp |p − Σ N_i x_i|, giving the bound
/// Σ_k 2 |J_k| [(n − 1) Δt_DE max|v| + warp_k] (J_k the FE step's interface impulse; the factor 2
/// covers Σ_j Δt_DE |F_j| ≥ |J_k|, the contact force keeping its direction within one FE step).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fedem/core/parallel.hpp"
#include "fedem/coupling/quad_face.hpp"
#include "verification/coupling/coupled_scene.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::coupling;
using namespace fedem::coupling::test;
namespace de = fedem::de;
namespace fe = fedem::fe;

namespace {

struct Outcome {
  Vec3 l0 = Vec3::Zero();
  double worst_ratio = 0.0;    ///< max over FE steps of the residual over its allowance
  double worst_residual = 0.0; ///< the residual at that step [kg m²/s]
  double max_geometric = 0.0;  ///< max |G| (n = 1) [kg m²/s]
  int n_max = 0;
  long touching_steps = 0;
  Vec3 block_l = Vec3::Zero();  ///< angular momentum of the block at the end
};

/// substeps: n (0 = automatic). With n = 1 the residual is |L − L0 − D − G| against round-off;
/// otherwise |L − L0 − D| against round-off plus the lever bound.
Outcome hit_free_block(int substeps) {
  fedem::set_thread_count(1);  // one sphere: no parallel team (thread independence: coupled_threads_test)
  fe::Mesh mesh = box_mesh(2, 2, 1, Vec3::Zero(), Vec3(0.1, 0.1, 0.04));
  fe::RelaxationSettings fs;
  fs.mass = fe::MassKind::kPhysical;
  fs.damping = fe::DampingKind::kFixed;
  fs.damping_coefficient = 0.0;
  fe::RelaxationSolver block(mesh, fe::ElasticMaterial(2e7, 0.3, 1000.0), fs);

  de::SolverSettings ds;
  ds.gravity = Vec3::Zero();
  ds.local_damping = 0.0;
  de::Solver dem(ds);
  const int sand = add_sand(dem);
  const double r = 0.01;
  // Off-centre, oblique, spinning: the block is set turning; friction and Eq. 12 both take part.
  dem.particles().add(Vec3(0.085, 0.02, 0.04 + r + 1e-4), r, sand, dem.materials());
  de::ParticleSet& p = dem.particles();
  p.velocity[0] = Vec3(0.4, 0.3, -1.0);
  p.angular_velocity[0] = Vec3(-4.0, 6.0, 3.0);
  InterfaceMaterial iface;
  iface.friction = 0.5;
  iface.stiffness_ratio = 0.5;
  CouplingSettings cs;
  cs.substeps = substeps;
  CoupledSolver coupled(dem, block, iface, cs);
  coupled.initialize();

  const Eigen::VectorXd& m = block.masses();
  auto block_l = [&] {
    Vec3 l = Vec3::Zero();
    for (Index n = 0; n < block.node_count(); ++n)
      l += block.position(n).cross(m.segment<3>(3 * n).cwiseProduct(block.velocity(n)));
    return l;
  };
  auto total_l = [&] {
    return Vec3(p.mass[0] * p.position[0].cross(p.velocity[0]) + p.inertia[0] * p.angular_velocity[0] + block_l());
  };
  Outcome o;
  o.l0 = total_l();
  Vec3 internal = Vec3::Zero(), geometric = Vec3::Zero();  // D, G
  double scale = 0.0;      // Σ Δt Σ_i |x_i| |(K u)_i|: the size of the terms D cancels out of
  double allowance = 0.0;  // lever bound (n > 1)
  std::vector<Vec3> x_start(static_cast<std::size_t>(block.node_count()));
  for (int k = 0; k < 400; ++k) {
    double v_max = 0.0;
    for (Index n = 0; n < block.node_count(); ++n) {
      x_start[static_cast<std::size_t>(n)] = block.position(n);
      v_max = std::max(v_max, block.velocity(n).norm());
    }
    coupled.step();
    o.n_max = std::max(o.n_max, coupled.substeps());
    o.touching_steps += coupled.facet_contacts().size();
    const double dt_fe = coupled.fe_time_step();
    const Eigen::VectorXd& ku = block.internal_forces();  // K u of the step's start state
    Vec3 impulse = Vec3::Zero();
    for (Index n = 0; n < block.node_count(); ++n) {
      const Vec3& x = x_start[static_cast<std::size_t>(n)];
      internal -= dt_fe * x.cross(Vec3(ku.segment<3>(3 * n)));
      scale += dt_fe * x.norm() * ku.segment<3>(3 * n).norm();
      impulse += dt_fe * coupled.interface_force().segment<3>(3 * n);
    }
    double warp = 0.0;
    for (const FacetContactRecord& c : coupled.facet_contacts().records()) {
      const fe::QuadFace& q = coupled.facets().quad_nodes(c.quad);
      const auto shape = quad_shape_functions(c.xi, c.eta);
      Vec3 on_face = Vec3::Zero();
      for (std::size_t j = 0; j < 4; ++j) on_face += shape[j] * x_start[static_cast<std::size_t>(q[j])];
      geometric += coupled.de_time_step() * (c.point - on_face).cross(c.force);
      warp = std::max(warp, (c.point - on_face).norm());
    }
    o.max_geometric = std::max(o.max_geometric, geometric.norm());
    allowance += 2.0 * impulse.norm() * ((coupled.substeps() - 1) * coupled.de_time_step() * v_max + warp);
    // Round-off: the sums behind L and D carry relative errors of a few ε per step on terms of
    // size scale + |L0|; 1e-14 of it covers 400 steps with a wide margin (observed ~1e-17).
    const double floor = 1e-14 * (scale + o.l0.norm());
    const double residual = substeps == 1 ? (total_l() - o.l0 - internal - geometric).norm()
                                          : (total_l() - o.l0 - internal).norm();
    const double ratio = residual / (floor + (substeps == 1 ? 0.0 : allowance));
    if (ratio > o.worst_ratio) {
      o.worst_ratio = ratio;
      o.worst_residual = residual;
    }
  }
  o.block_l = block_l();
  return o;
}

}  // namespace

TEST(CoupledAngularMomentum, OneDeStepPerFeStepConservesItToRoundOff) {
  const Outcome o = hit_free_block(1);
  ASSERT_EQ(o.n_max, 1);
  ASSERT_GT(o.touching_steps, 0) << "the sphere must hit the block";
  EXPECT_LE(o.worst_ratio, 1.0) << "|L - L0 - D - G| = " << o.worst_residual << " of |L0| = " << o.l0.norm();
  // The warp term is of second order in the face's deformation: small beside L0 (observed 1e-7).
  EXPECT_LT(o.max_geometric, 1e-5 * o.l0.norm());
  EXPECT_GT(o.max_geometric, 0.0) << "the face warped: G was exercised";
  // The block took a real share of the angular momentum (the test is not vacuous).
  EXPECT_GT(o.block_l.norm(), 0.1 * o.l0.norm());
}

TEST(CoupledAngularMomentum, SeveralDeStepsPerFeStepStayWithinTheLeverBound) {
  const Outcome o = hit_free_block(0);  // automatic n: the largest the FE bound allows
  ASSERT_GT(o.n_max, 1) << "the test should exercise several DE steps per FE step";
  ASSERT_GT(o.touching_steps, 0);
  EXPECT_LE(o.worst_ratio, 1.0) << "|L - L0 - D| = " << o.worst_residual << ", |L0| = " << o.l0.norm();
  EXPECT_GT(o.block_l.norm(), 0.1 * o.l0.norm());
}
