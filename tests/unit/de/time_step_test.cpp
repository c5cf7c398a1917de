#include "fedem/de/time_step.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "fedem/de/solver.hpp"

using fedem::Index;
using fedem::Vec3;
using namespace fedem::de;

namespace {

/// The exact stability limit 2/√λ_max of undamped leapfrog for the linearised contact network
/// of `s` (the candidate pairs and wall contacts that overlap now): λ_max of M^{-1/2} K M^{-1/2}, K assembled from each
/// contact's normal spring K_N, two tangential springs K_T acting on the contact-point
/// displacement (translation plus rotation × arm) and two rolling springs K_r on the relative
/// rotation, M = diag(m, m, m, I, I, I) of the free particles (fixed ones drop out).
/// This is an independent dense eigen-solve, not the Gershgorin estimate under test.
double exact_critical_step(const Solver& s) {
  const ParticleSet& p = s.particles();
  const auto n = static_cast<Index>(p.size());
  const Eigen::Index dofs = 6 * n;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(dofs, dofs);
  // Adds k_c g gᵀ for the generalised direction g given on particle i (and optionally j).
  auto add_spring = [&](double kc, Index i, const Eigen::Matrix<double, 6, 1>& gi, Index j,
                        const Eigen::Matrix<double, 6, 1>& gj) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(dofs);
    g.segment<6>(6 * i) += gi;
    if (j >= 0) g.segment<6>(6 * j) += gj;
    k += kc * g * g.transpose();
  };
  auto tangents = [](const Vec3& nrm) {
    const Vec3 t1 = nrm.unitOrthogonal();
    return std::array<Vec3, 2>{t1, nrm.cross(t1)};
  };
  const MaterialTable& mats = s.materials();
  const ContactList& pairs = s.pair_contacts();
  for (Index c = 0; c < pairs.size(); ++c) {
    const auto q = static_cast<std::size_t>(c);
    const Index i = pairs.a[q], j = pairs.b[q];
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    const Vec3 d = p.position[ui] - p.position[uj];
    const Vec3 nrm = d.normalized();
    const double overlap = p.radius[ui] + p.radius[uj] - d.norm();
    if (overlap <= 0.0) continue;  // touching decided from the geometry, not the list's K_N
    const Vec3 arm_i = -(p.radius[ui] - 0.5 * overlap) * nrm, arm_j = (p.radius[uj] - 0.5 * overlap) * nrm;
    const PairParameters& pp = mats.pair(p.material[ui], p.material[uj]);
    const ContactParameters cp = make_contact_parameters(mats[p.material[ui]].young_modulus, p.radius[ui],
                                                         mats[p.material[uj]].young_modulus, p.radius[uj],
                                                         pp.stiffness_ratio, pp.friction, pp.rolling_stiffness,
                                                         pp.rolling_limit);
    Eigen::Matrix<double, 6, 1> gi, gj;
    gi << nrm, Vec3::Zero();
    gj << -nrm, Vec3::Zero();
    add_spring(cp.kn, i, gi, j, gj);
    for (const Vec3& t : tangents(nrm)) {
      gi << t, arm_i.cross(t);
      gj << -t, -arm_j.cross(t);
      add_spring(cp.kt, i, gi, j, gj);
      gi << Vec3::Zero(), t;
      gj << Vec3::Zero(), -t;
      add_spring(cp.kr, i, gi, j, gj);
    }
  }
  const ContactList& walls = s.wall_contacts();
  for (Index c = 0; c < walls.size(); ++c) {
    const auto q = static_cast<std::size_t>(c);
    const Index i = walls.a[q];
    const auto ui = static_cast<std::size_t>(i);
    const Wall& w = s.walls()[static_cast<std::size_t>(walls.b[q])];
    const double r = p.radius[ui];
    if (w.distance(p.position[ui]) >= r) continue;
    const Vec3 arm = -(r - 0.5 * (r - w.distance(p.position[ui]))) * w.normal;
    const PairParameters& pp = mats.pair(p.material[ui], w.material);
    const ContactParameters cp = make_contact_parameters(mats[p.material[ui]].young_modulus, r,
                                                         mats[w.material].young_modulus, r, pp.stiffness_ratio,
                                                         pp.friction, pp.rolling_stiffness, pp.rolling_limit);
    Eigen::Matrix<double, 6, 1> gi, none = Eigen::Matrix<double, 6, 1>::Zero();
    gi << w.normal, Vec3::Zero();
    add_spring(cp.kn, i, gi, -1, none);
    for (const Vec3& t : tangents(w.normal)) {
      gi << t, arm.cross(t);
      add_spring(cp.kt, i, gi, -1, none);
      gi << Vec3::Zero(), t;
      add_spring(cp.kr, i, gi, -1, none);
    }
  }
  // Mass scaling; fixed particles have infinite mass (their rows and columns vanish).
  Eigen::VectorXd inv_sqrt_m(dofs);
  for (Index i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const bool fixed = (p.flags[ui] & kFixed) != 0;
    for (int d = 0; d < 3; ++d) {
      inv_sqrt_m(6 * i + d) = fixed ? 0.0 : 1.0 / std::sqrt(p.mass[ui]);
      inv_sqrt_m(6 * i + 3 + d) = fixed ? 0.0 : 1.0 / std::sqrt(p.inertia[ui]);
    }
  }
  const Eigen::MatrixXd scaled = inv_sqrt_m.asDiagonal() * k * inv_sqrt_m.asDiagonal();
  const double lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scaled, Eigen::EigenvaluesOnly)
                                .eigenvalues()
                                .maxCoeff();
  return 2.0 / std::sqrt(lambda_max);
}

