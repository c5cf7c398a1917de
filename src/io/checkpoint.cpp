#include "fedem/io/checkpoint.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "detail/hdf5_util.hpp"
#include "detail/state_archive.hpp"
#include "fedem/core/error.hpp"

namespace fedem::io {

using detail::H5Handle;

namespace {

constexpr const char* kRunFormat = "fedem-checkpoint";
constexpr const char* kPreparationFormat = "fedem-preparation-checkpoint";
constexpr const char* kBedFormat = "fedem-deposit-bed";

void put_format(hid_t f, const char* format) {
  detail::write_attribute(f, "format", std::string(format));
  detail::write_attribute(f, "layout", kStateFileLayout);
}

/// Files of another layout (the state fields differ) are refused with what to do.
void check_layout(hid_t f, const std::string& path) {
  const long layout = H5Aexists(f, "layout") > 0 ? detail::read_long_attribute(f, "layout") : 1;
  if (layout != kStateFileLayout)
    throw InputError(path + ": written by another version of fedem (file layout " + std::to_string(layout) +
                     ", this one reads " + std::to_string(kStateFileLayout) + "): run the case again without --resume");
}

void put_run_time(hid_t f, const RunTime& t) {
  detail::write_attribute(f, "wall_seconds", t.wall_seconds);
  detail::write_attribute(f, "cpu_seconds", t.cpu_seconds);
  detail::write_attribute(f, "processes", static_cast<long>(t.processes));
}

/// Absent in checkpoints written before the run time was kept: counted from zero.
RunTime get_run_time(hid_t f) {
  RunTime t;
  if (H5Aexists(f, "wall_seconds") <= 0) return t;
  t.wall_seconds = detail::read_double_attribute(f, "wall_seconds");
  t.cpu_seconds = detail::read_double_attribute(f, "cpu_seconds");
  t.processes = static_cast<int>(detail::read_long_attribute(f, "processes"));
  return t;
}

void put_de(hid_t f, const de::SolverState& s) { detail::put_state<de::Solver>(f, "de", s); }

/// The walls take the names of the case's walls at their places.
de::SolverState get_de(hid_t f, const std::vector<std::string>& wall_names) {
  de::SolverState s = detail::get_state<de::Solver, de::SolverState>(f, "de");
  if (s.walls.size() != wall_names.size()) throw InputError("checkpoint: its walls do not match the case");
  for (std::size_t i = 0; i < s.walls.size(); ++i) s.walls[i].name = wall_names[i];
  return s;
}

void put_fe(hid_t f, const fe::RelaxationState& s) { detail::put_state<fe::RelaxationSolver>(f, "fe", s); }
fe::RelaxationState get_fe(hid_t f) { return detail::get_state<fe::RelaxationSolver, fe::RelaxationState>(f, "fe"); }

void put_coupled(hid_t f, const coupling::CoupledState& s) { detail::put_state<coupling::CoupledSolver>(f, "coupled", s); }
coupling::CoupledState get_coupled(hid_t f) {
  return detail::get_state<coupling::CoupledSolver, coupling::CoupledState>(f, "coupled");
}

void put_runner(hid_t f, const scene::RunnerState& r) {
  H5Handle g = detail::create_group(f, "runner");
  const hid_t h = g.get();
  detail::write_attribute(h, "stage", static_cast<long>(r.stage));
  detail::write_attribute(h, "stage_started", static_cast<long>(r.stage_started));
  detail::write_attribute(h, "stage_steps", r.stage_steps);
  detail::write_attribute(h, "stage_start_time", r.stage_start_time);
  detail::write_attribute(h, "steps_since_record", r.steps_since_record);
  detail::write_attribute(h, "records", r.records);
  detail::write_attribute(h, "drift_start_steps", r.drift_start_steps);
  detail::write_attribute(h, "drift_start_force", r.drift_start_force);
  detail::write_attribute(h, "results", static_cast<long>(r.results.size()));
  for (std::size_t k = 0; k < r.results.size(); ++k) {
    const scene::StageResult& s = r.results[k];
    H5Handle q = detail::create_group(h, "result_" + std::to_string(k));
    detail::write_attribute(q.get(), "name", s.name);
    detail::write_attribute(q.get(), "converged", static_cast<long>(s.converged));
    detail::write_attribute(q.get(), "steps", s.steps);
    detail::write_attribute(q.get(), "end_time", s.end_time);
    detail::write_attribute(q.get(), "unbalanced_force", s.unbalanced_force);
    detail::write_attribute(q.get(), "fe_residual", s.fe_residual);
    detail::write_attribute(q.get(), "servo_error", s.servo_error);
    detail::write_attribute(q.get(), "reason", s.reason);
  }
}

scene::RunnerState get_runner(hid_t f) {
  H5Handle g = detail::open_group(f, "runner");
  const hid_t h = g.get();
  scene::RunnerState r;
  r.stage = static_cast<int>(detail::read_long_attribute(h, "stage"));
  r.stage_started = detail::read_long_attribute(h, "stage_started") != 0;
  r.stage_steps = detail::read_long_attribute(h, "stage_steps");
  r.stage_start_time = detail::read_double_attribute(h, "stage_start_time");
  r.steps_since_record = detail::read_long_attribute(h, "steps_since_record");
  r.records = detail::read_long_attribute(h, "records");
  r.drift_start_steps = detail::read_long_attribute(h, "drift_start_steps");
  r.drift_start_force = detail::read_double_attribute(h, "drift_start_force");
  const long n = detail::read_long_attribute(h, "results");
  for (long k = 0; k < n; ++k) {
    H5Handle q = detail::open_group(h, "result_" + std::to_string(k));
    scene::StageResult s;
    s.name = detail::read_string_attribute(q.get(), "name");
    s.converged = detail::read_long_attribute(q.get(), "converged") != 0;
    s.steps = detail::read_long_attribute(q.get(), "steps");
    s.end_time = detail::read_double_attribute(q.get(), "end_time");
    s.unbalanced_force = detail::read_double_attribute(q.get(), "unbalanced_force");
    s.fe_residual = detail::read_double_attribute(q.get(), "fe_residual");
    s.servo_error = detail::read_double_attribute(q.get(), "servo_error");
    s.reason = detail::read_string_attribute(q.get(), "reason");
    r.results.push_back(s);
  }
  return r;
}

/// A preparation report as attributes of `g`.
void put_report(hid_t g, const scene::SamplePreparationReport& r) {
  detail::write_attribute(g, "method", static_cast<long>(r.method));
  detail::write_attribute(g, "porosity", r.porosity);
  detail::write_attribute(g, "surface", r.surface);
  detail::write_attribute(g, "unbalanced_force", r.unbalanced_force_ratio);
  detail::write_attribute(g, "steps", r.steps);
  detail::write_attribute(g, "levelled", r.levelled);
  detail::write_attribute(g, "converged", static_cast<long>(r.converged));
  detail::write_attribute(g, "message", r.message);
}

scene::SamplePreparationReport get_report(hid_t g) {
  scene::SamplePreparationReport r;
  r.method = static_cast<scene::PackingMethod>(detail::read_long_attribute(g, "method"));
  r.porosity = detail::read_double_attribute(g, "porosity");
  r.surface = detail::read_double_attribute(g, "surface");
  r.unbalanced_force_ratio = detail::read_double_attribute(g, "unbalanced_force");
  r.steps = detail::read_long_attribute(g, "steps");
  r.levelled = detail::read_long_attribute(g, "levelled");
  r.converged = detail::read_long_attribute(g, "converged") != 0;
  r.message = detail::read_string_attribute(g, "message");
  return r;
}

void put_sample_setup(hid_t f, const scene::SampleSetup& s) {
  H5Handle g = detail::create_group(f, "sample_setup");
  detail::put_value(g.get(), "initial_positions", s.initial_positions);
  detail::write_attribute(g.get(), "cleared", static_cast<long>(s.cleared));
  detail::write_attribute(g.get(), "prepared", static_cast<long>(s.preparation.has_value()));
  if (s.preparation) put_report(g.get(), *s.preparation);
}

std::optional<scene::SampleSetup> get_sample_setup(hid_t f) {
  if (H5Lexists(f, "sample_setup", H5P_DEFAULT) <= 0) return std::nullopt;
  H5Handle g = detail::open_group(f, "sample_setup");
  scene::SampleSetup s;
  detail::get_value(g.get(), "initial_positions", s.initial_positions);
  s.cleared = static_cast<Index>(detail::read_long_attribute(g.get(), "cleared"));
  if (detail::read_long_attribute(g.get(), "prepared") != 0) s.preparation = get_report(g.get());
  return s;
}

}  // namespace

std::string checkpoint_path(const std::string& output_path) { return output_path + ".checkpoint"; }

Checkpoint make_checkpoint(const scene::Scene& scene, const scene::RunnerState& runner) {
  Checkpoint c;
  c.case_effective = scene.description().effective;
  c.runner = runner;
  if (scene.has_de()) c.de = scene.de().save_state();
  if (scene.has_fe()) c.fe = scene.fe().save_state();
  if (scene.has_facets()) c.coupled = scene.coupled().save_state();
  c.protocol = scene.protocol_state();
  if (scene.has_de()) c.sample = scene.sample_setup();
  return c;
}

void restore_checkpoint(scene::Scene& scene, const Checkpoint& c) {
  if (c.case_effective != scene.description().effective)
    throw InputError(scene.description().source + ": the case differs from the one the checkpoint was written for");
  if (scene.has_de() != c.de.has_value() || scene.has_fe() != c.fe.has_value() ||
      scene.has_facets() != c.coupled.has_value())
    throw InputError("checkpoint: its solvers do not match the case");
  if (c.de) scene.de().restore_state(*c.de);
  if (c.fe) scene.fe().restore_state(*c.fe);
  if (c.coupled) scene.coupled().restore_state(*c.coupled);  // after both solvers: it reads their states
  scene.restore_protocol_state(c.protocol);
}

std::unique_ptr<scene::Scene> resume_scene(const scene::CaseDescription& description, const Checkpoint& c) {
  if (c.case_effective != description.effective)
    throw InputError(description.source + ": the case differs from the one the checkpoint was written for");
  if (description.sample.has_value() != c.de.has_value()) throw InputError("checkpoint: its solvers do not match the case");
  if (c.de && !c.sample)
    throw InputError("checkpoint: it has no sample set-up (written by an older fedem-run): run the case again");
  auto scene = c.de ? std::make_unique<scene::Scene>(description, c.de->particles, *c.sample)
                    : std::make_unique<scene::Scene>(description);
  restore_checkpoint(*scene, c);
  return scene;
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  const std::string tmp = path + ".partial";
  {
    H5Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!f.valid()) throw Error("cannot create checkpoint " + tmp);
    put_format(f.get(), kRunFormat);
    detail::write_attribute(f.get(), "case_effective", c.case_effective);
    put_run_time(f.get(), c.run_time);
    put_runner(f.get(), c.runner);
    detail::write_attribute(f.get(), "footing_moving", static_cast<long>(c.protocol.footing_moving));
    detail::write_attribute(f.get(), "footing_target", c.protocol.footing_target);
    detail::put_value(f.get(), "clamp_direction", std::vector<Vec3>{c.protocol.clamp_direction});
    detail::write_attribute(f.get(), "triaxial_height", c.protocol.triaxial.height);
    detail::write_attribute(f.get(), "triaxial_volume", c.protocol.triaxial.volume);
    detail::write_attribute(f.get(), "shear_reference", c.protocol.shear_reference);
    if (c.de) {
      put_de(f.get(), *c.de);
      if (c.sample) put_sample_setup(f.get(), *c.sample);
    }
    if (c.fe) put_fe(f.get(), *c.fe);
    if (c.coupled) put_coupled(f.get(), *c.coupled);
  }
  std::filesystem::rename(tmp, path);
}

