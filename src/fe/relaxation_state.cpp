#include "fedem/fe/relaxation_state.hpp"

#include "fedem/core/error.hpp"

namespace fedem::fe {

RelaxationState RelaxationSolver::save_state() const {
  RelaxationState s;
  save_fields(*this, s);
  return s;
}

void RelaxationSolver::restore_state(const RelaxationState& s) {
  const Eigen::Index n = u_.size();
  if (s.displacement.size() != n || s.velocity.size() != n || s.constraints.size() != groups_.size())
    throw InputError("relaxation solver: the saved state does not match this model (dofs or constraint groups)");
  restore_fields(*this, s);
  dirty_ = true;  // masses and bound follow from node_stiffness (prepare() is a pure function of it)
}

}  // namespace fedem::fe
