// fedem-bench-coupled: coupled FE-DE throughput on a settled slab of the pullout sand (Table 1)
// on and under a strip of the pullout geogrid (fe::pullout_ss1_geogrid: SS-1 ribs, E = 2.8 GPa,
// ν = 0.3, both ends held) at mid-height, in a box of smooth walls under gravity; interface
// E 100 MPa, K_T/K_N 0.1, friction 0.95. The sand is placed on a loose lattice under and over
// the grid and settled with the coupled solver until the DE unbalanced-force ratio and the FE
// residual ratio are under their tolerances (capped in simulated time), or a settled slab is
// read (--packing, written by --save-packing) and settled again briefly. Then a fixed number of
// FE steps is timed. Prints one JSON line.
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/coupling/coupled_solver.hpp"
#include "fedem/de/paper_materials.hpp"
#include "fedem/de/size_distribution.hpp"
#include "fedem/de/solver.hpp"
#include "fedem/fe/geogrid.hpp"
#include "fedem/fe/relaxation_state.hpp"
#include "slab_state.hpp"

namespace po = boost::program_options;
using fedem::Index;
using fedem::Vec3;
namespace de = fedem::de;
namespace fe = fedem::fe;
namespace cp = fedem::coupling;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  long particles = 3000, fe_steps = 400;
  int threads = fedem::thread_count(), substeps = 5;
  double tolerance = 0.01, fe_tolerance = 0.01, max_settle_time = 3.0, settle_damping = 0.5;
  std::string packing, save;
  po::options_description opts("fedem-bench-coupled options");
  opts.add_options()("help,h", "show this help")
      ("particles", po::value(&particles)->default_value(particles), "number of spheres (ignored with --packing)")
      ("threads", po::value(&threads)->default_value(threads), "OpenMP threads")
      ("substeps", po::value(&substeps)->default_value(substeps), "DE steps per FE step n (relaxation masses)")
      ("steps", po::value(&fe_steps)->default_value(fe_steps), "timed FE steps")
      ("tolerance", po::value(&tolerance)->default_value(tolerance), "settled: DE unbalanced-force ratio below this")
      ("fe-tolerance", po::value(&fe_tolerance)->default_value(fe_tolerance), "settled: FE residual ratio below this")
      ("max-settle-time", po::value(&max_settle_time)->default_value(max_settle_time),
       "cap on the settling, simulated time [s]")
      ("settle-damping", po::value(&settle_damping)->default_value(settle_damping),
       "DE local damping while settling (Table 1's 0.2 is restored for timing)")
      ("packing", po::value(&packing), "start from this settled slab (written by --save-packing)")
      ("save-packing", po::value(&save), "write the settled slab to this file (also every 2000 FE steps of settling)");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "fedem-bench-coupled: " << e.what() << "\n" << opts;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  if (particles < 1 || fe_steps < 1 || substeps < 1 || !(tolerance > 0.0) || !(fe_tolerance > 0.0) ||
      !(max_settle_time >= 0.0) || !(settle_damping >= 0.0 && settle_damping < 1.0)) {
    std::cerr << "fedem-bench-coupled: --particles, --steps, --substeps must be >= 1, the tolerances > 0, "
                 "--max-settle-time >= 0 and --settle-damping in [0, 1)\n";
    return 2;
  }
  fedem::set_thread_count(threads);
  fedem::bench::SlabState loaded;
  if (!packing.empty()) {
    try {
      loaded = fedem::bench::read_slab_state(packing);
    } catch (const fedem::InputError& e) {
      std::cerr << "fedem-bench-coupled: " << e.what() << "\n";
      return 2;
    }
    particles = static_cast<long>(loaded.centre.size());
  }

  // Grid strip: the SS-1 ribs and pitch, 6 transverse × 2 longitudinal members.
  fe::GeogridParams g = fe::pullout_ss1_geogrid();
  const double pitch_x = 0.5 / 19, pitch_y = 0.3 / 8;
  g.transverse_count = 6;
  g.longitudinal_count = 2;
  g.length = 6 * pitch_x;
  g.width = 2 * pitch_y;
  // Sand slab: the grid's plan, height from the particle count (loose lattice of 7.2 mm).
  const double h = 7.2e-3;
  const int nx = static_cast<int>(g.length / h), ny = static_cast<int>(g.width / h);
  const long layers = (particles + nx * ny - 1) / (nx * ny);
  const long below = layers / 2;                             // lattice layers under the grid
  const double clear = 0.5 * g.junction_thickness + 0.5e-3;  // extra gap each side of the grid
  const double z_grid = static_cast<double>(below) * h + clear;
  g.origin = Vec3(0.0, 0.0, z_grid);
  fe::RelaxationSettings fs;  // relaxation masses, adaptive damping (the solver's defaults)
  fe::RelaxationSolver grid(fe::make_geogrid(g), fe::ElasticMaterial(2.8e9, 0.3), fs);
  grid.constrain("clamp");
  grid.constrain("far_end");
  if (!packing.empty()) {
    if (static_cast<Index>(loaded.displacement.size()) != grid.node_count()) {
      std::cerr << "fedem-bench-coupled: " << packing << ": 'fe_nodes " << loaded.displacement.size()
                << "' does not match the grid's " << grid.node_count() << " nodes\n";
      return 2;
    }
    fe::RelaxationState st = grid.save_state();
    for (Index n = 0; n < grid.node_count(); ++n)
      st.displacement.segment<3>(3 * n) = loaded.displacement[static_cast<std::size_t>(n)];
    grid.restore_state(st);
  }

  de::Solver s;  // Table 1's local damping 0.2 while timing
  const double timing_damping = s.settings().local_damping;
  const int sand = s.materials().add(de::pullout_sand());
  const int smooth = s.materials().add(de::smooth_wall(de::pullout_sand()));
  auto wall = [&](const char* name, Vec3 p, Vec3 n) {
    de::Wall w;
    w.name = name;
    w.point = p;
    w.normal = n;
    w.material = smooth;
    s.add_wall(w);
  };
  wall("floor", Vec3::Zero(), Vec3::UnitZ());
  wall("x-", Vec3::Zero(), Vec3::UnitX());
  wall("x+", Vec3(g.length, 0, 0), -Vec3::UnitX());
  wall("y-", Vec3::Zero(), Vec3::UnitY());
  wall("y+", Vec3(0, g.width, 0), -Vec3::UnitY());
  s.particles().reserve(static_cast<Index>(particles));
  if (!packing.empty()) {
    for (std::size_t k = 0; k < loaded.centre.size(); ++k)
      s.particles().add(loaded.centre[k], loaded.radius[k], sand, s.materials());
  } else {
    // Diameters N(5.1 mm, 1.0 mm) truncated to [3.1, 7.1] mm (15× D50 of Silica Sand No. 5).
    const auto sizes = de::SizeDistribution::truncated_normal(5.1e-3, 1.0e-3, 3.1e-3, 7.1e-3);
    std::mt19937_64 rng(20261213);
    for (long k = 0; k < particles; ++k) {
      const long layer = k / (nx * ny), in = k % (nx * ny);
      const double z = (static_cast<double>(layer) + 0.5) * h + (layer >= below ? 2.0 * clear : 0.0);
      const double jitter = 0.02 * h * (static_cast<double>(rng() % 1000) / 1000.0 - 0.5);
      const Vec3 x((static_cast<double>(in % nx) + 0.5) * h + jitter,
                   (static_cast<double>(in / nx) + 0.5) * h - jitter, z);
      s.particles().add(x, 0.5 * sizes.sample(rng), sand, s.materials());
    }
  }
  s.sort_particles_spatially();

  cp::InterfaceMaterial iface{.young_modulus = 100e6, .stiffness_ratio = 0.1, .friction = 0.95};
  cp::CouplingSettings cs;
  cs.substeps = substeps;
  cp::CoupledSolver coupled(s, grid, iface, cs);
  coupled.initialize();

  // Settle (heavier damping): a prepared lattice for at least the damped free-fall time of its
  // top (the grains still in the air would not count), then until both domains are under their
  // tolerances, at most max_settle_time of simulated time. A loaded slab has no minimum.
  const auto t_prep = std::chrono::steady_clock::now();
  s.settings().local_damping = settle_damping;
  double top = 0.0;
  for (const Vec3& x : s.particles().position) top = std::max(top, x.z());
  const double fall =
      packing.empty() ? 1.3 * std::sqrt(2.0 * top / (9.81 * (1.0 - settle_damping))) : 0.0;
  // The slab as it is now, to --save-packing (also during settling, so an interrupted settle can
  // be continued with --packing).
  auto save_slab = [&]() -> bool {
    fedem::bench::SlabState out;
    for (Index i = 0; i < s.particles().size(); ++i) {
      out.centre.push_back(s.particles().position[static_cast<std::size_t>(i)]);
      out.radius.push_back(s.particles().radius[static_cast<std::size_t>(i)]);
    }
    for (Index n = 0; n < grid.node_count(); ++n) out.displacement.push_back(grid.displacement(n));
    try {
      fedem::bench::write_slab_state(save, out);
    } catch (const fedem::InputError& e) {
      std::cerr << "fedem-bench-coupled: " << e.what() << "\n";
      return false;
    }
    return true;
  };
  long settle_fe_steps = 0;
  cp::CoupledConvergence conv = coupled.convergence(tolerance, fe_tolerance);
  while (s.time() < max_settle_time) {
    coupled.run(50);
    settle_fe_steps += 50;
    conv = coupled.convergence(tolerance, fe_tolerance);
    if (s.time() > fall && conv.converged) break;
    if (settle_fe_steps % 2000 != 0) continue;
    if (!save.empty() && !save_slab()) return 2;
    std::fprintf(stderr, "settling: t = %.4f s, unbalanced %.3e, FE residual %.3e, facet contacts %d\n", s.time(),
                   conv.de_unbalanced_ratio, conv.fe_residual_ratio, static_cast<int>(coupled.facet_contacts().size()));
  }
  s.settings().local_damping = timing_damping;
  const double settle_seconds = seconds_since(t_prep);
  const double settle_time = s.time();
  if (!save.empty() && !save_slab()) return 2;

  const long de_before = s.step_count();
  const cp::CouplingTimers before = coupled.timers();
  const auto t0 = std::chrono::steady_clock::now();
  coupled.run(fe_steps);
  const double seconds = seconds_since(t0);
  const cp::CouplingTimers& after = coupled.timers();
  const double t_de = after.de - before.de, t_fe = after.fe - before.fe, t_cp = after.coupling - before.coupling;
  const double parts = t_de + t_fe + t_cp;
  const long de_steps = s.step_count() - de_before;
  const double n = static_cast<double>(s.particles().size());
  const cp::CoupledConvergence end = coupled.convergence(tolerance, fe_tolerance);
  auto finite = [](double v) { return std::isfinite(v) ? v : -1.0; };  // -1: free spheres, nothing touching
  std::printf(
      "{\"benchmark\":\"coupled_slab\",\"particles\":%d,\"facets\":%d,\"elements\":%d,\"nodes\":%d,\"threads\":%d,"
      "\"n_substeps\":%d,\"de_time_step\":%.6e,\"fe_time_step\":%.6e,\"fe_steps\":%ld,\"de_steps\":%ld,"
      "\"facet_contacts\":%d,\"pair_contacts\":%d,\"facet_searches\":%ld,"
      "\"settled\":%s,\"unbalanced_force_ratio_start\":%.4e,\"fe_residual_ratio_start\":%.4e,"
      "\"unbalanced_force_ratio_end\":%.4e,\"settle_fe_steps\":%ld,\"settle_simulated_time\":%.4f,"
      "\"settle_seconds\":%.2f,\"seconds\":%.4f,\"seconds_per_de_step\":%.6e,\"particle_steps_per_second\":%.4e,"
      "\"share_de\":%.4f,\"share_fe\":%.4f,\"share_coupling\":%.4f}\n",
      static_cast<int>(s.particles().size()), static_cast<int>(coupled.facets().facet_count()),
      static_cast<int>(grid.mesh().element_count()), static_cast<int>(grid.node_count()), threads, coupled.substeps(),
      s.time_step(), coupled.fe_time_step(), fe_steps, de_steps, static_cast<int>(coupled.facet_contacts().size()),
      static_cast<int>(s.contact_statistics().pair_contacts), coupled.facet_searches(),
      conv.converged ? "true" : "false", finite(conv.de_unbalanced_ratio), conv.fe_residual_ratio,
      finite(end.de_unbalanced_ratio), settle_fe_steps, settle_time, settle_seconds, seconds,
      seconds / static_cast<double>(de_steps), n * static_cast<double>(de_steps) / seconds, t_de / parts,
      t_fe / parts, t_cp / parts);
  if (!conv.converged)
    std::cerr << "fedem-bench-coupled: the slab did not settle within --max-settle-time (timed anyway)\n";
  return conv.converged ? 0 : 1;
}
