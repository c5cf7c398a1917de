#include "demo_pullout_sand.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <numbers>
#include <ostream>

#include "fedem/build_info.hpp"
#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/de/packing.hpp"
#include "fedem/de/sample_metrics.hpp"
#include "fedem/de/size_distribution.hpp"
#include "fedem/de/solver.hpp"
#include "fedem/io/sample_file.hpp"

namespace fedem::app {
namespace {

// The pullout box of the paper (§3): 0.68 m long (x, the pull direction), 0.30 m wide (y),
// 0.62 m high (z). The demo keeps its proportions and scales it to the particle count.
constexpr double kBoxLength = 0.68, kBoxWidth = 0.30, kBoxHeight = 0.62;
constexpr double kPorosity = 0.39;  // paper §3.1

/// Table 1's discrete particles. η_r is not given in the paper: 0.1, the value the project's
/// DE benchmark uses for the same sand (a moderate rolling limit; YADE examples use 0.1-1).
de::Material pullout_sand() {
  de::Material m;
  m.name = "pullout sand";
  m.density = 2640.0;
  m.young_modulus = 100e6;
  m.stiffness_ratio = 0.1;
  m.friction = 0.54;
  m.rolling_stiffness = 0.05;
  m.rolling_limit = 0.1;
  return m;
}

/// The box walls: smooth (frictionless) and rigid; E as the particles'.
de::Material smooth_wall() {
  de::Material m;
  m.name = "smooth wall";
  m.density = 2640.0;
  m.young_modulus = 100e6;
  m.stiffness_ratio = 0.1;
  m.friction = 0.0;
  return m;
}

double mean_radius(const de::ParticleSet& p) {
  double s = 0.0;
  for (double r : p.radius) s += r;
  return p.empty() ? 0.0 : s / static_cast<double>(p.size());
}

}  // namespace

int run_pullout_sand_demo(const PulloutSandDemoOptions& o, std::ostream& out) {
  if (o.particles < 100 || o.particles > 5'000'000) throw InputError("--particles must be in [100, 5000000]");
  if (!o.output.empty() && !o.overwrite && std::filesystem::exists(o.output))
    throw InputError(o.output + ": exists; refusing to overwrite it (use --overwrite)");  // before the run, not after
  const auto start = std::chrono::steady_clock::now();

  de::Solver solver;  // Table 1: local damping 0.2 (the default)
  const int sand = solver.materials().add(pullout_sand());
  const int wall = solver.materials().add(smooth_wall());

  // Mean diameter 5.1 mm = 15 × D50 (0.34 mm), std 1.0 mm (§3.1), truncated at ±2 std.
  const auto sizes = de::SizeDistribution::truncated_normal(5.1e-3, 1.0e-3, 3.1e-3, 7.1e-3);
  const std::vector<double> diameters = sizes.sample(static_cast<Index>(o.particles), o.seed);
  std::vector<double> radii(diameters.size());
  double solid = 0.0;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    radii[i] = 0.5 * diameters[i];
    solid += std::numbers::pi / 6.0 * diameters[i] * diameters[i] * diameters[i];
  }
  const double box_volume = solid / (1.0 - kPorosity);
  const double scale = std::cbrt(box_volume / (kBoxLength * kBoxWidth * kBoxHeight));
  const de::Box box(Vec3::Zero(), Vec3(kBoxLength, kBoxWidth, kBoxHeight) * scale);

  out << "fedem " << build::version << ": DE demonstration, pullout sand (paper Table 1) at coarse resolution\n"
      << std::setprecision(4)
      << "  material   rho 2640 kg/m3, E 100 MPa, K_T/K_N 0.1, tan(phi) 0.54, beta_r 0.05, eta_r 0.1 (not in the paper),"
         " local damping 0.2\n"
      << "  sizes      diameters normal, mean 5.1 mm (15 x D50 0.34 mm), std 1.0 mm, truncated to 3.1-7.1 mm\n"
      << "  box        " << box.sizes().x() << " x " << box.sizes().y() << " x " << box.sizes().z()
      << " m (the 0.68 x 0.30 x 0.62 m pullout box scaled by " << scale << "), smooth rigid walls\n"
      << "  method     radius expansion to porosity " << kPorosity
      << " without gravity, friction reduced while jammed, then restored and relaxed to equilibrium\n"
      << "  threads    " << thread_count() << "\n"
      << std::flush;

