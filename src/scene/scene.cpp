#include "fedem/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "fedem/core/error.hpp"
#include "fedem/fe/section_force.hpp"
#include "fedem/scene/mesh_clearance.hpp"
#include "fedem/de/contact_stress.hpp"
#include "fedem/scene/sample_generator.hpp"
#include "fedem/scene/sample_preparation.hpp"

namespace fedem::scene {
namespace {

/// Elements of each geogrid layer (the element sets `layer<k>` of fe.geogrid.layers), or the
/// whole mesh as one layer.
std::vector<std::vector<Index>> layer_elements(const CaseDescription& c) {
  const fe::Mesh& mesh = c.mesh->mesh;
  std::vector<std::vector<Index>> layers;
  if (c.mesh->layer_offsets.empty()) {
    std::vector<Index> all(static_cast<std::size_t>(mesh.element_count()));
    for (Index e = 0; e < mesh.element_count(); ++e) all[static_cast<std::size_t>(e)] = e;
    layers.push_back(std::move(all));
  } else {
    for (std::size_t k = 0; k < c.mesh->layer_offsets.size(); ++k)
      layers.push_back(mesh.element_sets.at("layer" + std::to_string(k)));
  }
  return layers;
}

/// z range [m] of each layer, in ascending order.
std::vector<std::pair<double, double>> mesh_layer_z_ranges(const CaseDescription& c) {
  const fe::Mesh& mesh = c.mesh->mesh;
  std::vector<std::pair<double, double>> out;
  for (const std::vector<Index>& elements : layer_elements(c)) {
    std::pair<double, double> r{1e300, -1e300};
    for (Index e : elements)
      for (Index n : mesh.elements[static_cast<std::size_t>(e)]) {
        r.first = std::min(r.first, mesh.nodes[static_cast<std::size_t>(n)].z());
        r.second = std::max(r.second, mesh.nodes[static_cast<std::size_t>(n)].z());
      }
    out.push_back(r);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The grid a slab of a rain_through deposit is rained onto: the grid layer whose upper face is
/// at the slab's floor z = `floor` [m], as its elements' bounding boxes and its lower face (where
/// the sand under it was levelled). Empty for the lowest slab, rained onto the box floor.
RainThrough rain_through_grid(const CaseDescription& c, double floor) {
  const fe::Mesh& mesh = c.mesh->mesh;
  for (const std::vector<Index>& elements : layer_elements(c)) {
    RainThrough r;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Index e : elements) {
      de::Box b;
      for (Index n : mesh.elements[static_cast<std::size_t>(e)]) b.extend(mesh.nodes[static_cast<std::size_t>(n)]);
      lo = std::min(lo, b.min().z());
      hi = std::max(hi, b.max().z());
      r.grid.push_back(b);
    }
    if (hi != floor) continue;  // a slab starts exactly at a grid's upper face (split_around_layers)
    r.grid_bottom = lo;
    return r;
  }
  return {};
}

/// The sample cut into the slabs below, between and above the layers (slabs thinner than a
/// largest sphere are dropped). A pack fills each slab of the box, with its own seed. A deposit's
/// sample is its nominal height (box_min.z + layers × layer_thickness; box_max.z only caps the
/// released clouds): each slab takes the whole layers that fit it, drawn as the same layers of
/// the undivided deposit (same thickness, same seeds), and is levelled at the grid's lower face,
/// so that the sand under a grid is the undivided deposit's, screeded flat where the grid is laid;
/// the next slab is rained onto the grid's upper face. The top slab is levelled only if the
/// deposit is (deposit.level).
std::vector<SampleGeneration> split_around_layers(const SampleGeneration& g,
                                                  const std::vector<std::pair<double, double>>& layers) {
  std::vector<SampleGeneration> parts;
  const bool deposit = g.method == PackingMethod::kDeposit;
  const double top = deposit ? g.box_min.z() + g.deposit.layers * g.deposit.layer_thickness : g.box_max.z();
  double bottom = g.box_min.z();
  int layers_below = g.deposit.first_layer;
  const double d_max = 2.0 * largest_radius(g);
  auto add = [&](double lo, double hi, bool last) {
    if (hi - lo < d_max) return;
    SampleGeneration p = g;
    p.box_min.z() = lo;
    if (deposit) {
      p.deposit.layers = std::max(1, static_cast<int>(std::lround((hi - lo) / g.deposit.layer_thickness)));
      p.deposit.first_layer = layers_below;
      p.deposit.level = false;
      p.deposit.level_at = last ? (g.deposit.level ? hi : g.deposit.level_at) : hi;
      layers_below += p.deposit.layers;
    } else {
      p.box_max.z() = hi;
      p.seed = g.seed + static_cast<long>(parts.size());
    }
    parts.push_back(p);
  };
  for (const auto& [lo, hi] : layers) {
    if (hi <= g.box_min.z() || lo >= top) continue;
    add(bottom, std::max(bottom, lo), false);
    bottom = std::max(bottom, hi);
  }
  add(bottom, top, true);
  return parts;
}

/// Height [m] of the sand a generation part fills (its volume's weight in the total porosity).
double filled_height(const SampleGeneration& g) {
  if (g.method != PackingMethod::kDeposit) return g.box_max.z() - g.box_min.z();
  return std::min(g.deposit.level_at, g.box_min.z() + g.deposit.layers * g.deposit.layer_thickness) - g.box_min.z();
}

/// Move a footing wall along its normal until it touches the nearest sphere under it (§4.1: the
/// footing placed at the soil surface). Moved by t, the wall touches a sphere of radius r whose
/// centre lies at height h = (x − point)·n and at in-plane distance e outside the rectangle when
/// e² + (h − t)² ≤ r²: the wall goes to the smallest h − √(r² − e²).
void place_on_surface(de::Wall& w, const de::ParticleSet& p, const std::string& source) {
  const Vec3 v = w.normal.cross(w.axis);
  double t = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < p.size(); ++i) {
    const Vec3 d = p.position[static_cast<std::size_t>(i)] - w.point;
    const double r = p.radius[static_cast<std::size_t>(i)];
    const double eu = std::max(0.0, std::abs(d.dot(w.axis)) - w.half_u);
    const double ev = std::max(0.0, std::abs(d.dot(v)) - w.half_v);
    const double e2 = eu * eu + ev * ev;
    if (e2 >= r * r) continue;
    t = std::min(t, d.dot(w.normal) - std::sqrt(r * r - e2));
  }
  if (!std::isfinite(t)) throw InputError(source + ": footing.place_on_surface: no sphere lies under the footing wall");
  w.point += t * w.normal;
}

/// The report of a sample prepared slab by slab: porosity weighted by the slabs' filled volumes,
/// the largest surface and unbalanced-force ratio, the sums of steps and levelled spheres.
SamplePreparationReport combined_report(const std::vector<SampleGeneration>& parts,
                                        const std::vector<SamplePreparationReport>& reports) {
  SamplePreparationReport total;
  double volume = 0.0;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const SampleGeneration& g = parts[k];
    const SamplePreparationReport& r = reports[k];
    const double v = (g.box_max.x() - g.box_min.x()) * (g.box_max.y() - g.box_min.y()) * filled_height(g);
    total.method = r.method;
    total.porosity += v * r.porosity;
    total.surface = std::max(total.surface, r.surface);
    total.unbalanced_force_ratio = std::max(total.unbalanced_force_ratio, r.unbalanced_force_ratio);
    total.steps += r.steps;
    total.levelled += r.levelled;
    if (!r.converged) {
      total.converged = false;
      total.message = r.message;
    }
    volume += v;
  }
  total.porosity /= volume;
  return total;
}

}  // namespace

