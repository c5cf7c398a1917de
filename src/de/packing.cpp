#include "fedem/de/packing.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>

#include "detail/random_placement.hpp"
#include "fedem/core/error.hpp"
#include "fedem/de/solver.hpp"

namespace fedem::de {
namespace {

void check(const PackingSettings& s) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("packing settings: ") + what);
  };
  need(s.target_porosity > 0.0 && s.target_porosity < 1.0, "target_porosity must be in (0, 1)");
  need(s.measurement_margin >= 0.0, "measurement_margin must be >= 0 m");
  need(s.initial_solid_fraction > 0.0 && s.initial_solid_fraction < 1.0 - s.target_porosity,
       "initial_solid_fraction must be in (0, 1 - target_porosity)");
  need(s.placement_attempts > 0, "placement_attempts must be > 0");
  need(s.growth_rate > 0.0 && s.growth_rate < 0.01, "growth_rate must be in (0, 0.01) per step");
  need(s.growth_interval > 0, "growth_interval must be > 0");
  need(s.jamming_stress > 0.0, "jamming_stress must be > 0 Pa");
  need(s.jamming_ratio > 0.0, "jamming_ratio must be > 0");
  need(s.jamming_steps > 0, "jamming_steps must be > 0");
  need(s.initial_friction_factor >= 0.0 && s.initial_friction_factor <= 1.0, "initial_friction_factor must be in [0, 1]");
  need(s.friction_reduction > 0.0 && s.friction_reduction < 1.0, "friction_reduction must be in (0, 1)");
  need(s.min_friction_factor >= 0.0 && s.min_friction_factor < 1.0, "min_friction_factor must be in [0, 1)");
  need(s.equilibrium_tolerance > 0.0, "equilibrium_tolerance must be > 0");
  need(s.local_damping < 1.0, "local_damping must be < 1 (negative keeps the solver's)");
  need(s.max_steps > 0, "max_steps must be > 0");
}

/// Scales the friction (and rolling limit) of every pair involving one material, and puts
/// the original table entries back on restore() or destruction.
class FrictionScaler {
 public:
  FrictionScaler(MaterialTable& table, int material) : table_(table), material_(material) {
    for (int j = 0; j < table.size(); ++j) saved_.push_back(table.pair(material, j));
  }
  ~FrictionScaler() { restore(); }
  FrictionScaler(const FrictionScaler&) = delete;
  FrictionScaler& operator=(const FrictionScaler&) = delete;

  void scale(double factor) {
    for (int j = 0; j < table_.size(); ++j) {
      PairParameters p = saved_[static_cast<std::size_t>(j)];
      p.friction *= factor;
      p.rolling_limit *= factor;
      table_.set_pair(material_, j, p);
    }
  }
  void restore() {
    for (int j = 0; j < table_.size(); ++j) table_.set_pair(material_, j, saved_[static_cast<std::size_t>(j)]);
  }

 private:
  MaterialTable& table_;
  int material_;
  std::vector<PairParameters> saved_;
};

/// Puts the solver's gravity and damping back when packing ends, also by an exception.
class SettingsGuard {
 public:
  explicit SettingsGuard(SolverSettings& s) : s_(s), gravity_(s.gravity), damping_(s.local_damping) {}
  ~SettingsGuard() {
    s_.gravity = gravity_;
    s_.local_damping = damping_;
  }
  SettingsGuard(const SettingsGuard&) = delete;
  SettingsGuard& operator=(const SettingsGuard&) = delete;

 private:
  SolverSettings& s_;
  Vec3 gravity_;
  double damping_;
};

}  // namespace

