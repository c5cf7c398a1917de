#pragma once
/// The paper's contact law (Eqs. 4-10) as a pure function of pair geometry, parameters and
/// history (STYLE §3). The same function serves particle-particle, particle-wall and
/// particle-facet contacts: only the geometry and parameters differ.
///
/// Conventions: A is a sphere, B a sphere, wall or facet. n is the unit normal from B to A.
/// Forces and moments returned act on A; B receives their opposite (plus the moment of the
/// force about its own reference point, which the caller forms from the contact point).
#include <algorithm>
#include <cmath>

#include "fedem/core/saved_fields.hpp"
#include "fedem/core/types.hpp"

namespace fedem::de {

/// Geometry and kinematics of one contact at the current step (global frame).
struct ContactGeometry {
  Vec3 normal;                ///< unit normal from B to A
  double overlap;             ///< Δ_N > 0 when in contact [m]
  Vec3 relative_velocity;     ///< velocity of A's material point at the contact minus B's [m/s]
  Vec3 relative_spin;         ///< ω_A − ω_B [rad/s], for rolling (Eq. 8)
  double mean_spin_normal;    ///< ((ω_A + ω_B)/2)·n [rad/s]: twist of the contact frame
  double mean_radius;         ///< (r_A + r_B)/2 [m], lever of Eqs. 9-10
};

/// Stiffness and limits of one contact, from the pair's materials (Eqs. 5, 6, 9, 10).
struct ContactParameters {
  double kn;               ///< K_N, Eq. 5 [N/m]
  double kt;               ///< K_T = α K_N, Eq. 6 [N/m]
  double friction;         ///< tan φ_micro, Eq. 7 [-]
  double kr;               ///< K_r = β_r r̄² K_T, Eq. 10 [N m/rad]
  double rolling_limit;    ///< η_r r̄ [m]: |M_r| ≤ η_r |F_N| r̄, Eq. 9
};

/// State a contact carries from step to step. Zero-initialised for a new contact.
struct ContactHistory {
  Vec3 shear_force = Vec3::Zero();    ///< F_T on A [N], in the tangent plane of `normal`
  Vec3 rolling_angle = Vec3::Zero();  ///< θ_r [rad], in the tangent plane of `normal`
  Vec3 normal = Vec3::Zero();         ///< normal of the previous step (zero: new contact)

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f("shear_force", &ContactHistory::shear_force);
    f("rolling_angle", &ContactHistory::rolling_angle);
    f("normal", &ContactHistory::normal);
  }
};
static_assert(lists_every_member<ContactHistory>());

/// What the law returns for A.
struct ContactResponse {
  Vec3 force;          ///< F_N + F_T on A [N]
  Vec3 moment;         ///< rolling resistance moment on A [N m] (zero without rolling)
  double normal_force; ///< |F_N| [N]
};

/// Whether the rolling branch of Eqs. 8-10 is compiled into the law (chosen once per scene).
enum class Rolling { kOff, kOn };

/// Rotate a tangent vector `t` of the previous contact frame into the current one by the
/// small rotation vector `axis` (tilt old normal → new normal plus twist about n), then remove
/// any normal component and restore |t|. A pair that rotates rigidly thus keeps |F_T| and |θ_r|.
inline Vec3 rotate_tangent(const Vec3& t, const Vec3& axis, const Vec3& n) {
  Vec3 r = t + axis.cross(t);
  r -= r.dot(n) * n;
  const double r2 = r.squaredNorm();
  // r2 = 0 for a new contact (t = 0), or if the normal turned by ~90° in one step, which the
  // overlap check rejects as unstable.
  if (r2 == 0.0) return Vec3::Zero();
  const double s = t.squaredNorm() / r2;  // ≈ 1 + O(|axis|²)
  // sqrt(s) to round-off for the small per-step rotations, exact sqrt otherwise.
  const double scale = std::abs(s - 1.0) < 1e-6 ? 0.5 * (1.0 + s) : std::sqrt(s);
  return scale * r;
}

/// Eqs. 4-10 for one contact. Updates `h` in place and returns the action on A.
/// Preconditions: g.overlap > 0, |g.normal| = 1, dt > 0.
template <Rolling R>
[[gnu::always_inline]] inline ContactResponse contact_law(const ContactGeometry& g, const ContactParameters& p,
                                                          ContactHistory& h, double dt) {
  const Vec3& n = g.normal;
  // Rotation of the contact frame over the step: tilt from the stored normal to the new one
  // (first order; zero for a new contact, whose stored normal is zero) and twist by the pair's
  // mean spin about n.
  const Vec3 axis = h.normal.cross(n) + (g.mean_spin_normal * dt) * n;

  // Normal force, Eq. 4a (no tension: overlap > 0 by precondition).
  const double fn = p.kn * g.overlap;

  // Tangential force, Eq. 4b: rotate the stored force into the new frame, add the increment.
  const Vec3 vt = g.relative_velocity - g.relative_velocity.dot(n) * n;
  Vec3 ft = rotate_tangent(h.shear_force, axis, n) - (p.kt * dt) * vt;

  // Coulomb cap, Eq. 7; the stored history is the capped value.
  const double ft_max = p.friction * fn;
  const double ft2 = ft.squaredNorm();
  if (ft2 > ft_max * ft_max) ft *= ft_max / std::sqrt(ft2);  // ft2 > 0 here since ft_max ≥ 0
  h.shear_force = ft;
  h.normal = n;

  ContactResponse out{fn * n + ft, Vec3::Zero(), fn};
  if constexpr (R == Rolling::kOn) {
    // Rolling resistance, Eqs. 8-10: accumulate the rolling part of the relative rotation.
    const Vec3 wr = g.relative_spin - g.relative_spin.dot(n) * n;
    Vec3 theta = rotate_tangent(h.rolling_angle, axis, n) + dt * wr;
    Vec3 m = -p.kr * theta;
    const double m_max = p.rolling_limit * fn;
    const double m2 = m.squaredNorm();
    if (m2 > m_max * m_max) {
      m *= m_max / std::sqrt(m2);
      // Elastic-perfectly plastic: keep θ_r consistent with the capped moment.
      theta = p.kr > 0.0 ? Vec3(-m / p.kr) : Vec3::Zero();
    }
    h.rolling_angle = theta;
    out.moment = m;
  }
  return out;
}

/// Normal stiffness of Eq. 5 [N/m]: K_N = 2 E_A r_A E_B r_B / (E_A r_A + E_B r_B).
inline double normal_stiffness(double e_a, double r_a, double e_b, double r_b) {
  const double ka = e_a * r_a;
  const double kb = e_b * r_b;
  return 2.0 * ka * kb / (ka + kb);
}

/// Contact parameters from the two moduli and radii and the pair's mixed parameters.
/// For a wall or facet, r_b is the radius the partner takes (see WallSet / coupling docs).
inline ContactParameters make_contact_parameters(double e_a, double r_a, double e_b, double r_b, double alpha,
                                                 double friction, double beta_r, double eta_r) {
  const double kn = normal_stiffness(e_a, r_a, e_b, r_b);  // Eq. 5
  const double kt = alpha * kn;                 // Eq. 6
  const double rbar = 0.5 * (r_a + r_b);
  return {kn, kt, friction, beta_r * rbar * rbar * kt, eta_r * rbar};
}

}  // namespace fedem::de
