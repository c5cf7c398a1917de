#include "fedem/io/case_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "fedem/core/error.hpp"
#include "fedem/fe/gmsh_reader.hpp"
#include "fedem/io/case_schema.hpp"
#include "detail/hdf5_util.hpp"
#include "fedem/de/material.hpp"
#include "fedem/io/sample_hdf5.hpp"
#include "fedem/io/sample_text.hpp"
#include "fedem/scene/box_walls.hpp"
#include "fedem/scene/reference_error.hpp"
#include "fedem/scene/sample_generator.hpp"
#include "fedem/scene/sample_preparation.hpp"

namespace fedem::io {
namespace {

using scene::CaseDescription;

/// Children of each section pattern ("" is the root), in schema order.
const std::map<std::string, std::vector<const KeySpec*>, std::less<>>& schema_children() {
  static const auto children = [] {
    std::map<std::string, std::vector<const KeySpec*>, std::less<>> m;
    for (const KeySpec& k : case_schema()) {
      const std::string path(k.path);
      const auto dot = path.rfind('.');
      m[dot == std::string::npos ? "" : path.substr(0, dot)].push_back(&k);
    }
    return m;
  }();
  return children;
}

std::string last_segment(std::string_view path) {
  const auto dot = path.rfind('.');
  return std::string(dot == std::string_view::npos ? path : path.substr(dot + 1));
}

std::string join(const std::string& parent, const std::string& key) { return parent.empty() ? key : parent + "." + key; }

/// Where messages point: the file and line of a node, or the --set that gave it.
class Reporter {
 public:
  Reporter(std::string source, std::set<std::string> overridden)
      : source_(std::move(source)), overridden_(std::move(overridden)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& message) const {
    throw InputError(where(node, path) + message);
  }
  [[nodiscard]] std::string where(const YAML::Node& node, const std::string& path) const {
    for (const std::string& o : overridden_)
      if (path == o || path.starts_with(o + ".") || path.starts_with(o + "["))
        return source_ + ": " + path + " (--set): ";
    // A value the schema filled in: point at the map it was added to.
    for (auto it = defaulted_.rbegin(); it != defaulted_.rend(); ++it)
      if (path == it->first || path.starts_with(it->first + ".") || path.starts_with(it->first + "["))
        return source_ + (it->second.line >= 0 ? ":" + std::to_string(it->second.line + 1) : std::string()) + ": " + path +
               " (default): ";
    const YAML::Mark m = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
    if (m.line >= 0) return source_ + ":" + std::to_string(m.line + 1) + ": " + (path.empty() ? "" : path + ": ");
    return source_ + ": " + (path.empty() ? "" : path + ": ");
  }
  [[nodiscard]] const std::string& source() const { return source_; }
  /// Remember that the schema filled `path` into a map at `parent`.
  void note_default(const std::string& path, const YAML::Mark& parent) const { defaulted_.emplace_back(path, parent); }

 private:
  std::string source_;
  std::set<std::string> overridden_;
  mutable std::vector<std::pair<std::string, YAML::Mark>> defaulted_;
};

// ---- Schema validation ----------------------------------------------------------------------

void validate_map(YAML::Node map, const std::string& pattern, const std::string& path, const Reporter& rep);

bool in_range(const KeySpec& k, double x) {
  if (k.min_open ? !(x > k.min) : !(x >= k.min)) return false;
  if (k.max_open ? !(x < k.max) : !(x <= k.max)) return false;
  return true;
}

double read_real(const YAML::Node& v, const std::string& path, const Reporter& rep, bool allow_infinite) {
  double x = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, x)) rep.fail(v, path, "expected a number, got '" + (v.IsScalar() ? v.Scalar() : std::string("a list or map")) + "'");
  if (std::isnan(x) || (!allow_infinite && std::isinf(x))) rep.fail(v, path, "expected a finite number, got '" + v.Scalar() + "'");
  return x;
}

void validate_value(YAML::Node v, const KeySpec& k, const std::string& path, const Reporter& rep) {
  auto range_fail = [&](const std::string& value) {
    rep.fail(v, path, "value " + value + " is out of range (must be " + range_text(k) + ")");
  };
  switch (k.type) {
    case KeyType::kSection:
      if (!v.IsMap()) rep.fail(v, path, "expected a map of keys");
      validate_map(v, std::string(k.path), path, rep);
      return;
    case KeyType::kList: {
      if (!v.IsSequence()) rep.fail(v, path, "expected a list");
      for (std::size_t i = 0; i < v.size(); ++i) {
        YAML::Node item = v[i];
        const std::string item_path = path + "[" + std::to_string(i) + "]";
        if (!item.IsMap()) rep.fail(item, item_path, "expected a map of keys");
        validate_map(item, std::string(k.path) + "[]", item_path, rep);
      }
      return;
    }
    case KeyType::kBool: {
      bool b = false;
      if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) rep.fail(v, path, "expected true or false");
      return;
    }
    case KeyType::kInt: {
      long long n = 0;
      if (!v.IsScalar() || !YAML::convert<long long>::decode(v, n)) rep.fail(v, path, "expected an integer, got '" + (v.IsScalar() ? v.Scalar() : std::string("a list or map")) + "'");
      if (!in_range(k, static_cast<double>(n))) range_fail(v.Scalar());
      return;
    }
    case KeyType::kReal: {
      const double x = read_real(v, path, rep, k.default_value == ".inf");
      if (!in_range(k, x)) range_fail(v.Scalar());
      return;
    }
    case KeyType::kString:
      if (!v.IsScalar()) rep.fail(v, path, "expected a string");
      return;
    case KeyType::kChoice: {
      if (!v.IsScalar()) rep.fail(v, path, "expected one of " + std::string(k.choices));
      std::stringstream choices{std::string(k.choices)};
      for (std::string c; std::getline(choices, c, '|');)
        if (c == v.Scalar()) return;
      rep.fail(v, path, "'" + v.Scalar() + "' is not one of " + std::string(k.choices));
    }
    case KeyType::kVec3:
      if (!v.IsSequence() || v.size() != 3) rep.fail(v, path, "expected a list of three numbers [x, y, z]");
      for (std::size_t i = 0; i < 3; ++i) read_real(v[i], path + "[" + std::to_string(i) + "]", rep, false);
      return;
    case KeyType::kStringList:
      if (!v.IsSequence()) rep.fail(v, path, "expected a list of strings");
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!v[i].IsScalar()) rep.fail(v[i], path + "[" + std::to_string(i) + "]", "expected a string");
      return;
  }
}

