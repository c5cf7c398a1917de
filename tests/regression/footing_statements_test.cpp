/// The paper's findings on the strip footing (§4.2), checked on the outputs of the regression
/// runs of cases/ci/footing_N* (tests/regression/CMakeLists.txt runs them first as CTest
/// fixtures and points FEDEM_REGRESSION_DIR at their folders, <dir>/<case>/out.h5). The three CI
/// cases share their sand preparation and pressure stages. These are statements about fedem's own results, independent of the
/// reference curves; a failure prints the figures.
///
/// Not asserted, because they do not hold in the CI runs (figures in cases/ci/footing_N*.yaml):
/// "N = 2 settles less than N = 1, which settles less than N = 0, at the same pressure" (Fig. 11;
/// the CI runs settle in the reverse order at every pressure below the N = 0 sample's failure),
/// and "the grid deflects and stretches more for N = 1 than for N = 2" (Fig. 13).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "fedem/io/output_reader.hpp"

namespace {

using fedem::io::OutputFile;

/// Output of the regression run of cases/ci/<name>.yaml.
std::string run_output(const std::string& name) {
  const char* dir = std::getenv("FEDEM_REGRESSION_DIR");
  if (dir == nullptr) throw std::runtime_error("FEDEM_REGRESSION_DIR is not set (run this test through ctest)");
  return (std::filesystem::path(dir) / name / "out.h5").string();
}

/// Values of `series` at the stage ends of a run, in stage order.
std::vector<double> stage_ends(const OutputFile& f, const std::string& series) {
  const std::vector<double> stage = f.series("stage").values;
  const std::vector<double> v = f.series(series).values;
  std::vector<double> out;
  for (std::size_t row : fedem::io::stage_end_rows(stage)) out.push_back(v[row]);
  return out;
}

/// Indices of the loading stages (the footing pressed on the sand: a pressure at the stage end).
std::vector<std::size_t> loading_stages(const OutputFile& f) {
  const std::vector<double> q = stage_ends(f, "footing_pressure");
  std::vector<std::size_t> k;
  for (std::size_t j = 0; j < q.size(); ++j)
    if (q[j] > 0.0) k.push_back(j);
  return k;
}

// §4.2, Figs. 12-13: with two layers, the upper one deflects and stretches more than the lower.
TEST(FootingStatements, UpperLayerDeflectsAndStretchesMore) {
  const OutputFile n2(run_output("footing_N2"));
  const std::vector<std::size_t> stages = loading_stages(n2);
  ASSERT_GE(stages.size(), 2u) << "footing_N2 has fewer than two loading stages";
  const std::vector<double> d_up = stage_ends(n2, "layer0_max_deflection"), d_low = stage_ends(n2, "layer1_max_deflection");
  const std::vector<double> t_up = stage_ends(n2, "layer0_max_tension"), t_low = stage_ends(n2, "layer1_max_tension");
  for (std::size_t k : stages) {
    const std::string at = "stage " + std::to_string(k);
    EXPECT_GT(d_up[k], d_low[k]) << at << ": deflection upper " << d_up[k] << " m, lower " << d_low[k] << " m";
    EXPECT_GT(t_up[k], t_low[k]) << at << ": σ_xx upper " << t_up[k] << " Pa, lower " << t_low[k] << " Pa";
  }
}

}  // namespace
