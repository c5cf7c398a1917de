// fedem-bench-de: DE throughput on a settled, dense bed of the pullout sand (Table 1) in a
// 0.30 × 0.15 m box of frictionless walls under gravity, at a fixed step of half the p-wave
// step. Prints one JSON line. The bed is prepared here (lattice placement, settling under
// gravity) or read from an `x y z r` file (--packing) so other codes can be timed on it.
#include <boost/program_options.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <random>

#include "fedem/core/parallel.hpp"
#include "fedem/de/paper_materials.hpp"
#include "fedem/de/size_distribution.hpp"
#include "fedem/de/solver.hpp"
#include "fedem/io/sample_text.hpp"

namespace po = boost::program_options;
using fedem::Vec3;
using namespace fedem::de;

namespace {

constexpr double kLx = 0.30, kLy = 0.15;  // box plan [m]

void add_box(Solver& s, int wall_material) {
  auto wall = [&](const char* name, Vec3 p, Vec3 n) {
    Wall w;
    w.name = name;
    w.point = p;
    w.normal = n;
    w.material = wall_material;
    s.add_wall(w);
  };
  wall("floor", Vec3::Zero(), Vec3::UnitZ());
  wall("x-", Vec3::Zero(), Vec3::UnitX());
  wall("x+", Vec3(kLx, 0, 0), -Vec3::UnitX());
  wall("y-", Vec3::Zero(), Vec3::UnitY());
  wall("y+", Vec3(0, kLy, 0), -Vec3::UnitY());
}

}  // namespace

int main(int argc, char** argv) {
  long particles = 20000, steps = 1000;
  int threads = fedem::thread_count();
  std::string packing, save;
  bool settle_packing = false;
  double skin_ratio = 0.0;
  po::options_description opts("fedem-bench-de options");
  opts.add_options()("help,h", "show this help")
      ("particles", po::value(&particles)->default_value(particles), "number of spheres (ignored with --packing)")
      ("threads", po::value(&threads)->default_value(threads), "OpenMP threads")
      ("steps", po::value(&steps)->default_value(steps), "timed steps after settling")
      ("packing", po::value(&packing), "start from this settled `x y z r` bed instead of preparing one")
      ("save-packing", po::value(&save), "write the settled bed as `x y z r` to this file")
      ("settle", po::bool_switch(&settle_packing), "settle a --packing bed before timing (as a prepared one)")
      ("skin", po::value(&skin_ratio), "Verlet skin as a multiple of the smallest radius (default: the solver's)");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "fedem-bench-de: " << e.what() << "\n" << opts;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  fedem::set_thread_count(threads);

  SolverSettings settings;
  settings.local_damping = 0.2;
  if (vm.count("skin") && !(skin_ratio > 0.0)) {
    std::cerr << "fedem-bench-de: --skin must be > 0\n";
    return 2;
  }
  Solver s(settings);
  const int sand = s.materials().add(pullout_sand());  // Table 1, η_r = 0.1
  const int smooth = s.materials().add(smooth_wall(pullout_sand()));
  add_box(s, smooth);

  if (!packing.empty()) {
    for (const auto& rec : fedem::io::read_sample_text(packing)) s.particles().add(rec.position, rec.radius, sand, s.materials());
  } else {
    // Loose simple-cubic lattice of spacing d_max with a small seeded jitter.
    // Diameters: N(5.1 mm, 1.0 mm) truncated to [3.1, 7.1] mm (15× D50 of Silica Sand No. 5).
    const auto sizes = SizeDistribution::truncated_normal(5.1e-3, 1.0e-3, 3.1e-3, 7.1e-3);
    std::mt19937_64 rng(20261213);
    const double h = 7.2e-3;
    const int nx = static_cast<int>(kLx / h), ny = static_cast<int>(kLy / h);
    s.particles().reserve(static_cast<fedem::Index>(particles));
    for (long k = 0; k < particles; ++k) {
      const long layer = k / (nx * ny), in = k % (nx * ny);
      const double jitter = 0.02 * h * (static_cast<double>(rng() % 1000) / 1000.0 - 0.5);
      const Vec3 x((static_cast<double>(in % nx) + 0.5) * h + jitter, (static_cast<double>(in / nx) + 0.5) * h - jitter,
                   (static_cast<double>(layer) + 0.5) * h);
      s.particles().add(x, 0.5 * sizes.sample(rng), sand, s.materials());
    }
  }
  s.sort_particles_spatially();
  if (skin_ratio > 0.0) {
    const auto& radii = s.particles().radius;
    s.settings().skin = skin_ratio * *std::min_element(radii.begin(), radii.end());
  }
  const double dt = 0.5 * p_wave_time_step(s.particles(), s.materials());
  s.settings().time_step = dt;
  s.initialize();

  const auto t_prep = std::chrono::steady_clock::now();
  if (packing.empty() || settle_packing) {
    // Settle: at least the free-fall time of a prepared lattice's top (slowed by damping), then until
    // quasi-static (unbalanced-force ratio < 0.01), at most 1 s of simulated time.
    double top = 0.0;
    for (const Vec3& x : s.particles().position) top = std::max(top, x.z());
    // A given packing is nearly in place: no minimum (its falling grains keep the ratio high).
    const long min_steps =
        packing.empty() ? static_cast<long>(1.3 * std::sqrt(2.0 * top / (9.81 * (1.0 - settings.local_damping))) / dt) : 0;
    const long limit = static_cast<long>(1.0 / dt);
    while (s.step_count() < limit) {
      s.run(2000);
      if (s.step_count() > min_steps && s.unbalanced_force_ratio() < 0.01) break;
    }
  }
  const double prep_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_prep).count();
  if (!save.empty()) {
    std::vector<fedem::io::SphereRecord> out;
    for (fedem::Index i = 0; i < s.particles().size(); ++i)
      out.push_back({s.particles().position[static_cast<std::size_t>(i)], s.particles().radius[static_cast<std::size_t>(i)]});
    fedem::io::write_sample_text(save, out, true);
  }

  const long rebuilds_before = s.rebuild_count();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();  // process CPU time, all threads: robust on a shared machine
  s.run(steps);
  const double cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& st = s.contact_statistics();
  const double n = static_cast<double>(s.particles().size());
  std::printf(
      "{\"benchmark\":\"de_bed\",\"particles\":%d,\"threads\":%d,\"steps\":%ld,\"dt\":%.6e,\"contacts\":%d,"
      "\"wall_contacts\":%d,\"listed_pairs\":%d,\"skin\":%.4e,\"coordination\":%.3f,\"unbalanced_force_ratio\":%.4e,\"rebuilds\":%ld,"
      "\"settle_steps\":%ld,\"settle_seconds\":%.2f,\"seconds\":%.4f,\"seconds_per_step\":%.6e,"
      "\"particle_steps_per_second\":%.4e,\"cpu_seconds_per_step\":%.6e,\"state_checksum\":\"%016llx\"}\n",
      s.particles().size(), threads, steps, dt, st.pair_contacts, st.wall_contacts, s.pair_contacts().size(), s.skin(), s.coordination_number(),
      s.unbalanced_force_ratio(), s.rebuild_count() - rebuilds_before, s.step_count() - steps, prep_seconds, seconds,
      seconds / static_cast<double>(steps), n * static_cast<double>(steps) / seconds, cpu_seconds / static_cast<double>(steps),
      static_cast<unsigned long long>(s.state_checksum()));
  return 0;
}
