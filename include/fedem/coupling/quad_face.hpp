#pragma once
/// Bilinear geometry of one quadrilateral face of a hex8 element: shape functions, natural
/// coordinates of a point on (or near) a warped face, and the force split of Eq. 12.
///
/// Corner order is that of fe::kHex8Faces (counter-clockwise seen from outside); corner i sits
/// at natural coordinates (ξ_i, η_i):
///
///     η
///     3 (−1,+1) ------- 2 (+1,+1)
///     |                 |          N_i(ξ, η) = ¼ (1 + ξ_i ξ)(1 + η_i η)
///     |        +--ξ     |          x(ξ, η)   = Σ N_i x_i
///     |                 |          x(0, 0)   = ¼ Σ x_i = the centre node of Eq. 11
///     0 (−1,−1) ------- 1 (+1,−1)
///
/// so ∂x/∂ξ × ∂x/∂η points out of the element.
#include <algorithm>
#include <array>
#include <cmath>

#include "fedem/core/types.hpp"

namespace fedem::coupling {

using QuadCorners = std::array<Vec3, 4>;

inline constexpr std::array<double, 4> kQuadXi{-1.0, 1.0, 1.0, -1.0};
inline constexpr std::array<double, 4> kQuadEta{-1.0, -1.0, 1.0, 1.0};

/// N_i(ξ, η), i = 0..3. Σ N_i = 1 for every (ξ, η) (partition of unity).
inline std::array<double, 4> quad_shape_functions(double xi, double eta) {
  const double xm = 1.0 - xi, xp = 1.0 + xi, em = 1.0 - eta, ep = 1.0 + eta;
  return {0.25 * xm * em, 0.25 * xp * em, 0.25 * xp * ep, 0.25 * xm * ep};
}

/// Σ N_i(ξ, η) a_i for any per-corner vector (positions, velocities).
inline Vec3 quad_interpolate(const QuadCorners& a, double xi, double eta) {
  const auto n = quad_shape_functions(xi, eta);
  return n[0] * a[0] + n[1] * a[1] + n[2] * a[2] + n[3] * a[3];
}

/// Natural coordinates of a point, and whether the Newton iteration converged.
struct NaturalCoordinates {
  double xi = 0.0;
  double eta = 0.0;
  bool converged = false;  ///< false: (xi, eta) is the starting estimate, not a solution
  int iterations = 0;
};

/// Natural coordinates (ξ, η) of point p on, or near, the bilinear face x(ξ, η).
///
/// Gauss-Newton on |x(ξ, η) − p|²: with J = [∂x/∂ξ ∂x/∂η] (3×2), solve (JᵀJ) δ = Jᵀ (p − x).
/// For p on the surface this is Newton's method and converges quadratically; for p slightly
/// off a warped face (a point on one of the flat facets of Eq. 11) it converges to the foot of
/// p on the surface. Start from an estimate close to the answer (the sub-triangle's own
/// barycentric estimate, facet_natural_estimate); two or three steps then reach round-off.
///
/// Converged when a step is below `step_tol` in (ξ, η). If the normal matrix becomes singular,
/// the iterate leaves [−1.5, 1.5]² or max_iterations is reached, the start (ξ0, η0) is returned
/// with converged = false: the caller keeps the sub-triangle estimate (an O(warp) error in the
/// force split, never a wrong node).
inline NaturalCoordinates quad_natural_coordinates(const QuadCorners& x, const Vec3& p, double xi0, double eta0,
                                                   int max_iterations = 12, double step_tol = 1e-13) {
  // x(ξ, η) = a + b ξ + c η + d ξ η with
  const Vec3 a = 0.25 * (x[0] + x[1] + x[2] + x[3]);
  const Vec3 b = 0.25 * (-x[0] + x[1] + x[2] - x[3]);
  const Vec3 c = 0.25 * (-x[0] - x[1] + x[2] + x[3]);
  const Vec3 d = 0.25 * (x[0] - x[1] + x[2] - x[3]);
  double xi = xi0, eta = eta0;
  for (int it = 1; it <= max_iterations; ++it) {
    const Vec3 r = p - (a + xi * b + eta * c + (xi * eta) * d);
    const Vec3 jx = b + eta * d;  // ∂x/∂ξ
    const Vec3 je = c + xi * d;   // ∂x/∂η
    const double m11 = jx.dot(jx), m12 = jx.dot(je), m22 = je.dot(je);
    const double det = m11 * m22 - m12 * m12;
    // Singular when the face collapses at this point (zero area): give up, keep the estimate.
    if (!(det > 1e-28 * m11 * m22) || !(m11 > 0.0)) break;
    const double g1 = jx.dot(r), g2 = je.dot(r);
    const double dxi = (m22 * g1 - m12 * g2) / det;
    const double deta = (m11 * g2 - m12 * g1) / det;
    xi += dxi;
    eta += deta;
    if (!(std::abs(xi) <= 1.5 && std::abs(eta) <= 1.5)) break;
    if (std::abs(dxi) + std::abs(deta) <= step_tol) return {xi, eta, true, it};
  }
  return {xi0, eta0, false, max_iterations};
}

/// Starting estimate of (ξ, η) for a point of facet k (triangle x_k, x_{k+1}, x0 of Eq. 11)
/// with barycentric coordinates (u, v, w): exact for a parallelogram face, whose bilinear map
/// is affine on each sub-triangle.
inline void facet_natural_estimate(int k, const Vec3& barycentric, double& xi, double& eta) {
  const auto k0 = static_cast<std::size_t>(k), k1 = static_cast<std::size_t>((k + 1) % 4);
  xi = barycentric[0] * kQuadXi[k0] + barycentric[1] * kQuadXi[k1];    // the centre node is (0, 0)
  eta = barycentric[0] * kQuadEta[k0] + barycentric[1] * kQuadEta[k1];
}

/// Eq. 12: nodal shares F_i = N_i(ξ, η) F of a force acting at (ξ, η) on the face.
/// (ξ, η) is clamped to [−1, 1]² so every share has the sign of F (a point of a facet of a
/// warped face can project a hair outside the square). The shares sum to F up to round-off
/// (Σ N_i = 1), and their moment about any point equals that of F applied at x(ξ, η).
inline std::array<Vec3, 4> quad_distribute_force(const Vec3& force, double xi, double eta) {
  const auto n = quad_shape_functions(std::clamp(xi, -1.0, 1.0), std::clamp(eta, -1.0, 1.0));
  return {n[0] * force, n[1] * force, n[2] * force, n[3] * force};
}

/// Velocity of the face at (ξ, η) from its corner velocities, the same interpolation as Eq. 12.
inline Vec3 quad_velocity(const QuadCorners& corner_velocity, double xi, double eta) {
  return quad_interpolate(corner_velocity, std::clamp(xi, -1.0, 1.0), std::clamp(eta, -1.0, 1.0));
}

}  // namespace fedem::coupling