Scene::Scene(const CaseDescription& c) : c_(&c) { build(nullptr, nullptr, {}); }

Scene::Scene(const CaseDescription& c, const PreparationHooks& hooks) : c_(&c) { build(nullptr, nullptr, hooks); }

Scene::Scene(const CaseDescription& c, const de::ParticleSet& particles, const SampleSetup& setup) : c_(&c) {
  if (!c.sample) throw InputError(c.source + ": restoring spheres into a case without a sample");
  if (setup.initial_positions.size() != particles.position.size())
    throw InputError(c.source + ": the sample set-up does not fit the restored spheres (" +
                     std::to_string(setup.initial_positions.size()) + " initial positions, " +
                     std::to_string(particles.position.size()) + " spheres)");
  build(&particles, &setup, {});
}

void Scene::build(const de::ParticleSet* restored, const SampleSetup* setup, const PreparationHooks& hooks) {
  const CaseDescription& c = *c_;
  if (setup != nullptr) {
    preparation_ = setup->preparation;
    cleared_ = setup->cleared;
    sample_restored_ = true;
  }
  if (c.sample) build_de(restored, hooks);
  if (c.mesh) build_fe();
  // Coupled: the spheres that sit where the structure is are removed (not those of a split
  // deposit, levelled below each grid and rained onto its upper face: they touch a face at most
  // by a contact's overlap, which is a contact; nor restored ones, cleared by the set-up that
  // saved them), then the coupled solver initialises the DE solver, builds the facets and
  // chooses both steps.
  const CouplingSpec::Placement placement = c.coupling ? c.coupling->sample_placement : CouplingSpec::Placement::kKeep;
  const bool split_deposit = (placement == CouplingSpec::Placement::kSplit ||
                              placement == CouplingSpec::Placement::kRainThrough) && preparation_.has_value() &&
                             preparation_->method == PackingMethod::kDeposit;
  if (de_ && fe_ && placement != CouplingSpec::Placement::kKeep && !split_deposit && restored == nullptr)
    cleared_ = remove_spheres_overlapping(c.mesh->mesh, de_->materials(), de_->particles());
  if (de_ && fe_) {
    const de::Material& m = *c.materials.interface;
    coupling::InterfaceMaterial iface{.young_modulus = m.young_modulus,
                                      .stiffness_ratio = m.stiffness_ratio,
                                      .friction = m.friction,
                                      .rolling_stiffness = m.rolling_stiffness,
                                      .rolling_limit = m.rolling_limit};
    coupling::CouplingSettings cs;
    cs.substeps = c.coupling->n_substeps;
    cs.fe_time_step_safety = c.coupling->fe_time_step_safety;
    coupled_ = std::make_unique<coupling::CoupledSolver>(*de_, *fe_, iface, cs);
    coupled_->initialize();
  } else if (de_) {
    de_->initialize();
  }
  if (de_) {
    initial_positions_ = setup != nullptr ? setup->initial_positions : de_->particles().position;
    if (triaxial_) triaxial_->set_reference(de_->walls());
    if (c.direct_shear) {
      shear_box_.emplace(*c.direct_shear);
      shear_box_->set_reference(de_->walls());
    }
  }
  build_columns();
}

