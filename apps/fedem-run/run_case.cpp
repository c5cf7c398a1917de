#include "run_case.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "fedem/build_info.hpp"
#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/io/case_loader.hpp"
#include "fedem/io/case_schema.hpp"
#include "fedem/io/checkpoint.hpp"
#include "fedem/io/deposit_cache.hpp"
#include "fedem/io/hdf5_writer.hpp"
#include "fedem/io/output_reader.hpp"
#include "fedem/scene/bearing_capacity.hpp"
#include "fedem/scene/reference_error.hpp"
#include "fedem/scene/stage_runner.hpp"

namespace po = boost::program_options;

namespace fedem::app {
namespace {

// Set by SIGINT or SIGTERM (a batch system's notice). `g_stop` also asks the stage runner to
// return for a periodic checkpoint (--checkpoint-every) without an interrupt.
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_stop{false};
extern "C" void on_interrupt(int signal) {
  g_interrupted.store(true);
  g_stop.store(true);
  std::signal(signal, SIG_DFL);  // a second signal stops at once
  constexpr char kNote[] = "\nfedem-run: stopping at the next step or deposited layer (again: stop at once)\n";
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kNote, sizeof kNote - 1);
}

/// Thrown out of a deposit's preparation after its checkpoint, to stop the run.
struct PreparationInterrupted {
  int layers_done = 0;
};

constexpr int kExitOk = 0, kExitFailed = 1, kExitBadInput = 2, kExitInterrupted = 130;

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
      continue;
    }
    o += c;
  }
  return o;
}

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream o;
  o << std::setprecision(17) << x;
  return o.str();
}

/// Prints progress: a rewritten line on a terminal, a log line per stage otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter(bool quiet, bool terminal) : quiet_(quiet), terminal_(terminal), start_(Clock::now()) {}

  void operator()(const scene::Progress& p) {
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - stage_start_).count();
    if (p.finished) {
      if (terminal_) std::cerr << "\r\033[K";
      const scene::StageResult& r = *p.finished;
      std::cerr << "stage " << p.stage + 1 << "/" << p.stage_count << " " << r.name << ": "
                << (r.converged ? "converged" : "NOT CONVERGED (" + r.reason + ")") << " after " << r.steps
                << " steps, t = " << r.end_time << " s";
      if (p.spec) describe(std::cerr, p);
      std::cerr << "\n";
      stage_start_ = Clock::now();
      first_steps_ = -1;
      return;
    }
    if (!terminal_) return;
    if (first_steps_ < 0 || p.stage_steps < first_steps_) {
      first_steps_ = p.stage_steps;
      stage_start_ = Clock::now();
    }
    const double rate = elapsed > 0.0 ? static_cast<double>(p.stage_steps - first_steps_) / elapsed : 0.0;
    std::cerr << "\r\033[Kstage " << p.stage + 1 << "/" << p.stage_count << " " << p.spec->name << ": waiting for";
    describe(std::cerr, p);
    std::cerr << ", t = " << std::setprecision(4) << p.time << " s, " << std::setprecision(3) << rate << " steps/s";
    if (rate > 0.0)
      std::cerr << ", at most " << static_cast<long>(static_cast<double>(p.spec->limits.max_steps - p.stage_steps) / rate)
                << " s left";
    std::cerr << std::flush;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static void describe(std::ostream& o, const scene::Progress& p) {
    const scene::StageTolerances& t = p.spec->tolerances;
    o << std::setprecision(3);
    if (p.unbalanced_force > 0.0) o << " unbalanced force " << p.unbalanced_force << " (tol " << t.unbalanced_force << ")";
    if (p.servo_error > 0.0) o << " servo error " << p.servo_error << " (tol " << t.servo_stress << ")";
    if (p.fe_residual > 0.0) o << " FE residual " << p.fe_residual << " (tol " << t.fe_residual << ")";
  }
  bool quiet_, terminal_;
  Clock::time_point start_, stage_start_ = Clock::now();
  long first_steps_ = -1;
};

/// "ok" / "EXCEEDED" against the reference's tolerance, "-" without one.
std::string tolerance_verdict(const scene::ReferenceSpec& ref, const scene::ReferenceError& e) {
  if (!(ref.tolerance > 0.0)) return "-";
  return scene::within_tolerance(ref, e) ? "ok" : "EXCEEDED";
}

/// Name of stage `k` ("" outside the list).
std::string stage_name(const std::vector<scene::StageResult>& stages, int k) {
  return k >= 0 && k < static_cast<int>(stages.size()) ? stages[static_cast<std::size_t>(k)].name : std::string();
}

