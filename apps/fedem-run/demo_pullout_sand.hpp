#pragma once
/// `fedem-run --demo pullout-sand`: prepare the pullout sand of the paper's Table 1 at a
/// coarse resolution and report the sample.
#include <cstdint>
#include <iosfwd>
#include <string>

namespace fedem::app {

struct PulloutSandDemoOptions {
  long particles = 6000;       ///< number of spheres (the box is sized to hold them at n = 0.39)
  std::uint64_t seed = 1;      ///< size and placement seed
  std::string output;          ///< sample file to write ("" = none); .h5/.hdf5 or text x y z r
  bool overwrite = false;      ///< allow replacing an existing output file
};

/// Runs the demonstration, printing its report to `out`. Returns the process exit code
/// (0 when the sample reached its porosity and equilibrium).
int run_pullout_sand_demo(const PulloutSandDemoOptions& options, std::ostream& out);

}  // namespace fedem::app