Index add_box_walls(Solver& solver, const Box& box, int wall_material, bool with_top) {
  const Vec3 lo = box.min(), hi = box.max(), size = box.sizes();
  const double area[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  const char* names[3][2] = {{"-x", "+x"}, {"-y", "+y"}, {"-z", "+z"}};
  const auto first = static_cast<Index>(solver.walls().size());
  for (int k = 0; k < 3; ++k) {
    for (int side = 0; side < 2; ++side) {
      if (k == 2 && side == 1 && !with_top) continue;
      Wall w;
      w.name = std::string("box ") + names[k][side];
      w.point = side == 0 ? lo : hi;
      w.normal = Vec3::Zero();
      w.normal[k] = side == 0 ? 1.0 : -1.0;
      w.material = wall_material;
      w.area = area[k];
      solver.add_wall(w);
    }
  }
  return first;
}

double mean_wall_stress(const Solver& solver, Index first, Index last) {
  double sum = 0.0;
  for (Index w = first; w < last; ++w) sum += solver.walls()[static_cast<std::size_t>(w)].normal_stress();
  return last > first ? sum / (last - first) : 0.0;
}

PackingReport pack_box(Solver& solver, const Box& box, const std::vector<double>& radii, int material,
                       int wall_material, const PackingSettings& s) {
  check(s);
  if (!solver.particles().empty() || !solver.walls().empty())
    throw InputError("pack_box: the solver must start without particles and walls");
  if (radii.empty()) throw InputError("pack_box: no radii to pack");
  if (box.isEmpty() || !(box.volume() > 0.0)) throw InputError("pack_box: the box is empty");
  const Vec3 margin = Vec3::Constant(s.measurement_margin);
  const Box region(box.min() + margin, box.max() - margin);
  if (!((region.sizes().array() > 0.0).all()))
    throw InputError("pack_box: measurement_margin leaves no measurement region inside the box");
  MaterialTable& mats = solver.materials();
  if (material < 0 || material >= mats.size() || wall_material < 0 || wall_material >= mats.size())
    throw InputError("pack_box: material id out of range");
  for (double r : radii)
    if (!(r > 0.0 && std::isfinite(r))) throw InputError("pack_box: radii must be finite and > 0");

  // Radius factor of the loose placement: Σ V(s₀ r) = φ₀ V_box.
  double solid = 0.0;
  for (double r : radii) solid += 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
  const double s0 = std::cbrt(s.initial_solid_fraction * box.volume() / solid);
  if (!(s0 < 1.0)) {
    std::ostringstream m;
    m << "pack_box: the radii fill only " << solid / box.volume() << " of the box, below initial_solid_fraction "
      << s.initial_solid_fraction << "; the target porosity cannot be reached by growth";
    throw InputError(m.str());
  }

  // 1. Random loose placement, largest spheres first (they are the hardest to fit).
  std::vector<std::size_t> order(radii.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return radii[a] > radii[b]; });
  ParticleSet& p = solver.particles();
  p.reserve(static_cast<Index>(radii.size()));
  detail::RandomPlacer placer(box, s0 * radii[order.front()]);
  std::mt19937_64 rng(s.seed);
  std::vector<double> final_radius;  // by global id
  final_radius.reserve(radii.size());
  for (std::size_t k : order) {
    Vec3 x;
    if (!placer.place(s0 * radii[k], s.placement_attempts, rng, x)) {
      std::ostringstream m;
      m << "pack_box: could not place sphere " << final_radius.size() + 1 << " of " << radii.size() << " without overlap in "
        << s.placement_attempts << " attempts; lower initial_solid_fraction (" << s.initial_solid_fraction << ")";
      throw InputError(m.str());
    }
    const Index i = p.add(x, s0 * radii[k], material, mats);
    FEDEM_VERIFY(p.id[static_cast<std::size_t>(i)] == static_cast<GlobalId>(final_radius.size()), "pack_box: ids not sequential");
    final_radius.push_back(radii[k]);
  }
  const Index first_wall = add_box_walls(solver, box, wall_material);
  const auto last_wall = static_cast<Index>(solver.walls().size());

  const SettingsGuard restore_settings(solver.settings());
  solver.settings().gravity = Vec3::Zero();
  if (s.local_damping >= 0.0) solver.settings().local_damping = s.local_damping;
  solver.sort_particles_spatially();
  solver.initialize();

  auto apply_scale = [&](double scale) {
    for (Index i = 0; i < p.size(); ++i)
      p.set_radius(i, scale * final_radius[static_cast<std::size_t>(p.id[static_cast<std::size_t>(i)])], mats);
    solver.invalidate_neighbors();
  };

  PackingReport report;
  FrictionScaler friction(mats, material);
  double factor = s.initial_friction_factor;
  if (factor < 1.0) friction.scale(factor);
  double scale = s0;
  long steps = 0;
  long stalled = 0;  // steps since growth last moved
  bool jammed_frictionless = false;

  long next_progress = s.progress_interval;
  auto observe = [&](bool relaxing, double stress) {
    if (!s.progress || s.progress_interval <= 0 || steps < next_progress) return;
    next_progress += s.progress_interval;
    s.progress({steps, relaxing, scale, porosity(p, region), stress, solver.unbalanced_force_ratio(), relaxing ? 1.0 : factor});
  };

  // 2. Growth with friction reduced whenever the sample jams early.
  bool reached = false;
  long skip = 0;  // growth cycles before the porosity must be measured again
  while (steps < s.max_steps) {
    if (skip-- <= 0) {
      // Measuring costs a pass over the particles (slice quadrature for those on the region's
      // edges), so it is skipped while the target is far: one cycle lowers the porosity n by at
      // most 3 (1 − n) g (g the cycle's relative growth; grain motion shifts it far less).
      const double n = porosity(p, region);
      if (n <= s.target_porosity) {
        reached = true;
        break;
      }
      const double per_cycle = 3.0 * (1.0 - n) * s.growth_rate * s.growth_interval;
      skip = static_cast<long>(0.5 * (n - s.target_porosity) / per_cycle);
    }
    solver.run(s.growth_interval);
    steps += s.growth_interval;
    const double stress = mean_wall_stress(solver, first_wall, last_wall);
    observe(false, stress);
    const double slow = std::clamp(1.0 - stress / s.jamming_stress, 0.0, 1.0);
    if (slow > 0.0) {
      scale *= 1.0 + s.growth_rate * s.growth_interval * slow;
      apply_scale(scale);
      stalled = 0;
      continue;
    }
    stalled += s.growth_interval;
    if (stalled < s.jamming_steps && solver.unbalanced_force_ratio() >= s.jamming_ratio) continue;
    if (factor == 0.0) {  // jammed without friction: no denser packing is reachable here
      jammed_frictionless = true;
      break;
    }
    factor *= s.friction_reduction;
    if (factor < s.min_friction_factor) factor = 0.0;
    friction.scale(factor);
    ++report.friction_reductions;
    stalled = 0;
  }
  report.growth_steps = steps;
  report.growth_friction_factor = factor;

  // 3. Restore friction and relax.
  friction.restore();
  const long growth_end = steps;
  bool relaxed = false;
  while (reached && steps < s.max_steps) {
    solver.run(s.growth_interval);
    steps += s.growth_interval;
    observe(true, mean_wall_stress(solver, first_wall, last_wall));
    if (solver.unbalanced_force_ratio() < s.equilibrium_tolerance) {
      relaxed = true;
      break;
    }
  }
  report.relaxation_steps = steps - growth_end;
  report.converged = relaxed;
  if (jammed_frictionless) {
    std::ostringstream m;
    m << "the sample jammed without friction at porosity " << porosity(p, region) << " above the target "
      << s.target_porosity << " (radius factor " << scale << "): raise the target or enlarge the box";
    report.message = m.str();
  } else if (!relaxed) {
    report.message = reached ? "max_steps reached while relaxing" : "max_steps reached while growing";
  }
  report.porosity = porosity(p, region);
  report.box_porosity = porosity(p, box);
  report.radius_factor = scale;
  report.unbalanced_force_ratio = solver.unbalanced_force_ratio();
  report.coordination = coordination_statistics(solver);
  report.mean_wall_stress = mean_wall_stress(solver, first_wall, last_wall);
  report.time_step = solver.time_step();
  report.time_step_bound = solver.time_step_report().bound;
  return report;  // measured without gravity (the packing's own equilibrium); the guard gives it back
}

}  // namespace fedem::de