Material grain(double alpha, double beta_r) {
  Material m;
  m.name = "grain";
  m.density = 2650.0;
  m.young_modulus = 1e8;
  m.stiffness_ratio = alpha;
  m.friction = 0.5;
  m.rolling_stiffness = beta_r;
  m.rolling_limit = 0.1;
  return m;
}

/// A random polydisperse cluster with overlaps (radius ratio up to `ratio`), optionally on a
/// floor wall, initialised so its contacts carry stiffness.
Solver random_cluster(int count, double ratio, double alpha, double beta_r, bool floor, unsigned seed) {
  SolverSettings st;
  st.gravity = Vec3::Zero();
  Solver s(st);
  const int mat = s.materials().add(grain(alpha, beta_r));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r_min = 0.001, r_max = ratio * r_min;
  for (int k = 0; k < count; ++k) {
    // Log-uniform radii so both ends of the ratio are present; centres in a box about the
    // size of a few large spheres, so most spheres overlap several others.
    const double r = r_min * std::pow(ratio, u(rng));
    const double box = 2.5 * r_max;
    // Centres from 0.9 r up: the lowest spheres dip 10 % into the floor when there is one.
    s.particles().add(Vec3(box * u(rng), box * u(rng), 0.9 * r + 0.3 * box * u(rng)), r, mat, s.materials());
  }
  if (floor) {
    Wall w;
    w.name = "floor";
    w.material = mat;
    s.add_wall(w);
  }
  s.initialize();
  return s;
}

}  // namespace

TEST(CriticalTimeStep, TwoEqualSpheresMatchTheNormalModeBound) {
  // Two equal spheres in normal contact: λ_max = 2 K_N / m for the normal mode, above the
  // tangential-rotational one (7 K_T / m with α = 0.1), and the estimate is exact there.
  SolverSettings st;
  st.gravity = Vec3::Zero();
  Solver s(st);
  const int mat = s.materials().add(grain(0.1, 0.0));
  s.particles().add(Vec3(0.0, 0.0, 0.0), 0.005, mat, s.materials());
  s.particles().add(Vec3(0.0, 0.0, 0.00999), 0.005, mat, s.materials());
  s.initialize();
  const double kn = 1e8 * 0.005, m = s.particles().mass[0];
  const double exact = exact_critical_step(s);
  EXPECT_NEAR(exact, 2.0 / std::sqrt(2.0 * kn / m), 1e-9 * exact);  // the eigen-solve is right
  EXPECT_NEAR(s.time_step_report().bound, exact, 1e-9 * exact);
  EXPECT_NEAR(s.time_step(), 0.3 * s.time_step_report().bound, 1e-15);  // default safety 0.3
}