/// The bearing capacity line of the summary table (footing cases).
void print_bearing_capacity(std::ostream& o, const io::RunSummary& s, const std::vector<scene::StageResult>& stages) {
  o << "bearing capacity ";
  if (!s.footing_curve_recorded) {
    o << "not measured (record footing_pressure, footing_settlement and stage)\n";
    return;
  }
  if (!s.bearing_capacity) {
    o << "none (the pressure-settlement curve shows no failure)\n";
    return;
  }
  const scene::BearingCapacity& b = *s.bearing_capacity;
  if (b.criterion == scene::BearingCapacity::Criterion::kPeak) {
    o << "q_u = " << b.pressure / 1e3 << " kPa at " << b.settlement * 1e3 << " mm settlement (peak, stage '"
      << stage_name(stages, b.stage) << "')\n";
    return;
  }
  o << b.pressure / 1e3 << " kPa <= q_u < " << b.failed_pressure / 1e3 << " kPa (stage '"
    << stage_name(stages, b.failed_stage) << "' not carried, settlement runs away";
  if (b.stage >= 0) o << "; held at " << b.settlement * 1e3 << " mm in stage '" << stage_name(stages, b.stage) << "'";
  o << ")\n";
}

void print_summary(std::ostream& o, const io::RunSummary& s, const std::vector<scene::StageResult>& stages,
                   const std::vector<scene::ReferenceSpec>& refs) {
  o << "\n---- summary ----\n" << std::setprecision(4);
  const std::string over = s.processes > 1 ? " (over " + std::to_string(s.processes) + " processes: the run was resumed)" : "";
  o << "wall time        " << s.wall_seconds << " s" << over << "\n"
    << "CPU time         " << s.cpu_seconds << " s" << over << "\n"
    << "particles        " << s.particles << "\n"
    << "elements         " << s.elements << "\n"
    << "DE steps         " << s.de_steps << "\n"
    << "FE steps         " << s.fe_steps << "\n"
    << "stages           " << stages.size() << (s.converged ? " (all converged)" : " (NOT all converged)") << "\n";
  for (const scene::StageResult& r : stages)
    o << "  " << std::left << std::setw(16) << r.name << std::right << (r.converged ? " converged    " : " NOT converged")
      << "  " << r.steps << " steps (" << r.reason << ")\n";
  if (s.stages_not_run > 0)
    o << "  the footing settled past footing.max_settlement: the last " << s.stages_not_run << " stages were not run\n";
  if (s.footing) print_bearing_capacity(o, s, stages);
  if (!s.errors.empty()) {
    o << "reference          points     RMS abs     max abs     RMS rel     max rel  tolerance\n";
    for (std::size_t k = 0; k < s.errors.size(); ++k) {
      const scene::ReferenceError& e = s.errors[k];
      o << std::left << std::setw(18) << e.name << std::right << std::setw(7) << e.points << std::setw(12) << e.rms_abs
        << std::setw(12) << e.max_abs << std::setw(12) << e.rms_rel << std::setw(12) << e.max_rel << "  ";
      if (refs[k].tolerance > 0.0)
        o << scene::tolerance_measure_name(refs[k].tolerance_measure) << " <= " << refs[k].tolerance << ": ";
      o << tolerance_verdict(refs[k], e) << "\n";
    }
  }
}

