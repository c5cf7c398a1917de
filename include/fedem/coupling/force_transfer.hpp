#pragma once
/// Forces of the sphere-facet contacts on the FE nodes (paper Eq. 12) and their accumulation
/// over the DE steps of one FE step (DESIGN appendix, "Multi-rate loop").
///
/// A contact whose force on the sphere is F, at natural coordinates (ξ, η) of quad face q,
/// loads the face's corner nodes with F_i = −N_i(ξ, η) F (quad_distribute_force): the shares sum
/// to −F up to round-off and have the moment of −F applied at x(ξ, η). Over the n DE steps of
/// one FE step the impulse J_i = Σ_steps Δt_DE F_i is accumulated, and the FE step receives the
/// averaged force J_i / Δt_FE, Δt_FE = Σ Δt_DE (not the last step's force).
///
/// The scatters run serially in contact order: deterministic for any thread count, and the
/// interface contacts are a thin layer beside the particle contacts.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/coupling/facet_contacts.hpp"
#include "fedem/coupling/facet_set.hpp"
#include "fedem/coupling/quad_face.hpp"

namespace fedem::coupling {

/// Add `weight` × the Eq. 12 nodal shares of every contact's reaction (−force on the sphere) to
/// `nodal` (3 per node, node-major, [N] × weight's unit).
inline void add_nodal_shares(const FacetSet& facets, std::span<const FacetContactRecord> contacts, double weight,
                             Eigen::VectorXd& nodal) {
  for (const FacetContactRecord& c : contacts) {
    const auto shares = quad_distribute_force(-weight * c.force, c.xi, c.eta);
    const fe::QuadFace& q = facets.quad_nodes(c.quad);
    for (std::size_t k = 0; k < 4; ++k) nodal.segment<3>(3 * static_cast<Eigen::Index>(q[k])) += shares[k];
  }
}

/// Gershgorin row bound of one contact's spring on a node's dofs, per unit share N_i:
/// the contact adds N_i N_j (K_N n nᵀ + K_T (I − n nᵀ)) between nodes i and j, whose absolute
/// row sum at dof a of node i is N_i (K_T + (K_N − K_T) |n_a| ‖n‖₁) ≤ N_i (1 + √3)/2 max(K_N, K_T)
/// (max of |n_a| ‖n‖₁ over unit n).
inline constexpr double kContactRowBoundFactor = 1.3660254037844386;  // (1 + √3)/2

/// Stiffness per node [N/m] the contacts add to the FE step bound (Eq. 3): Σ_c N_i(ξ_c, η_c)
/// (1 + √3)/2 max(K_N, K_T). Writes into `per_node` (size ≥ node count, zeroed first).
inline void contact_node_stiffness(const FacetSet& facets, std::span<const FacetContactRecord> contacts,
                                   std::vector<double>& per_node) {
  std::fill(per_node.begin(), per_node.end(), 0.0);
  for (const FacetContactRecord& c : contacts) {
    const auto n = quad_shape_functions(std::clamp(c.xi, -1.0, 1.0), std::clamp(c.eta, -1.0, 1.0));
    const double k = kContactRowBoundFactor * std::max(c.kn, c.kt);
    const fe::QuadFace& q = facets.quad_nodes(c.quad);
    for (std::size_t i = 0; i < 4; ++i) per_node[static_cast<std::size_t>(q[i])] += n[i] * k;
  }
}

/// The interface impulse of the DE steps of one FE step.
class InterfaceImpulse {
 public:
  void resize(Index node_count) {
    impulse_ = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(node_count));
    duration_ = 0.0;
  }
  void clear() {
    impulse_.setZero();
    duration_ = 0.0;
  }
  /// Add the nodal shares of this DE step's contacts times its step dt [s].
  void add(const FacetSet& facets, std::span<const FacetContactRecord> contacts, double dt) {
    add_nodal_shares(facets, contacts, dt, impulse_);
    duration_ += dt;
  }
  /// Averaged nodal force J / Σ dt [N] into `out` (resized); zero before any step.
  void average(Eigen::VectorXd& out) const {
    if (duration_ > 0.0)
      out = impulse_ / duration_;
    else
      out = Eigen::VectorXd::Zero(impulse_.size());
  }
  [[nodiscard]] const Eigen::VectorXd& impulse() const { return impulse_; }  ///< [N s]
  [[nodiscard]] double duration() const { return duration_; }                ///< Σ dt [s]

 private:
  Eigen::VectorXd impulse_;
  double duration_ = 0.0;
};

}  // namespace fedem::coupling
