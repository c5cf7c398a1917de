#include "fedem/scene/sample_preparation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "fedem/build_info.hpp"
#include "fedem/core/error.hpp"
#include "fedem/de/deposition.hpp"
#include "fedem/de/packing.hpp"
#include "fedem/de/paper_materials.hpp"
#include "fedem/de/sample_metrics.hpp"
#include "fedem/de/solver.hpp"

namespace fedem::scene {
namespace {

de::Box box_of(const SampleGeneration& g) { return de::Box{g.box_min, g.box_max}; }

double volume(const SampleGeneration& g) { return (g.box_max - g.box_min).prod(); }

/// Solid volume the generation aims at [m³].
double solid_volume(const SampleGeneration& g) {
  if (g.method == PackingMethod::kPack) return (1.0 - g.pack.target_porosity) * volume(g);
  const Vec3 e = g.box_max - g.box_min;
  return (1.0 - g.deposit.expected_porosity) * e.x() * e.y() * g.deposit.layer_thickness * g.deposit.layers;
}

de::SolverSettings preparation_settings(const RunSettings& run) {
  de::SolverSettings s;
  s.gravity = run.gravity;
  s.local_damping = run.local_damping;
  s.time_step = run.time_step;
  s.time_step_safety = run.time_step_safety;
  s.skin = run.skin;
  return s;
}

/// A bed of another generation with the same key (deposit_bed_key) has the walls of its own box:
/// the same planes, but the far side walls' points and the walls' areas follow the box top. Give
/// `s` those of `box` (for a resume of the same generation this changes nothing).
void adopt_box_walls(de::SolverState& s, const de::Box& box, const de::SolverSettings& settings) {
  de::Solver own(settings);
  const int wall = own.materials().add(de::Material{});
  de::add_box_walls(own, box, wall, /*with_top=*/false);
  if (s.walls.size() != own.walls().size())
    throw InputError("sample.generate.deposit: the saved bed's walls do not fit the box");
  for (std::size_t k = 0; k < s.walls.size(); ++k) {
    const de::Wall& w = own.walls()[k];
    if (s.walls[k].normal != w.normal || s.walls[k].name != w.name)
      throw InputError("sample.generate.deposit: the saved bed's walls do not fit the box");
    s.walls[k].point = w.point;
    s.walls[k].area = w.area;
    s.wall_point_at_build[k] = w.point;
  }
}

/// The preparation of a slab rained through a grid (RainThrough): the spheres of `bed`
/// reaching into the `band` under the grid's lower face, held fixed; the box's smooth walls with
/// the floor under the lowest of them (touching none); the grid's elements as smooth blocks (the
/// face on top, the block below it).
void hold_grid_and_bed(de::Solver& prep, const RainThrough& rain, const de::ParticleSet& bed, const de::Box& box,
                       double band, int grain, int wall) {
  double floor = rain.grid_bottom;
  for (Index i = 0; i < bed.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (bed.position[k].z() + bed.radius[k] <= rain.grid_bottom - band) continue;
    prep.particles().add(bed.position[k], bed.radius[k], grain, prep.materials());
    prep.particles().flags.back() = de::kFixed;
    floor = std::min(floor, bed.position[k].z() - bed.radius[k]);
  }
  de::add_box_walls(prep, de::Box(Vec3(box.min().x(), box.min().y(), floor), box.max()), wall, /*with_top=*/false);
  for (std::size_t k = 0; k < rain.grid.size(); ++k) {
    const de::Box& b = rain.grid[k];
    de::Wall w;
    w.name = "grid element " + std::to_string(k);
    w.point = Vec3(b.center().x(), b.center().y(), b.max().z());
    w.normal = Vec3::UnitZ();
    w.axis = Vec3::UnitX();
    w.half_u = 0.5 * b.sizes().x();
    w.half_v = 0.5 * b.sizes().y();
    w.thickness = b.sizes().z();
    w.material = wall;
    prep.add_wall(w);
  }
}

}  // namespace

de::SizeDistribution diameter_distribution(const SampleGeneration& g) {
  switch (g.distribution) {
    case RadiusDistribution::kNormal: {
      const double mean = 2.0 * g.mean_radius, sd = 2.0 * g.radius_spread;
      if (sd == 0.0) return de::SizeDistribution::truncated_normal(mean, 0.0, 0.5 * mean, 1.5 * mean);
      return de::SizeDistribution::truncated_normal(mean, sd, mean - 2.0 * sd, mean + 2.0 * sd);
    }
    case RadiusDistribution::kSieve: {
      std::vector<double> sizes, passing;
      for (const SievePoint& p : g.sieve) {
        sizes.push_back(p.size);
        passing.push_back(p.passing);
      }
      return de::SizeDistribution::sieve_curve(sizes, passing, g.upscaling, de::SieveBasis::kMass);
    }
    case RadiusDistribution::kUniform: break;
  }
  throw InputError("sample.generate.distribution: pack and deposit need a normal or sieve distribution");
}

long prepared_particle_count(const SampleGeneration& g) {
  const double n = solid_volume(g) / diameter_distribution(g).mean_volume();
  return n > 0x1.0p62 ? (1L << 62) : static_cast<long>(std::ceil(n));
}

std::string deposit_bed_key(const SampleGeneration& g, const de::Material& particle, const RunSettings& run) {
  if (g.method != PackingMethod::kDeposit || g.deposit.first_layer != 0) return "";
  std::ostringstream o;
  o << std::hexfloat;  // exact
  const DepositGeneration& d = g.deposit;
  o << "fedem deposit bed 1, fedem " << build::version << "\n"
    << "plan " << g.box_min.x() << " " << g.box_min.y() << " " << g.box_max.x() << " " << g.box_max.y() << " floor "
    << g.box_min.z() << "\n"
    << "distribution " << static_cast<int>(g.distribution) << " mean_radius " << g.mean_radius << " spread "
    << g.radius_spread << " upscaling " << g.upscaling << " seed " << g.seed << "\n";
  for (const SievePoint& s : g.sieve) o << "sieve " << s.size << " " << s.passing << "\n";
  o << "layer_thickness " << d.layer_thickness << " expected_porosity " << d.expected_porosity << " cloud "
    << d.cloud_solid_fraction << " tolerance " << d.equilibrium_tolerance << " max_steps " << d.max_steps_per_layer
    << " friction " << d.friction << "\n"
    << "particle " << particle.density << " " << particle.young_modulus << " " << particle.stiffness_ratio << " "
    << particle.friction << " " << particle.rolling_stiffness << " " << particle.rolling_limit << "\n"
    << "run time_step " << run.time_step << " safety " << run.time_step_safety << " gravity " << run.gravity.x() << " "
    << run.gravity.y() << " " << run.gravity.z() << " damping " << run.local_damping << " skin " << run.skin << "\n";
  return o.str();
}

SamplePreparationReport prepare_dense_sample(const SampleGeneration& g, const de::Material& particle, const RunSettings& run,
                                             int material_id, const de::MaterialTable& materials,
                                             de::ParticleSet& particles, const DepositHooks& hooks,
                                             const RainThrough* rain) {
  FEDEM_VERIFY(g.method == PackingMethod::kPack || g.method == PackingMethod::kDeposit,
               "prepare_dense_sample: method must be pack or deposit");
  const de::SizeDistribution sizes = diameter_distribution(g);
  de::Solver prep(preparation_settings(run));
  // A deposit may be rained with a lower interparticle friction than the scene's (denser).
  de::Material raining = particle;
  if (g.method == PackingMethod::kDeposit && !std::isnan(g.deposit.friction)) raining.friction = g.deposit.friction;
  const int grain = prep.materials().add(raining);
  const int wall = prep.materials().add(de::smooth_wall(particle));
  SamplePreparationReport rep;
  rep.method = g.method;
  if (g.method == PackingMethod::kPack) {
    const PackGeneration& p = g.pack;
    std::vector<double> radii = sizes.sample_volume(solid_volume(g), static_cast<std::uint64_t>(g.seed));
    for (double& d : radii) d *= 0.5;
    de::PackingSettings ps;
    ps.target_porosity = p.target_porosity;
    ps.measurement_margin = p.measurement_margin;
    ps.seed = static_cast<std::uint64_t>(g.seed);
    ps.growth_rate = p.growth_rate;
    ps.jamming_stress = p.jamming_stress;
    ps.initial_friction_factor = p.initial_friction_factor;
    ps.friction_reduction = p.friction_reduction;
    ps.equilibrium_tolerance = p.equilibrium_tolerance;
    ps.max_steps = p.max_steps;
    const de::PackingReport r = de::pack_box(prep, box_of(g), radii, grain, wall, ps);
    rep.porosity = r.porosity;
    rep.unbalanced_force_ratio = r.unbalanced_force_ratio;
    rep.steps = r.growth_steps + r.relaxation_steps;
    rep.converged = r.converged;
    rep.message = r.message;
  } else {
    const DepositGeneration& d = g.deposit;
    DepositProgress done;  // the layers settled before this call (a resumed preparation)
    if (hooks.resume != nullptr) {
      done.layers_done = hooks.resume->layers_done;
      done.steps = hooks.resume->steps;
      done.converged = hooks.resume->converged;
      done.last = hooks.resume->last;
      if (done.layers_done < 0 || done.layers_done > d.layers)
        throw InputError("sample.generate.deposit: the saved preparation has " + std::to_string(done.layers_done) +
                         " layers, the case " + std::to_string(d.layers));
      de::SolverState s = hooks.resume->solver;
      // A slab rained through a grid is not looked up in a bed cache: its saved state is its own
      // (with the blocks and the held sand).
      if (rain == nullptr) adopt_box_walls(s, box_of(g), prep.settings());
      prep.restore_state(s);
    } else if (rain != nullptr) {
      hold_grid_and_bed(prep, *rain, particles, box_of(g), 2.0 * sizes.max_diameter(), grain, wall);
    }
    de::DepositionSettings ds;
    ds.layer_thickness = d.layer_thickness;
    ds.expected_porosity = d.expected_porosity;
    ds.cloud_solid_fraction = d.cloud_solid_fraction;
    ds.seed = static_cast<std::uint64_t>(g.seed);
    ds.equilibrium_tolerance = d.equilibrium_tolerance;
    ds.max_steps_per_layer = d.max_steps_per_layer;
    ds.first_layer = d.first_layer + done.layers_done;  // the layers' seeds follow their index in the deposit
    DepositProgress counters = done;
    de::LayerHook after_layer;
    if (hooks.after_layer)
      after_layer = [&](de::Solver& s, const de::LayerReport& l) {
        ++counters.layers_done;
        counters.steps += l.steps;
        counters.converged = counters.converged && l.settled;
        counters.last = l;
        hooks.after_layer(counters, s);
      };
    const de::DepositionReport r =
        de::deposit_layers(prep, box_of(g), sizes, grain, wall, d.layers - done.layers_done, ds, after_layer);
    rep.converged = done.converged && r.converged;
    rep.steps = done.steps;
    if (!r.layers.empty() || done.layers_done > 0) {
      const de::LayerReport& last = r.layers.empty() ? done.last : r.layers.back();
      rep.porosity = last.bed_porosity;
      rep.surface = last.surface;
      rep.unbalanced_force_ratio = last.unbalanced_force_ratio;
    }
    for (const de::LayerReport& l : r.layers) rep.steps += l.steps;
    if (!rep.converged) rep.message = "a deposited layer did not settle within max_steps_per_layer";
  }
  // A levelled deposit keeps only the spheres below its level (the surface screeded flat).
  double level = std::numeric_limits<double>::infinity();
  if (g.method == PackingMethod::kDeposit) {
    level = g.deposit.level_at;
    if (g.deposit.level) level = std::min(level, g.box_min.z() + g.deposit.layers * g.deposit.layer_thickness);
  }
  const de::ParticleSet& ps = prep.particles();
  particles.reserve(particles.size() + ps.size());
  double top = g.box_min.z();
  for (Index i = 0; i < ps.size(); ++i) {
    if (ps.flags[static_cast<std::size_t>(i)] & de::kFixed) continue;  // the held sand below: placed already
    const Vec3& x = ps.position[static_cast<std::size_t>(i)];
    const double r = ps.radius[static_cast<std::size_t>(i)];
    if (x.z() + r > level) {
      ++rep.levelled;
      continue;
    }
    top = std::max(top, x.z() + r);
    particles.add(x, r, material_id, materials);
  }
  if (rep.levelled > 0) {
    // Surface and bed porosity of what is kept (this slab's spheres only lie in its z range).
    rep.surface = top;
    const double slab_top = top - sizes.max_diameter();
    rep.porosity = slab_top > g.box_min.z()
                       ? de::porosity(particles, de::Box(g.box_min, Vec3(g.box_max.x(), g.box_max.y(), slab_top)))
                       : 1.0;
  }
  return rep;
}

}  // namespace fedem::scene