  de::PackingSettings settings;
  settings.target_porosity = kPorosity;
  settings.seed = o.seed;
  // Porosity is the paper's bulk figure: measure it one largest diameter away from the walls,
  // outside the looser layer each smooth wall orders next to it (in a box a few tens of
  // diameters wide that layer would keep the whole-box porosity above 0.39).
  settings.measurement_margin = sizes.max_diameter();
  settings.progress_interval = 5000;
  settings.progress = [&out](const de::PackingProgress& p) {
    out << "  step " << std::setw(8) << p.step << (p.relaxing ? "  relax " : "  grow  ") << std::setprecision(5)
        << "s " << p.radius_factor << "  porosity " << p.porosity << "  wall stress " << std::setprecision(3)
        << p.mean_wall_stress << " Pa  unbalanced " << p.unbalanced_force_ratio << "  friction x" << p.friction_factor
        << std::endl;
  };
  const de::PackingReport r = de::pack_box(solver, box, radii, sand, wall, settings);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  out << std::setprecision(4) << "result\n"
      << "  particles               " << solver.particles().size() << "\n"
      << "  porosity                " << std::fixed << std::setprecision(4) << r.porosity << std::defaultfloat
      << " (target " << kPorosity << ", in the box " << settings.measurement_margin * 1e3
      << " mm inside the walls; spheres cut by its faces count with their inside part)\n"
      << "  porosity of whole box   " << std::fixed << std::setprecision(4) << r.box_porosity << std::defaultfloat << "\n"
      << "  radius factor           " << std::setprecision(4) << r.radius_factor << " (final mean diameter "
      << 2e3 * mean_radius(solver.particles()) << " mm)\n"
      << "  coordination number     " << std::setprecision(3) << r.coordination.coordination
      << " (mechanical, without " << r.coordination.rattlers << " rattlers of < 2 contacts: "
      << r.coordination.mechanical_coordination << ")\n"
      << "  unbalanced force ratio  " << r.unbalanced_force_ratio << " (tolerance " << settings.equilibrium_tolerance
      << ")\n"
      << "  mean wall stress        " << r.mean_wall_stress << " Pa\n"
      << "  time step               " << r.time_step << " s (bound " << r.time_step_bound << " s)\n"
      << "  steps                   " << r.growth_steps << " growth (" << r.friction_reductions
      << " friction reductions, growth friction factor " << r.growth_friction_factor << "), " << r.relaxation_steps
      << " relaxation\n"
      << "  run time                " << std::setprecision(3) << seconds << " s\n";
  if (!o.output.empty()) {
    io::SampleMetadata meta;
    meta.box = box;
    meta.description = "fedem-run --demo pullout-sand: pullout sand of Table 1, radius expansion without gravity";
    meta.values = {{"porosity", r.porosity},
                   {"target_porosity", kPorosity},
                   {"coordination_number", r.coordination.coordination},
                   {"mechanical_coordination_number", r.coordination.mechanical_coordination},
                   {"unbalanced_force_ratio", r.unbalanced_force_ratio},
                   {"box_porosity", r.box_porosity},
                   {"measurement_margin", settings.measurement_margin},
                   {"radius_factor", r.radius_factor},
                   {"seed", static_cast<double>(o.seed)}};
    io::save_sample(o.output, solver.particles(), meta, o.overwrite);
    out << "  sample written to       " << o.output << "\n";
  }
  if (!r.converged) {
    out << "NOT CONVERGED: " << r.message << "\n";
    return 1;
  }
  return 0;
}

}  // namespace fedem::app