TEST(CriticalTimeStep, ParticleWithoutContactsGetsAFiniteAPrioriBound) {
  SolverSettings st;
  Solver s(st);
  const int mat = s.materials().add(grain(0.1, 0.0));
  s.particles().add(Vec3::Zero(), 0.005, mat, s.materials());
  s.initialize();
  // One contact with an equal sphere: K_N = E r, λ = 2 max(K_N, 3.5 K_T) / m = 2 K_N / m.
  const double lambda = 2.0 * 1e8 * 0.005 / s.particles().mass[0];
  EXPECT_NEAR(s.time_step_report().bound, 2.0 / std::sqrt(lambda), 1e-12);
}

/// The estimate must never exceed the exact limit (else the automatic step can be unstable)
/// and must not be so conservative that a step 3× the bound is still stable (the stability
/// test relies on that): exact/3 < bound ≤ exact.
void expect_bound_safe(const Solver& s, const char* what) {
  const double exact = exact_critical_step(s);
  const double bound = s.time_step_report().bound;
  EXPECT_LE(bound, exact) << what << ": estimate " << bound << " s above the exact limit " << exact << " s";
  EXPECT_GT(bound, exact / 3.0) << what << ": estimate " << bound << " s, exact " << exact << " s";
}

TEST(CriticalTimeStep, BoundIsBelowTheExactLimitForPolydisperseClusters) {
  const struct {
    double ratio, alpha, beta_r;
  } cases[] = {{1.0, 0.1, 0.0}, {3.0, 0.1, 0.05}, {10.0, 0.1, 0.05}, {10.0, 1.0, 0.0}, {10.0, 1.0, 1.0},
               {10.0, 0.5, 5.0}};
  unsigned seed = 1;
  for (const auto& c : cases)
    for (int rep = 0; rep < 3; ++rep) {
      const Solver s = random_cluster(40, c.ratio, c.alpha, c.beta_r, false, seed++);
      EXPECT_GT(s.contact_statistics().pair_contacts, 20);
      expect_bound_safe(s, ("ratio " + std::to_string(c.ratio) + " alpha " + std::to_string(c.alpha) + " beta_r " +
                            std::to_string(c.beta_r)).c_str());
    }
}

TEST(CriticalTimeStep, BoundIsBelowTheExactLimitForSpheresOnAWall) {
  const struct {
    double alpha, beta_r;
  } cases[] = {{0.1, 0.05}, {1.0, 0.0}, {1.0, 1.0}, {0.5, 5.0}};
  for (const auto& c : cases) {
    // One sphere resting on the floor, then a cluster on it.
    SolverSettings st;
    st.gravity = Vec3::Zero();
    Solver s(st);
    const int mat = s.materials().add(grain(c.alpha, c.beta_r));
    s.particles().add(Vec3(0.0, 0.0, 0.0049), 0.005, mat, s.materials());
    Wall w;
    w.name = "floor";
    w.material = mat;
    s.add_wall(w);
    s.initialize();
    expect_bound_safe(s, ("single sphere, alpha " + std::to_string(c.alpha) + " beta_r " + std::to_string(c.beta_r)).c_str());
    const Solver cl = random_cluster(40, 10.0, c.alpha, c.beta_r, true, 100u + static_cast<unsigned>(c.beta_r * 10));
    EXPECT_GE(cl.contact_statistics().wall_contacts, 1);
    expect_bound_safe(cl, ("cluster on floor, alpha " + std::to_string(c.alpha) + " beta_r " + std::to_string(c.beta_r)).c_str());
  }
}

TEST(CriticalTimeStep, BoundAfterANeighbourRebuildStillCountsTheContacts) {
  // The automatic step is re-derived at every neighbour rebuild. It must still see the
  // touching contacts then, not fall back to the a-priori one-contact estimate of a loose
  // particle (which in a dense cluster lies far above the exact limit).
  Solver s = random_cluster(40, 3.0, 0.1, 0.05, true, 77);
  ASSERT_GT(s.contact_statistics().pair_contacts, 40);
  s.invalidate_neighbors();
  s.begin_step();  // rebuild, then the new bound (the cluster's overlaps are not for stepping)
  ASSERT_GE(s.rebuild_count(), 2);
  expect_bound_safe(s, "after a rebuild");
}
