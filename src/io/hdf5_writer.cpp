#include "fedem/io/hdf5_writer.hpp"

#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>

#include "detail/hdf5_util.hpp"
#include "fedem/build_info.hpp"
#include "fedem/core/error.hpp"
#include "fedem/fe/section_force.hpp"
#include "fedem/io/xdmf_writer.hpp"

namespace fedem::io {

using detail::H5Handle;

namespace {

const char* const kDoubleStageFields[] = {"end_time", "unbalanced_force", "fe_residual", "servo_error"};
const char* const kIntStageFields[] = {"converged", "steps"};
const char* const kStringStageFields[] = {"name", "reason"};

}  // namespace

struct Hdf5Writer::Impl {
  H5Handle file;
  std::vector<std::string> names;
  std::vector<H5Handle> series;
  std::map<std::string, H5Handle> stage_fields;
  std::vector<XdmfSnapshot> snapshots;
  H5Handle string_type = detail::string_type();
};

Hdf5Writer::Hdf5Writer(std::string path, std::unique_ptr<Impl> impl) : path_(std::move(path)), impl_(std::move(impl)) {}
Hdf5Writer::~Hdf5Writer() = default;

std::string Hdf5Writer::xdmf_path(const std::string& h5_path) {
  return std::filesystem::path(h5_path).replace_extension(".xmf").string();
}

std::unique_ptr<Hdf5Writer> Hdf5Writer::create(const std::string& path, const scene::CaseDescription& c,
                                               const std::vector<scene::SeriesInfo>& series, bool overwrite) {
  if (!overwrite && std::filesystem::exists(path))
    throw InputError(path + ": the output file exists (use --overwrite to replace it)");
  auto impl = std::make_unique<Impl>();
  impl->file = H5Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!impl->file.valid()) throw InputError(path + ": cannot create the output file");
  const hid_t f = impl->file.get();
  detail::write_attribute(f, "format", std::string("fedem-output"));
  detail::write_attribute(f, "format_version", 1L);
  detail::write_attribute(f, "case_file", c.source);
  detail::write_attribute(f, "case_text", c.text);
  detail::write_attribute(f, "case_effective", c.effective);
  detail::write_attribute(f, "fedem_version", std::string(build::version));
  detail::write_attribute(f, "build_type", std::string(build::build_type));
  detail::write_attribute(f, "compiler", std::string(build::compiler));
  H5Handle g = detail::create_group(f, "series");
  for (const scene::SeriesInfo& s : series) {
    H5Handle d = detail::create_extendible(g.get(), s.name, H5T_NATIVE_DOUBLE);
    detail::write_attribute(d.get(), "units", s.units);
    detail::write_attribute(d.get(), "meaning", s.meaning);
    impl->names.push_back(s.name);
    impl->series.push_back(std::move(d));
  }
  H5Handle st = detail::create_group(f, "stages");
  for (const char* n : kDoubleStageFields) impl->stage_fields[n] = detail::create_extendible(st.get(), n, H5T_NATIVE_DOUBLE);
  for (const char* n : kIntStageFields) impl->stage_fields[n] = detail::create_extendible(st.get(), n, H5T_NATIVE_INT64);
  for (const char* n : kStringStageFields)
    impl->stage_fields[n] = detail::create_extendible(st.get(), n, impl->string_type.get());
  detail::create_group(f, "snapshots");
  detail::create_group(f, "profiles");
  std::unique_ptr<Hdf5Writer> w(new Hdf5Writer(path, std::move(impl)));
  w->flush();
  return w;
}

