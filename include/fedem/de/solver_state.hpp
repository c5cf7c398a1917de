#pragma once
/// The complete stepping state of a de::Solver (checkpoints): a solver restored from it takes
/// the same steps, bit for bit, as the one it was saved from. Materials and settings are not
/// part of it: they come from the scene that is rebuilt before restoring.
#include <vector>

#include "fedem/core/saved_fields.hpp"
#include "fedem/de/solver.hpp"

namespace fedem::de {

struct SolverState {
  ParticleSet particles;
  std::vector<Wall> walls;
  ContactList pairs;       ///< with history and the last step's outputs
  ContactList wall_pairs;
  std::vector<Vec3> position_at_build;    ///< particle positions at the last list build [m]
  std::vector<Vec3> wall_point_at_build;  ///< wall points at the last list build [m]
  bool rolling = false;
  bool needs_rebuild = true;
  double skin = 0.0;          ///< [m]
  double time_step = 0.0;     ///< [s]
  double fixed_time_step = 0.0;  ///< settings().time_step (set_time_step changes it) [s]
  TimeStepReport time_step_report;
  double time = 0.0;          ///< [s]
  long steps = 0;
  long rebuilds = 0;
  double max_travel2 = 0.0;   ///< [m²]
  ContactStatistics statistics;
};

template <class F>
constexpr void Solver::state_fields(F&& f) {
  using S = SolverState;
  f("particles", &S::particles, &Solver::particles_);
  f("walls", &S::walls, &Solver::walls_);
  f("pairs", &S::pairs, &Solver::pairs_);
  f("wall_pairs", &S::wall_pairs, &Solver::wall_pairs_);
  f("position_at_build", &S::position_at_build, &Solver::position_at_build_);
  f("wall_point_at_build", &S::wall_point_at_build, &Solver::wall_point_at_build_);
  f("rolling", &S::rolling, &Solver::rolling_);
  f("needs_rebuild", &S::needs_rebuild, &Solver::needs_rebuild_);
  f("skin", &S::skin, &Solver::skin_);
  f("time_step", &S::time_step, &Solver::dt_);
  f("fixed_time_step", &S::fixed_time_step,
    computed([](const Solver& s) { return s.settings_.time_step; }, [](Solver& s, double v) { s.settings_.time_step = v; }));
  f("time_step_report", &S::time_step_report, &Solver::dt_report_);
  f("time", &S::time, &Solver::time_);
  f("steps", &S::steps, &Solver::steps_);
  f("rebuilds", &S::rebuilds, &Solver::rebuilds_);
  f("max_travel2", &S::max_travel2, &Solver::max_travel2_);
  f("statistics", &S::statistics, &Solver::stats_);
}
static_assert(lists_every_state_member<Solver, SolverState>());

}  // namespace fedem::de
