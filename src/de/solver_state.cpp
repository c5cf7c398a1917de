#include "fedem/de/solver_state.hpp"

#include <algorithm>

#include "fedem/core/error.hpp"

namespace fedem::de {

SolverState Solver::save_state() const {
  FEDEM_VERIFY(initialized_, "Solver::save_state() before initialize()");
  SolverState s;
  s.particles = particles_;
  s.walls = walls_;
  s.pairs = pairs_;
  s.wall_pairs = wall_pairs_;
  s.position_at_build = position_at_build_;
  s.wall_point_at_build = wall_point_at_build_;
  s.rolling = rolling_;
  s.needs_rebuild = needs_rebuild_;
  s.skin = skin_;
  s.time_step = dt_;
  s.fixed_time_step = settings_.time_step;
  s.time_step_report = dt_report_;
  s.time = time_;
  s.steps = steps_;
  s.rebuilds = rebuilds_;
  s.max_travel2 = max_travel2_;
  s.statistics = stats_;
  return s;
}

void Solver::restore_state(const SolverState& s) {
  for (int m : s.particles.material)
    if (m < 0 || m >= materials_.size()) throw InputError("restore_state: a particle's material id is not in the scene");
  if (s.position_at_build.size() != s.particles.position.size() || s.wall_point_at_build.size() != s.walls.size())
    throw InputError("restore_state: inconsistent saved state");
  particles_ = s.particles;
  walls_ = s.walls;
  pairs_ = s.pairs;
  wall_pairs_ = s.wall_pairs;
  position_at_build_ = s.position_at_build;
  wall_point_at_build_ = s.wall_point_at_build;
  rolling_ = s.rolling;
  finite_walls_ = std::any_of(walls_.begin(), walls_.end(), [](const Wall& w) { return w.finite(); });
  needs_rebuild_ = s.needs_rebuild;
  skin_ = s.skin;
  dt_ = s.time_step;
  settings_.time_step = s.fixed_time_step;
  dt_report_ = s.time_step_report;
  time_ = s.time;
  steps_ = s.steps;
  rebuilds_ = s.rebuilds;
  max_travel2_ = s.max_travel2;
  stats_ = s.statistics;
  adjacency_.build(pairs_, particles_.size());
  build_rows(wall_pairs_.a, particles_.size(), wall_first_);
  update_contact_parameters();
  initialized_ = true;
}

}  // namespace fedem::de