void validate_map(YAML::Node map, const std::string& pattern, const std::string& path, const Reporter& rep) {
  const auto& all = schema_children();
  const auto it = all.find(pattern);
  static const std::vector<const KeySpec*> none;
  const std::vector<const KeySpec*>& children = it == all.end() ? none : it->second;
  auto spec_of = [&](const std::string& name) -> const KeySpec* {
    for (const KeySpec* k : children)
      if (last_segment(k->path) == name) return k;
    return nullptr;
  };
  for (auto kv = map.begin(); kv != map.end(); ++kv) {
    const YAML::Node key = kv->first;
    if (!key.IsScalar()) rep.fail(key, path, "a key must be a plain name");
    const std::string name = key.Scalar();
    const KeySpec* k = spec_of(name);
    if (!k) {
      std::string valid;
      for (const KeySpec* c : children) valid += (valid.empty() ? "" : ", ") + last_segment(c->path);
      rep.fail(key, join(path, name), "unknown key '" + name + "'" + (valid.empty() ? "" : " (valid here: " + valid + ")"));
    }
    validate_value(kv->second, *k, join(path, name), rep);
  }
  for (const KeySpec* k : children) {
    const std::string name = last_segment(k->path);
    if (map[name]) continue;
    if (k->presence == Presence::kRequired)
      rep.fail(map, join(path, name), "missing required key '" + name + "'" + (path.empty() ? "" : " in " + path));
    if (k->presence != Presence::kDefault) continue;
    rep.note_default(join(path, name), map.Mark());
    if (k->type == KeyType::kSection) {
      YAML::Node created(YAML::NodeType::Map);
      validate_map(created, std::string(k->path), join(path, name), rep);
      map[name] = created;
    } else if (k->default_value.empty()) {
      map[name] = std::string();  // an empty text default (YAML::Load("") would be null, read as "null")
    } else {
      map[name] = YAML::Load(std::string(k->default_value));
    }
  }
}

// ---- --set overrides ------------------------------------------------------------------------

/// Apply `key.path=value` to the tree; returns the concrete path set.
std::string apply_override(YAML::Node& root, const std::string& assignment, const std::string& source) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(source + ": --set '" + assignment + "': expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": " + path + " (--set): cannot parse the value: " + e.msg);
  }
  // Segments: names separated by '.', each optionally followed by [index].
  YAML::Node cur = root;
  std::string done;
  std::size_t pos = 0;
  std::vector<std::pair<std::string, long>> segments;  // (name, -1) or ("", index)
  while (pos < path.size()) {
    std::size_t end = path.find_first_of(".[", pos);
    if (end == std::string::npos) end = path.size();
    if (end > pos) segments.emplace_back(path.substr(pos, end - pos), -1);
    if (end < path.size() && path[end] == '[') {
      const auto close = path.find(']', end);
      if (close == std::string::npos) throw InputError(source + ": " + path + " (--set): missing ']'");
      try {
        segments.emplace_back("", std::stol(path.substr(end + 1, close - end - 1)));
      } catch (const std::exception&) {
        throw InputError(source + ": " + path + " (--set): bad list index");
      }
      end = close + 1;
    }
    pos = end + (end < path.size() && path[end] == '.' ? 1 : 0);
  }
  if (segments.empty()) throw InputError(source + ": --set '" + assignment + "': empty key path");
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const bool last = s + 1 == segments.size();
    const auto& [name, index] = segments[s];
    if (index < 0) {
      if (!cur.IsMap() && !cur.IsNull()) throw InputError(source + ": " + path + " (--set): " + done + " is not a map");
      done = join(done, name);
      if (last) {
        cur[name] = value;
      } else {
        if (!cur[name]) cur[name] = YAML::Node(YAML::NodeType::Map);
        YAML::Node next = cur[name];
        cur.reset(next);
      }
    } else {
      if (!cur.IsSequence() || index >= static_cast<long>(cur.size()))
        throw InputError(source + ": " + path + " (--set): " + done + " has no item " + std::to_string(index) +
                         (cur.IsSequence() ? " (it has " + std::to_string(cur.size()) + ")" : " (not a list)"));
      done += "[" + std::to_string(index) + "]";
      if (last) {
        cur[static_cast<std::size_t>(index)] = value;
      } else {
        YAML::Node next = cur[static_cast<std::size_t>(index)];
        cur.reset(next);
      }
    }
  }
  return done;
}

// ---- Conversion to the scene description ----------------------------------------------------

Vec3 vec(const YAML::Node& n) { return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()}; }

de::Material contact_material(const YAML::Node& n, const std::string& name) {
  de::Material m;
  m.name = name;
  m.young_modulus = n["young_modulus"].as<double>();
  m.stiffness_ratio = n["stiffness_ratio"].as<double>();
  m.friction = std::tan(n["friction_angle"].as<double>() * std::numbers::pi / 180.0);
  m.rolling_stiffness = n["rolling_stiffness"].as<double>();
  m.rolling_limit = n["rolling_limit"].as<double>();
  m.density = n["density"].as<double>();
  return m;
}

