#pragma once
/// Solver objects built from a CaseDescription, and only those it declares (DESIGN §2): a case
/// without a sample has no DE solver, a case without a mesh no FE solver and no interface
/// facets; a case with both is stepped by the coupled solver (one scene step = one FE step of
/// n DE steps). Also measures the time series the case asked for.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fedem/coupling/coupled_solver.hpp"
#include "fedem/de/solver.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "fedem/scene/case_description.hpp"
#include "fedem/scene/calibration_measures.hpp"
#include "fedem/scene/sample_preparation.hpp"

namespace fedem::scene {

/// What a scene's set-up made of its sample besides the spheres themselves (checkpoints): a
/// resumed run's scene takes it from the checkpoint instead of preparing its sample again.
struct SampleSetup {
  std::vector<Vec3> initial_positions;                 ///< sphere positions after set-up (displacement reference) [m]
  std::optional<SamplePreparationReport> preparation;  ///< a packed or deposited sample's preparation
  Index cleared = 0;                                   ///< spheres removed where the mesh is
};

/// A sample preparation stopped between two settled layers of a deposit (checkpoints of a long
/// preparation, fedem::io::write_preparation_checkpoint). With coupling.sample_placement split the
/// sand is prepared slab by slab: the finished slabs' spheres are already the scene's.
struct PreparationProgress {
  int part = 0;                                     ///< slab in progress (0 for an undivided sample)
  std::vector<SamplePreparationReport> parts_done;  ///< reports of the slabs before it
  de::ParticleSet spheres_done;                     ///< the scene's spheres from those slabs
  DepositProgress deposit;                          ///< the slab in progress
};

/// Hooks into a scene's sample preparation (deposits only). `resume` continues a saved
/// preparation of the same case. After every settled layer `layer_settled` is told which slab
/// (of how many) and its counters (the solver state left empty); then, if `checkpoint_due` says
/// so, `checkpoint` receives the progress; it may throw to stop the set-up (an interrupt).
struct PreparationHooks {
  const PreparationProgress* resume = nullptr;
  std::function<void(int part, int parts, int layers, const DepositProgress& counters)> layer_settled;
  std::function<bool()> checkpoint_due;
  std::function<void(const PreparationProgress&)> checkpoint;
  /// A store of settled beds shared between runs (fedem-run --deposit-cache). A slab with a key
  /// (deposit_bed_key: the undivided deposit, a split deposit's lowest slab) starts from
  /// `find_bed`'s bed, the deepest stored one with at most its own layers, if there is one, and
  /// hands `store_bed` its bed after every settled layer.
  std::function<std::optional<DepositProgress>(const std::string& key, int max_layers)> find_bed;
  std::function<void(const std::string& key, const DepositProgress& bed)> store_bed;
};

class Scene {
 public:
  /// Build the solvers (loads a text sample, generates one, constrains node sets). Throws
  /// InputError for a sample or mesh that the solvers refuse.
  explicit Scene(const CaseDescription& description);
  /// As above, with hooks into a deposit's preparation (a checkpoint after a layer, a resume).
  Scene(const CaseDescription& description, const PreparationHooks& hooks);
  /// Build the solvers of a resumed run: the spheres are `particles` (a checkpoint's), the sample
  /// is neither prepared, read nor cleared again, and `setup` is what the interrupted run's
  /// set-up recorded. The solver states are restored afterwards (fedem::io::resume_scene).
  /// Throws InputError if `setup` does not fit `particles` or the case has no sample.
  Scene(const CaseDescription& description, const de::ParticleSet& particles, const SampleSetup& setup);

  [[nodiscard]] bool has_de() const { return de_ != nullptr; }
  [[nodiscard]] bool has_fe() const { return fe_ != nullptr; }
  /// FE-DE interface facets (built only by coupled cases).
  [[nodiscard]] bool has_facets() const { return coupled_ != nullptr && coupled_->has_fe(); }
  [[nodiscard]] bool has_coupling() const { return coupled_ != nullptr; }
  coupling::CoupledSolver& coupled() { return *coupled_; }
  [[nodiscard]] const coupling::CoupledSolver& coupled() const { return *coupled_; }
  /// Spheres removed at set-up because they overlapped the mesh (coupling.sample_placement).
  [[nodiscard]] Index cleared_spheres() const { return cleared_; }
  de::Solver& de() { return *de_; }
  [[nodiscard]] const de::Solver& de() const { return *de_; }
  fe::RelaxationSolver& fe() { return *fe_; }
  [[nodiscard]] const fe::RelaxationSolver& fe() const { return *fe_; }
  [[nodiscard]] const CaseDescription& description() const { return *c_; }
  /// How a packed or deposited sample's preparation ended (absent for other samples).
  [[nodiscard]] const std::optional<SamplePreparationReport>& sample_preparation() const { return preparation_; }
  /// What the set-up made of the sample (checkpoints).
  [[nodiscard]] SampleSetup sample_setup() const { return {initial_positions_, preparation_, cleared_}; }
  /// True if the spheres came from a checkpoint (no sample preparation in this process).
  [[nodiscard]] bool sample_restored() const { return sample_restored_; }

