/// fedem-run: command-line driver. Parses options and hands over to a job; for now the job is
/// a demonstration (`--demo pullout-sand`). Case files (`fedem-run CASE.yaml`) come later.
#include <boost/program_options.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "demo_pullout_sand.hpp"
#include "fedem/build_info.hpp"
#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  po::options_description visible("Usage: fedem-run [options] [CASE.yaml]\n\nOptions");
  int threads = 0;
  fedem::app::PulloutSandDemoOptions demo;
  std::string demo_name;
  visible.add_options()
      ("help,h", "print this help and exit")
      ("version", "print the version and build information and exit")
      ("demo", po::value<std::string>(&demo_name), "run a demonstration: pullout-sand")
      ("threads", po::value<int>(&threads)->default_value(0), "OpenMP threads (0: the OpenMP default)")
      ("particles", po::value<long>(&demo.particles)->default_value(demo.particles),
       "number of particles of the demonstration sample")
      ("seed", po::value<std::uint64_t>(&demo.seed)->default_value(demo.seed), "random seed of sizes and placement")
      ("output,o", po::value<std::string>(&demo.output), "write the sample to FILE (.h5/.hdf5: HDF5, else text x y z r)")
      ("overwrite", po::bool_switch(&demo.overwrite), "allow --output to replace an existing file");
  po::options_description hidden;
  hidden.add_options()("case", po::value<std::string>(), "case file");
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
    return 2;
  }
  if (vm.count("help")) {
    std::cout << visible << "\n";
    return 0;
  }
  if (vm.count("version")) {
    std::cout << "fedem-run " << fedem::build::version << " (" << fedem::build::build_type << ", "
              << fedem::build::compiler << ")\n";
    return 0;
  }
  if (threads < 0) {
    std::cerr << "fedem-run: --threads must be >= 0\n";
    return 2;
  }
  if (threads > 0) fedem::set_thread_count(threads);

  try {
    if (vm.count("case")) {
      std::cerr << "fedem-run: " << vm["case"].as<std::string>()
                << ": case files are not supported yet; run --demo pullout-sand\n";
      return 2;
    }
    if (demo_name == "pullout-sand") return fedem::app::run_pullout_sand_demo(demo, std::cout);
    if (!demo_name.empty()) {
      std::cerr << "fedem-run: unknown demo '" << demo_name << "' (available: pullout-sand)\n";
      return 2;
    }
    std::cerr << "fedem-run: nothing to do (try --demo pullout-sand or --help)\n";
    return 2;
  } catch (const fedem::InputError& e) {
    std::cerr << "fedem-run: input error: " << e.what() << "\n";
    return 2;
  } catch (const fedem::InstabilityError& e) {
    std::cerr << "fedem-run: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "fedem-run: error: " << e.what() << "\n";
    return 1;
  }
}
