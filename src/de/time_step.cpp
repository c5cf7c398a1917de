#include "fedem/de/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fedem/de/contact_list.hpp"
#include "fedem/de/material.hpp"
#include "fedem/de/particles.hpp"

namespace fedem::de {

double critical_time_step(const ParticleSet& p, const MaterialTable& materials, const ContactList& pairs,
                          const ContactList& walls) {
  const auto n = static_cast<std::size_t>(p.size());
  if (n == 0) return std::numeric_limits<double>::infinity();
  std::vector<double> trans(n, 0.0), rot(n, 0.0);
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
    trans[i] += kn + kt;
    trans[j] += kn + kt;
    rot[i] += kt * p.radius[i] * (p.radius[i] + p.radius[j]) + kr;
    rot[j] += kt * p.radius[j] * (p.radius[i] + p.radius[j]) + kr;
    ++count[i];
    ++count[j];
  }
  for (Index c = 0; c < walls.size(); ++c) {
    const double kn = walls.normal_stiffness[static_cast<std::size_t>(c)];
    if (kn <= 0.0) continue;
    const auto i = static_cast<std::size_t>(walls.a[c]);
    const double kt = kn;  // upper bound: α ≤ 1 for any material (checked at input)
    const double r = p.radius[i];
    // A wall does not move: only the diagonal term, which is half the Gershgorin row of a pair.
    trans[i] += 0.5 * (kn + kt);
    rot[i] += 0.5 * (kt * 2.0 * r * r);
    ++count[i];
  }

  double lambda_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.flags[i] & kFixed) continue;
    double t = trans[i], r = rot[i];
    if (count[i] == 0) {  // a priori: one contact with an equal sphere of its own material
      const Material& m = materials[p.material[i]];
      const double kn = m.young_modulus * p.radius[i];
      const double kt = m.stiffness_ratio * kn;
      t = kn + kt;
      r = kt * 2.0 * p.radius[i] * p.radius[i] + m.rolling_stiffness * p.radius[i] * p.radius[i] * kt;
    }
    lambda_max = std::max({lambda_max, 2.0 * t / p.mass[i], 2.0 * r / p.inertia[i]});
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