void Scene::build_de(const de::ParticleSet* restored, const PreparationHooks& hooks) {
  const CaseDescription& c = *c_;
  de::SolverSettings s;
  s.gravity = c.run.gravity;
  s.local_damping = c.run.local_damping;
  s.time_step = c.run.time_step;
  s.time_step_safety = c.run.time_step_safety;
  s.skin = c.run.skin;
  de_ = std::make_unique<de::Solver>(s);
  const int particle = de_->materials().add(*c.materials.particle);
  const int wall = c.materials.wall ? de_->materials().add(*c.materials.wall) : -1;
  int footing_base = wall;
  if (c.footing && c.footing->friction) {
    de::Material base = *c.materials.wall;
    base.name = "footing base";
    base.friction = *c.footing->friction;
    footing_base = de_->materials().add(base);
  }
  for (std::size_t k = 0; k < c.walls.size(); ++k) {
    de::Wall copy = c.walls[k].wall;
    copy.material = c.footing && static_cast<int>(k) == c.footing->wall_index ? footing_base : wall;
    de_->add_wall(copy);
  }
  const SampleSpec& sample = *c.sample;
  const bool dense = sample.source == SampleSource::kGenerate && sample.generate->method != PackingMethod::kLattice;
  if (restored != nullptr) {
    // A resumed run: the checkpoint's spheres (ids, materials, state), no preparation.
    for (int m : restored->material)
      if (m < 0 || m >= de_->materials().size())
        throw InputError(c.source + ": a restored sphere's material is not in the case");
    de_->particles() = *restored;
  } else if (dense) {
    // With split placement the sand is placed around the grid as in the test: each slab of the
    // box between the mesh layers' z ranges is prepared on its own, the layer faces acting as
    // smooth walls; with rain_through a slab above a grid is rained onto the grid's elements and
    // the sand under it instead. Otherwise the whole box is one slab.
    const CouplingSpec::Placement placement = c.coupling ? c.coupling->sample_placement : CouplingSpec::Placement::kKeep;
    const bool through = placement == CouplingSpec::Placement::kRainThrough;
    const bool split = placement == CouplingSpec::Placement::kSplit || through;
    const std::vector<SampleGeneration> parts =
        split ? split_around_layers(*sample.generate, mesh_layer_z_ranges(c)) : std::vector<SampleGeneration>{*sample.generate};
    std::vector<SamplePreparationReport> reports;
    std::size_t first = 0;
    if (const PreparationProgress* r = hooks.resume) {
      if (r->part < 0 || static_cast<std::size_t>(r->part) >= parts.size() ||
          r->parts_done.size() != static_cast<std::size_t>(r->part))
        throw InputError(c.source + ": the saved preparation does not fit the case's sample slabs");
      reports = r->parts_done;
      de_->particles() = r->spheres_done;
      first = static_cast<std::size_t>(r->part);
    }
    for (std::size_t k = first; k < parts.size(); ++k) {
      DepositHooks dh;
      const std::string key = parts[k].method == PackingMethod::kDeposit && (hooks.find_bed || hooks.store_bed)
                                  ? deposit_bed_key(parts[k], *c.materials.particle, c.run)
                                  : std::string();
      std::optional<DepositProgress> stored;
      if (hooks.resume != nullptr && k == first) dh.resume = &hooks.resume->deposit;
      else if (!key.empty() && hooks.find_bed && (stored = hooks.find_bed(key, parts[k].deposit.layers))) dh.resume = &*stored;
      if (hooks.checkpoint || hooks.layer_settled || (!key.empty() && hooks.store_bed))
        dh.after_layer = [&](const DepositProgress& counters, const de::Solver& prep) {
          if (hooks.layer_settled)
            hooks.layer_settled(static_cast<int>(k), static_cast<int>(parts.size()), parts[k].deposit.layers, counters);
          const bool store = !key.empty() && hooks.store_bed;
          const bool checkpoint = hooks.checkpoint && (!hooks.checkpoint_due || hooks.checkpoint_due());
          if (!store && !checkpoint) return;
          PreparationProgress p;
          p.deposit = counters;
          p.deposit.solver = prep.save_state();
          if (store) hooks.store_bed(key, p.deposit);
          if (!checkpoint) return;
          p.part = static_cast<int>(k);
          p.parts_done = reports;
          p.spheres_done = de_->particles();
          hooks.checkpoint(p);
        };
      // rain_through: a slab that starts on a grid is rained onto it and the sand under it.
      std::optional<RainThrough> rain;
      if (through) rain = rain_through_grid(c, parts[k].box_min.z());
      reports.push_back(prepare_dense_sample(parts[k], *c.materials.particle, c.run, particle, de_->materials(),
                                             de_->particles(), dh, rain && !rain->grid.empty() ? &*rain : nullptr));
    }
    preparation_ = parts.size() == 1 ? reports.front() : combined_report(parts, reports);
  } else if (sample.source == SampleSource::kGenerate) {
    generate_lattice_sample(*sample.generate, particle, de_->materials(), de_->particles());
  } else {
    if (sample.positions.empty() || sample.positions.size() != sample.radii.size())
      throw InputError(c.source + ": sample.file: the sample's spheres were not read (io::read_sample_data)");
    de_->particles().reserve(static_cast<Index>(sample.radii.size()));
    for (std::size_t i = 0; i < sample.radii.size(); ++i)
      de_->particles().add(sample.positions[i], sample.radii[i], particle, de_->materials());
  }
  if (restored == nullptr)
    for (Index i = 0; i < de_->particles().size(); ++i) de_->particles().id[static_cast<std::size_t>(i)] = i;
  if (c.triaxial) {
    triaxial_.emplace(*c.triaxial);
    triaxial_->update_areas(de_->walls());
  }
}

