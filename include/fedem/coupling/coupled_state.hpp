#pragma once
/// The state a coupling::CoupledSolver carries from one FE step to the next (checkpoints): with
/// the DE and FE solvers' own states restored first, a solver restored from it takes the same
/// steps, bit for bit, as the one it was saved from.
///
/// Saved only between two FE steps (the stage runner stops there): the interface impulse J is
/// cleared at the start of every FE step and the step choice (Δt_DE, n, the contacts' node
/// stiffness) is remade from the saved contacts, so neither is part of the state. Everything
/// that follows from the saved quantities is rebuilt on restore by the same code as in a run:
///  - the facets from the FE node positions (Eq. 11; a full refresh is bitwise the hot-quad one),
///  - the facet grid from the facets at the node positions it was binned with,
///  - the broad-phase candidates, active spheres and hot quads from that grid and the sphere
///    positions of the last search.
#include <Eigen/Core>
#include <vector>

#include "fedem/core/saved_fields.hpp"
#include "fedem/core/types.hpp"
#include "fedem/coupling/coupled_solver.hpp"
#include "fedem/coupling/facet_contacts.hpp"

namespace fedem::coupling {

struct CoupledState {
  /// Facet contacts of the last DE step, in sphere then patch order, with their shear force,
  /// rolling angle and normal histories.
  std::vector<FacetContactRecord> contacts;
  FacetContactStatistics contact_statistics;  ///< of the last DE step (its λ enters the step choice)
  std::vector<Vec3> node_positions_binned;    ///< FE node positions when the grid was binned [m]
  std::vector<Vec3> position_at_search;       ///< sphere positions at the last candidate search [m]
  Eigen::VectorXd interface_force;            ///< averaged interface force of the last FE step [N]
  int substeps = 1;                           ///< n of the last FE step
  long searches = 0;                          ///< broad-phase searches so far
  long narrow_phase_passes = 0;
};

template <class F>
constexpr void CoupledSolver::state_fields(F&& f) {
  using S = CoupledState;
  using C = CoupledSolver;
  // restore_state hands the contacts to the contact list once the candidates are rebuilt.
  f("contacts", &S::contacts,
    rebuilt([](const C& c) { return std::vector<FacetContactRecord>(c.contacts_.records().begin(), c.contacts_.records().end()); }));
  f("contact_statistics", &S::contact_statistics, rebuilt([](const C& c) { return c.contacts_.statistics(); }));
  f("node_positions_binned", &S::node_positions_binned, &C::node_x_binned_);
  f("position_at_search", &S::position_at_search, &C::position_at_search_);
  f("interface_force", &S::interface_force, &C::interface_force_);
  f("substeps", &S::substeps, &C::n_);
  f("searches", &S::searches, &C::searches_);
  f("narrow_phase_passes", &S::narrow_phase_passes, &C::narrow_passes_);
}
static_assert(lists_every_state_member<CoupledSolver, CoupledState>());

}  // namespace fedem::coupling
