#pragma once
/// Runs a scene's stages in order. A stage applies its boundary actions, then steps until it
/// has converged — every measure that applies below its tolerance: the DE unbalanced-force ratio
/// (with at least one contact), the servo walls' stress error, the FE residual ratio with no
/// constraint still moving — or until a limit (steps, simulated time), which ends it not
/// converged. With tolerances.clamp_force_drift, a held clamp whose reaction stays steady over a
/// window also satisfies the FE side (a sliding grid's residual stays at the contact noise).
/// Series are recorded every outputs.every_steps steps and at each stage end.
///
/// A stop request (an atomic flag, e.g. set by a SIGINT handler) is honoured between two steps;
/// the runner then returns kInterrupted with a consistent RunnerState that a checkpoint saves
/// and run() continues from after the solvers' states are restored.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "fedem/scene/scene.hpp"

namespace fedem::scene {

/// How a stage ended.
struct StageResult {
  std::string name;
  bool converged = false;
  long steps = 0;                 ///< steps the stage took
  double end_time = 0.0;          ///< [s]
  double unbalanced_force = 0.0;  ///< at the end (0 without DE)
  double fe_residual = 0.0;       ///< at the end (0 without FE)
  double servo_error = 0.0;       ///< at the end (0 without servo walls)
  std::string reason;             ///< "converged", "converged (clamp force steady)", "step limit", "time limit"
};

/// Where the run is (saved in checkpoints).
struct RunnerState {
  int stage = 0;               ///< current stage index
  bool stage_started = false;  ///< its actions have been applied
  long stage_steps = 0;        ///< steps taken in the current stage
  double stage_start_time = 0.0;
  long steps_since_record = 0;
  long records = 0;            ///< rows recorded so far
  /// Start of the current clamp-force drift window (tolerances.clamp_force_drift): stage step
  /// and clamp force there; −1: no window open (clamp moving, or a new stage).
  long drift_start_steps = -1;
  double drift_start_force = 0.0;
  std::vector<StageResult> results;  ///< finished stages
};

/// Where records go (the HDF5 writer implements it).
class Recorder {
 public:
  virtual ~Recorder() = default;
  virtual void record(const std::vector<double>& row) = 0;
  /// A stage ended; `snapshot` says whether particles and mesh should be written.
  virtual void stage_end(int stage, const StageResult& result, const Scene& scene, bool snapshot) = 0;
};

/// Progress reports (a terminal progress line or a log line per stage).
struct Progress {
  int stage = 0;
  int stage_count = 0;
  const StageSpec* spec = nullptr;
  long stage_steps = 0;
  double time = 0.0;
  double unbalanced_force = 0.0;
  double fe_residual = 0.0;
  double servo_error = 0.0;
  const StageResult* finished = nullptr;  ///< set when a stage has just ended
};

class StageRunner {
 public:
  enum class Outcome { kFinished, kInterrupted };

  StageRunner(Scene& scene, Recorder& recorder, RunnerState state = {});

  /// Run the remaining stages. `stop` (may be null) is polled every step; `progress` (may be
  /// empty) is called at every convergence check and stage end. `stop_at_step` ≥ 0 acts as a
  /// stop request once the scene has taken that many steps in total (tests of interrupts).
  Outcome run(const std::atomic<bool>* stop, const std::function<void(const Progress&)>& progress = {},
              long stop_at_step = -1);

  [[nodiscard]] const RunnerState& state() const { return state_; }
  /// True if every finished stage converged.
  [[nodiscard]] bool all_converged() const;

 private:
  /// At a convergence check: whether the clamp-force drift window that just closed stayed
  /// within tolerances.clamp_force_drift (false while none has closed, or the criterion is off).
  bool clamp_force_steady(const StageSpec& s);
  bool converged(const StageSpec& s, bool clamp_force_steady) const;
  void finish_stage(const StageSpec& s, bool converged, const char* reason,
                    const std::function<void(const Progress&)>& progress);
  void record();

  Scene& scene_;
  Recorder& recorder_;
  RunnerState state_;
  std::vector<double> row_;
};

}  // namespace fedem::scene