void Scene::build_fe() {
  const CaseDescription& c = *c_;
  const StructureMaterial& m = *c.materials.structure;
  fe_ = std::make_unique<fe::RelaxationSolver>(c.mesh->mesh, fe::ElasticMaterial(m.young_modulus, m.poisson_ratio, m.density),
                                               c.mesh->relaxation);
  for (const FixedSet& f : c.mesh->fixed) {
    fe_->constrain(f.set, f.dofs);
    constrained_sets_.push_back(f.set);
  }
  auto ensure = [&](const std::string& set) {
    if (std::find(constrained_sets_.begin(), constrained_sets_.end(), set) != constrained_sets_.end()) return;
    fe_->constrain(set, fe::kAllDofs);
    constrained_sets_.push_back(set);
  };
  bool clamp = false;
  for (const StageSpec& st : c.stages) {
    for (const PrescribeAction& p : st.prescribe) ensure(p.set);
    clamp = clamp || st.clamp.has_value();
  }
  if (clamp) {
    ensure(c.mesh->clamp_set);
    clamp_group_ = group_of(c.mesh->clamp_set);
    for (const StageSpec& st : c.stages)
      if (st.clamp) {
        clamp_direction_ = st.clamp->direction;
        break;
      }
  }
  for (const LoadedSet& l : c.mesh->loads) {
    const auto& nodes = c.mesh->mesh.node_sets.at(l.set);
    const Vec3 share = l.force / static_cast<double>(nodes.size());
    for (Index n : nodes) fe_->set_nodal_load(n, share);
  }
  layer_elements_ = layer_elements(c);
}