void write_summary_json(const std::string& path, const io::RunSummary& s, const std::vector<scene::StageResult>& stages,
                        const std::vector<scene::ReferenceSpec>& refs) {
  std::ofstream o(path);
  if (!o) throw Error("cannot write the summary " + path);
  o << "{\n  \"wall_seconds\": " << json_number(s.wall_seconds) << ",\n  \"cpu_seconds\": " << json_number(s.cpu_seconds)
    << ",\n  \"processes\": " << s.processes
    << ",\n  \"particles\": " << s.particles << ",\n  \"elements\": " << s.elements << ",\n  \"de_steps\": " << s.de_steps
    << ",\n  \"fe_steps\": " << s.fe_steps << ",\n  \"stages\": [";
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const scene::StageResult& r = stages[k];
    o << (k ? "," : "") << "\n    {\"name\": \"" << json_escape(r.name) << "\", \"converged\": " << (r.converged ? "true" : "false")
      << ", \"steps\": " << r.steps << ", \"end_time\": " << json_number(r.end_time) << ", \"reason\": \""
      << json_escape(r.reason) << "\"}";
  }
  o << "\n  ],\n  \"stages_not_run\": " << s.stages_not_run << ",\n  \"converged\": " << (s.converged ? "true" : "false")
    << ",\n  \"ultimate_bearing_capacity\": ";
  if (const auto& b = s.bearing_capacity) {
    const bool runaway = b->criterion == scene::BearingCapacity::Criterion::kRunaway;
    auto name_or_null = [&](int k) {
      if (k < 0) return std::string("null");
      std::string q(1, '"');
      q.append(json_escape(stage_name(stages, k))).push_back('"');
      return q;
    };
    o << "{\"pressure\": " << json_number(b->pressure) << ", \"settlement\": "
      << (b->stage >= 0 ? json_number(b->settlement) : "null") << ", \"stage\": " << name_or_null(b->stage)
      << ", \"criterion\": \"" << scene::criterion_name(b->criterion) << "\", \"failed_stage\": "
      << (runaway ? name_or_null(b->failed_stage) : "null") << ", \"failed_pressure\": "
      << (runaway ? json_number(b->failed_pressure) : "null") << "}";
  } else {
    o << "null";
  }
  o << ",\n  \"errors\": {";
  for (std::size_t k = 0; k < s.errors.size(); ++k) {
    const scene::ReferenceError& e = s.errors[k];
    o << (k ? "," : "") << "\n    \"" << json_escape(e.name) << "\": {\"points\": " << e.points
      << ", \"rms_abs\": " << json_number(e.rms_abs) << ", \"max_abs\": " << json_number(e.max_abs)
      << ", \"rms_rel\": " << json_number(e.rms_rel) << ", \"max_rel\": " << json_number(e.max_rel)
      << ", \"tolerance\": " << json_number(refs[k].tolerance) << ", \"tolerance_measure\": \""
      << scene::tolerance_measure_name(refs[k].tolerance_measure) << "\", \"within_tolerance\": "
      << (scene::within_tolerance(refs[k], e) ? "true" : "false") << "}";
  }
  o << "\n  }\n}\n";
}

}  // namespace