std::unique_ptr<Hdf5Writer> Hdf5Writer::reopen(const std::string& path, const std::vector<scene::SeriesInfo>& series,
                                               long records, int stages) {
  auto impl = std::make_unique<Impl>();
  impl->file = H5Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  if (!impl->file.valid()) throw InputError(path + ": cannot reopen the output file to resume");
  const hid_t f = impl->file.get();
  for (const scene::SeriesInfo& s : series) {
    if (!detail::exists(f, "/series/" + s.name)) throw InputError(path + ": has no series '" + s.name + "' to resume");
    H5Handle d(detail::check(H5Dopen2(f, ("/series/" + s.name).c_str(), H5P_DEFAULT), "open series " + s.name));
    detail::set_size(d.get(), static_cast<std::size_t>(records));
    impl->names.push_back(s.name);
    impl->series.push_back(std::move(d));
  }
  auto open_field = [&](const char* n) {
    H5Handle d(detail::check(H5Dopen2(f, (std::string("/stages/") + n).c_str(), H5P_DEFAULT), "open stage field"));
    detail::set_size(d.get(), static_cast<std::size_t>(stages));
    impl->stage_fields[n] = std::move(d);
  };
  for (const char* n : kDoubleStageFields) open_field(n);
  for (const char* n : kIntStageFields) open_field(n);
  for (const char* n : kStringStageFields) open_field(n);
  // Drop snapshots and profiles of stages the checkpoint had not finished; keep the others.
  H5Handle snaps = detail::open_group(f, "snapshots");
  for (int s = 0;; ++s) {
    const std::string name = detail::stage_group(s);
    if (H5Lexists(snaps.get(), name.c_str(), H5P_DEFAULT) <= 0) {
      if (s >= stages) break;
      continue;
    }
    if (s >= stages) {
      H5Ldelete(snaps.get(), name.c_str(), H5P_DEFAULT);
      continue;
    }
    H5Handle g = detail::open_group(snaps.get(), name);
    XdmfSnapshot x;
    x.group = "/snapshots/" + name;
    x.name = detail::read_string_attribute(g.get(), "name");
    x.time = detail::read_double_attribute(g.get(), "time");
    x.particles = detail::read_long_attribute(g.get(), "particles");
    x.nodes = detail::read_long_attribute(g.get(), "nodes");
    x.elements = detail::read_long_attribute(g.get(), "elements");
    impl->snapshots.push_back(x);
  }
  H5Handle profiles = detail::open_group(f, "profiles");
  hsize_t count = 0;
  H5Gget_num_objs(profiles.get(), &count);
  for (hsize_t k = 0; k < count; ++k) {
    char buf[256];
    H5Gget_objname_by_idx(profiles.get(), k, buf, sizeof buf);
    H5Handle p = detail::open_group(profiles.get(), buf);
    for (int s = stages;; ++s) {
      const std::string name = detail::stage_group(s);
      if (H5Lexists(p.get(), name.c_str(), H5P_DEFAULT) <= 0) break;
      H5Ldelete(p.get(), name.c_str(), H5P_DEFAULT);
    }
  }
  if (H5Lexists(f, "summary", H5P_DEFAULT) > 0) H5Ldelete(f, "summary", H5P_DEFAULT);
  std::unique_ptr<Hdf5Writer> w(new Hdf5Writer(path, std::move(impl)));
  write_xdmf(xdmf_path(path), std::filesystem::path(path).filename().string(), w->impl_->snapshots);
  w->flush();
  return w;
}

void Hdf5Writer::flush() { H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL); }

void Hdf5Writer::record(const std::vector<double>& row) {
  if (row.size() != impl_->series.size()) throw Error("Hdf5Writer::record: row size does not match the series");
  for (std::size_t k = 0; k < row.size(); ++k) detail::append(impl_->series[k].get(), H5T_NATIVE_DOUBLE, &row[k]);
  flush();
}

std::vector<double> Hdf5Writer::series(const std::string& name) const {
  return detail::read_doubles(impl_->file.get(), "/series/" + name);
}