namespace {

std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> v;
  std::size_t begin = 0;
  for (std::size_t end; (end = s.find('\n', begin)) != std::string::npos; begin = end + 1) v.push_back(s.substr(begin, end - begin));
  return v;
}

void put_deposit(hid_t f, const scene::DepositProgress& p) {
  H5Handle d = detail::create_group(f, "deposit");
  detail::write_attribute(d.get(), "layers_done", static_cast<long>(p.layers_done));
  detail::write_attribute(d.get(), "steps", p.steps);
  detail::write_attribute(d.get(), "converged", static_cast<long>(p.converged));
  const de::LayerReport& l = p.last;
  detail::write_attribute(d.get(), "last_layer", static_cast<long>(l.layer));
  detail::write_attribute(d.get(), "last_added", static_cast<long>(l.added));
  detail::write_attribute(d.get(), "last_particles", static_cast<long>(l.particles));
  detail::write_attribute(d.get(), "last_surface", l.surface);
  detail::write_attribute(d.get(), "last_bed_porosity", l.bed_porosity);
  detail::write_attribute(d.get(), "last_unbalanced_force", l.unbalanced_force_ratio);
  detail::write_attribute(d.get(), "last_steps", l.steps);
  detail::write_attribute(d.get(), "last_settled", static_cast<long>(l.settled));
  std::vector<std::string> walls;
  for (const de::Wall& w : p.solver.walls) walls.push_back(w.name);
  detail::write_attribute(d.get(), "wall_names", join_lines(walls));
  put_de(d.get(), p.solver);
}

