#pragma once
/// Checkpoints: the full state of an interrupted run (solver states with contact histories,
/// walls, FE state, in a coupled run the facet contacts with their histories and the broad
/// phase's search state, the stage index and counters), so that `--resume` continues bitwise
/// identically to an uninterrupted run. A coupled run is saved between two FE steps. Stored as HDF5 next to the output (OUT.h5.checkpoint),
/// written through a temporary file and a rename; the case it belongs to is stored with it and
/// must match on resume.
#include <memory>
#include <optional>
#include <string>

#include "fedem/coupling/coupled_state.hpp"
#include "fedem/de/solver_state.hpp"
#include "fedem/fe/relaxation_state.hpp"
#include "fedem/scene/stage_runner.hpp"

namespace fedem::io {

/// Layout of checkpoint and deposit-bed files (the solvers' state field lists): a file of
/// another layout is refused; a deposit cache keeps the beds of each layout apart.
inline constexpr long kStateFileLayout = 2;

/// Run time up to a checkpoint, over all the run's processes (a resumed run adds its own).
struct RunTime {
  double wall_seconds = 0.0;  ///< [s]
  double cpu_seconds = 0.0;   ///< [s]
  int processes = 1;
};

struct Checkpoint {
  std::string case_effective;  ///< the validated case with defaults (must match on resume)
  scene::RunnerState runner;
  std::optional<de::SolverState> de;
  std::optional<fe::RelaxationState> fe;
  std::optional<coupling::CoupledState> coupled;  ///< coupled scenes with facets only
  scene::Scene::ProtocolState protocol;
  /// What the set-up made of the sample (scenes with a sample; absent in a checkpoint written
  /// before fedem-run kept it: restore_checkpoint accepts it, resume_scene does not).
  std::optional<scene::SampleSetup> sample;
  RunTime run_time;
};

/// Checkpoint file of an output file.
std::string checkpoint_path(const std::string& output_path);

/// Save the state of `scene` and `runner`.
Checkpoint make_checkpoint(const scene::Scene& scene, const scene::RunnerState& runner);
/// Restore the solvers of `scene` (built from the same case) from `c`.
void restore_checkpoint(scene::Scene& scene, const Checkpoint& c);
/// The scene of a resumed run of `description` (which must outlive it), built from the
/// checkpoint: its spheres and sample set-up instead of a sample preparation (or a sample file
/// read), then restored. Throws InputError if the case differs from the checkpoint's.
std::unique_ptr<scene::Scene> resume_scene(const scene::CaseDescription& description, const Checkpoint& c);

void write_checkpoint(const std::string& path, const Checkpoint& c);

/// A checkpoint of a deposit's preparation, written between two settled layers, before the output
/// file exists: `--resume` continues the preparation bit for bit, then runs the stages.
struct PreparationCheckpoint {
  std::string case_effective;  ///< the validated case with defaults (must match on resume)
  scene::PreparationProgress progress;
  RunTime run_time;
};

/// What a checkpoint file holds: a run between two steps, or a preparation between two layers.
enum class CheckpointKind { kRun, kPreparation };
/// Throws InputError if `path` is missing or not a fedem checkpoint.
CheckpointKind checkpoint_kind(const std::string& path);

/// A settled deposit bed with its key (scene::deposit_bed_key), the entries of a DepositCache
/// (fedem/io/deposit_cache.hpp). Written through a temporary file and a rename.
void write_deposit_bed(const std::string& path, const std::string& key, const scene::DepositProgress& bed);
/// Throws InputError if the file is missing or malformed, or holds the bed of another key.
scene::DepositProgress read_deposit_bed(const std::string& path, const std::string& key);

/// Written through a temporary file and a rename, as write_checkpoint.
void write_preparation_checkpoint(const std::string& path, const PreparationCheckpoint& c);
/// Throws InputError if the file is missing or malformed, or belongs to another case.
PreparationCheckpoint read_preparation_checkpoint(const std::string& path, const scene::CaseDescription& description);
/// Read the checkpoint of a run of `description`. Throws InputError if the file is missing or malformed.
Checkpoint read_checkpoint(const std::string& path, const scene::CaseDescription& description);

}  // namespace fedem::io
