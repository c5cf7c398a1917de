#include "fedem/de/solver_state.hpp"

#include <algorithm>

#include "fedem/core/error.hpp"

namespace fedem::de {

SolverState Solver::save_state() const {
  FEDEM_VERIFY(initialized_, "Solver::save_state() before initialize()");
  SolverState s;
  save_fields(*this, s);
  return s;
}

void Solver::restore_state(const SolverState& s) {
  for (int m : s.particles.material)
    if (m < 0 || m >= materials_.size()) throw InputError("restore_state: a particle's material id is not in the scene");
  if (s.position_at_build.size() != s.particles.position.size() || s.wall_point_at_build.size() != s.walls.size())
    throw InputError("restore_state: inconsistent saved state");
  restore_fields(*this, s);
  // What follows from the restored fields.
  finite_walls_ = std::any_of(walls_.begin(), walls_.end(), [](const Wall& w) { return w.finite(); });
  adjacency_.build(pairs_, particles_.size());
  build_rows(wall_pairs_.a, particles_.size(), wall_first_);
  update_contact_parameters();
  initialized_ = true;
}

}  // namespace fedem::de