scene::DepositProgress get_deposit(hid_t f) {
  scene::DepositProgress p;
  H5Handle d = detail::open_group(f, "deposit");
  p.layers_done = static_cast<int>(detail::read_long_attribute(d.get(), "layers_done"));
  p.steps = detail::read_long_attribute(d.get(), "steps");
  p.converged = detail::read_long_attribute(d.get(), "converged") != 0;
  de::LayerReport& l = p.last;
  l.layer = static_cast<int>(detail::read_long_attribute(d.get(), "last_layer"));
  l.added = static_cast<Index>(detail::read_long_attribute(d.get(), "last_added"));
  l.particles = static_cast<Index>(detail::read_long_attribute(d.get(), "last_particles"));
  l.surface = detail::read_double_attribute(d.get(), "last_surface");
  l.bed_porosity = detail::read_double_attribute(d.get(), "last_bed_porosity");
  l.unbalanced_force_ratio = detail::read_double_attribute(d.get(), "last_unbalanced_force");
  l.steps = detail::read_long_attribute(d.get(), "last_steps");
  l.settled = detail::read_long_attribute(d.get(), "last_settled") != 0;
  p.solver = get_de(d.get(), split_lines(detail::read_string_attribute(d.get(), "wall_names")));
  return p;
}

/// Open the state file `path` (a `what`: checkpoint, deposit bed) and run `read` on it; an HDF5
/// failure inside becomes an InputError that names the file.
template <class Read>
auto read_state_file(const std::string& path, const std::string& what, const std::string& missing, Read&& read) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": " + missing);
  H5Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) throw InputError(path + ": cannot open the " + what);
  try {
    return read(f.get());
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    throw InputError(path + ": malformed " + what + " (" + e.what() + ")");
  }
}

}  // namespace

