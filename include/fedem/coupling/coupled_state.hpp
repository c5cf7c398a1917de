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

#include "fedem/core/types.hpp"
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

}  // namespace fedem::coupling
