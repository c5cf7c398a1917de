#pragma once
/// The stepping state of an fe::RelaxationSolver (checkpoints). The solver it is restored into
/// must have the same mesh, material, settings and constraint groups (built by the same scene);
/// it then takes the same steps bit for bit.
#include <Eigen/Core>
#include <vector>

#include "fedem/core/saved_fields.hpp"
#include "fedem/fe/relaxation_solver.hpp"

namespace fedem::fe {

struct RelaxationState {
  Eigen::VectorXd displacement, velocity;   ///< x [m], v at the half step [m/s]
  Eigen::VectorXd internal, previous_internal, reactions;  ///< K x^n, K x^{n−1}, R [N]
  Eigen::VectorXd loads, external, node_stiffness, base;
  Eigen::VectorXd smoothed_velocity, smoothed_increment;  ///< RelaxationSettings::damping_smoothing
  std::vector<ConstraintMotion> constraints;  ///< per constraint group, in group order
  bool settled = false;
  double damping = 0.0;
  double residual_ratio = 0.0;
  double time = 0.0;
  long steps = 0;
};

template <class F>
constexpr void RelaxationSolver::state_fields(F&& f) {
  using S = RelaxationState;
  using R = RelaxationSolver;
  f("displacement", &S::displacement, &R::u_);
  f("velocity", &S::velocity, &R::v_);
  f("internal", &S::internal, &R::internal_);
  f("previous_internal", &S::previous_internal, &R::previous_internal_);
  f("reactions", &S::reactions, &R::reactions_);
  f("loads", &S::loads, &R::loads_);
  f("external", &S::external, &R::external_);
  f("node_stiffness", &S::node_stiffness, &R::node_stiffness_);
  f("base", &S::base, &R::base_);
  f("smoothed_velocity", &S::smoothed_velocity, &R::smoothed_velocity_);
  f("smoothed_increment", &S::smoothed_increment, &R::smoothed_increment_);
  f("constraints", &S::constraints,
    computed([](const R& r) { return std::vector<ConstraintMotion>(r.groups_.begin(), r.groups_.end()); },
             [](R& r, const std::vector<ConstraintMotion>& m) {  // sizes checked by restore_state
               for (std::size_t k = 0; k < m.size(); ++k) static_cast<ConstraintMotion&>(r.groups_[k]) = m[k];
             }));
  f("settled", &S::settled, &R::evaluated_state_settled_);
  f("damping", &S::damping, &R::damping_);
  f("residual_ratio", &S::residual_ratio, &R::residual_ratio_);
  f("time", &S::time, &R::time_);
  f("steps", &S::steps, &R::steps_);
}
static_assert(lists_every_state_member<RelaxationSolver, RelaxationState>());

}  // namespace fedem::fe
