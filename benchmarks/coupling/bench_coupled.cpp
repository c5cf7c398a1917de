// fedem-bench-coupled: coupled FE-DE throughput on a strip of the pullout geogrid (SS-1 ribs,
// E = 2.8 GPa, ν = 0.3, both ends held) embedded at mid-height of a slab of the pullout sand
// (Table 1: ρ 2640 kg/m³, E 100 MPa, K_T/K_N 0.1, friction 0.54, β_r 0.05, η_r 0.1; interface
// E 100 MPa, K_T/K_N 0.1, friction 0.95) in a box of smooth walls under gravity. The sand is
// placed on a loose lattice above and below the grid and settled with the coupled solver, then
// a fixed number of FE steps is timed. Prints one JSON line.
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>

#include "fedem/core/parallel.hpp"
#include "fedem/coupling/coupled_solver.hpp"
#include "fedem/de/solver.hpp"
#include "fedem/fe/geogrid.hpp"

namespace po = boost::program_options;
using fedem::Index;
using fedem::Vec3;
namespace de = fedem::de;
namespace fe = fedem::fe;
namespace cp = fedem::coupling;

namespace {

/// Diameter from N(5.1 mm, 1.0 mm) truncated to [3.1, 7.1] mm (the DE benchmark's sand).
double sample_diameter(std::mt19937_64& rng) {
  auto u01 = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  for (;;) {
    const double z = std::sqrt(-2.0 * std::log(u01())) * std::cos(2.0 * M_PI * u01());
    const double d = 5.1e-3 + 1.0e-3 * z;
    if (d >= 3.1e-3 && d <= 7.1e-3) return d;
  }
}

}  // namespace

int main(int argc, char** argv) {
  long particles = 3000, fe_steps = 400, settle_fe_steps = 8000;
  int threads = fedem::thread_count(), substeps = 5;
  po::options_description opts("fedem-bench-coupled options");
  opts.add_options()("help,h", "show this help")("particles", po::value(&particles)->default_value(particles),
                                                 "number of spheres")(
      "threads", po::value(&threads)->default_value(threads), "OpenMP threads")(
      "substeps", po::value(&substeps)->default_value(substeps), "DE steps per FE step n (relaxation masses)")(
      "settle-steps", po::value(&settle_fe_steps)->default_value(settle_fe_steps),
      "at most this many FE steps of settling before timing")("steps", po::value(&fe_steps)->default_value(fe_steps),
                                                              "timed FE steps");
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
  fedem::set_thread_count(threads);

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

  de::Solver s;
  const int sand = s.materials().add({.name = "pullout sand",
                                      .density = 2640.0,
                                      .young_modulus = 100e6,
                                      .stiffness_ratio = 0.1,
                                      .friction = 0.54,
                                      .rolling_stiffness = 0.05,
                                      .rolling_limit = 0.1});
  const int smooth = s.materials().add(
      {.name = "smooth wall", .density = 2640.0, .young_modulus = 100e6, .stiffness_ratio = 0.1, .friction = 0.0});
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
  std::mt19937_64 rng(20261213);
  s.particles().reserve(static_cast<Index>(particles));
  for (long k = 0; k < particles; ++k) {
    const long layer = k / (nx * ny), in = k % (nx * ny);
    const double z = (static_cast<double>(layer) + 0.5) * h + (layer >= below ? 2.0 * clear : 0.0);
    const double jitter = 0.02 * h * (static_cast<double>(rng() % 1000) / 1000.0 - 0.5);
    const Vec3 x((static_cast<double>(in % nx) + 0.5) * h + jitter, (static_cast<double>(in / nx) + 0.5) * h - jitter,
                 z);
    s.particles().add(x, 0.5 * sample_diameter(rng), sand, s.materials());
  }
  s.sort_particles_spatially();

  cp::InterfaceMaterial iface{.young_modulus = 100e6, .stiffness_ratio = 0.1, .friction = 0.95};
  cp::CouplingSettings cs;
  cs.substeps = substeps;
  cp::CoupledSolver coupled(s, grid, iface, cs);
  coupled.initialize();
  const auto t_prep = std::chrono::steady_clock::now();
  // Settle: at least the (damped) free-fall time of the lattice top, then until the sand is
  // nearly quasi-static (unbalanced-force ratio < 0.02), at most settle_fe_steps FE steps.
  double top = 0.0;
  for (const Vec3& x : s.particles().position) top = std::max(top, x.z());
  const double fall = 1.3 * std::sqrt(2.0 * top / (9.81 * (1.0 - s.settings().local_damping)));
  long settled = 0;
  while (settled < settle_fe_steps) {
    coupled.run(250);
    settled += 250;
    if (s.time() > fall && coupled.unbalanced_force_ratio() < 0.02) break;
  }
  const double settle_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prep).count();

  const long de_before = s.step_count();
  const cp::CouplingTimers before = coupled.timers();
  const auto t0 = std::chrono::steady_clock::now();
  coupled.run(fe_steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const cp::CouplingTimers& after = coupled.timers();
  const double t_de = after.de - before.de, t_fe = after.fe - before.fe, t_cp = after.coupling - before.coupling;
  const double parts = t_de + t_fe + t_cp;
  const long de_steps = s.step_count() - de_before;
  const double n = static_cast<double>(s.particles().size());
  const auto conv = coupled.convergence(0.01, 1e-3);
  std::printf(
      "{\"benchmark\":\"coupled_slab\",\"particles\":%d,\"facets\":%d,\"elements\":%d,\"nodes\":%d,\"threads\":%d,"
      "\"n_substeps\":%d,\"de_time_step\":%.6e,\"fe_time_step\":%.6e,\"fe_steps\":%ld,\"de_steps\":%ld,"
      "\"facet_contacts\":%d,\"pair_contacts\":%d,\"facet_searches\":%ld,\"unbalanced_force_ratio\":%.4e,"
      "\"fe_residual_ratio\":%.4e,\"settle_fe_steps\":%ld,\"settle_seconds\":%.2f,\"seconds\":%.4f,\"seconds_per_de_"
      "step\":%.6e,"
      "\"particle_steps_per_second\":%.4e,\"share_de\":%.4f,\"share_fe\":%.4f,\"share_coupling\":%.4f}\n",
      static_cast<int>(s.particles().size()), static_cast<int>(coupled.facets().facet_count()),
      static_cast<int>(grid.mesh().element_count()), static_cast<int>(grid.node_count()), threads, coupled.substeps(),
      s.time_step(), coupled.fe_time_step(), fe_steps, de_steps, static_cast<int>(coupled.facet_contacts().size()),
      static_cast<int>(s.contact_statistics().pair_contacts), coupled.facet_searches(),
      std::isfinite(conv.de_unbalanced_ratio) ? conv.de_unbalanced_ratio : -1.0,  // -1: nothing touching
      conv.fe_residual_ratio, settled, settle_seconds, seconds, seconds / static_cast<double>(de_steps),
      n * static_cast<double>(de_steps) / seconds, t_de / parts, t_fe / parts, t_cp / parts);
  return 0;
}