  /// Apply a stage's boundary actions (wall controls, clamp and prescribed motions).
  void start_stage(const StageSpec& stage);
  /// One step of the scene: a DE step; an FE step in an FE-only case; in a coupled case one FE
  /// step with its n DE steps. Returns the steps it counted (DE steps; FE steps if FE-only).
  long step();
  [[nodiscard]] double time() const;
  /// DE steps so far (FE steps in an FE-only case).
  [[nodiscard]] long steps() const;
  /// Unbalanced-force ratio of the particles (facet contacts included when coupled); +inf
  /// while free particles carry a resultant but nothing touches; 0 without a sample.
  [[nodiscard]] double unbalanced_force_ratio() const;
  /// Contacts that carry force (pair, wall and facet).
  [[nodiscard]] Index touching_contacts() const;
  /// The case has a clamp (some stage pulls it; it is then held in every stage).
  [[nodiscard]] bool has_clamp() const { return fe_ != nullptr && clamp_group_ >= 0; }
  /// Clamp reaction along the pull direction [N] (has_clamp() only).
  [[nodiscard]] double clamp_force() const;
  /// The footing's settlement: its wall's displacement along its normal since the start [m]
  /// (a case with a footing).
  [[nodiscard]] double footing_settlement() const;
  /// A stage target is still being approached (a footing moving to its settlement).
  [[nodiscard]] bool target_pending() const { return footing_moving_; }

  /// Protocol state that lives in the scene rather than in a solver (checkpoints).
  struct ProtocolState {
    bool footing_moving = false;  ///< a footing velocity stage is still travelling
    double footing_target = 0.0;  ///< its settlement target [m]
    Vec3 clamp_direction = Vec3::UnitX();  ///< pull direction of the last clamp stage (clamp series)
    TriaxialCell::Reference triaxial;      ///< strain reference, set at triaxial.from_stage
    double shear_reference = 0.0;          ///< shear displacement reference, set at direct_shear.from_stage [m]
  };
  [[nodiscard]] ProtocolState protocol_state() const {
    return {footing_moving_, footing_target_, clamp_direction_, triaxial_ ? triaxial_->reference() : TriaxialCell::Reference{},
            shear_box_ ? shear_box_->reference() : 0.0};
  }
  void restore_protocol_state(const ProtocolState& s) {
    footing_moving_ = s.footing_moving;
    footing_target_ = s.footing_target;
    clamp_direction_ = s.clamp_direction;
    if (triaxial_) triaxial_->restore_reference(s.triaxial);
    if (shear_box_) shear_box_->restore_reference(s.shear_reference);
  }

  /// The series recorded (outputs.series, or all available), in column order.
  [[nodiscard]] const std::vector<SeriesInfo>& series() const { return series_; }
  /// Measure the recorded series into `row` (size series().size()); `stage` is the stage index.
  void measure(int stage, std::vector<double>& row) const;

  /// One measurement cell of a stress profile.
  struct CellSample {
    double distance = 0.0;       ///< of the cell centre from the line's start [m]
    Vec3 centre = Vec3::Zero();  ///< [m]
    Mat3 stress = Mat3::Zero();  ///< average contact stress, compression positive [Pa]
    Index contacts = 0;
  };
  /// The cells of an outputs.stress_cells entry, measured now (only when asked: stage ends).
  [[nodiscard]] std::vector<CellSample> stress_profile(const StressCellSpec& spec) const;

  /// Largest relative stress error of the servo walls (0 without any).
  [[nodiscard]] double servo_error() const;
  /// Constraint group of a node set (−1 if not constrained).
  [[nodiscard]] Index group_of(const std::string& set) const;
  /// Reference initial positions of the particles (displacement snapshots) [m].
  [[nodiscard]] const std::vector<Vec3>& initial_positions() const { return initial_positions_; }
  /// Names of the constrained node sets, in group order.
  [[nodiscard]] const std::vector<std::string>& constrained_sets() const { return constrained_sets_; }

 private:
  enum class Quantity { kTime, kStage, kSteps, kUnbalanced, kKinetic, kWallStress, kWallPosition, kFeResidual, kFeDamping,
                        kClampDisplacement, kClampForce, kClampStrain, kClampForcePerWidth, kSetForce, kAxialStrain,
                        kVolumetricStrain, kSigma1, kSigma3, kDeviator, kTriaxialFriction, kShearDisplacement,
                        kShearStress, kNormalStress, kShearFriction, kFriction, kBearing, kFacetContacts,
                        kFootingPressure, kFootingSettlement, kLayerDeflection, kLayerTension };
  struct Column {
    Quantity quantity;
    int index = 0;      // wall or constraint group
    int component = 0;  // x, y, z of a set force
  };
  void build(const de::ParticleSet* restored, const SampleSetup* setup, const PreparationHooks& hooks);
  void build_de(const de::ParticleSet* restored, const PreparationHooks& hooks);
  void build_fe();
  void build_columns();
  [[nodiscard]] double layer_deflection(int layer) const;
  [[nodiscard]] double layer_tension(int layer) const;

  const CaseDescription* c_;
  std::unique_ptr<de::Solver> de_;
  std::unique_ptr<fe::RelaxationSolver> fe_;
  std::unique_ptr<coupling::CoupledSolver> coupled_;
  Index cleared_ = 0;
  bool sample_restored_ = false;
  bool footing_moving_ = false;  // a footing velocity stage has not reached its settlement yet
  double footing_target_ = 0.0;  // settlement at which it stops [m]
  std::vector<std::vector<Index>> layer_elements_;  // elements of each geogrid layer
  std::vector<std::string> constrained_sets_;
  Index clamp_group_ = -1;
  Vec3 clamp_direction_ = Vec3::UnitX();
  std::vector<SeriesInfo> series_;
  std::vector<Column> columns_;
  std::vector<Vec3> initial_positions_;
  std::optional<SamplePreparationReport> preparation_;
  // Calibration tests (triaxial:, direct_shear:), see fedem/scene/calibration_measures.hpp.
  std::optional<TriaxialCell> triaxial_;
  std::optional<ShearBox> shear_box_;
};

}  // namespace fedem::scene
