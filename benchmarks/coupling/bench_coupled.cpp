// fedem-bench-coupled: coupled FE-DE throughput on a settled slab of the pullout sand (Table 1)
// on and under a strip of the pullout geogrid. The scene is a scene::CaseDescription built in
// slab_case.cpp and prepared by the library as the pullout cases are: the sand packed in the
// slabs below and above the grid (split placement), then consolidated under servo walls at
// σ_v until the DE unbalanced-force ratio, the servo stress error and the FE residual ratio are
// under their tolerances. The settled state can be written (--save-state) and read back
// (--state) as a checkpoint, which continues bit for bit, so repeated timings do not settle
// again. Then a fixed number of FE steps (n DE steps each) is timed with the servo walls still
// holding σ_v. Prints one JSON line, with a checksum of the final state (sphere positions and
// FE displacements) that does not depend on the thread count.
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/io/checkpoint.hpp"
#include "fedem/scene/scene.hpp"
#include "fedem/scene/stage_runner.hpp"
#include "slab_case.hpp"

namespace po = boost::program_options;
using fedem::Index;
using fedem::Vec3;
namespace scene = fedem::scene;
namespace io = fedem::io;

namespace {

/// The settling records nothing.
struct NoRecorder final : scene::Recorder {
  void record(const std::vector<double>&) override {}
  void stage_end(int, const scene::StageResult&, const scene::Scene&, bool) override {}
};

/// FNV-1a over the DE state checksum and the bytes of every FE nodal displacement.
std::uint64_t state_checksum(const scene::Scene& s) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](std::uint64_t bits) {
    for (int b = 0; b < 8; ++b) {
      h ^= (bits >> (8 * b)) & 0xffu;
      h *= 1099511628211ULL;
    }
  };
  mix(s.de().state_checksum());
  for (Index n = 0; n < s.fe().node_count(); ++n)
    for (int d = 0; d < 3; ++d) {
      std::uint64_t bits;
      const double v = s.fe().displacement(n)[d];
      std::memcpy(&bits, &v, sizeof bits);
      mix(bits);
    }
  return h;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  fedem::bench::SlabParams p;
  long fe_steps = 200;
  int threads = fedem::thread_count();
  std::string load, save;
  po::options_description opts("fedem-bench-coupled options");
  opts.add_options()("help,h", "show this help")
      ("particles", po::value(&p.particles)->default_value(p.particles),
       "spheres requested (sets the slabs' height; the pack draws by volume)")
      ("mean-radius", po::value(&p.mean_radius)->default_value(p.mean_radius), "mean sphere radius [m]")
      ("seed", po::value(&p.seed)->default_value(p.seed), "seed of the pack")
      ("stress", po::value(&p.stress)->default_value(p.stress), "σ_v of the servo walls [Pa]")
      ("substeps", po::value(&p.substeps)->default_value(p.substeps), "DE steps per FE step n (relaxation masses)")
      ("tolerance", po::value(&p.tolerance)->default_value(p.tolerance), "settled: DE unbalanced-force ratio below this")
      ("fe-tolerance", po::value(&p.fe_tolerance)->default_value(p.fe_tolerance), "settled: FE residual ratio below this")
      ("max-settle-steps", po::value(&p.max_settle_steps)->default_value(p.max_settle_steps),
       "DE steps of the consolidation at most")
      ("threads", po::value(&threads)->default_value(threads), "OpenMP threads")
      ("steps", po::value(&fe_steps)->default_value(fe_steps), "timed FE steps (n DE steps each)")
      ("state", po::value(&load), "start from this settled state (written by --save-state with the same slab options)")
      ("save-state", po::value(&save), "write the settled state to this file (HDF5 checkpoint)");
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
  if (p.particles < 1 || fe_steps < 1 || p.substeps < 1 || threads < 1 || !(p.mean_radius > 0.0) ||
      !(p.stress > 0.0) || !(p.tolerance > 0.0) || !(p.fe_tolerance > 0.0) || p.max_settle_steps < 1) {
    std::cerr << "fedem-bench-coupled: --particles, --steps, --substeps, --threads, --max-settle-steps must be >= 1 "
                 "and --mean-radius, --stress and the tolerances > 0\n";
    return 2;
  }
  p.radius_spread = p.mean_radius * (0.5e-3 / 2.55e-3);  // the paper's spread in proportion
  fedem::set_thread_count(threads);

  try {
    scene::CaseDescription c = fedem::bench::slab_case(p);
    std::optional<io::Checkpoint> saved;
    if (!load.empty()) {
      saved = io::read_checkpoint(load, c);
      if (saved->case_effective != c.effective)
        throw fedem::InputError(load + ": settled for '" + saved->case_effective + "', not for '" + c.effective +
                                "' (give the options it was saved with)");
      if (!saved->de) throw fedem::InputError(load + ": the checkpoint has no DE state");
      // The saved spheres stand in for the preparation (placed as they are); the solver states
      // then replace everything, contact histories included.
      scene::SampleSpec& s = *c.sample;
      s.source = scene::SampleSource::kText;
      s.generate.reset();
      s.positions = saved->de->particles.position;
      s.radii = saved->de->particles.radius;
      c.coupling->sample_placement = scene::CouplingSpec::Placement::kKeep;
    }
    const auto t_prep = std::chrono::steady_clock::now();
    scene::Scene sc(c);
    NoRecorder none;
    scene::StageResult settled;
    char preparation[160] = "";  // JSON fields of the pack (not kept in a saved state)
    if (saved) {
      io::restore_checkpoint(sc, *saved);
      if (saved->runner.results.empty()) throw fedem::InputError(load + ": the checkpoint holds no settled stage");
      settled = saved->runner.results.back();
    } else {
      if (const auto& r = sc.sample_preparation()) {
        std::snprintf(preparation, sizeof preparation,
                      "\"preparation_steps\":%ld,\"preparation_porosity\":%.4f,\"preparation_converged\":%s,", r->steps,
                      r->porosity, r->converged ? "true" : "false");
        std::fprintf(stderr, "sample: packed in %ld DE steps, porosity %.4f%s%s\n", r->steps, r->porosity,
                     r->converged ? "" : ", not converged: ", r->message.c_str());
      }
      scene::StageRunner runner(sc, none);
      runner.run(nullptr, [](const scene::Progress& g) {
        if (g.finished == nullptr && g.stage_steps % 20000 != 0) return;
        std::fprintf(stderr, "settling: %ld DE steps, t = %.4f s, unbalanced %.3e, FE residual %.3e, servo %.3e\n",
                     g.stage_steps, g.time, g.unbalanced_force, g.fe_residual, g.servo_error);
      });
      settled = runner.state().results.back();
      if (!save.empty()) io::write_checkpoint(save, io::make_checkpoint(sc, runner.state()));
    }
    const double settle_seconds = seconds_since(t_prep);

    fedem::coupling::CoupledSolver& cp = sc.coupled();
    const long de_before = sc.steps();
    const fedem::coupling::CouplingTimers before = cp.timers();
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < fe_steps; ++k) sc.step();
    const double seconds = seconds_since(t0);
    const fedem::coupling::CouplingTimers& after = cp.timers();
    const double t_de = after.de - before.de, t_fe = after.fe - before.fe, t_cp = after.coupling - before.coupling;
    const double parts = t_de + t_fe + t_cp;
    const long de_steps = sc.steps() - de_before;
    const double n = static_cast<double>(sc.de().particles().size());
    const fedem::de::ContactStatistics& st = sc.de().contact_statistics();
    std::printf(
        "{\"benchmark\":\"coupled_slab\",\"particles\":%d,\"facets\":%d,\"elements\":%d,\"nodes\":%d,\"threads\":%d,"
        "\"n_substeps\":%d,\"de_time_step\":%.6e,\"fe_time_step\":%.6e,\"fe_steps\":%ld,\"de_steps\":%ld,"
        "\"facet_contacts\":%d,\"pair_contacts\":%d,\"wall_contacts\":%d,"
        "\"loaded_state\":%s,%s"
        "\"settled\":%s,\"settle_de_steps\":%ld,\"settle_unbalanced_force_ratio\":%.4e,\"settle_fe_residual_ratio\":%.4e,"
        "\"settle_servo_error\":%.4e,\"settle_seconds\":%.2f,"
        "\"unbalanced_force_ratio_end\":%.4e,\"fe_residual_ratio_end\":%.4e,"
        "\"seconds\":%.4f,\"seconds_per_de_step\":%.6e,\"particle_steps_per_second\":%.4e,"
        "\"share_de\":%.4f,\"share_fe\":%.4f,\"share_coupling\":%.4f,\"state_checksum\":\"%016llx\"}\n",
        static_cast<int>(sc.de().particles().size()), static_cast<int>(cp.facets().facet_count()),
        static_cast<int>(sc.fe().mesh().element_count()), static_cast<int>(sc.fe().node_count()), threads,
        cp.substeps(), sc.de().time_step(), cp.fe_time_step(), fe_steps, de_steps,
        static_cast<int>(cp.facet_contacts().size()), static_cast<int>(st.pair_contacts),
        static_cast<int>(st.wall_contacts), saved ? "true" : "false", preparation, settled.converged ? "true" : "false", settled.steps,
        settled.unbalanced_force, settled.fe_residual, settled.servo_error, settle_seconds,
        sc.unbalanced_force_ratio(), sc.fe().residual_ratio(), seconds, seconds / static_cast<double>(de_steps),
        n * static_cast<double>(de_steps) / seconds, t_de / parts, t_fe / parts, t_cp / parts,
        static_cast<unsigned long long>(state_checksum(sc)));
    if (!settled.converged)
      std::cerr << "fedem-bench-coupled: the slab did not settle (" << settled.reason << "); timed anyway\n";
    return settled.converged ? 0 : 1;
  } catch (const fedem::InputError& e) {
    std::cerr << "fedem-bench-coupled: " << e.what() << "\n";
    return 2;
  }
}