void write_deposit_bed(const std::string& path, const std::string& key, const scene::DepositProgress& bed) {
  // Runs sharing a cache may store the same bed at once: each writes its own temporary file.
  const std::string tmp = path + ".partial." + std::to_string(::getpid());
  {
    H5Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!f.valid()) throw Error("cannot create the deposit bed " + tmp);
    put_format(f.get(), kBedFormat);
    detail::write_attribute(f.get(), "key", key);
    put_deposit(f.get(), bed);
  }
  std::filesystem::rename(tmp, path);
}

scene::DepositProgress read_deposit_bed(const std::string& path, const std::string& key) {
  return read_state_file(path, "deposit bed", "no such deposit bed", [&](hid_t f) {
    if (detail::read_string_attribute(f, "format") != kBedFormat) throw InputError(path + ": not a fedem deposit bed");
    check_layout(f, path);
    if (detail::read_string_attribute(f, "key") != key) throw InputError(path + ": the bed of another deposit");
    return get_deposit(f);
  });
}

CheckpointKind checkpoint_kind(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no checkpoint to resume from");
  H5Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) throw InputError(path + ": cannot open the checkpoint");
  std::string format;
  try {
    format = detail::read_string_attribute(f.get(), "format");
  } catch (const Error&) {
    throw InputError(path + ": not a fedem checkpoint (no format attribute)");
  }
  if (format == kRunFormat) return CheckpointKind::kRun;
  if (format == kPreparationFormat) return CheckpointKind::kPreparation;
  throw InputError(path + ": not a fedem checkpoint (format '" + format + "')");
}

