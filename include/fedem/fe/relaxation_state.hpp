#pragma once
/// The stepping state of an fe::RelaxationSolver (checkpoints). The solver it is restored into
/// must have the same mesh, material, settings and constraint groups (built by the same scene);
/// it then takes the same steps bit for bit.
#include <Eigen/Core>
#include <vector>

#include "fedem/fe/relaxation_solver.hpp"

namespace fedem::fe {

struct RelaxationState {
  Eigen::VectorXd displacement, velocity;   ///< x [m], v at the half step [m/s]
  Eigen::VectorXd internal, previous_internal, reactions;  ///< K x^n, K x^{n−1}, R [N]
  Eigen::VectorXd loads, external, node_stiffness, base;
  Eigen::VectorXd smoothed_velocity, smoothed_increment;  ///< RelaxationSettings::damping_smoothing
  /// Per constraint group: offset (3), start (3), increment (3), length, remaining, speed.
  std::vector<double> group_motion;
  bool settled = false;
  double damping = 0.0;
  double residual_ratio = 0.0;
  double time = 0.0;
  long steps = 0;
};

}  // namespace fedem::fe
