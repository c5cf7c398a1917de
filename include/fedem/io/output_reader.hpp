#pragma once
/// Read-only access to a fedem-run output file (layout: fedem/io/hdf5_writer.hpp): the recorded
/// series, the root attributes (case and build information), the stage table and the summary.
/// Used by tools that post-process a run in C++ (reference curves, apps/fedem-reference).
#include <memory>
#include <string>
#include <vector>

namespace fedem::io {

/// One recorded time series.
struct OutputSeries {
  std::string name;
  std::string units;
  std::string meaning;
  std::vector<double> values;
};

/// A profile recorded at one stage end (/profiles/<name>/stage_NNN): the FE displacement at the
/// mesh nodes along a line, and with `quantity: tension` the members' mean section force there.
struct OutputProfile {
  std::vector<double> s;             ///< distance along the line from its start point [m]
  std::vector<double> displacement;  ///< K×3 row-major nodal displacement [m]
  std::vector<double> tension;       ///< K mean longitudinal section force P [N] (empty if not recorded)
  /// Displacement component `axis` (0 x, 1 y, 2 z) of point k [m].
  [[nodiscard]] double u(std::size_t k, int axis) const { return displacement[3 * k + static_cast<std::size_t>(axis)]; }
};

class OutputFile {
 public:
  /// Opens `path`; throws InputError naming it if it is missing or not a fedem output
  /// (root attribute format = "fedem-output").
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  [[nodiscard]] const std::string& path() const { return path_; }
  /// Names of the recorded series (alphabetical, as HDF5 lists them).
  [[nodiscard]] std::vector<std::string> series_names() const;
  /// A recorded series; throws InputError naming the file, the series and the ones present.
  [[nodiscard]] OutputSeries series(const std::string& name) const;
  /// Root string attribute (case_file, case_text, case_effective, fedem_version, build_type,
  /// compiler); "" if absent.
  [[nodiscard]] std::string attribute(const std::string& name) const;
  /// The profile `name` recorded at the end of stage `stage` (0-based); throws InputError naming
  /// the file, profile and stage if it was not recorded.
  [[nodiscard]] OutputProfile profile(const std::string& name, long stage) const;
  /// Number of finished stages in /stages.
  [[nodiscard]] long stage_count() const;
  /// Names of the finished stages, in order (/stages/name).
  [[nodiscard]] std::vector<std::string> stage_names() const;
  /// True if the run wrote its summary group (it finished).
  [[nodiscard]] bool has_summary() const;
  /// Numeric attribute of /summary (wall_seconds, cpu_seconds, particles, elements, de_steps,
  /// fe_steps, stages, converged); throws InputError if the run has no summary.
  [[nodiscard]] double summary(const std::string& name) const;
  /// String attribute of /summary (bearing_capacity_criterion); throws InputError if absent.
  [[nodiscard]] std::string summary_text(const std::string& name) const;
  /// True if the run's /summary has the attribute (the bearing_capacity* ones: footing cases).
  [[nodiscard]] bool has_summary_attribute(const std::string& name) const;

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

/// Rows of a recording that end a stage: row i where the stage index changes after it, and the
/// last row (the runner records every stage end, fedem/scene/stage_runner.hpp).
std::vector<std::size_t> stage_end_rows(const std::vector<double>& stage);

/// Rows of a recording compared with a reference curve (references[].model_points and
/// .from_stage): every row, or the stage-end rows only, of the stages from `from_stage`
/// (0-based index) on.
std::vector<std::size_t> reference_rows(const std::vector<double>& stage, bool stage_ends_only, int from_stage);

}  // namespace fedem::io