void write_preparation_checkpoint(const std::string& path, const PreparationCheckpoint& c) {
  const std::string tmp = path + ".partial";
  {
    H5Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!f.valid()) throw Error("cannot create checkpoint " + tmp);
    const scene::PreparationProgress& p = c.progress;
    put_format(f.get(), kPreparationFormat);
    detail::write_attribute(f.get(), "case_effective", c.case_effective);
    put_run_time(f.get(), c.run_time);
    detail::write_attribute(f.get(), "part", static_cast<long>(p.part));
    detail::write_attribute(f.get(), "parts_done", static_cast<long>(p.parts_done.size()));
    for (std::size_t k = 0; k < p.parts_done.size(); ++k) {
      H5Handle g = detail::create_group(f.get(), "part_report_" + std::to_string(k));
      put_report(g.get(), p.parts_done[k]);
    }
    detail::put_value(f.get(), "spheres_done", p.spheres_done);
    put_deposit(f.get(), p.deposit);
  }
  std::filesystem::rename(tmp, path);
}

PreparationCheckpoint read_preparation_checkpoint(const std::string& path, const scene::CaseDescription& description) {
  if (checkpoint_kind(path) != CheckpointKind::kPreparation) throw InputError(path + ": not a preparation checkpoint");
  return read_state_file(path, "checkpoint", "no checkpoint to resume from", [&](hid_t f) {
    check_layout(f, path);
    PreparationCheckpoint c;
    c.case_effective = detail::read_string_attribute(f, "case_effective");
    if (c.case_effective != description.effective)
      throw InputError(description.source + ": the case differs from the one the checkpoint was written for");
    c.run_time = get_run_time(f);
    scene::PreparationProgress& p = c.progress;
    p.part = static_cast<int>(detail::read_long_attribute(f, "part"));
    const long done = detail::read_long_attribute(f, "parts_done");
    for (long k = 0; k < done; ++k) {
      H5Handle g = detail::open_group(f, "part_report_" + std::to_string(k));
      p.parts_done.push_back(get_report(g.get()));
    }
    detail::get_value(f, "spheres_done", p.spheres_done);
    p.deposit = get_deposit(f);
    return c;
  });
}

Checkpoint read_checkpoint(const std::string& path, const scene::CaseDescription& description) {
  return read_state_file(path, "checkpoint", "no checkpoint to resume from", [&](hid_t f) {
    Checkpoint c;
    if (detail::read_string_attribute(f, "format") != kRunFormat) throw InputError(path + ": not a fedem checkpoint");
    check_layout(f, path);
    c.case_effective = detail::read_string_attribute(f, "case_effective");
    c.run_time = get_run_time(f);
    c.runner = get_runner(f);
    c.protocol.footing_moving = detail::read_long_attribute(f, "footing_moving") != 0;
    c.protocol.footing_target = detail::read_double_attribute(f, "footing_target");
    std::vector<Vec3> clamp;
    detail::get_value(f, "clamp_direction", clamp);
    if (clamp.size() != 1) throw InputError(path + ": malformed checkpoint (clamp_direction)");
    c.protocol.clamp_direction = clamp[0];
    c.protocol.triaxial.height = detail::read_double_attribute(f, "triaxial_height");
    c.protocol.triaxial.volume = detail::read_double_attribute(f, "triaxial_volume");
    c.protocol.shear_reference = detail::read_double_attribute(f, "shear_reference");
    if (H5Lexists(f, "fe", H5P_DEFAULT) > 0) c.fe = get_fe(f);
    if (H5Lexists(f, "coupled", H5P_DEFAULT) > 0) c.coupled = get_coupled(f);
    if (H5Lexists(f, "de", H5P_DEFAULT) > 0) {
      std::vector<std::string> names;
      for (const scene::WallSpec& w : description.walls) names.push_back(w.wall.name);
      c.de = get_de(f, names);
      c.sample = get_sample_setup(f);
    }
    return c;
  });
}

}  // namespace fedem::io