de::WallControl wall_control(const std::string& s) {
  if (s == "velocity") return de::WallControl::kVelocity;
  if (s == "servo") return de::WallControl::kServo;
  return de::WallControl::kFixed;
}

std::string resolve(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? file : (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

void require_unit(const YAML::Node& n, const std::string& path, const Reporter& rep) {
  if (std::abs(vec(n).norm() - 1.0) > 1e-9) rep.fail(n, path, "must be a unit vector");
}

/// The pack, deposit and sieve keys of sample.generate (checked: a distribution pack and
/// deposit can draw from, a valid sieve curve).
void read_dense_generation(const YAML::Node& g, scene::SampleGeneration& gen, const Reporter& rep) {
  const YAML::Node p = g["pack"];
  gen.pack.target_porosity = p["target_porosity"].as<double>();
  gen.pack.measurement_margin = p["measurement_margin"].as<double>();
  gen.pack.jamming_stress = p["jamming_stress"].as<double>();
  gen.pack.growth_rate = p["growth_rate"].as<double>();
  gen.pack.initial_friction_factor = p["initial_friction_factor"].as<double>();
  gen.pack.friction_reduction = p["friction_reduction"].as<double>();
  gen.pack.equilibrium_tolerance = p["equilibrium_tolerance"].as<double>();
  gen.pack.max_steps = p["max_steps"].as<long>();
  const YAML::Node d = g["deposit"];
  gen.deposit.layers = d["layers"].as<int>();
  gen.deposit.layer_thickness = d["layer_thickness"].as<double>();
  gen.deposit.expected_porosity = d["expected_porosity"].as<double>();
  gen.deposit.cloud_solid_fraction = d["cloud_solid_fraction"].as<double>();
  gen.deposit.equilibrium_tolerance = d["equilibrium_tolerance"].as<double>();
  gen.deposit.max_steps_per_layer = d["max_steps_per_layer"].as<long>();
  gen.deposit.level = d["level"].as<bool>();
  if (d["friction_angle"]) gen.deposit.friction = std::tan(d["friction_angle"].as<double>() * std::numbers::pi / 180.0);
  gen.upscaling = g["upscaling"].as<double>();
  if (const YAML::Node sv = g["sieve"])
    for (std::size_t i = 0; i < sv.size(); ++i) gen.sieve.push_back({sv[i]["size"].as<double>(), sv[i]["passing"].as<double>()});
  if (gen.distribution == scene::RadiusDistribution::kSieve && gen.sieve.size() < 2)
    rep.fail(g, "sample.generate.sieve", "distribution: sieve needs a sieve curve of at least two points");
  if (gen.method == scene::PackingMethod::kLattice) {
    if (gen.distribution == scene::RadiusDistribution::kSieve)
      rep.fail(g["distribution"], "sample.generate.distribution", "method lattice draws uniform or normal radii");
    return;
  }
  if (gen.distribution == scene::RadiusDistribution::kUniform)
    rep.fail(g["distribution"] ? g["distribution"] : g, "sample.generate.distribution",
             "method " + g["method"].as<std::string>() + " needs distribution normal or sieve");
  try {
    (void)scene::diameter_distribution(gen);
  } catch (const InputError& e) {
    rep.fail(g["sieve"] ? g["sieve"] : g, "sample.generate.sieve", e.what());
  }
}

/// Index of the stage named `name` ("" = 0), or a failure at `node`.
int stage_index(const scene::CaseDescription& c, const std::string& name, const YAML::Node& node, const std::string& path,
                const Reporter& rep) {
  if (name.empty()) return 0;
  for (std::size_t k = 0; k < c.stages.size(); ++k)
    if (c.stages[k].name == name) return static_cast<int>(k);
  rep.fail(node, path, "no stage named '" + name + "'");
}

/// Index of the wall named `name`, or a failure at `node`.
int wall_index(const scene::CaseDescription& c, const std::string& name, const YAML::Node& node, const std::string& path,
               const Reporter& rep) {
  for (std::size_t k = 0; k < c.walls.size(); ++k)
    if (c.walls[k].wall.name == name) return static_cast<int>(k);
  rep.fail(node, path, "no wall named '" + name + "'");
}

/// The triaxial: and direct_shear: sections (after walls and stages).
void read_calibration_tests(const YAML::Node& root, scene::CaseDescription& c, const Reporter& rep) {
  if (const YAML::Node t = root["triaxial"]) {
    if (!c.sample) rep.fail(t, "triaxial", "a triaxial test needs a sample");
    scene::TriaxialSpec s;
    s.from_stage = t["from_stage"].as<std::string>();
    s.from_stage_index = stage_index(c, s.from_stage, t["from_stage"], "triaxial.from_stage", rep);
    const char* names[6] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
    for (int k = 0; k < 6; ++k) {
      if (!root["box"]) rep.fail(t, "triaxial", "a triaxial cell is the six walls of box: (no box given)");
      s.walls[k] = wall_index(c, names[k], root["box"], "box", rep);
    }
    c.triaxial = s;
  }
  if (const YAML::Node d = root["direct_shear"]) {
    if (!c.sample) rep.fail(d, "direct_shear", "a direct shear test needs a sample");
    scene::DirectShearSpec s;
    for (std::size_t i = 0; i < d["upper_walls"].size(); ++i) {
      s.upper_walls.push_back(d["upper_walls"][i].as<std::string>());
      s.upper_indices.push_back(wall_index(c, s.upper_walls.back(), d["upper_walls"][i],
                                           "direct_shear.upper_walls[" + std::to_string(i) + "]", rep));
    }
    if (s.upper_walls.empty()) rep.fail(d["upper_walls"], "direct_shear.upper_walls", "must name at least one wall");
    s.normal_wall = d["normal_wall"].as<std::string>();
    s.normal_index = wall_index(c, s.normal_wall, d["normal_wall"], "direct_shear.normal_wall", rep);
    require_unit(d["direction"], "direct_shear.direction", rep);
    s.direction = vec(d["direction"]).normalized();
    s.area = d["area"].as<double>();
    s.from_stage = d["from_stage"].as<std::string>();
    s.from_stage_index = stage_index(c, s.from_stage, d["from_stage"], "direct_shear.from_stage", rep);
    c.direct_shear = s;
  }
}

long count_text_lines(const std::string& file, const YAML::Node& node, const std::string& path, const Reporter& rep) {
  std::ifstream in(file);
  if (!in) rep.fail(node, path, "cannot open sample file '" + file + "'");
  long n = 0;
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#') ++n;
  }
  return n;
}

long count_hdf5_particles(const std::string& file, const YAML::Node& node, const std::string& path, const Reporter& rep) {
  if (!std::filesystem::exists(file)) rep.fail(node, path, "cannot open sample file '" + file + "'");
  detail::H5Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid() || !detail::exists(f.get(), "/particles/radius"))
    rep.fail(node, path, "'" + file + "' is not an HDF5 sample (no /particles/radius)");
  detail::H5Handle d(H5Dopen2(f.get(), "/particles/radius", H5P_DEFAULT));
  return static_cast<long>(detail::size_of(d.get()));
}