void Scene::build_columns() {
  const CaseDescription& c = *c_;
  const std::vector<SeriesInfo> all = available_series(c);
  for (const SeriesInfo& s : all) {
    if (!c.outputs.series.empty() && std::find(c.outputs.series.begin(), c.outputs.series.end(), s.name) == c.outputs.series.end())
      continue;
    Column col{Quantity::kTime};
    const std::string& n = s.name;
    if (n == "time") col.quantity = Quantity::kTime;
    else if (n == "stage") col.quantity = Quantity::kStage;
    else if (n == "steps") col.quantity = Quantity::kSteps;
    else if (n == "unbalanced_force") col.quantity = Quantity::kUnbalanced;
    else if (n == "kinetic_energy") col.quantity = Quantity::kKinetic;
    else if (n == "fe_residual") col.quantity = Quantity::kFeResidual;
    else if (n == "fe_damping") col.quantity = Quantity::kFeDamping;
    else if (n == "clamp_displacement") col.quantity = Quantity::kClampDisplacement;
    else if (n == "clamp_force") col.quantity = Quantity::kClampForce;
    else if (n == "clamp_strain") col.quantity = Quantity::kClampStrain;
    else if (n == "clamp_force_per_width") col.quantity = Quantity::kClampForcePerWidth;
    else if (n == "friction_resistance") col.quantity = Quantity::kFriction;
    else if (n == "bearing_resistance") col.quantity = Quantity::kBearing;
    else if (n == "facet_contacts") col.quantity = Quantity::kFacetContacts;
    else if (n == "footing_pressure") col.quantity = Quantity::kFootingPressure;
    else if (n == "footing_settlement") col.quantity = Quantity::kFootingSettlement;
    else if (n.starts_with("layer")) {
      for (std::size_t k = 0; k < layer_elements_.size(); ++k) {
        if (n == "layer" + std::to_string(k) + "_max_deflection") col = {Quantity::kLayerDeflection, static_cast<int>(k)};
        if (n == "layer" + std::to_string(k) + "_max_tension") col = {Quantity::kLayerTension, static_cast<int>(k)};
      }
    }
    else if (n == "axial_strain") col.quantity = Quantity::kAxialStrain;
    else if (n == "volumetric_strain") col.quantity = Quantity::kVolumetricStrain;
    else if (n == "sigma1") col.quantity = Quantity::kSigma1;
    else if (n == "sigma3") col.quantity = Quantity::kSigma3;
    else if (n == "deviator_stress") col.quantity = Quantity::kDeviator;
    else if (n == "friction_angle") col.quantity = Quantity::kTriaxialFriction;
    else if (n == "shear_displacement") col.quantity = Quantity::kShearDisplacement;
    else if (n == "shear_stress") col.quantity = Quantity::kShearStress;
    else if (n == "normal_stress") col.quantity = Quantity::kNormalStress;
    else if (n == "shear_friction_angle") col.quantity = Quantity::kShearFriction;
    else if (n.starts_with("wall_")) {
      for (std::size_t w = 0; w < c.walls.size(); ++w) {
        if (n == "wall_" + c.walls[w].wall.name + "_stress") col = {Quantity::kWallStress, static_cast<int>(w)};
        if (n == "wall_" + c.walls[w].wall.name + "_position") col = {Quantity::kWallPosition, static_cast<int>(w)};
      }
    } else if (n.starts_with("set_")) {
      for (std::size_t g = 0; g < constrained_sets_.size(); ++g)
        for (int a = 0; a < 3; ++a)
          if (n == "set_" + constrained_sets_[g] + "_force_" + std::string(1, "xyz"[a]))
            col = {Quantity::kSetForce, static_cast<int>(g), a};
    }
    columns_.push_back(col);
    series_.push_back(s);
  }
}