void Hdf5Writer::stage_end(int stage, const scene::StageResult& r, const scene::Scene& scene, bool snapshot) {
  auto put_d = [&](const char* n, double v) { detail::append(impl_->stage_fields.at(n).get(), H5T_NATIVE_DOUBLE, &v); };
  auto put_i = [&](const char* n, std::int64_t v) { detail::append(impl_->stage_fields.at(n).get(), H5T_NATIVE_INT64, &v); };
  auto put_s = [&](const char* n, const std::string& v) {
    const char* p = v.c_str();
    detail::append(impl_->stage_fields.at(n).get(), impl_->string_type.get(), &p);
  };
  put_d("end_time", r.end_time);
  put_d("unbalanced_force", r.unbalanced_force);
  put_d("fe_residual", r.fe_residual);
  put_d("servo_error", r.servo_error);
  put_i("converged", r.converged ? 1 : 0);
  put_i("steps", r.steps);
  put_s("name", r.name);
  put_s("reason", r.reason);

  const hid_t f = impl_->file.get();
  const scene::CaseDescription& c = scene.description();
  if (scene.has_fe() && !c.outputs.profiles.empty()) {
    H5Handle profiles = detail::open_group(f, "profiles");
    for (const scene::ProfileSpec& p : c.outputs.profiles) {
      H5Handle g = H5Lexists(profiles.get(), p.name.c_str(), H5P_DEFAULT) > 0 ? detail::open_group(profiles.get(), p.name)
                                                                             : detail::create_group(profiles.get(), p.name);
      H5Handle s = detail::create_group(g.get(), detail::stage_group(stage));
      const auto pts = scene.fe().displacement_profile(p.point, p.direction, p.tolerance);
      std::vector<double> sv, pos, disp;
      for (const auto& q : pts) {
        sv.push_back(q.s);
        pos.insert(pos.end(), {q.position.x(), q.position.y(), q.position.z()});
        disp.insert(disp.end(), {q.displacement.x(), q.displacement.y(), q.displacement.z()});
      }
      detail::write_doubles(s.get(), "s", sv.data(), sv.size());
      detail::write_doubles(s.get(), "position", pos.data(), pts.size(), 3);
      detail::write_doubles(s.get(), "displacement", disp.data(), pts.size(), 3);
      if (p.tension) {
        // Mean tensile force of the longitudinal members at the node plane of each point
        // (Fig. 7's P_xx); NaN where the plane cuts no longitudinal member.
        const fe::RelaxationSolver& fe = scene.fe();
        const fe::ElasticMaterial material(c.materials.structure->young_modulus, c.materials.structure->poisson_ratio,
                                           c.materials.structure->density);
        const fe::SectionModel model{fe.mesh(), material, fe.settings().element, fe.settings().kinematics};
        std::vector<double> tension;
        tension.reserve(pts.size());
        for (const auto& q : pts) {
          double t = std::numeric_limits<double>::quiet_NaN();
          try {
            t = fe::mean_longitudinal_section_force(model, fe.displacements(), {p.point + q.s * p.direction, p.direction});
          } catch (const InputError&) {
          }
          tension.push_back(t);
        }
        detail::write_doubles(s.get(), "tension", tension.data(), tension.size());
      }
      detail::write_attribute(s.get(), "time", r.end_time);
    }
  }
  if (scene.has_de() && !c.outputs.stress_cells.empty()) {
    H5Handle profiles = detail::open_group(f, "profiles");
    for (const scene::StressCellSpec& p : c.outputs.stress_cells) {
      H5Handle g = H5Lexists(profiles.get(), p.name.c_str(), H5P_DEFAULT) > 0 ? detail::open_group(profiles.get(), p.name)
                                                                             : detail::create_group(profiles.get(), p.name);
      H5Handle s = detail::create_group(g.get(), detail::stage_group(stage));
      const auto cells = scene.stress_profile(p);
      std::vector<double> dist, centre, stress;
      std::vector<std::int64_t> contacts;
      for (const auto& q : cells) {
        dist.push_back(q.distance);
        centre.insert(centre.end(), {q.centre.x(), q.centre.y(), q.centre.z()});
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) stress.push_back(q.stress(i, j));
        contacts.push_back(static_cast<std::int64_t>(q.contacts));
      }
      detail::write_doubles(s.get(), "distance", dist.data(), dist.size());
      detail::write_doubles(s.get(), "centre", centre.data(), cells.size(), 3);
      detail::write_doubles(s.get(), "stress", stress.data(), cells.size(), 9);
      detail::write_ints(s.get(), "contacts", contacts.data(), contacts.size());
      detail::write_attribute(s.get(), "time", r.end_time);
      detail::write_attribute(s.get(), "units", std::string("distance, centre: m; stress: Pa, compression > 0, row-major 3x3"));
    }
  }
  if (snapshot) {
    H5Handle snaps = detail::open_group(f, "snapshots");
    H5Handle g = detail::create_group(snaps.get(), detail::stage_group(stage));
    XdmfSnapshot x;
    x.group = "/snapshots/" + detail::stage_group(stage);
    x.name = r.name;
    x.time = r.end_time;
    if (scene.has_de()) {
      const de::ParticleSet& p = scene.de().particles();
      const std::size_t n = p.radius.size();
      std::vector<double> pos(3 * n), disp(3 * n), vel(3 * n);
      for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a) {
          pos[3 * i + static_cast<std::size_t>(a)] = p.position[i][a];
          disp[3 * i + static_cast<std::size_t>(a)] = p.position[i][a] - scene.initial_positions()[i][a];
          vel[3 * i + static_cast<std::size_t>(a)] = p.velocity[i][a];
        }
      H5Handle pg = detail::create_group(g.get(), "particles");
      detail::write_doubles(pg.get(), "position", pos.data(), n, 3);
      detail::write_doubles(pg.get(), "displacement", disp.data(), n, 3);
      detail::write_doubles(pg.get(), "velocity", vel.data(), n, 3);
      detail::write_doubles(pg.get(), "radius", p.radius.data(), n);
      // 0 … N−1: the XDMF companion's vertex cells, so a reader sees the spheres as cells too.
      std::vector<std::int64_t> vertex(n);
      std::iota(vertex.begin(), vertex.end(), std::int64_t{0});
      detail::write_ints(pg.get(), "vertex", vertex.data(), n);
      x.particles = static_cast<long>(n);
    }
    if (scene.has_fe()) {
      const fe::RelaxationSolver& s = scene.fe();
      const fe::Mesh& m = s.mesh();
      const std::size_t nn = m.nodes.size(), ne = m.elements.size();
      std::vector<double> pos(3 * nn), disp(3 * nn), stress(6 * ne);
      std::vector<std::int64_t> conn(8 * ne);
      for (std::size_t i = 0; i < nn; ++i) {
        const Vec3 u = s.displacement(static_cast<Index>(i));
        for (int a = 0; a < 3; ++a) {
          disp[3 * i + static_cast<std::size_t>(a)] = u[a];
          pos[3 * i + static_cast<std::size_t>(a)] = m.nodes[i][a] + u[a];
        }
      }
      const auto gauss = s.gauss_stresses();
      for (std::size_t e = 0; e < ne; ++e) {
        for (int k = 0; k < 8; ++k) conn[8 * e + static_cast<std::size_t>(k)] = m.elements[e][static_cast<std::size_t>(k)];
        const auto mean = gauss[e].rowwise().mean();
        for (int k = 0; k < 6; ++k) stress[6 * e + static_cast<std::size_t>(k)] = mean(k);
      }
      H5Handle mg = detail::create_group(g.get(), "mesh");
      detail::write_doubles(mg.get(), "position", pos.data(), nn, 3);
      detail::write_doubles(mg.get(), "displacement", disp.data(), nn, 3);
      detail::write_ints(mg.get(), "connectivity", conn.data(), ne, 8);
      detail::write_doubles(mg.get(), "stress", stress.data(), ne, 6);
      // The same components one dataset each, for the XDMF companion (xdmf_writer.hpp: readers
      // do not agree on the order of a 6-component tensor).
      std::vector<double> component(ne);
      for (std::size_t k = 0; k < kStressComponentNames.size(); ++k) {
        for (std::size_t e = 0; e < ne; ++e) component[e] = stress[6 * e + k];
        detail::write_doubles(mg.get(), kStressComponentNames[k], component.data(), ne);
      }
      x.nodes = static_cast<long>(nn);
      x.elements = static_cast<long>(ne);
    }
    detail::write_attribute(g.get(), "name", r.name);
    detail::write_attribute(g.get(), "stage", static_cast<long>(stage));
    detail::write_attribute(g.get(), "time", r.end_time);
    detail::write_attribute(g.get(), "particles", x.particles);
    detail::write_attribute(g.get(), "nodes", x.nodes);
    detail::write_attribute(g.get(), "elements", x.elements);
    impl_->snapshots.push_back(x);
    flush();
    write_xdmf(xdmf_path(path_), std::filesystem::path(path_).filename().string(), impl_->snapshots);
  }
  flush();
}