void read_reference(scene::ReferenceSpec& r, const YAML::Node& node, const std::string& path, const Reporter& rep) {
  std::ifstream in(r.file);
  if (!in) rep.fail(node, path, "cannot open reference curve '" + r.file + "'");
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream row(line);
    double x = 0.0, y = 0.0;
    if (!(row >> x >> y)) {
      // A header line of names is allowed before the first point.
      if (r.x_points.empty()) continue;
      rep.fail(node, path, r.file + ":" + std::to_string(line_no) + ": expected two numbers x,y");
    }
    r.x_points.push_back(x);
    r.y_points.push_back(y);
  }
  if (r.x_points.size() < 2) rep.fail(node, path, "reference curve '" + r.file + "' has fewer than two points");
}

CaseDescription convert(const YAML::Node& root, const Reporter& rep, const std::string& base_dir) {
  CaseDescription c;
  // run
  const YAML::Node run = root["run"];
  c.run.threads = run["threads"].as<int>();
  c.run.time_step = run["time_step"].as<double>();
  c.run.time_step_safety = run["time_step_safety"].as<double>();
  c.run.gravity = vec(run["gravity"]);
  c.run.local_damping = run["local_damping"].as<double>();
  c.run.skin = run["skin"].as<double>();
  c.run.max_memory_fraction = run["max_memory_fraction"].as<double>();
  // materials
  const YAML::Node mats = root["materials"];
  if (mats["particle"]) c.materials.particle = contact_material(mats["particle"], "particle");
  if (mats["wall"]) c.materials.wall = contact_material(mats["wall"], "wall");
  if (mats["interface"]) c.materials.interface = contact_material(mats["interface"], "interface");
  if (const YAML::Node s = mats["structure"]) {
    c.materials.structure = scene::StructureMaterial{s["young_modulus"].as<double>(), s["poisson_ratio"].as<double>(),
                                                     s["density"].as<double>()};
  }
  // sample
  if (const YAML::Node s = root["sample"]) {
    if (!c.materials.particle) rep.fail(mats, "materials.particle", "a case with a sample needs materials.particle");
    scene::SampleSpec spec;
    const std::string src = s["source"].as<std::string>();
    if (src == "generate") {
      if (!s["generate"]) rep.fail(s, "sample.generate", "source: generate needs a sample.generate section");
      const YAML::Node g = s["generate"];
      scene::SampleGeneration gen;
      gen.box_min = vec(g["box_min"]);
      gen.box_max = vec(g["box_max"]);
      if (!(gen.box_max.array() > gen.box_min.array()).all())
        rep.fail(g["box_max"], "sample.generate.box_max", "must exceed box_min in every component");
      const std::string dist = g["distribution"].as<std::string>();
      gen.distribution = dist == "normal"  ? scene::RadiusDistribution::kNormal
                         : dist == "sieve" ? scene::RadiusDistribution::kSieve
                                           : scene::RadiusDistribution::kUniform;
      const std::string method = g["method"].as<std::string>();
      gen.method = method == "pack"      ? scene::PackingMethod::kPack
                   : method == "deposit" ? scene::PackingMethod::kDeposit
                                         : scene::PackingMethod::kLattice;
      gen.mean_radius = g["mean_radius"].as<double>();
      gen.radius_spread = g["radius_spread"].as<double>();
      gen.lattice_gap = g["lattice_gap"].as<double>();
      gen.seed = g["seed"].as<long>();
      if (scene::smallest_radius(gen) <= 0.0)
        rep.fail(g["radius_spread"], "sample.generate.radius_spread", "leaves radii <= 0 (the spread must be below the mean radius)");
      read_dense_generation(g, gen, rep);
      spec.particle_count_hint = gen.method == scene::PackingMethod::kLattice ? scene::lattice_particle_count(gen)
                                                                                : scene::prepared_particle_count(gen);
      if (spec.particle_count_hint == 0)
        rep.fail(g, "sample.generate", "the box is too small for one particle of the largest radius");
      spec.source = scene::SampleSource::kGenerate;
      spec.generate = gen;
    } else {
      if (!s["file"]) rep.fail(s, "sample.file", "source: " + src + " needs sample.file");
      spec.file = resolve(base_dir, s["file"].as<std::string>());
      if (src == "text") {
        spec.source = scene::SampleSource::kText;
        spec.particle_count_hint = count_text_lines(spec.file, s["file"], "sample.file", rep);
      } else {
        spec.source = scene::SampleSource::kHdf5;
        spec.particle_count_hint = count_hdf5_particles(spec.file, s["file"], "sample.file", rep);
      }
    }
    c.sample = spec;
  }
  // walls
  std::map<std::string, YAML::Node> wall_nodes;
  auto add_wall = [&](de::Wall w, const YAML::Node& where, const std::string& path) {
    if (wall_nodes.count(w.name)) rep.fail(where, path, "duplicate wall name '" + w.name + "'");
    wall_nodes[w.name] = where;
    c.walls.push_back({std::move(w)});
  };
  if (const YAML::Node b = root["box"]) {
    const Vec3 lo = vec(b["min"]), hi = vec(b["max"]);
    if (!(hi.array() > lo.array()).all()) rep.fail(b["max"], "box.max", "must exceed box.min in every component");
    for (scene::WallSpec& w : scene::box_walls(lo, hi)) add_wall(std::move(w.wall), b, "box");
  }
  if (const YAML::Node ws = root["walls"]) {
    for (std::size_t i = 0; i < ws.size(); ++i) {
      const YAML::Node n = ws[i];
      const std::string p = "walls[" + std::to_string(i) + "]";
      de::Wall w;
      w.name = n["name"].as<std::string>();
      w.point = vec(n["point"]);
      require_unit(n["normal"], p + ".normal", rep);
      w.normal = vec(n["normal"]).normalized();
      w.control = wall_control(n["control"].as<std::string>());
      w.velocity = vec(n["velocity"]);
      w.target_stress = n["stress"].as<double>();
      w.area = n["area"].as<double>();
      w.servo_relaxation = n["servo_relaxation"].as<double>();
      w.max_speed = n["max_speed"].as<double>();
      w.half_u = n["half_u"].as<double>();
      w.half_v = n["half_v"].as<double>();
      w.thickness = n["thickness"].as<double>();
      if (w.thickness > 0.0 && !w.finite())
        rep.fail(n["thickness"], p + ".thickness", "only a finite wall (half_u or half_v given) has a thickness");
      if (w.finite()) {
        if (!n["axis"]) rep.fail(n, p + ".axis", "a finite wall (half_u or half_v given) needs axis");
        require_unit(n["axis"], p + ".axis", rep);
        w.axis = vec(n["axis"]).normalized();
        if (std::abs(w.axis.dot(w.normal)) > 1e-9) rep.fail(n["axis"], p + ".axis", "must lie in the wall's plane (normal to normal)");
        if (w.area <= 0.0 && std::isfinite(w.half_u) && std::isfinite(w.half_v)) w.area = 4.0 * w.half_u * w.half_v;
      }
      if (w.control == de::WallControl::kServo && !(w.area > 0.0))
        rep.fail(n["area"], p + ".area", "a servo wall needs area > 0 (or both half-widths finite)");
      add_wall(w, n["name"], p + ".name");
    }
  }
  if (!c.walls.empty() && !c.materials.wall) rep.fail(mats, "materials.wall", "a case with walls needs materials.wall");
  // fe
  if (const YAML::Node f = root["fe"]) {
    if (!c.materials.structure) rep.fail(mats, "materials.structure", "a case with fe needs materials.structure");
    scene::MeshSpec m;
    if (f["mesh"].as<std::string>() == "gmsh") {
      if (!f["gmsh_file"]) rep.fail(f, "fe.gmsh_file", "mesh: gmsh needs fe.gmsh_file");
      m.source = scene::MeshSource::kGmsh;
      m.gmsh_file = resolve(base_dir, f["gmsh_file"].as<std::string>());
      m.length_scale = f["length_scale"].as<double>();
      try {
        m.mesh = fe::read_gmsh_file(m.gmsh_file, {m.length_scale});
      } catch (const InputError& e) {
        rep.fail(f["gmsh_file"], "fe.gmsh_file", e.what());
      }
    } else {
      const YAML::Node g = f["geogrid"];
      fe::GeogridParams& gp = m.geogrid;
      gp.length = g["length"].as<double>();
      gp.width = g["width"].as<double>();
      gp.longitudinal_count = g["longitudinal_count"].as<int>();
      gp.transverse_count = g["transverse_count"].as<int>();
      gp.longitudinal_width = g["longitudinal_width"].as<double>();
      gp.longitudinal_thickness = g["longitudinal_thickness"].as<double>();
      gp.transverse_width = g["transverse_width"].as<double>();
      gp.transverse_thickness = g["transverse_thickness"].as<double>();
      gp.junction_length = g["junction_length"].as<double>();
      gp.junction_width = g["junction_width"].as<double>();
      gp.junction_thickness = g["junction_thickness"].as<double>();
      gp.clamp_length = g["clamp_length"].as<double>();
      gp.elements_across = g["elements_across"].as<int>();
      gp.elements_along = g["elements_along"].as<int>();
      gp.elements_through_thickness = g["elements_through_thickness"].as<int>();
      gp.origin = vec(g["origin"]);
      if (const YAML::Node ly = g["layers"])
        for (std::size_t k = 0; k < ly.size(); ++k) m.layer_offsets.push_back(vec(ly[k]["offset"]));
      try {
        if (m.layer_offsets.empty()) {
          m.mesh = fe::make_geogrid(gp);
        } else {
          for (std::size_t k = 0; k < m.layer_offsets.size(); ++k) {
            fe::GeogridParams layer = gp;
            layer.origin = gp.origin + m.layer_offsets[k];
            fe::append_mesh(m.mesh, fe::make_geogrid(layer), "layer" + std::to_string(k) + ".");
          }
        }
      } catch (const InputError& e) {
        rep.fail(g, "fe.geogrid", e.what());
      }
    }
    fe::RelaxationSettings& rs = m.relaxation;
    rs.element = f["element"].as<std::string>() == "incompatible" ? fe::Hex8Formulation::kIncompatibleModes
                                                                  : fe::Hex8Formulation::kStandard;
    rs.kinematics = f["kinematics"].as<std::string>() == "corotational" ? fe::Kinematics::kCorotational
                                                                         : fe::Kinematics::kSmallStrain;
    rs.mass = f["mass"].as<std::string>() == "physical" ? fe::MassKind::kPhysical : fe::MassKind::kFictitious;
    rs.time_step = f["time_step"].as<double>();
    rs.damping = f["damping"].as<std::string>() == "fixed" ? fe::DampingKind::kFixed : fe::DampingKind::kAdaptive;
    rs.damping_coefficient = f["damping_coefficient"].as<double>();
    rs.damping_smoothing = f["damping_smoothing"].as<double>();
    rs.mass_scale = f["mass_scale"].as<double>();
    if (rs.mass == fe::MassKind::kPhysical && !(c.materials.structure->density > 0.0))
      rep.fail(mats["structure"], "materials.structure.density", "physical masses need density > 0");
    m.clamp_set = f["clamp_set"].as<std::string>();
    auto check_set = [&](const YAML::Node& n, const std::string& path) {
      const std::string name = n.as<std::string>();
      if (!m.mesh.node_sets.count(name)) {
        std::string known;
        for (const auto& [k, v] : m.mesh.node_sets) known += (known.empty() ? "" : ", ") + k;
        rep.fail(n, path, "the mesh has no node set '" + name + "' (it has: " + known + ")");
      }
      return name;
    };
    if (const YAML::Node fx = f["fixed"]) {
      for (std::size_t i = 0; i < fx.size(); ++i) {
        scene::FixedSet fs;
        fs.set = check_set(fx[i]["set"], "fe.fixed[" + std::to_string(i) + "].set");
        const std::string d = fx[i]["dofs"].as<std::string>();
        fs.dofs = {d.find('x') != std::string::npos, d.find('y') != std::string::npos, d.find('z') != std::string::npos};
        m.fixed.push_back(fs);
      }
    }
    if (const YAML::Node ld = f["loads"]) {
      for (std::size_t i = 0; i < ld.size(); ++i)
        m.loads.push_back({check_set(ld[i]["set"], "fe.loads[" + std::to_string(i) + "].set"), vec(ld[i]["force"])});
    }
    c.mesh = std::move(m);
  }
  // coupling
  if (const YAML::Node cp = root["coupling"]) {
    if (!c.sample || !c.mesh) rep.fail(cp, "coupling", "coupling needs both sample and fe");
    if (!c.materials.interface) rep.fail(mats, "materials.interface", "a coupled case needs materials.interface");
    scene::CouplingSpec spec;
    spec.n_substeps = cp["n_substeps"].as<int>();
    spec.fe_time_step_safety = cp["fe_time_step_safety"].as<double>();
    const std::string placement = cp["sample_placement"].as<std::string>();
    spec.sample_placement = placement == "split"          ? scene::CouplingSpec::Placement::kSplit
                            : placement == "rain_through" ? scene::CouplingSpec::Placement::kRainThrough
                            : placement == "clear"        ? scene::CouplingSpec::Placement::kClear
                                                          : scene::CouplingSpec::Placement::kKeep;
    if (spec.sample_placement == scene::CouplingSpec::Placement::kRainThrough &&
        !(c.sample && c.sample->source == scene::SampleSource::kGenerate && c.sample->generate &&
          c.sample->generate->method == scene::PackingMethod::kDeposit))
      rep.fail(cp["sample_placement"], "coupling.sample_placement",
               "rain_through rains the sand onto the grid: it needs sample.generate.method deposit");
    c.coupling = spec;
  } else if (c.sample && c.mesh) {
    rep.fail(root, "coupling", "a case with both a sample and an fe mesh is coupled: add a coupling section");
  }
  if (const YAML::Node ft = root["footing"]) {
    scene::FootingSpec spec;
    spec.wall = ft["wall"].as<std::string>();
    for (std::size_t k = 0; k < c.walls.size(); ++k)
      if (c.walls[k].wall.name == spec.wall) spec.wall_index = static_cast<int>(k);
    if (spec.wall_index < 0) rep.fail(ft["wall"], "footing.wall", "no wall named '" + spec.wall + "'");
    if (!(c.walls[static_cast<std::size_t>(spec.wall_index)].wall.area > 0.0))
      rep.fail(ft["wall"], "footing.wall", "the footing wall '" + spec.wall + "' needs an area (its base, for the pressure)");
    if (ft["friction_angle"]) spec.friction = std::tan(ft["friction_angle"].as<double>() * std::numbers::pi / 180.0);
    spec.place_on_surface = ft["place_on_surface"].as<bool>();
    spec.peak_drop = ft["peak_drop"].as<double>();
    if (ft["max_settlement"]) spec.max_settlement = ft["max_settlement"].as<double>();
    if (spec.place_on_surface && !c.sample)
      rep.fail(ft["place_on_surface"], "footing.place_on_surface", "needs a sample to place the footing on");
    c.footing = spec;
  }
  if (!c.sample && !c.mesh) rep.fail(root, "sample", "a case needs a sample, an fe mesh, or both");
  // stages
  const YAML::Node st = root["stages"];
  if (st.size() == 0) rep.fail(st, "stages", "needs at least one stage");
  for (std::size_t i = 0; i < st.size(); ++i) {
    const YAML::Node n = st[i];
    const std::string p = "stages[" + std::to_string(i) + "]";
    scene::StageSpec s;
    s.name = n["name"].as<std::string>();
    if (const YAML::Node wa = n["walls"]) {
      for (std::size_t j = 0; j < wa.size(); ++j) {
        const std::string q = p + ".walls[" + std::to_string(j) + "]";
        scene::WallAction a;
        a.wall = wa[j]["wall"].as<std::string>();
        if (!c.sample) rep.fail(wa[j]["wall"], q + ".wall", "wall actions need a sample (walls act on particles)");
        for (std::size_t k = 0; k < c.walls.size(); ++k)
          if (c.walls[k].wall.name == a.wall) a.wall_index = static_cast<int>(k);
        if (a.wall_index < 0) rep.fail(wa[j]["wall"], q + ".wall", "no wall named '" + a.wall + "'");
        a.control = wall_control(wa[j]["control"].as<std::string>());
        a.velocity = vec(wa[j]["velocity"]);
        a.stress = wa[j]["stress"].as<double>();
        if (a.control == de::WallControl::kServo && !(c.walls[static_cast<std::size_t>(a.wall_index)].wall.area > 0.0))
          rep.fail(wa[j]["control"], q + ".control", "wall '" + a.wall + "' has no area for a servo stress");
        s.walls.push_back(a);
      }
    }
    if (const YAML::Node cl = n["clamp"]) {
      if (!c.mesh) rep.fail(cl, p + ".clamp", "a clamp action needs an fe mesh");
      if (!c.mesh->mesh.node_sets.count(c.mesh->clamp_set))
        rep.fail(cl, p + ".clamp", "the mesh has no node set '" + c.mesh->clamp_set + "' (fe.clamp_set)");
      require_unit(cl["direction"], p + ".clamp.direction", rep);
      s.clamp = scene::ClampAction{cl["velocity"].as<double>(), cl["displacement"].as<double>(), vec(cl["direction"])};
    }
    if (const YAML::Node pr = n["prescribe"]) {
      for (std::size_t j = 0; j < pr.size(); ++j) {
        const std::string q = p + ".prescribe[" + std::to_string(j) + "]";
        if (!c.mesh) rep.fail(pr[j], q, "a prescribe action needs an fe mesh");
        const std::string set = pr[j]["set"].as<std::string>();
        if (!c.mesh->mesh.node_sets.count(set)) rep.fail(pr[j]["set"], q + ".set", "the mesh has no node set '" + set + "'");
        s.prescribe.push_back({set, vec(pr[j]["displacement"]), pr[j]["speed"].as<double>()});
      }
    }
    if (const YAML::Node ft = n["footing"]) {
      if (!c.footing) rep.fail(ft, p + ".footing", "a footing action needs a footing section naming its wall");
      scene::FootingAction a;
      if (ft["pressure"]) a.pressure = ft["pressure"].as<double>();
      if (ft["velocity"]) a.velocity = ft["velocity"].as<double>();
      if (ft["settlement"]) a.settlement = ft["settlement"].as<double>();
      if (a.pressure.has_value() == a.velocity.has_value())
        rep.fail(ft, p + ".footing", "give exactly one of pressure and velocity");
      if (a.settlement && !a.velocity) rep.fail(ft["settlement"], p + ".footing.settlement", "a settlement target needs a velocity");
      if (a.settlement && !(*a.velocity > 0.0))
        rep.fail(ft["velocity"], p + ".footing.velocity", "must be > 0 (into the soil) to reach a settlement target");
      s.footing = a;
    }
    s.tolerances.unbalanced_force = n["tolerances"]["unbalanced_force"].as<double>();
    s.tolerances.fe_residual = n["tolerances"]["fe_residual"].as<double>();
    s.tolerances.servo_stress = n["tolerances"]["servo_stress"].as<double>();
    s.tolerances.clamp_force_drift = n["tolerances"]["clamp_force_drift"].as<double>();
    s.tolerances.clamp_force_window = n["tolerances"]["clamp_force_window"].as<long>();
    s.limits.max_steps = n["limits"]["max_steps"].as<long>();
    s.limits.max_time = n["limits"]["max_time"].as<double>();
    s.check_every = n["check_every"].as<long>();
    s.fatal = n["fatal"].as<bool>();
    s.duration = n["duration"].as<double>();
    s.snapshot = n["snapshot"].as<bool>();
    c.stages.push_back(s);
  }
  // A clamp force drift needs a clamp: some stage with a clamp action (the clamp is then held
  // in every stage, scene.cpp).
  const bool any_clamp = std::any_of(c.stages.begin(), c.stages.end(), [](const scene::StageSpec& s) { return s.clamp.has_value(); });
  for (std::size_t i = 0; i < c.stages.size(); ++i)
    if (c.stages[i].tolerances.clamp_force_drift > 0.0 && !any_clamp) {
      const std::string p = "stages[" + std::to_string(i) + "].tolerances.clamp_force_drift";
      rep.fail(root["stages"][i]["tolerances"]["clamp_force_drift"], p, "a clamp force drift needs a clamp: no stage has a clamp action");
    }
  read_calibration_tests(root, c, rep);
  // outputs
  const YAML::Node out = root["outputs"];
  const auto available = scene::available_series(c);
  auto check_series = [&](const YAML::Node& n, const std::string& path) {
    const std::string name = n.as<std::string>();
    for (const auto& s : available)
      if (s.name == name) return name;
    std::string known;
    for (const auto& s : available) known += (known.empty() ? "" : ", ") + s.name;
    rep.fail(n, path, "this case records no series '" + name + "' (it has: " + known + ")");
  };
  for (std::size_t i = 0; i < out["series"].size(); ++i)
    c.outputs.series.push_back(check_series(out["series"][i], "outputs.series[" + std::to_string(i) + "]"));
  c.outputs.every_steps = out["every_steps"].as<long>();
  c.outputs.snapshots = out["snapshots"].as<bool>();
  if (const YAML::Node pf = out["profiles"]) {
    for (std::size_t i = 0; i < pf.size(); ++i) {
      const std::string p = "outputs.profiles[" + std::to_string(i) + "]";
      if (!c.mesh) rep.fail(pf[i], p, "profiles need an fe mesh");
      if (!(vec(pf[i]["direction"]).norm() > 0.0)) rep.fail(pf[i]["direction"], p + ".direction", "must not be zero");
      c.outputs.profiles.push_back({pf[i]["name"].as<std::string>(), vec(pf[i]["point"]),
                                    vec(pf[i]["direction"]).normalized(), pf[i]["tolerance"].as<double>(),
                                    pf[i]["quantity"].as<std::string>() == "tension"});
    }
  }
  if (const YAML::Node sc = out["stress_cells"]) {
    for (std::size_t i = 0; i < sc.size(); ++i) {
      const std::string p = "outputs.stress_cells[" + std::to_string(i) + "]";
      if (!c.sample) rep.fail(sc[i], p, "stress cells need a sample");
      const Vec3 d = vec(sc[i]["direction"]);
      require_unit(sc[i]["direction"], p + ".direction", rep);
      if ((d.array().abs() > 1e-12).count() != 1) rep.fail(sc[i]["direction"], p + ".direction", "must lie along a coordinate axis");
      c.outputs.stress_cells.push_back({sc[i]["name"].as<std::string>(), vec(sc[i]["point"]), d, sc[i]["size"].as<double>(),
                                        sc[i]["width"].as<double>(), sc[i]["count"].as<int>()});
    }
  }
  // references
  if (const YAML::Node rf = root["references"]) {
    for (std::size_t i = 0; i < rf.size(); ++i) {
      const std::string p = "references[" + std::to_string(i) + "]";
      scene::ReferenceSpec r;
      r.name = rf[i]["name"].as<std::string>();
      r.file = resolve(base_dir, rf[i]["file"].as<std::string>());
      r.x = check_series(rf[i]["x"], p + ".x");
      r.y = check_series(rf[i]["y"], p + ".y");
      read_reference(r, rf[i]["file"], p + ".file", rep);
      r.tolerance = rf[i]["tolerance"].as<double>();
      const bool stage_recorded = c.outputs.series.empty() ||
                                  std::find(c.outputs.series.begin(), c.outputs.series.end(), "stage") != c.outputs.series.end();
      r.stage_ends_only = rf[i]["model_points"].as<std::string>() == "stage_ends";
      if (r.stage_ends_only && !stage_recorded)
        rep.fail(rf[i]["model_points"], p + ".model_points", "stage_ends needs the stage series in outputs.series");
      r.from_stage = rf[i]["from_stage"].as<std::string>();
      r.from_stage_index = stage_index(c, r.from_stage, rf[i]["from_stage"], p + ".from_stage", rep);
      if (!r.from_stage.empty() && !stage_recorded)
        rep.fail(rf[i]["from_stage"], p + ".from_stage", "from_stage needs the stage series in outputs.series");
      r.tolerance_measure = scene::tolerance_measure(rf[i]["tolerance_measure"].as<std::string>());
      c.references.push_back(std::move(r));
    }
  }
  return c;
}

}  // namespace

