#pragma once
/// Solver objects built from a CaseDescription, and only those it declares (DESIGN §2): a case
/// without a sample has no DE solver, a case without a mesh no FE solver and no interface
/// facets. Also measures the time series the case asked for.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fedem/de/solver.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "fedem/scene/case_description.hpp"
#include "fedem/scene/calibration_measures.hpp"
#include "fedem/scene/sample_preparation.hpp"

namespace fedem::scene {

class Scene {
 public:
  /// Build the solvers (loads a text sample, generates one, constrains node sets). Throws
  /// InputError for a sample or mesh that the solvers refuse.
  explicit Scene(const CaseDescription& description);

  [[nodiscard]] bool has_de() const { return de_ != nullptr; }
  [[nodiscard]] bool has_fe() const { return fe_ != nullptr; }
  /// FE-DE interface facets (built only by coupled cases).
  [[nodiscard]] bool has_facets() const { return false; }
  de::Solver& de() { return *de_; }
  [[nodiscard]] const de::Solver& de() const { return *de_; }
  fe::RelaxationSolver& fe() { return *fe_; }
  [[nodiscard]] const fe::RelaxationSolver& fe() const { return *fe_; }
  [[nodiscard]] const CaseDescription& description() const { return *c_; }
  /// How a packed or deposited sample's preparation ended (absent for other samples).
  [[nodiscard]] const std::optional<SamplePreparationReport>& sample_preparation() const { return preparation_; }

  /// Apply a stage's boundary actions (wall controls, clamp and prescribed motions).
  void start_stage(const StageSpec& stage);
  /// One step of the scene (a DE step; an FE step in an FE-only case).
  void step();
  [[nodiscard]] double time() const;
  [[nodiscard]] long steps() const;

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
  enum class Quantity { kTime, kStage, kSteps, kUnbalanced, kKinetic, kWallStress, kWallPosition, kFeResidual,
                        kClampDisplacement, kClampForce, kClampStrain, kClampForcePerWidth, kSetForce, kAxialStrain,
                        kVolumetricStrain, kSigma1, kSigma3, kDeviator, kTriaxialFriction, kShearDisplacement,
                        kShearStress, kNormalStress, kShearFriction };
  struct Column {
    Quantity quantity;
    int index = 0;      // wall or constraint group
    int component = 0;  // x, y, z of a set force
  };
  const CaseDescription* c_;
  std::unique_ptr<de::Solver> de_;
  std::unique_ptr<fe::RelaxationSolver> fe_;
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