void Hdf5Writer::write_sample_preparation(const scene::SamplePreparationReport& r) {
  const hid_t f = impl_->file.get();
  H5Handle g = H5Lexists(f, "sample_preparation", H5P_DEFAULT) > 0 ? detail::open_group(f, "sample_preparation")
                                                                   : detail::create_group(f, "sample_preparation");
  detail::write_attribute(g.get(), "method", std::string(r.method == scene::PackingMethod::kPack ? "pack" : "deposit"));
  detail::write_attribute(g.get(), "porosity", r.porosity);
  detail::write_attribute(g.get(), "surface", r.surface);
  detail::write_attribute(g.get(), "unbalanced_force", r.unbalanced_force_ratio);
  detail::write_attribute(g.get(), "steps", r.steps);
  detail::write_attribute(g.get(), "converged", static_cast<long>(r.converged ? 1 : 0));
  detail::write_attribute(g.get(), "message", r.message);
}

void Hdf5Writer::write_summary(const RunSummary& s) {
  const hid_t f = impl_->file.get();
  if (H5Lexists(f, "summary", H5P_DEFAULT) > 0) H5Ldelete(f, "summary", H5P_DEFAULT);
  H5Handle g = detail::create_group(f, "summary");
  detail::write_attribute(g.get(), "wall_seconds", s.wall_seconds);
  detail::write_attribute(g.get(), "cpu_seconds", s.cpu_seconds);
  detail::write_attribute(g.get(), "processes", static_cast<long>(s.processes));
  detail::write_attribute(g.get(), "particles", s.particles);
  detail::write_attribute(g.get(), "elements", s.elements);
  detail::write_attribute(g.get(), "de_steps", s.de_steps);
  detail::write_attribute(g.get(), "fe_steps", s.fe_steps);
  detail::write_attribute(g.get(), "stages", static_cast<long>(s.stages));
  detail::write_attribute(g.get(), "stages_not_run", static_cast<long>(s.stages_not_run));
  detail::write_attribute(g.get(), "converged", static_cast<long>(s.converged ? 1 : 0));
  if (s.footing) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::optional<scene::BearingCapacity>& b = s.bearing_capacity;
    const bool runaway = b && b->criterion == scene::BearingCapacity::Criterion::kRunaway;
    detail::write_attribute(g.get(), "bearing_capacity", b ? b->pressure : nan);
    detail::write_attribute(g.get(), "bearing_capacity_settlement", b && b->stage >= 0 ? b->settlement : nan);
    detail::write_attribute(g.get(), "bearing_capacity_stage", static_cast<long>(b ? b->stage : -1));
    detail::write_attribute(g.get(), "bearing_capacity_failed_pressure", runaway ? b->failed_pressure : nan);
    detail::write_attribute(g.get(), "bearing_capacity_failed_stage", static_cast<long>(runaway ? b->failed_stage : -1));
    detail::write_attribute(g.get(), "bearing_capacity_criterion",
                            std::string(b ? scene::criterion_name(b->criterion) : s.footing_curve_recorded ? "none" : "not recorded"));
  }
  H5Handle errors = detail::create_group(g.get(), "errors");
  for (const scene::ReferenceError& e : s.errors) {
    H5Handle r = detail::create_group(errors.get(), e.name);
    detail::write_attribute(r.get(), "points", e.points);
    detail::write_attribute(r.get(), "rms_abs", e.rms_abs);
    detail::write_attribute(r.get(), "max_abs", e.max_abs);
    detail::write_attribute(r.get(), "rms_rel", e.rms_rel);
    detail::write_attribute(r.get(), "max_rel", e.max_rel);
  }
  flush();
}

}  // namespace fedem::io