Index Scene::group_of(const std::string& set) const {
  const auto it = std::find(constrained_sets_.begin(), constrained_sets_.end(), set);
  return it == constrained_sets_.end() ? -1 : static_cast<Index>(it - constrained_sets_.begin());
}

void Scene::start_stage(const StageSpec& stage) {
  if (de_) {
    const auto index = static_cast<int>(&stage - c_->stages.data());
    if (triaxial_ && index == c_->triaxial->from_stage_index) triaxial_->set_reference(de_->walls());
    if (shear_box_ && index == c_->direct_shear->from_stage_index) shear_box_->set_reference(de_->walls());
    for (const WallAction& a : stage.walls) {
      de::Wall& w = de_->walls()[static_cast<std::size_t>(a.wall_index)];
      w.control = a.control;
      w.velocity = a.control == de::WallControl::kVelocity ? a.velocity : Vec3::Zero();
      if (a.control == de::WallControl::kServo) w.target_stress = a.stress;
    }
    if (stage.footing) {
      de::Wall& w = de_->walls()[static_cast<std::size_t>(c_->footing->wall_index)];
      const auto first = std::find_if(c_->stages.begin(), c_->stages.end(), [](const StageSpec& s) { return s.footing.has_value(); });
      if (c_->footing->place_on_surface && index == static_cast<int>(first - c_->stages.begin()))
        place_on_surface(w, de_->particles(), c_->source);  // the footing's first stage starts in contact
      const FootingAction& f = *stage.footing;
      footing_moving_ = false;
      if (f.pressure) {
        w.control = de::WallControl::kServo;
        w.target_stress = *f.pressure;
        w.velocity = Vec3::Zero();
      } else {
        w.control = de::WallControl::kVelocity;
        w.velocity = *f.velocity * w.normal;
        if (f.settlement) {
          footing_moving_ = true;
          footing_target_ = footing_settlement() + *f.settlement;
        }
      }
    }
  }
  if (fe_) {
    if (stage.clamp) {
      clamp_direction_ = stage.clamp->direction;
      fe_->move_constraint(clamp_group_, stage.clamp->displacement * stage.clamp->direction, stage.clamp->velocity);
    }
    for (const PrescribeAction& p : stage.prescribe) {
      const double len = p.displacement.norm();
      if (len > 0.0) fe_->move_constraint(group_of(p.set), p.displacement, p.speed);
    }
  }
}

