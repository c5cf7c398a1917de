#include "fedem/io/checkpoint.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "detail/hdf5_util.hpp"
#include "fedem/core/error.hpp"

namespace fedem::io {

using detail::H5Handle;

namespace {

constexpr const char* kRunFormat = "fedem-checkpoint";
constexpr const char* kPreparationFormat = "fedem-preparation-checkpoint";
constexpr const char* kBedFormat = "fedem-deposit-bed";

// ---- Flattening helpers: every double is stored as a float64 (bit exact) -------------------

void put_vec3s(hid_t g, const std::string& name, const std::vector<Vec3>& v) {
  std::vector<double> flat(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int a = 0; a < 3; ++a) flat[3 * i + static_cast<std::size_t>(a)] = v[i][a];
  detail::write_doubles(g, name, flat.data(), v.size(), 3);
}
std::vector<Vec3> get_vec3s(hid_t g, const std::string& name) {
  const std::vector<double> flat = detail::read_doubles(g, name);
  std::vector<Vec3> v(flat.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return v;
}
template <class T>
void put_ints(hid_t g, const std::string& name, const std::vector<T>& v) {
  std::vector<std::int64_t> w(v.begin(), v.end());
  detail::write_ints(g, name, w.data(), w.size());
}
template <class T>
std::vector<T> get_ints(hid_t g, const std::string& name) {
  const std::vector<std::int64_t> w = detail::read_ints(g, name);
  std::vector<T> v(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) v[i] = static_cast<T>(w[i]);
  return v;
}
void put_doubles(hid_t g, const std::string& name, const std::vector<double>& v) {
  detail::write_doubles(g, name, v.data(), v.size());
}
void put_vector(hid_t g, const std::string& name, const Eigen::VectorXd& v) {
  detail::write_doubles(g, name, v.data(), static_cast<std::size_t>(v.size()));
}
Eigen::VectorXd get_vector(hid_t g, const std::string& name) {
  const std::vector<double> w = detail::read_doubles(g, name);
  return Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
}

void put_contacts(hid_t parent, const std::string& name, const de::ContactList& c) {
  H5Handle g = detail::create_group(parent, name);
  put_ints(g.get(), "a", c.a);
  put_ints(g.get(), "b", c.b);
  std::vector<Vec3> shear, rolling, normal;
  for (const de::ContactHistory& h : c.history) {
    shear.push_back(h.shear_force);
    rolling.push_back(h.rolling_angle);
    normal.push_back(h.normal);
  }
  put_vec3s(g.get(), "shear_force", shear);
  put_vec3s(g.get(), "rolling_angle", rolling);
  put_vec3s(g.get(), "normal", normal);
  put_vec3s(g.get(), "force", c.force);
  put_vec3s(g.get(), "torque_a", c.torque_a);
  put_vec3s(g.get(), "torque_b", c.torque_b);
  put_doubles(g.get(), "normal_stiffness", c.normal_stiffness);
}
de::ContactList get_contacts(hid_t parent, const std::string& name) {
  H5Handle g = detail::open_group(parent, name);
  de::ContactList c;
  c.a = get_ints<Index>(g.get(), "a");
  c.b = get_ints<Index>(g.get(), "b");
  const auto shear = get_vec3s(g.get(), "shear_force"), rolling = get_vec3s(g.get(), "rolling_angle"),
             normal = get_vec3s(g.get(), "normal");
  c.history.resize(shear.size());
  for (std::size_t i = 0; i < shear.size(); ++i) c.history[i] = {shear[i], rolling[i], normal[i]};
  c.force = get_vec3s(g.get(), "force");
  c.torque_a = get_vec3s(g.get(), "torque_a");
  c.torque_b = get_vec3s(g.get(), "torque_b");
  c.normal_stiffness = detail::read_doubles(g.get(), "normal_stiffness");
  return c;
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

void put_particles(hid_t parent, const std::string& name, const de::ParticleSet& ps) {
  H5Handle p = detail::create_group(parent, name);
  put_vec3s(p.get(), "position", ps.position);
  put_vec3s(p.get(), "velocity", ps.velocity);
  put_vec3s(p.get(), "angular_velocity", ps.angular_velocity);
  put_vec3s(p.get(), "force", ps.force);
  put_vec3s(p.get(), "torque", ps.torque);
  put_doubles(p.get(), "radius", ps.radius);
  put_doubles(p.get(), "mass", ps.mass);
  put_doubles(p.get(), "inertia", ps.inertia);
  put_ints(p.get(), "material", ps.material);
  detail::write_uint8(p.get(), "flags", ps.flags.data(), ps.flags.size());
  put_ints(p.get(), "id", ps.id);
}

de::ParticleSet get_particles(hid_t parent, const std::string& name) {
  H5Handle p = detail::open_group(parent, name);
  de::ParticleSet ps;
  ps.position = get_vec3s(p.get(), "position");
  ps.velocity = get_vec3s(p.get(), "velocity");
  ps.angular_velocity = get_vec3s(p.get(), "angular_velocity");
  ps.force = get_vec3s(p.get(), "force");
  ps.torque = get_vec3s(p.get(), "torque");
  ps.radius = detail::read_doubles(p.get(), "radius");
  ps.mass = detail::read_doubles(p.get(), "mass");
  ps.inertia = detail::read_doubles(p.get(), "inertia");
  ps.material = get_ints<int>(p.get(), "material");
  ps.flags = detail::read_uint8(p.get(), "flags");
  ps.id = get_ints<GlobalId>(p.get(), "id");
  const std::size_t n = ps.position.size();
  if (ps.velocity.size() != n || ps.angular_velocity.size() != n || ps.force.size() != n || ps.torque.size() != n ||
      ps.radius.size() != n || ps.mass.size() != n || ps.inertia.size() != n || ps.material.size() != n ||
      ps.flags.size() != n || ps.id.size() != n)
    throw InputError("checkpoint: the particle arrays of '" + name + "' differ in length");
  return ps;
}

void put_de(hid_t f, const de::SolverState& s) {
  H5Handle g = detail::create_group(f, "de");
  put_particles(g.get(), "particles", s.particles);
  {
    H5Handle w = detail::create_group(g.get(), "walls");
    std::vector<Vec3> point, normal, velocity, force, displacement, axis;
    std::vector<double> target, area, relaxation, speed, stiffness, half_u, half_v, thickness;
    std::vector<int> material, control, count;
    for (const de::Wall& x : s.walls) {
      point.push_back(x.point);
      normal.push_back(x.normal);
      velocity.push_back(x.velocity);
      force.push_back(x.force);
      displacement.push_back(x.displacement);
      axis.push_back(x.axis);
      half_u.push_back(x.half_u);
      half_v.push_back(x.half_v);
      thickness.push_back(x.thickness);
      target.push_back(x.target_stress);
      area.push_back(x.area);
      relaxation.push_back(x.servo_relaxation);
      speed.push_back(x.max_speed);
      stiffness.push_back(x.contact_stiffness);
      material.push_back(x.material);
      control.push_back(static_cast<int>(x.control));
      count.push_back(x.contact_count);
    }
    put_vec3s(w.get(), "point", point);
    put_vec3s(w.get(), "normal", normal);
    put_vec3s(w.get(), "velocity", velocity);
    put_vec3s(w.get(), "force", force);
    put_vec3s(w.get(), "displacement", displacement);
    put_vec3s(w.get(), "axis", axis);
    put_doubles(w.get(), "half_u", half_u);
    put_doubles(w.get(), "half_v", half_v);
    put_doubles(w.get(), "thickness", thickness);
    put_doubles(w.get(), "target_stress", target);
    put_doubles(w.get(), "area", area);
    put_doubles(w.get(), "servo_relaxation", relaxation);
    put_doubles(w.get(), "max_speed", speed);
    put_doubles(w.get(), "contact_stiffness", stiffness);
    put_ints(w.get(), "material", material);
    put_ints(w.get(), "control", control);
    put_ints(w.get(), "contact_count", count);
  }
  put_contacts(g.get(), "pairs", s.pairs);
  put_contacts(g.get(), "wall_pairs", s.wall_pairs);
  put_vec3s(g.get(), "position_at_build", s.position_at_build);
  put_vec3s(g.get(), "wall_point_at_build", s.wall_point_at_build);
  const hid_t h = g.get();
  detail::write_attribute(h, "rolling", static_cast<long>(s.rolling));
  detail::write_attribute(h, "needs_rebuild", static_cast<long>(s.needs_rebuild));
  detail::write_attribute(h, "skin", s.skin);
  detail::write_attribute(h, "time_step", s.time_step);
  detail::write_attribute(h, "fixed_time_step", s.fixed_time_step);
  detail::write_attribute(h, "report_step", s.time_step_report.step);
  detail::write_attribute(h, "report_bound", s.time_step_report.bound);
  detail::write_attribute(h, "report_safety", s.time_step_report.safety);
  detail::write_attribute(h, "report_automatic", static_cast<long>(s.time_step_report.automatic));
  detail::write_attribute(h, "time", s.time);
  detail::write_attribute(h, "steps", s.steps);
  detail::write_attribute(h, "rebuilds", s.rebuilds);
  detail::write_attribute(h, "max_travel2", s.max_travel2);
  detail::write_attribute(h, "pair_contacts", static_cast<long>(s.statistics.pair_contacts));
  detail::write_attribute(h, "wall_contacts", static_cast<long>(s.statistics.wall_contacts));
  detail::write_attribute(h, "max_overlap_ratio", s.statistics.max_overlap_ratio);
}

de::SolverState get_de(hid_t f, const std::vector<std::string>& wall_names) {
  H5Handle g = detail::open_group(f, "de");
  de::SolverState s;
  s.particles = get_particles(g.get(), "particles");
  {
    H5Handle w = detail::open_group(g.get(), "walls");
    const auto point = get_vec3s(w.get(), "point"), normal = get_vec3s(w.get(), "normal"),
               velocity = get_vec3s(w.get(), "velocity"), force = get_vec3s(w.get(), "force"),
               displacement = get_vec3s(w.get(), "displacement"), axis = get_vec3s(w.get(), "axis");
    const auto target = detail::read_doubles(w.get(), "target_stress"), area = detail::read_doubles(w.get(), "area"),
               relaxation = detail::read_doubles(w.get(), "servo_relaxation"),
               speed = detail::read_doubles(w.get(), "max_speed"),
               stiffness = detail::read_doubles(w.get(), "contact_stiffness"),
               half_u = detail::read_doubles(w.get(), "half_u"), half_v = detail::read_doubles(w.get(), "half_v");
    // Absent in checkpoints written before walls had a thickness: plates.
    const auto thickness = H5Lexists(w.get(), "thickness", H5P_DEFAULT) > 0 ? detail::read_doubles(w.get(), "thickness")
                                                                           : std::vector<double>{};
    const auto material = get_ints<int>(w.get(), "material"), control = get_ints<int>(w.get(), "control"),
               count = get_ints<int>(w.get(), "contact_count");
    if (point.size() != wall_names.size()) throw InputError("checkpoint: its walls do not match the case");
    for (std::size_t i = 0; i < point.size(); ++i) {
      de::Wall x;
      x.name = wall_names[i];
      x.point = point[i];
      x.normal = normal[i];
      x.velocity = velocity[i];
      x.force = force[i];
      x.displacement = displacement[i];
      x.axis = axis[i];
      x.half_u = half_u[i];
      x.half_v = half_v[i];
      if (!thickness.empty()) x.thickness = thickness[i];
      x.target_stress = target[i];
      x.area = area[i];
      x.servo_relaxation = relaxation[i];
      x.max_speed = speed[i];
      x.contact_stiffness = stiffness[i];
      x.material = material[i];
      x.control = static_cast<de::WallControl>(control[i]);
      x.contact_count = count[i];
      s.walls.push_back(x);
    }
  }
  s.pairs = get_contacts(g.get(), "pairs");
  s.wall_pairs = get_contacts(g.get(), "wall_pairs");
  s.position_at_build = get_vec3s(g.get(), "position_at_build");
  s.wall_point_at_build = get_vec3s(g.get(), "wall_point_at_build");
  const hid_t h = g.get();
  s.rolling = detail::read_long_attribute(h, "rolling") != 0;
  s.needs_rebuild = detail::read_long_attribute(h, "needs_rebuild") != 0;
  s.skin = detail::read_double_attribute(h, "skin");
  s.time_step = detail::read_double_attribute(h, "time_step");
  s.fixed_time_step = detail::read_double_attribute(h, "fixed_time_step");
  s.time_step_report.step = detail::read_double_attribute(h, "report_step");
  s.time_step_report.bound = detail::read_double_attribute(h, "report_bound");
  s.time_step_report.safety = detail::read_double_attribute(h, "report_safety");
  s.time_step_report.automatic = detail::read_long_attribute(h, "report_automatic") != 0;
  s.time = detail::read_double_attribute(h, "time");
  s.steps = detail::read_long_attribute(h, "steps");
  s.rebuilds = detail::read_long_attribute(h, "rebuilds");
  s.max_travel2 = detail::read_double_attribute(h, "max_travel2");
  s.statistics.pair_contacts = static_cast<Index>(detail::read_long_attribute(h, "pair_contacts"));
  s.statistics.wall_contacts = static_cast<Index>(detail::read_long_attribute(h, "wall_contacts"));
  s.statistics.max_overlap_ratio = detail::read_double_attribute(h, "max_overlap_ratio");
  return s;
}

void put_fe(hid_t f, const fe::RelaxationState& s) {
  H5Handle g = detail::create_group(f, "fe");
  put_vector(g.get(), "displacement", s.displacement);
  put_vector(g.get(), "velocity", s.velocity);
  put_vector(g.get(), "internal", s.internal);
  put_vector(g.get(), "previous_internal", s.previous_internal);
  put_vector(g.get(), "reactions", s.reactions);
  put_vector(g.get(), "loads", s.loads);
  put_vector(g.get(), "external", s.external);
  put_vector(g.get(), "node_stiffness", s.node_stiffness);
  put_vector(g.get(), "base", s.base);
  put_vector(g.get(), "smoothed_velocity", s.smoothed_velocity);
  put_vector(g.get(), "smoothed_increment", s.smoothed_increment);
  put_doubles(g.get(), "group_motion", s.group_motion);
  detail::write_attribute(g.get(), "settled", static_cast<long>(s.settled));
  detail::write_attribute(g.get(), "damping", s.damping);
  detail::write_attribute(g.get(), "residual_ratio", s.residual_ratio);
  detail::write_attribute(g.get(), "time", s.time);
  detail::write_attribute(g.get(), "steps", s.steps);
}

fe::RelaxationState get_fe(hid_t f) {
  H5Handle g = detail::open_group(f, "fe");
  fe::RelaxationState s;
  s.displacement = get_vector(g.get(), "displacement");
  s.velocity = get_vector(g.get(), "velocity");
  s.internal = get_vector(g.get(), "internal");
  s.previous_internal = get_vector(g.get(), "previous_internal");
  s.reactions = get_vector(g.get(), "reactions");
  s.loads = get_vector(g.get(), "loads");
  s.external = get_vector(g.get(), "external");
  s.node_stiffness = get_vector(g.get(), "node_stiffness");
  s.base = get_vector(g.get(), "base");
  if (H5Lexists(g.get(), "smoothed_velocity", H5P_DEFAULT) > 0) {  // absent in older checkpoints
    s.smoothed_velocity = get_vector(g.get(), "smoothed_velocity");
    s.smoothed_increment = get_vector(g.get(), "smoothed_increment");
  }
  s.group_motion = detail::read_doubles(g.get(), "group_motion");
  s.settled = detail::read_long_attribute(g.get(), "settled") != 0;
  s.damping = detail::read_double_attribute(g.get(), "damping");
  s.residual_ratio = detail::read_double_attribute(g.get(), "residual_ratio");
  s.time = detail::read_double_attribute(g.get(), "time");
  s.steps = detail::read_long_attribute(g.get(), "steps");
  return s;
}

void put_coupled(hid_t f, const coupling::CoupledState& s) {
  H5Handle g = detail::create_group(f, "coupled");
  {
    H5Handle c = detail::create_group(g.get(), "facet_contacts");
    std::vector<Index> sphere, patch, quad;
    std::vector<double> xi, eta, overlap, normal_force, kn, kt;
    std::vector<Vec3> normal, point, force, shear, rolling, history_normal;
    for (const coupling::FacetContactRecord& r : s.contacts) {
      sphere.push_back(r.sphere);
      patch.push_back(r.patch);
      quad.push_back(r.quad);
      xi.push_back(r.xi);
      eta.push_back(r.eta);
      overlap.push_back(r.overlap);
      normal_force.push_back(r.normal_force);
      kn.push_back(r.kn);
      kt.push_back(r.kt);
      normal.push_back(r.normal);
      point.push_back(r.point);
      force.push_back(r.force);
      shear.push_back(r.history.shear_force);
      rolling.push_back(r.history.rolling_angle);
      history_normal.push_back(r.history.normal);
    }
    const hid_t h = c.get();
    put_ints(h, "sphere", sphere);
    put_ints(h, "patch", patch);
    put_ints(h, "quad", quad);
    put_doubles(h, "xi", xi);
    put_doubles(h, "eta", eta);
    put_doubles(h, "overlap", overlap);
    put_doubles(h, "normal_force", normal_force);
    put_doubles(h, "kn", kn);
    put_doubles(h, "kt", kt);
    put_vec3s(h, "normal", normal);
    put_vec3s(h, "point", point);
    put_vec3s(h, "force", force);
    put_vec3s(h, "shear_force", shear);
    put_vec3s(h, "rolling_angle", rolling);
    put_vec3s(h, "history_normal", history_normal);
    detail::write_attribute(h, "contacts", static_cast<long>(s.contact_statistics.contacts));
    detail::write_attribute(h, "max_overlap_ratio", s.contact_statistics.max_overlap_ratio);
    detail::write_attribute(h, "max_lambda", s.contact_statistics.max_lambda);
  }
  put_vec3s(g.get(), "node_positions_binned", s.node_positions_binned);
  put_vec3s(g.get(), "position_at_search", s.position_at_search);
  put_vector(g.get(), "interface_force", s.interface_force);
  detail::write_attribute(g.get(), "substeps", static_cast<long>(s.substeps));
  detail::write_attribute(g.get(), "searches", s.searches);
  detail::write_attribute(g.get(), "narrow_phase_passes", s.narrow_phase_passes);
}

coupling::CoupledState get_coupled(hid_t f) {
  H5Handle g = detail::open_group(f, "coupled");
  coupling::CoupledState s;
  {
    H5Handle c = detail::open_group(g.get(), "facet_contacts");
    const hid_t h = c.get();
    const auto sphere = get_ints<Index>(h, "sphere"), patch = get_ints<Index>(h, "patch"), quad = get_ints<Index>(h, "quad");
    const auto xi = detail::read_doubles(h, "xi"), eta = detail::read_doubles(h, "eta"),
               overlap = detail::read_doubles(h, "overlap"), normal_force = detail::read_doubles(h, "normal_force"),
               kn = detail::read_doubles(h, "kn"), kt = detail::read_doubles(h, "kt");
    const auto normal = get_vec3s(h, "normal"), point = get_vec3s(h, "point"), force = get_vec3s(h, "force"),
               shear = get_vec3s(h, "shear_force"), rolling = get_vec3s(h, "rolling_angle"),
               history_normal = get_vec3s(h, "history_normal");
    const std::size_t n = sphere.size();
    for (std::size_t size : {patch.size(), quad.size(), xi.size(), eta.size(), overlap.size(), normal_force.size(),
                             kn.size(), kt.size(), normal.size(), point.size(), force.size(), shear.size(),
                             rolling.size(), history_normal.size()})
      if (size != n) throw InputError("checkpoint: its facet contact arrays differ in length");
    s.contacts.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      coupling::FacetContactRecord& r = s.contacts[k];
      r.sphere = sphere[k];
      r.patch = patch[k];
      r.quad = quad[k];
      r.xi = xi[k];
      r.eta = eta[k];
      r.overlap = overlap[k];
      r.normal_force = normal_force[k];
      r.kn = kn[k];
      r.kt = kt[k];
      r.normal = normal[k];
      r.point = point[k];
      r.force = force[k];
      r.history = {shear[k], rolling[k], history_normal[k]};
    }
    s.contact_statistics.contacts = static_cast<Index>(detail::read_long_attribute(h, "contacts"));
    s.contact_statistics.max_overlap_ratio = detail::read_double_attribute(h, "max_overlap_ratio");
    s.contact_statistics.max_lambda = detail::read_double_attribute(h, "max_lambda");
  }
  s.node_positions_binned = get_vec3s(g.get(), "node_positions_binned");
  s.position_at_search = get_vec3s(g.get(), "position_at_search");
  s.interface_force = get_vector(g.get(), "interface_force");
  s.substeps = static_cast<int>(detail::read_long_attribute(g.get(), "substeps"));
  s.searches = detail::read_long_attribute(g.get(), "searches");
  s.narrow_phase_passes = detail::read_long_attribute(g.get(), "narrow_phase_passes");
  return s;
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
  put_vec3s(g.get(), "initial_positions", s.initial_positions);
  detail::write_attribute(g.get(), "cleared", static_cast<long>(s.cleared));
  detail::write_attribute(g.get(), "prepared", static_cast<long>(s.preparation.has_value()));
  if (s.preparation) put_report(g.get(), *s.preparation);
}

std::optional<scene::SampleSetup> get_sample_setup(hid_t f) {
  if (H5Lexists(f, "sample_setup", H5P_DEFAULT) <= 0) return std::nullopt;
  H5Handle g = detail::open_group(f, "sample_setup");
  scene::SampleSetup s;
  s.initial_positions = get_vec3s(g.get(), "initial_positions");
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
    detail::write_attribute(f.get(), "format", std::string(kRunFormat));
    detail::write_attribute(f.get(), "case_effective", c.case_effective);
    put_run_time(f.get(), c.run_time);
    put_runner(f.get(), c.runner);
    detail::write_attribute(f.get(), "footing_moving", static_cast<long>(c.protocol.footing_moving));
    detail::write_attribute(f.get(), "footing_target", c.protocol.footing_target);
    put_vec3s(f.get(), "clamp_direction", {c.protocol.clamp_direction});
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
    detail::write_attribute(f.get(), "format", std::string(kBedFormat));
    detail::write_attribute(f.get(), "key", key);
    put_deposit(f.get(), bed);
  }
  std::filesystem::rename(tmp, path);
}

scene::DepositProgress read_deposit_bed(const std::string& path, const std::string& key) {
  return read_state_file(path, "deposit bed", "no such deposit bed", [&](hid_t f) {
    if (detail::read_string_attribute(f, "format") != kBedFormat) throw InputError(path + ": not a fedem deposit bed");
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
    detail::write_attribute(f.get(), "format", std::string(kPreparationFormat));
    detail::write_attribute(f.get(), "case_effective", c.case_effective);
    put_run_time(f.get(), c.run_time);
    detail::write_attribute(f.get(), "part", static_cast<long>(p.part));
    detail::write_attribute(f.get(), "parts_done", static_cast<long>(p.parts_done.size()));
    for (std::size_t k = 0; k < p.parts_done.size(); ++k) {
      H5Handle g = detail::create_group(f.get(), "part_report_" + std::to_string(k));
      put_report(g.get(), p.parts_done[k]);
    }
    put_particles(f.get(), "spheres_done", p.spheres_done);
    put_deposit(f.get(), p.deposit);
  }
  std::filesystem::rename(tmp, path);
}

PreparationCheckpoint read_preparation_checkpoint(const std::string& path, const scene::CaseDescription& description) {
  if (checkpoint_kind(path) != CheckpointKind::kPreparation) throw InputError(path + ": not a preparation checkpoint");
  return read_state_file(path, "checkpoint", "no checkpoint to resume from", [&](hid_t f) {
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
    p.spheres_done = get_particles(f, "spheres_done");
    p.deposit = get_deposit(f);
    return c;
  });
}

Checkpoint read_checkpoint(const std::string& path, const scene::CaseDescription& description) {
  return read_state_file(path, "checkpoint", "no checkpoint to resume from", [&](hid_t f) {
    Checkpoint c;
    if (detail::read_string_attribute(f, "format") != kRunFormat) throw InputError(path + ": not a fedem checkpoint");
    c.case_effective = detail::read_string_attribute(f, "case_effective");
    c.run_time = get_run_time(f);
    c.runner = get_runner(f);
    c.protocol.footing_moving = detail::read_long_attribute(f, "footing_moving") != 0;
    c.protocol.footing_target = detail::read_double_attribute(f, "footing_target");
    const std::vector<Vec3> clamp = get_vec3s(f, "clamp_direction");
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
