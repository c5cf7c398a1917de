/// Whole-run throughput of the FE engine: the paper's pullout geogrid (SS-1 preset, E = 2.8 GPa,
/// ν = 0.3) in an in-air tensile test, far end held, clamp pulled 2.5 mm and held, relaxed to a
/// residual ratio of 1e-6. Prints one JSON line.
///
///   build/bin/fedem-bench-fe [--threads N] [--product ebe|sparse] [--element plain|enhanced]
///                            [--mass fictitious|physical] [--along N] [--across N]
///                            [--ramp-steps N] [--tolerance X] [--max-steps N]
///
/// `seconds` is the wall time of the relaxation loop only (set-up is `setup_seconds`);
/// element_steps_per_second = elements × steps / seconds.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"
#include "fedem/fe/geogrid.hpp"
#include "fedem/fe/relaxation_solver.hpp"

using namespace fedem::fe;

namespace {

[[noreturn]] void usage(const std::string& what) {
  std::fprintf(stderr, "fedem-bench-fe: %s\n", what.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  int threads = fedem::thread_count();
  RelaxationSettings settings;
  GeogridParams grid = pullout_ss1_geogrid();
  long ramp_steps = 500;
  double tolerance = 1e-6;
  long max_steps = 2000000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage("option " + a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--threads")
      threads = std::stoi(v);
    else if (a == "--product" && v == "ebe")
      settings.product = StiffnessProduct::kElementByElement;
    else if (a == "--product" && v == "sparse")
      settings.product = StiffnessProduct::kAssembledSparse;
    else if (a == "--element" && v == "plain")
      settings.element = Hex8Formulation::kStandard;
    else if (a == "--element" && v == "enhanced")
      settings.element = Hex8Formulation::kIncompatibleModes;
    else if (a == "--mass" && v == "fictitious")
      settings.mass = MassKind::kFictitious;
    else if (a == "--mass" && v == "physical")
      settings.mass = MassKind::kPhysical;
    else if (a == "--along")
      grid.elements_along = std::stoi(v);
    else if (a == "--across")
      grid.elements_across = std::stoi(v);
    else if (a == "--ramp-steps")
      ramp_steps = std::stol(v);
    else if (a == "--tolerance")
      tolerance = std::stod(v);
    else if (a == "--max-steps")
      max_steps = std::stol(v);
    else
      usage("unknown option or value: " + a + " " + v);
  }
  fedem::set_thread_count(threads);
  try {
    const auto t0 = std::chrono::steady_clock::now();
    // Polypropylene density (SS-1) only matters for physical masses.
    RelaxationSolver solver(make_geogrid(grid), ElasticMaterial(2.8e9, 0.3, 910.0), settings);
    solver.constrain("far_end");
    const fedem::Index clamp = solver.constrain("clamp");
    const double pull = 2.5e-3;  // [m], one pullout increment of the paper (§3.2)
    solver.move_constraint(clamp, fedem::Vec3(pull, 0, 0),
                           pull / (static_cast<double>(ramp_steps) * solver.time_step()));
    const FeTimeStepReport report = solver.time_step_report();
    const auto t1 = std::chrono::steady_clock::now();
    const RelaxationResult r = solver.run_to_convergence(tolerance, max_steps);
    const auto t2 = std::chrono::steady_clock::now();
    const double setup = std::chrono::duration<double>(t1 - t0).count();
    const double seconds = std::chrono::duration<double>(t2 - t1).count();
    const auto elements = solver.mesh().element_count();
    std::printf(
        "{\"benchmark\":\"fe_pullout_tensile\",\"elements\":%d,\"nodes\":%d,\"dofs\":%d,\"threads\":%d,"
        "\"product\":\"%s\",\"element\":\"%s\",\"mass\":\"%s\",\"distinct_element_matrices\":%d,"
        "\"dt\":%.6g,\"dt_bound\":%.6g,\"dt_ratio\":%.6g,\"ramp_steps\":%ld,\"tolerance\":%g,"
        "\"converged\":%s,\"steps_to_converge\":%ld,\"residual_ratio\":%.3g,\"clamp_force_N\":%.6g,"
        "\"setup_seconds\":%.4g,\"seconds\":%.4g,\"element_steps_per_second\":%.4g}\n",
        elements, solver.node_count(), 3 * solver.node_count(), threads,
        settings.product == StiffnessProduct::kElementByElement ? "ebe" : "sparse",
        settings.element == Hex8Formulation::kStandard ? "plain" : "enhanced",
        settings.mass == MassKind::kFictitious ? "fictitious" : "physical",
        solver.stiffness().distinct_element_matrices(), report.step, report.bound, report.ratio(), ramp_steps,
        tolerance, r.converged ? "true" : "false", r.steps, r.residual_ratio, solver.reaction(clamp).x(), setup,
        seconds, static_cast<double>(elements) * static_cast<double>(r.steps) / seconds);
    return r.converged ? 0 : 1;
  } catch (const fedem::Error& e) {
    std::fprintf(stderr, "fedem-bench-fe: %s\n", e.what());
    return 1;
  }
}