double Scene::clamp_force() const { return fe_->reaction(clamp_group_).dot(clamp_direction_); }

long Scene::step() {
  if (triaxial_) triaxial_->update_areas(de_->walls());  // the servo walls act on the current faces
  long taken = 1;
  if (coupled_) {
    const long before = de_->step_count();
    coupled_->step();
    taken = de_->step_count() - before;
  } else if (de_) {
    de_->step();
  } else {
    fe_->step();
  }
  if (footing_moving_ && footing_settlement() >= footing_target_) {
    // The settlement increment is reached: hold the footing where it is.
    de::Wall& w = de_->walls()[static_cast<std::size_t>(c_->footing->wall_index)];
    w.control = de::WallControl::kFixed;
    w.velocity = Vec3::Zero();
    footing_moving_ = false;
  }
  return taken;
}

double Scene::time() const { return de_ ? de_->time() : fe_->time(); }
long Scene::steps() const { return de_ ? de_->step_count() : fe_->step_count(); }

double Scene::unbalanced_force_ratio() const {
  if (coupled_) return coupled_->unbalanced_force_ratio();
  return de_ ? de_->unbalanced_force_ratio() : 0.0;
}

Index Scene::touching_contacts() const {
  if (!de_) return 0;
  const de::ContactStatistics& s = de_->contact_statistics();
  Index n = s.pair_contacts + s.wall_contacts;
  if (coupled_) n += static_cast<Index>(coupled_->facet_contacts().size());
  return n;
}

std::vector<Scene::CellSample> Scene::stress_profile(const StressCellSpec& spec) const {
  std::vector<CellSample> cells;
  const Vec3 half = 0.5 * (spec.size * spec.direction.cwiseAbs() + spec.width * (Vec3::Ones() - spec.direction.cwiseAbs()));
  for (int k = 0; k < spec.count; ++k) {
    CellSample s;
    s.distance = (k + 0.5) * spec.size;
    s.centre = spec.point + s.distance * spec.direction;
    const de::CellStress cs = de::contact_stress(*de_, de::Box(s.centre - half, s.centre + half));
    s.stress = cs.stress;
    s.contacts = cs.contacts;
    cells.push_back(s);
  }
  return cells;
}

double Scene::servo_error() const {
  double e = 0.0;
  if (de_)
    for (const de::Wall& w : de_->walls())
      if (w.control == de::WallControl::kServo) e = std::max(e, w.stress_error());
  return e;
}

double Scene::footing_settlement() const {
  const de::Wall& w = de_->walls()[static_cast<std::size_t>(c_->footing->wall_index)];
  return w.displacement.dot(w.normal);
}

double Scene::layer_deflection(int layer) const {
  // Largest vertical (z) displacement magnitude over the layer's nodes [m].
  double d = 0.0;
  const fe::Mesh& mesh = fe_->mesh();
  for (Index e : layer_elements_[static_cast<std::size_t>(layer)])
    for (Index n : mesh.elements[static_cast<std::size_t>(e)]) d = std::max(d, std::abs(fe_->displacement(n).z()));
  return d;
}

