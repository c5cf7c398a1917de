#pragma once
/// The complete stepping state of a de::Solver (checkpoints): a solver restored from it takes
/// the same steps, bit for bit, as the one it was saved from. Materials and settings are not
/// part of it: they come from the scene that is rebuilt before restoring.
#include <vector>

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

}  // namespace fedem::de