int run_case_main(int argc, char** argv) {
  po::options_description visible(
      "Usage: fedem-run CASE.yaml [options]\n"
      "Runs the staged test a case file describes and writes its HDF5 output.\n"
      "Exit status: 0 success, 1 failed run, 2 bad input (nothing written), 130 interrupted\n"
      "(Ctrl-C or SIGTERM: a checkpoint is written next to the output at the next step, or after\n"
      "the next layer of a deposit; continue with --resume).\n"
      "Case keys: docs/case_reference.md (or --schema-markdown).\n"
      "Demonstrations: fedem-run --demo pullout-sand --help\n\nOptions");
  std::string output, summary_path, deposit_cache;
  std::vector<std::string> sets;
  int threads = -1;
  long interrupt_at = -1;
  int interrupt_after_layers = -1;
  double checkpoint_minutes = 0.0;
  visible.add_options()
      ("help,h", "print this help and exit")
      ("version", "print the version and build information and exit")
      ("output,o", po::value<std::string>(&output), "output file (default: the case name with .h5, in the current folder)")
      ("threads", po::value<int>(&threads), "OpenMP threads (overrides run.threads; 0 = OpenMP default)")
      ("set", po::value<std::vector<std::string>>(&sets)->composing(), "override a case key: --set key.path=value (repeatable)")
      ("check", "validate the case and the memory estimate, then exit")
      ("resume", "continue an interrupted run from its checkpoint")
      ("deposit-cache", po::value<std::string>(&deposit_cache),
       "a folder of settled deposit beds shared between runs: a deposit starts from the deepest stored bed of the "
       "same sand and settings, and stores its own after every layer (the footing cases N = 0, 1, 2 rain the same "
       "first layers)")
      ("checkpoint-every", po::value<double>(&checkpoint_minutes),
       "also write the checkpoint every MINUTES of wall time (after a deposit's layers, once the sample is "
       "prepared, and between steps), so that a killed run can be resumed")
      ("overwrite", "replace an existing output file")
      ("summary", po::value<std::string>(&summary_path), "write the summary as JSON to FILE")
      ("quiet,q", "no progress or summary on screen")
      ("schema-markdown", "print the case reference (Markdown) generated from the schema and exit")
      ("list-references", "print the case's reference curves (name, file, x, y; tab separated) and exit");
  po::options_description hidden;
  hidden.add_options()("case", po::value<std::string>(), "case file")
      ("test-interrupt-at-step", po::value<long>(&interrupt_at), "act as if interrupted after this many steps (tests)")
      ("test-interrupt-after-layers", po::value<int>(&interrupt_after_layers),
       "act as if interrupted after this many deposited layers (tests)");
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description positional;
  positional.add("case", 1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "fedem-run: " << e.what() << "\n(try --help)\n";
    return kExitBadInput;
  }
  if (vm.count("help")) {
    std::cout << visible << "\n";
    return kExitOk;
  }
  if (vm.count("version")) {
    std::cout << "fedem-run " << build::version << " (" << build::build_type << ", " << build::compiler << ")\n";
    return kExitOk;
  }
  if (vm.count("schema-markdown")) {
    std::cout << io::schema_markdown();
    return kExitOk;
  }
  if (!vm.count("case")) {
    std::cerr << "fedem-run: no case file given (try --help)\n";
    return kExitBadInput;
  }
  const std::string case_path = vm["case"].as<std::string>();
  const bool quiet = vm.count("quiet") > 0, resume = vm.count("resume") > 0, overwrite = vm.count("overwrite") > 0;
  if (output.empty()) output = std::filesystem::path(case_path).stem().string() + ".h5";
  if (threads < -1 || (vm.count("threads") && threads < 0)) {
    std::cerr << "fedem-run: --threads must be >= 0\n";
    return kExitBadInput;
  }
  if (vm.count("checkpoint-every") && !(checkpoint_minutes > 0.0)) {
    std::cerr << "fedem-run: --checkpoint-every must be > 0 minutes\n";
    return kExitBadInput;
  }

  bool created = false;
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  try {
    // Checks that need no work come first: nothing is read or written before they pass.
    const std::string checkpoint = io::checkpoint_path(output);
    if (!vm.count("check") && !vm.count("list-references")) {
      if (resume && !std::filesystem::exists(checkpoint))
        throw InputError(output + ": no checkpoint (" + checkpoint + ") to resume from");
      if (!resume && !overwrite && std::filesystem::exists(output))
        throw InputError(output + ": the output file exists (use --overwrite to replace it, or --resume)");
      // A checkpoint without its output is a sample preparation's: hours of raining, kept too.
      if (!resume && !overwrite && std::filesystem::exists(checkpoint))
        throw InputError(checkpoint + ": an unfinished run's checkpoint exists (continue it with --resume, or start "
                                      "again with --overwrite)");
    }
    scene::CaseDescription c = io::load_case(case_path, sets);
    if (vm.count("list-references")) {
      for (const scene::ReferenceSpec& r : c.references) std::cout << r.name << '\t' << r.file << '\t' << r.x << '\t' << r.y << '\n';
      return kExitOk;
    }
    io::check_memory(c, io::machine_memory_bytes());
    if (vm.count("check")) {
      if (!quiet)
        std::cout << case_path << ": valid; " << (c.sample ? c.sample->particle_count_hint : 0) << " particles, "
                  << (c.mesh ? c.mesh->mesh.element_count() : 0) << " elements, " << c.stages.size()
                  << " stages, memory estimate " << std::setprecision(3) << scene::estimate_memory_bytes(c) / 1e6 << " MB\n";
      return kExitOk;
    }
    // A resumed run builds its scene from the checkpoint: the sample is neither read nor prepared;
    // a preparation checkpoint (written before the output existed) continues the deposit.
    const io::CheckpointKind kind = resume ? io::checkpoint_kind(checkpoint) : io::CheckpointKind::kRun;
    const bool resume_run = resume && kind == io::CheckpointKind::kRun;
    std::optional<io::Checkpoint> saved;
    std::optional<io::PreparationCheckpoint> saved_preparation;
    if (resume_run) saved = io::read_checkpoint(checkpoint, c);
    else if (resume) saved_preparation = io::read_preparation_checkpoint(checkpoint, c);
    if (!resume_run) io::read_sample_data(c);
    if (resume && !resume_run && !overwrite && std::filesystem::exists(output))
      throw InputError(output + ": the output file exists, but the checkpoint is of an unfinished sample preparation "
                                "(use --overwrite to replace the output)");
    const int n_threads = threads >= 0 ? threads : c.run.threads;
    if (n_threads > 0) set_thread_count(n_threads);
    // Run time over all the run's processes: what the checkpoint carries plus this process's.
    const io::RunTime before = saved ? saved->run_time : saved_preparation ? saved_preparation->run_time : io::RunTime{0.0, 0.0, 0};
    auto run_time = [&] {
      return io::RunTime{before.wall_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(),
                         before.cpu_seconds + static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC,
                         before.processes + 1};
    };

    using Clock = std::chrono::steady_clock;
    const auto checkpoint_period = std::chrono::duration<double>(60.0 * checkpoint_minutes);
    auto last_checkpoint = Clock::now();
    auto periodic_due = [&] { return checkpoint_minutes > 0.0 && Clock::now() - last_checkpoint >= checkpoint_period; };
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    // Deposits: a checkpoint after a layer when one is due or the run is interrupted.
    scene::PreparationHooks hooks;
    hooks.resume = saved_preparation ? &saved_preparation->progress : nullptr;
    int layers_seen = 0;
    hooks.checkpoint_due = [&] {
      if (interrupt_after_layers >= 0 && ++layers_seen >= interrupt_after_layers) g_interrupted.store(true);
      return g_interrupted.load() || periodic_due();
    };
    const auto preparation_start = Clock::now();
    if (!quiet)
      hooks.layer_settled = [&](int part, int parts, int layers, const scene::DepositProgress& d) {
        const double minutes = std::chrono::duration<double>(Clock::now() - preparation_start).count() / 60.0;
        std::cerr << "preparing the sample: " << (parts > 1 ? "slab " + std::to_string(part + 1) + "/" + std::to_string(parts) + ", " : "")
                  << "layer " << d.layers_done << "/" << layers << (d.last.settled ? " settled" : " NOT settled") << " after "
                  << d.last.steps << " steps (" << d.last.particles << " spheres, surface " << std::setprecision(4)
                  << d.last.surface << " m, unbalanced force " << std::setprecision(3) << d.last.unbalanced_force_ratio
                  << "), " << std::setprecision(3) << minutes << " min" << (saved_preparation ? " since the resume" : "") << std::endl;
      };
    std::optional<io::DepositCache> cache;
    if (!deposit_cache.empty()) {
      cache.emplace(deposit_cache);
      hooks.find_bed = [&](const std::string& key, int max_layers) {
        std::optional<scene::DepositProgress> bed = cache->find(key, max_layers);
        if (bed && !quiet)
          std::cerr << "preparing the sample: " << bed->layers_done << " of " << max_layers
                    << " layers from the deposit cache (" << cache->file(key, bed->layers_done).string() << ")" << std::endl;
        return bed;
      };
      hooks.store_bed = [&](const std::string& key, const scene::DepositProgress& bed) { cache->store(key, bed); };
    }
    hooks.checkpoint = [&](const scene::PreparationProgress& p) {
      io::write_preparation_checkpoint(checkpoint, {c.effective, p, run_time()});
      last_checkpoint = Clock::now();
      if (g_interrupted.load()) throw PreparationInterrupted{p.deposit.layers_done};
    };
    std::unique_ptr<scene::Scene> built;
    try {
      built = saved ? io::resume_scene(c, *saved) : std::make_unique<scene::Scene>(c, hooks);
    } catch (const PreparationInterrupted& i) {
      std::cerr << "\nfedem-run: interrupted while preparing the sample, after " << i.layers_done
                << " deposited layers of its slab; checkpoint written to " << checkpoint << " (continue with --resume)\n";
      return kExitInterrupted;
    }
    scene::Scene& scene = *built;

    std::unique_ptr<io::Hdf5Writer> writer;
    if (resume_run) {
      writer = io::Hdf5Writer::reopen(output, scene.series(), saved->runner.records,
                                      static_cast<int>(saved->runner.results.size()));
    } else {
      if (!resume) std::filesystem::remove(checkpoint);  // a stale checkpoint of an earlier run
      writer = io::Hdf5Writer::create(output, c, scene.series(), overwrite);
      created = true;
    }
    if (const auto& prep = scene.sample_preparation()) {
      if (!resume_run) writer->write_sample_preparation(*prep);
      if (!quiet)
        std::cout << "sample: " << (prep->method == scene::PackingMethod::kPack ? "packed" : "deposited") << ", porosity "
                  << prep->porosity << ", " << prep->steps << " DE steps"
                  << (prep->converged ? "" : ", NOT converged: " + prep->message)
                  << (scene.sample_restored() ? " (restored from the checkpoint, not prepared again)" : "")
                  << (saved_preparation ? " (the preparation continued from its checkpoint)" : "") << std::endl;
    } else if (scene.sample_restored() && !quiet) {
      std::cout << "sample: " << scene.de().particles().size() << " spheres restored from the checkpoint" << std::endl;
    }
    scene::StageRunner runner(scene, *writer, saved ? saved->runner : scene::RunnerState{});
    auto write_run_checkpoint = [&] {
      io::Checkpoint saving = io::make_checkpoint(scene, runner.state());
      saving.run_time = run_time();
      io::write_checkpoint(checkpoint, saving);
      writer->flush();
      last_checkpoint = Clock::now();
    };
    // The prepared sample is the costliest state to lose: secure it before the first stage.
    if (checkpoint_minutes > 0.0 && !resume_run) write_run_checkpoint();
    const bool terminal = isatty(STDERR_FILENO) != 0;
    ProgressPrinter printer(quiet, terminal);
    auto progress = [&](const scene::Progress& p) {
      printer(p);
      if (periodic_due()) g_stop.store(true);
    };
    scene::StageRunner::Outcome outcome;
    for (;;) {
      outcome = runner.run(&g_stop, progress, interrupt_at);
      const bool test_stop = interrupt_at >= 0 && scene.steps() >= interrupt_at;
      if (outcome == scene::StageRunner::Outcome::kFinished || g_interrupted.load() || test_stop) break;
      write_run_checkpoint();  // periodic: the run goes on
      g_stop.store(g_interrupted.load());
    }
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (outcome == scene::StageRunner::Outcome::kInterrupted) {
      write_run_checkpoint();
      std::cerr << "\nfedem-run: interrupted at stage " << runner.state().stage + 1 << "/" << c.stages.size()
                << "; checkpoint written to " << checkpoint << " (continue with --resume)\n";
      return kExitInterrupted;
    }

    io::RunSummary s;
    const io::RunTime total = run_time();
    s.wall_seconds = total.wall_seconds;
    s.cpu_seconds = total.cpu_seconds;
    s.processes = total.processes;
    s.particles = scene.has_de() ? scene.de().particles().size() : 0;
    s.elements = scene.has_fe() ? scene.fe().mesh().element_count() : 0;
    s.de_steps = scene.has_de() ? scene.de().step_count() : 0;
    s.fe_steps = scene.has_fe() ? scene.fe().step_count() : 0;
    s.stages = static_cast<int>(runner.state().results.size());
    s.stages_not_run = static_cast<int>(c.stages.size()) - s.stages;
    s.converged = runner.all_converged();
    for (const scene::ReferenceSpec& r : c.references) {
      std::vector<double> x = writer->series(r.x), y = writer->series(r.y);
      if (r.stage_ends_only || r.from_stage_index > 0) {  // stage ends: the converged state of each stage
        std::vector<double> xs, ys;
        for (std::size_t row : io::reference_rows(writer->series("stage"), r.stage_ends_only, r.from_stage_index)) {
          xs.push_back(x[row]);
          ys.push_back(y[row]);
        }
        x.swap(xs);
        y.swap(ys);
      }
      s.errors.push_back(scene::reference_error(r, x, y));
    }
    if (c.footing) {
      s.footing = true;
      auto recorded = [&](const char* name) {
        return std::any_of(scene.series().begin(), scene.series().end(), [&](const scene::SeriesInfo& i) { return i.name == name; });
      };
      s.footing_curve_recorded = recorded("stage") && recorded("footing_pressure") && recorded("footing_settlement");
      if (s.footing_curve_recorded)
        s.bearing_capacity = scene::ultimate_bearing_capacity(c, writer->series("stage"), writer->series("footing_settlement"),
                                                              writer->series("footing_pressure"));
    }
    writer->write_summary(s);
    std::filesystem::remove(checkpoint);
    if (!quiet) print_summary(std::cout, s, runner.state().results, c.references);
    if (!summary_path.empty()) write_summary_json(summary_path, s, runner.state().results, c.references);
    for (std::size_t k = 0; k < runner.state().results.size(); ++k)
      if (!runner.state().results[k].converged && c.stages[k].fatal) {
        std::cerr << "fedem-run: stage '" << c.stages[k].name << "' did not converge and is marked fatal\n";
        return kExitFailed;
      }
    return kExitOk;
  } catch (const InputError& e) {
    if (created) std::filesystem::remove(output);
    std::cerr << "fedem-run: input error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const InstabilityError& e) {
    std::cerr << "\nfedem-run: the run became unstable: " << e.what() << "\n";
    return kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "\nfedem-run: error: " << e.what() << "\n";
    return kExitFailed;
  }
}

}  // namespace fedem::app
