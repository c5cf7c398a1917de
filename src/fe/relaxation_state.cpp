#include "fedem/fe/relaxation_state.hpp"

#include "fedem/core/error.hpp"

namespace fedem::fe {
namespace {
/// Doubles per constraint group in RelaxationState::group_motion.
constexpr std::size_t kGroupMotionSize = 12;
}  // namespace

RelaxationState RelaxationSolver::save_state() const {
  RelaxationState s;
  s.displacement = u_;
  s.velocity = v_;
  s.internal = internal_;
  s.previous_internal = previous_internal_;
  s.reactions = reactions_;
  s.loads = loads_;
  s.external = external_;
  s.node_stiffness = node_stiffness_;
  s.base = base_;
  s.smoothed_velocity = smoothed_velocity_;
  s.smoothed_increment = smoothed_increment_;
  for (const ConstraintGroup& g : groups_) {
    for (const Vec3* v : {&g.offset, &g.start, &g.increment}) s.group_motion.insert(s.group_motion.end(), v->data(), v->data() + 3);
    s.group_motion.insert(s.group_motion.end(), {g.length, g.remaining, g.speed});
  }
  s.settled = evaluated_state_settled_;
  s.damping = damping_;
  s.residual_ratio = residual_ratio_;
  s.time = time_;
  s.steps = steps_;
  return s;
}

void RelaxationSolver::restore_state(const RelaxationState& s) {
  const Eigen::Index n = u_.size();
  if (s.displacement.size() != n || s.velocity.size() != n || s.group_motion.size() != kGroupMotionSize * groups_.size())
    throw InputError("relaxation solver: the saved state does not match this model (dofs or constraint groups)");
  u_ = s.displacement;
  v_ = s.velocity;
  internal_ = s.internal;
  previous_internal_ = s.previous_internal;
  reactions_ = s.reactions;
  loads_ = s.loads;
  external_ = s.external;
  node_stiffness_ = s.node_stiffness;
  base_ = s.base;
  if (s.smoothed_velocity.size() == n && s.smoothed_increment.size() == n) {
    smoothed_velocity_ = s.smoothed_velocity;
    smoothed_increment_ = s.smoothed_increment;
  } else {  // a state saved before the averages existed: they restart from the current velocity
    smoothed_velocity_ = v_;
    smoothed_increment_ = internal_ - previous_internal_;
  }
  for (std::size_t k = 0; k < groups_.size(); ++k) {
    const double* m = s.group_motion.data() + kGroupMotionSize * k;
    ConstraintGroup& g = groups_[k];
    g.offset = Vec3(m[0], m[1], m[2]);
    g.start = Vec3(m[3], m[4], m[5]);
    g.increment = Vec3(m[6], m[7], m[8]);
    g.length = m[9];
    g.remaining = m[10];
    g.speed = m[11];
  }
  evaluated_state_settled_ = s.settled;
  damping_ = s.damping;
  residual_ratio_ = s.residual_ratio;
  time_ = s.time;
  steps_ = s.steps;
  dirty_ = true;  // masses and bound follow from node_stiffness (prepare() is a pure function of it)
}

}  // namespace fedem::fe
