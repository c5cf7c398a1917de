#include "fedem/de/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fedem/de/contact_list.hpp"
#include "fedem/de/material.hpp"
#include "fedem/de/particles.hpp"

namespace fedem::de {
namespace {

/// Largest eigenvalue of one contact's stiffness block on particle i, scaled by i's mass and
/// inertia: the normal spring (K_N/m) and the two tangential springs acting on the contact
/// point (K_T (1/m + r²/I), their directions orthogonal to the normal one), plus the rolling
/// springs (K_r/I) on top. The lever r_i bounds the arm r_i − Δ_N/2.
inline double contact_eigen_bound(double kn, double kt, double kr, double m, double inertia, double r) {
  return std::max(kn / m, kt * (1.0 / m + r * r / inertia)) + kr / inertia;
}

}  // namespace

double critical_time_step(const ParticleSet& p, const MaterialTable& materials, const ContactList& pairs,
                          const ContactList& walls) {
  const auto n = static_cast<std::size_t>(p.size());
  if (n == 0) return std::numeric_limits<double>::infinity();
  // Bound on λ_max(M⁻¹K): with (g_i·u_i + g_j·u_j)² ≤ 2 (g_i·u_i)² + 2 (g_j·u_j)², K is below the
  // block-diagonal matrix of twice each pair contact's own block on each particle (once for a
  // wall contact), so λ_max ≤ max_i Σ_c w_c λ_c,i with λ_c,i from contact_eigen_bound.
  std::vector<double> lambda(n, 0.0);
  std::vector<int> count(n, 0);

  for (Index c = 0; c < pairs.size(); ++c) {
    const double kn = pairs.normal_stiffness[static_cast<std::size_t>(c)];
    if (kn <= 0.0) continue;
    const auto i = static_cast<std::size_t>(pairs.a[c]);
    const auto j = static_cast<std::size_t>(pairs.b[c]);
    const PairParameters& pp = materials.pair(p.material[i], p.material[j]);
    const double kt = pp.stiffness_ratio * kn;
    const double rbar = 0.5 * (p.radius[i] + p.radius[j]);
    const double kr = pp.rolling_stiffness * rbar * rbar * kt;
    lambda[i] += 2.0 * contact_eigen_bound(kn, kt, kr, p.mass[i], p.inertia[i], p.radius[i]);
    lambda[j] += 2.0 * contact_eigen_bound(kn, kt, kr, p.mass[j], p.inertia[j], p.radius[j]);
    ++count[i];
    ++count[j];
  }
  if (walls.size() > 0) {
    // The wall's material is not in the list: take, for the particle's material, the largest
    // α and α β_r over every partner material, which bounds whichever the wall has.
    const int nm = materials.size();
    std::vector<double> alpha_max(static_cast<std::size_t>(nm), 0.0), alpha_beta_max(static_cast<std::size_t>(nm), 0.0);
    for (int a = 0; a < nm; ++a)
      for (int b = 0; b < nm; ++b) {
        const PairParameters& pp = materials.pair(a, b);
        alpha_max[static_cast<std::size_t>(a)] = std::max(alpha_max[static_cast<std::size_t>(a)], pp.stiffness_ratio);
        alpha_beta_max[static_cast<std::size_t>(a)] =
            std::max(alpha_beta_max[static_cast<std::size_t>(a)], pp.stiffness_ratio * pp.rolling_stiffness);
      }
    for (Index c = 0; c < walls.size(); ++c) {
      const double kn = walls.normal_stiffness[static_cast<std::size_t>(c)];
      if (kn <= 0.0) continue;
      const auto i = static_cast<std::size_t>(walls.a[c]);
      const auto mat = static_cast<std::size_t>(p.material[i]);
      const double r = p.radius[i];  // a wall takes the particle's radius: r̄ = r (Eq. 10)
      lambda[i] += contact_eigen_bound(kn, alpha_max[mat] * kn, alpha_beta_max[mat] * r * r * kn, p.mass[i],
                                       p.inertia[i], r);
      ++count[i];
    }
  }

  double lambda_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.flags[i] & kFixed) continue;
    double l = lambda[i];
    if (count[i] == 0) {  // a priori: one contact with an equal sphere of its own material
      const Material& m = materials[p.material[i]];
      const double r = p.radius[i];
      const double kn = m.young_modulus * r;  // Eq. 5 with equal E and r
      const double kt = m.stiffness_ratio * kn;
      l = 2.0 * contact_eigen_bound(kn, kt, m.rolling_stiffness * r * r * kt, p.mass[i], p.inertia[i], r);
    }
    lambda_max = std::max(lambda_max, l);
  }
  return lambda_max > 0.0 ? 2.0 / std::sqrt(lambda_max) : std::numeric_limits<double>::infinity();
}

double p_wave_time_step(const ParticleSet& p, const MaterialTable& materials) {
  double dt = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < p.size(); ++i) {
    const Material& m = materials[p.material[static_cast<std::size_t>(i)]];
    dt = std::min(dt, p.radius[static_cast<std::size_t>(i)] / std::sqrt(m.young_modulus / m.density));
  }
  return dt;
}

}  // namespace fedem::de
