// stages[].tolerances.clamp_force_drift: a held clamp whose reaction stays steady over a window
// satisfies the FE side of a stage's convergence, whatever the residual. Checked on an FE-only
// grid strip, whose relaxation converges to a reference obtained with the residual criterion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>

#include "fedem/core/error.hpp"
#include "fedem/io/case_loader.hpp"
#include "fedem/io/checkpoint.hpp"
#include "fedem/scene/scene.hpp"
#include "fedem/scene/stage_runner.hpp"

namespace {

/// A 6 × 3 cm SS-1-like strip fixed at its far end, the clamp pulled by 10 µm in 10 FE steps
/// (fictitious masses: 1 s per step), then held until `tolerances` say it has converged.
std::string strip_case(const std::string& tolerances, long max_steps) {
  return "materials:\n"
         "  structure: {young_modulus: 1.0e9}\n"
         "fe:\n"
         "  mesh: geogrid\n"
         "  geogrid: {length: 0.06, width: 0.03, longitudinal_count: 2, transverse_count: 3, elements_along: 2}\n"
         "  fixed: [{set: far_end}]\n"
         "stages: [{name: pull, clamp: {velocity: 1.0e-6, displacement: 1.0e-5}, check_every: 10,\n"
         "          tolerances: " + tolerances + ", limits: {max_steps: " + std::to_string(max_steps) + "}}]\n";
}

struct Ended {
  fedem::scene::StageResult result;
  double clamp_force = 0.0;  // [N]
};

struct NullRecorder : fedem::scene::Recorder {
  void record(const std::vector<double>&) override {}
  void stage_end(int, const fedem::scene::StageResult&, const fedem::scene::Scene&, bool) override {}
};

Ended run(const std::string& text) {
  const auto c = fedem::io::load_case_text(text, "strip.yaml");
  fedem::scene::Scene s(c);
  NullRecorder rec;
  fedem::scene::StageRunner runner(s, rec);
  runner.run(nullptr);
  EXPECT_EQ(runner.state().results.size(), 1u);
  return {runner.state().results.at(0), s.clamp_force()};
}

constexpr double kDrift = 1e-3;

// The relaxed reaction: the residual criterion at 1e-10.
double converged_force() {
  static const double f = run(strip_case("{fe_residual: 1.0e-10}", 200000)).clamp_force;
  return f;
}

TEST(ClampForceDrift, EndsAHeldStageOnASteadyReactionNearTheRelaxedOne) {
  // A residual tolerance that is never met: only the drift criterion can end the stage.
  const Ended e = run(strip_case("{fe_residual: 1.0e-300, clamp_force_drift: 1.0e-3, clamp_force_window: 10}", 200000));
  EXPECT_TRUE(e.result.converged);
  EXPECT_EQ(e.result.reason, "converged (clamp force steady)");
  EXPECT_LT(e.result.steps, 200000);
  EXPECT_GT(e.result.fe_residual, 1e-300);
  const double f = converged_force();
  ASSERT_GT(std::abs(f), 0.0);
  // The relaxation decays geometrically; a window spanning at least one halving of the error
  // leaves at most twice the window's own change, which the criterion bounds by kDrift |F|.
  EXPECT_LE(std::abs(e.clamp_force - f), 2.0 * kDrift * std::abs(f)) << e.clamp_force << " vs " << f;
  // A ten times tighter drift ends later and closer.
  const Ended tight = run(strip_case("{fe_residual: 1.0e-300, clamp_force_drift: 1.0e-5, clamp_force_window: 10}", 200000));
  EXPECT_TRUE(tight.result.converged);
  EXPECT_GT(tight.result.steps, e.result.steps);
  EXPECT_LT(std::abs(tight.clamp_force - f), std::abs(e.clamp_force - f));
  EXPECT_LE(std::abs(tight.clamp_force - f), 2.0 * 1e-5 * std::abs(f));
}

TEST(ClampForceDrift, WithoutItTheSameStageRunsToItsStepLimit) {
  const Ended e = run(strip_case("{fe_residual: 1.0e-300}", 20000));
  EXPECT_FALSE(e.result.converged);
  EXPECT_EQ(e.result.reason, "step limit");
}

TEST(ClampForceDrift, NeverEndsAStageWhileTheClampMoves) {
  // The clamp moves 1 µm per step for 10^5 steps, past the 20,000-step limit: its reaction
  // changes slowly at the end of each window, but the clamp is not held.
  std::string text = strip_case("{fe_residual: 1.0e-300, clamp_force_drift: 0.5, clamp_force_window: 20}", 20000);
  text.replace(text.find("displacement: 1.0e-5"), 20, "displacement: 1.0e-1");
  const Ended e = run(text);
  EXPECT_FALSE(e.result.converged);
  EXPECT_EQ(e.result.reason, "step limit");
}

TEST(ClampForceDrift, NeedsAClampAndNamesTheKey) {
  const std::string text =
      "materials:\n"
      "  structure: {young_modulus: 1.0e9}\n"
      "fe:\n"
      "  mesh: geogrid\n"
      "  geogrid: {length: 0.06, width: 0.03, longitudinal_count: 2, transverse_count: 3, elements_along: 2}\n"
      "  fixed: [{set: far_end}]\n"
      "  loads: [{set: clamp, force: [1, 0, 0]}]\n"
      "stages: [{name: load, tolerances: {clamp_force_drift: 1.0e-3}}]\n";
  try {
    fedem::io::load_case_text(text, "noclamp.yaml");
    FAIL() << "accepted";
  } catch (const fedem::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stages[0].tolerances.clamp_force_drift"), std::string::npos) << m;
    EXPECT_NE(m.find("clamp"), std::string::npos) << m;
  }
}

TEST(ClampForceDrift, AResumedRunKeepsItsOpenWindow) {
  // Cut inside a window (windows of 50 steps from the clamp's stop at step 10), resume from the
  // checkpoint: the stage ends at the same step with the same reaction, bit for bit.
  const std::string text = strip_case("{fe_residual: 1.0e-300, clamp_force_drift: 1.0e-6, clamp_force_window: 50}", 200000);
  const auto c = fedem::io::load_case_text(text, "strip.yaml");
  const Ended straight = run(text);
  ASSERT_TRUE(straight.result.converged);
  ASSERT_GT(straight.result.steps, 200);

  const auto dir = std::filesystem::temp_directory_path() / ("fedem_drift_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "cut.h5.checkpoint").string();
  {
    fedem::scene::Scene s(c);
    NullRecorder rec;
    fedem::scene::StageRunner runner(s, rec);
    ASSERT_EQ(runner.run(nullptr, {}, 135), fedem::scene::StageRunner::Outcome::kInterrupted);
    ASSERT_GE(runner.state().drift_start_steps, 0);  // a window is open at the cut
    fedem::io::write_checkpoint(path, fedem::io::make_checkpoint(s, runner.state()));
  }
  auto resume = [&](bool forget_window) {
    fedem::io::Checkpoint ck = fedem::io::read_checkpoint(path, c);
    if (forget_window) ck.runner.drift_start_steps = -1;
    fedem::scene::Scene s(c);
    fedem::io::restore_checkpoint(s, ck);
    NullRecorder rec;
    fedem::scene::StageRunner runner(s, rec, ck.runner);
    runner.run(nullptr);
    return Ended{runner.state().results.at(0), s.clamp_force()};
  };
  const Ended resumed = resume(false);
  EXPECT_EQ(resumed.result.steps, straight.result.steps);
  EXPECT_EQ(resumed.result.reason, straight.result.reason);
  EXPECT_EQ(std::memcmp(&resumed.clamp_force, &straight.clamp_force, sizeof(double)), 0);
  // Without the saved window the stage ends elsewhere: the test sees the window state.
  EXPECT_NE(resume(true).result.steps, straight.result.steps);
  std::filesystem::remove_all(dir);
}

}  // namespace