double Scene::layer_tension(int layer) const {
  // Largest element-mean σ_xx (tension along the grid's x, across the footing) [Pa].
  double t = -std::numeric_limits<double>::infinity();
  for (Index e : layer_elements_[static_cast<std::size_t>(layer)]) {
    const fe::Hex8GaussStress s = fe_->gauss_stress(e);
    t = std::max(t, s.row(0).mean());
  }
  return std::max(t, 0.0);
}

void Scene::measure(int stage, std::vector<double>& row) const {
  row.resize(columns_.size());
  // Eq. 13 split, computed once per row when a column asks for it. The soil resists the pull:
  // its force on the grid is counted positive against the clamp direction.
  coupling::ResistanceSplit split;
  bool split_done = false;
  auto resistance = [&]() -> const coupling::ResistanceSplit& {
    if (!split_done) split = coupled_->resistance(-clamp_direction_);
    split_done = true;
    return split;
  };
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    const Column& col = columns_[k];
    double v = 0.0;
    switch (col.quantity) {
      case Quantity::kTime: v = time(); break;
      case Quantity::kStage: v = stage; break;
      case Quantity::kSteps: v = static_cast<double>(steps()); break;
      case Quantity::kUnbalanced: v = unbalanced_force_ratio(); break;
      case Quantity::kKinetic: v = de_->kinetic_energy(); break;
      case Quantity::kWallStress: v = de_->walls()[static_cast<std::size_t>(col.index)].normal_stress(); break;
      case Quantity::kWallPosition: {
        const de::Wall& w = de_->walls()[static_cast<std::size_t>(col.index)];
        v = w.displacement.dot(w.normal);
        break;
      }
      case Quantity::kFeResidual: v = fe_->residual_ratio(); break;
      case Quantity::kFeDamping: v = fe_->damping_coefficient(); break;
      case Quantity::kClampDisplacement: v = fe_->constraint_offset(clamp_group_).dot(clamp_direction_); break;
      case Quantity::kClampForce: v = clamp_force(); break;
      case Quantity::kClampStrain:
        v = fe_->constraint_offset(clamp_group_).dot(clamp_direction_) / c_->mesh->geogrid.length;
        break;
      case Quantity::kClampForcePerWidth: v = clamp_force() / c_->mesh->geogrid.width; break;
      case Quantity::kSetForce: v = fe_->reaction(col.index)[col.component]; break;
      case Quantity::kFriction: v = resistance().friction; break;
      case Quantity::kBearing: v = resistance().bearing; break;
      case Quantity::kFacetContacts: v = static_cast<double>(coupled_->facet_contacts().size()); break;
      case Quantity::kFootingPressure:
        v = de_->walls()[static_cast<std::size_t>(c_->footing->wall_index)].normal_stress();
        break;
      case Quantity::kFootingSettlement: v = footing_settlement(); break;
      case Quantity::kLayerDeflection: v = layer_deflection(col.index); break;
      case Quantity::kLayerTension: v = layer_tension(col.index); break;
      case Quantity::kAxialStrain: v = triaxial_->measure(de_->walls()).axial_strain; break;
      case Quantity::kVolumetricStrain: v = triaxial_->measure(de_->walls()).volumetric_strain; break;
      case Quantity::kSigma1: v = triaxial_->measure(de_->walls()).sigma1; break;
      case Quantity::kSigma3: v = triaxial_->measure(de_->walls()).sigma3; break;
      case Quantity::kDeviator: v = triaxial_->measure(de_->walls()).deviator(); break;
      case Quantity::kTriaxialFriction: v = triaxial_->measure(de_->walls()).friction_angle_deg(); break;
      case Quantity::kShearDisplacement: v = shear_box_->measure(de_->walls()).displacement; break;
      case Quantity::kShearStress: v = shear_box_->measure(de_->walls()).shear_stress; break;
      case Quantity::kNormalStress: v = shear_box_->measure(de_->walls()).normal_stress; break;
      case Quantity::kShearFriction: v = shear_box_->measure(de_->walls()).friction_angle_deg(); break;
    }
    row[k] = v;
  }
}

}  // namespace fedem::scene
