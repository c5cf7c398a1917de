#pragma once
/// The HDF5 output of a run (HDF5 stays private to fedem_io). Layout:
///
///   /                      attributes format = "fedem-output", format_version = 1, case_file,
///                          case_text (as read), case_effective (defaults filled), fedem_version,
///                          build_type, compiler
///   /series/<name>         1-D float64, extendible and chunked, one entry per record;
///                          attributes units, meaning (names: docs/case_reference.md)
///   /stages/<field>        1-D extendible, one entry per finished stage: name (string),
///                          converged (int64 0/1), steps (int64), end_time, unbalanced_force,
///                          fe_residual, servo_error (float64), reason (string)
///   /snapshots/stage_NNN   attributes name, stage, time; at a stage end:
///       particles/position, displacement, velocity (N×3 float64 [m], [m], [m/s]), radius (N),
///            vertex (N int64, 0 … N−1: the XDMF companion's vertex cells)
///       mesh/position (deformed), displacement (M×3 [m]), connectivity (E×8 int64),
///            stress (E×6 [Pa], Voigt xx yy zz yz xz xy, mean of the 8 Gauss points), and the
///            same columns one dataset each: stress_xx, stress_yy, stress_zz, stress_yz,
///            stress_xz, stress_xy (E [Pa]; the XDMF companion's cell attributes)
///   /profiles/<name>/stage_NNN  s (K [m]), position (K×3 reference [m]), displacement (K×3 [m]),
///                          tension (K [N], quantity: tension; NaN where the node plane cuts no
///                          longitudinal member, e.g. at s < 0 on a rigid clamp lead)
///   /summary               attributes wall_seconds, cpu_seconds, particles, elements, de_steps,
///                          fe_steps, stages, converged; errors/<reference> with attributes
///                          rms_abs, max_abs, rms_rel, max_rel, points; footing cases also
///                          bearing_capacity [Pa], bearing_capacity_settlement [m],
///                          bearing_capacity_stage, bearing_capacity_failed_pressure [Pa],
///                          bearing_capacity_failed_stage (NaN / −1 where they do not apply, all
///                          NaN when the curve shows no failure) and bearing_capacity_criterion
///                          ("peak", "runaway", "none", "not recorded"; docs/bearing_capacity.md)
///
/// Every record is flushed to disk, so a killed run keeps what was written. The XDMF companion
/// (same name, .xmf) is rewritten after every snapshot.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fedem/scene/bearing_capacity.hpp"
#include "fedem/scene/reference_error.hpp"
#include "fedem/scene/stage_runner.hpp"

namespace fedem::io {

/// What the summary group and the summary table hold.
struct RunSummary {
  double wall_seconds = 0.0;  ///< over all the run's processes (a resumed run: its earlier parts too) [s]
  double cpu_seconds = 0.0;   ///< same [s]
  int processes = 1;          ///< processes the run took (1 + resumes)
  long particles = 0;
  long elements = 0;
  long de_steps = 0;
  long fe_steps = 0;
  int stages = 0;
  int stages_not_run = 0;     ///< stages left when the footing settled past footing.max_settlement
  bool converged = false;
  std::vector<scene::ReferenceError> errors;
  /// Footing cases: whether the curve was recorded (footing_pressure, footing_settlement and
  /// stage series), and its ultimate bearing capacity, absent when the curve shows no failure.
  bool footing = false;
  bool footing_curve_recorded = false;
  std::optional<scene::BearingCapacity> bearing_capacity;
};

class Hdf5Writer final : public scene::Recorder {
 public:
  /// Create `path` with the case and build information and empty series. Throws InputError if
  /// the file exists and !overwrite, Error if it cannot be created.
  static std::unique_ptr<Hdf5Writer> create(const std::string& path, const scene::CaseDescription& c,
                                            const std::vector<scene::SeriesInfo>& series, bool overwrite);
  /// Reopen an existing output for a resumed run, cutting the series back to `records` entries
  /// and the stage table and snapshots back to `stages` (what the checkpoint had seen).
  static std::unique_ptr<Hdf5Writer> reopen(const std::string& path, const std::vector<scene::SeriesInfo>& series,
                                            long records, int stages);
  ~Hdf5Writer() override;

  void record(const std::vector<double>& row) override;
  void stage_end(int stage, const scene::StageResult& result, const scene::Scene& scene, bool snapshot) override;
  /// Profiles of the FE displacement along the case's lines (called by stage_end).
  void write_summary(const RunSummary& summary);
  /// Attributes of /sample_preparation: how a packed or deposited sample ended.
  void write_sample_preparation(const scene::SamplePreparationReport& report);
  /// Values of one recorded series (so far).
  [[nodiscard]] std::vector<double> series(const std::string& name) const;
  void flush();
  [[nodiscard]] const std::string& path() const { return path_; }
  /// The XDMF companion's path (OUT.xmf for OUT.h5).
  static std::string xdmf_path(const std::string& h5_path);

 private:
  struct Impl;
  Hdf5Writer(std::string path, std::unique_ptr<Impl> impl);
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fedem::io
