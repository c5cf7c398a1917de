#include "fedem/coupling/coupled_state.hpp"

#include "fedem/core/error.hpp"
#include "fedem/coupling/coupled_solver.hpp"

namespace fedem::coupling {

CoupledState CoupledSolver::save_state() const {
  FEDEM_VERIFY(initialized_, "CoupledSolver::save_state: initialize() first");
  CoupledState s;
  save_fields(*this, s);
  return s;
}

void CoupledSolver::restore_state(const CoupledState& s) {
  FEDEM_VERIFY(initialized_, "CoupledSolver::restore_state: initialize() first");
  if (!has_fe()) {  // a DE-only scene carries nothing of its own between steps
    if (!s.contacts.empty() || !s.node_positions_binned.empty())
      throw InputError("coupled state: it has facet contacts or FE nodes, the scene has no mesh");
    return;
  }
  const auto particles = static_cast<std::size_t>(de_.particles().size());
  if (s.node_positions_binned.size() != node_x_.size() || s.position_at_search.size() != particles ||
      s.interface_force.size() != interface_force_.size() || s.substeps < 1)
    throw InputError("coupled state: it does not match this scene (FE nodes or particles)");
  for (const FacetContactRecord& c : s.contacts)
    if (c.sphere < 0 || static_cast<std::size_t>(c.sphere) >= particles || c.quad < 0 || c.quad >= facets_.quad_count() ||
        c.patch < 0 || c.patch >= facets_.patch_count())
      throw InputError("coupled state: a facet contact names a sphere, quad or patch this scene does not have");

  restore_fields(*this, s);
  // Node positions and velocities from the restored FE solver; drift against the binned ones.
  load_fe_state();
  // The grid as it was binned: every facet at the binned node positions (update_broad_phase
  // refreshes them all before binning), then the facets at the current positions.
  facets_.refresh(node_x_binned_);
  grid_.build(facets_, cell_, margin_);
  refresh_all_facets();
  // The candidates of the last search, then the contacts found with them.
  collect_candidates();
  contacts_.restore(s.contacts, s.contact_statistics, active_);
}

}  // namespace fedem::coupling
