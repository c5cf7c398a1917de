/// The paper's findings on the strip footing (§4.2), checked on the outputs of the regression
/// runs of cases/ci/footing_N0, _N1, _N2 (tests/regression/CMakeLists.txt runs them first as
/// CTest fixtures and points FEDEM_REGRESSION_DIR at their folders, <dir>/<case>/out.h5). The
/// three CI cases share their sand preparation and pressure stages, so their stage ends pair up
/// at the same pressures. These are statements about fedem's own results, independent of the
/// reference curves; a failure prints the figures.
#include <gtest/gtest.h>

#include <cmath>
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

/// Stage ends of the loading stages (the footing pressed on the sand), with their pressure.
struct Loading {
  std::vector<std::size_t> stages;
  std::vector<double> pressure;  // [Pa]
};

Loading loading(const OutputFile& f) {
  const std::vector<double> q = stage_ends(f, "footing_pressure");
  Loading l;
  for (std::size_t k = 0; k < q.size(); ++k)
    if (q[k] > 0.0) {
      l.stages.push_back(k);
      l.pressure.push_back(q[k]);
    }
  return l;
}

/// The three runs, their loading stages checked to be held at the same pressures (within the
/// footing servo's 2 % tolerance of the stages' common target).
struct Runs {
  OutputFile n0{run_output("footing_N0")}, n1{run_output("footing_N1")}, n2{run_output("footing_N2")};
  Loading load = loading(n0);
  void check() const {
    ASSERT_GE(load.stages.size(), 2u) << "footing_N0 has fewer than two loading stages";
    for (const OutputFile* f : {&n1, &n2}) {
      const Loading other = loading(*f);
      ASSERT_EQ(other.stages, load.stages) << "the runs have different loading stages";
      for (std::size_t k = 0; k < load.stages.size(); ++k)
        ASSERT_NEAR(other.pressure[k], load.pressure[k], 0.04 * load.pressure[k]) << "loading stage " << k;
    }
  }
};

// §4.2, Fig. 11: at the same pressure, two grid layers settle less than one, which settles less
// than none.
TEST(FootingStatements, MoreGridLayersSettleLess) {
  const Runs r;
  ASSERT_NO_FATAL_FAILURE(r.check());
  const std::vector<double> s0 = stage_ends(r.n0, "footing_settlement"), s1 = stage_ends(r.n1, "footing_settlement"),
                            s2 = stage_ends(r.n2, "footing_settlement");
  for (std::size_t j = 0; j < r.load.stages.size(); ++j) {
    const std::size_t k = r.load.stages[j];
    const std::string at = "at q = " + std::to_string(r.load.pressure[j] / 1e3) + " kPa: N0 " +
                           std::to_string(s0[k] * 1e3) + " mm, N1 " + std::to_string(s1[k] * 1e3) + " mm, N2 " +
                           std::to_string(s2[k] * 1e3) + " mm";
    EXPECT_LT(s1[k], s0[k]) << at;
    EXPECT_LT(s2[k], s1[k]) << at;
  }
}

// §4.2, Figs. 12-13: with two layers, the upper one deflects and stretches more than the lower.
TEST(FootingStatements, UpperLayerDeflectsAndStretchesMore) {
  const Runs r;
  ASSERT_NO_FATAL_FAILURE(r.check());
  const std::vector<double> d_up = stage_ends(r.n2, "layer0_max_deflection"), d_low = stage_ends(r.n2, "layer1_max_deflection");
  const std::vector<double> t_up = stage_ends(r.n2, "layer0_max_tension"), t_low = stage_ends(r.n2, "layer1_max_tension");
  for (std::size_t k : r.load.stages) {
    const std::string at = "stage " + std::to_string(k);
    EXPECT_GT(d_up[k], d_low[k]) << at << ": deflection upper " << d_up[k] << " m, lower " << d_low[k] << " m";
    EXPECT_GT(t_up[k], t_low[k]) << at << ": σ_xx upper " << t_up[k] << " Pa, lower " << t_low[k] << " Pa";
  }
}

}  // namespace