CaseDescription load_case_text(const std::string& text, const std::string& source, const std::vector<std::string>& overrides,
                               const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(source + ": the case must be a map of keys");
  std::set<std::string> overridden;
  for (const std::string& o : overrides) overridden.insert(apply_override(root, o, source));
  const Reporter rep(source, overridden);
  validate_map(root, "", "", rep);
  CaseDescription c = convert(root, rep, base_dir);
  c.source = source;
  c.text = text;
  YAML::Emitter e;
  e << root;
  c.effective = e.c_str();
  return c;
}

CaseDescription load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the case file");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return load_case_text(text.str(), path, overrides, dir.empty() ? "." : dir);
}

void read_sample_data(CaseDescription& c) {
  if (!c.sample || c.sample->source == scene::SampleSource::kGenerate) return;
  if (c.sample->source == scene::SampleSource::kHdf5) {
    // The scene has one particle material (id 0): the sample's spheres must all use it.
    de::MaterialTable materials;
    materials.add(*c.materials.particle);
    const de::ParticleSet p = read_sample_hdf5(c.sample->file, materials);
    if (p.empty()) throw InputError(c.sample->file + ": the sample has no spheres");
    c.sample->positions = p.position;
    c.sample->radii = p.radius;
    return;
  }
  const std::vector<SphereRecord> spheres = read_sample_text(c.sample->file);
  if (spheres.empty()) throw InputError(c.sample->file + ": the sample has no spheres");
  c.sample->positions.clear();
  c.sample->radii.clear();
  for (const SphereRecord& s : spheres) {
    c.sample->positions.push_back(s.position);
    c.sample->radii.push_back(s.radius);
  }
}

double machine_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  for (std::string key; in >> key;) {
    double kb = 0.0;
    std::string unit;
    in >> kb >> unit;
    if (key == "MemTotal:") return kb * 1024.0;
  }
  return 0.0;
}

void check_memory(const CaseDescription& c, double available_bytes) {
  if (!(available_bytes > 0.0)) return;
  const double need = scene::estimate_memory_bytes(c);
  const double allowed = c.run.max_memory_fraction * available_bytes;
  if (need > allowed) {
    std::ostringstream o;
    o.precision(3);
    o << c.source << ": the case needs about " << need / 1e9 << " GB (" << (c.sample ? c.sample->particle_count_hint : 0)
      << " particles, " << (c.mesh ? c.mesh->mesh.element_count() : 0) << " elements) but run.max_memory_fraction × RAM is "
      << allowed / 1e9 << " GB";
    throw InputError(o.str());
  }
}

}  // namespace fedem::io
