// fedem-run as a user sees it: exit statuses, messages that name key path and line, no partial
// or overwritten files on bad input, stages reported as not converged, the JSON summary.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <regex>

#include "fedem/build_info.hpp"
#include "unit/cli/cli_support.hpp"

namespace {

using fedem::test::read_file;
using fedem::test::run_fedem;
using fedem::test::ScratchDir;
using fedem::test::small_de_case;
using fedem::test::write_file;

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return text.replace(p, from.size(), to);
}

TEST(FedemRun, HelpVersionAndSchema) {
  ScratchDir dir;
  const auto help = run_fedem(dir.path().string(), "--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("Usage: fedem-run CASE.yaml"), std::string::npos);
  for (const char* option : {"--output", "--threads", "--set", "--check", "--resume", "--overwrite", "--summary", "--quiet"})
    EXPECT_NE(help.output.find(option), std::string::npos) << option;
  const auto version = run_fedem(dir.path().string(), "--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.output.find(fedem::build::version), std::string::npos);
  EXPECT_EQ(run_fedem(dir.path().string(), "").status, 2);                 // no case
  EXPECT_EQ(run_fedem(dir.path().string(), "--no-such-option").status, 2);
  EXPECT_EQ(run_fedem(dir.path().string(), "missing.yaml").status, 2);
}

/// Each bad input: exit 2, a message naming file, line and key path, and nothing written.
TEST(FedemRun, BadInputExitsTwoNamingKeyAndLineAndWritesNothing) {
  const std::string good = small_de_case();
  struct Bad {
    std::string text, args, expect;
  };
  const std::vector<Bad> cases = {
      {replace(good, "check_every: 500\n  - name: press", "check_evry: 500\n  - name: press"), "",
       "case.yaml:13: stages[0].check_evry: unknown key"},
      {replace(good, "mean_radius: 1.0e-3, ", ""), "", "case.yaml:7: sample.generate.mean_radius: missing required key"},
      {replace(good, "max_steps: 20000", "max_steps: lots"), "", "case.yaml:12: stages[0].limits.max_steps: expected an integer"},
      {replace(good, "stress: 5000", "stress: -5"), "", "case.yaml:15: stages[1].walls[0].stress: value -5 is out of range"},
      {good, "--set stages[1].limits.max_steps=-3", "case.yaml: stages[1].limits.max_steps (--set): value -3 is out of range"},
      {good, "--set run.bogus=1", "run.bogus (--set): unknown key 'bogus'"},
      // About 1e9 particles: refused by the memory estimate before anything is built.
      {replace(good, "box_max: [0.01, 0.01, 0.01]", "box_max: [2, 2, 2]"), "", "case.yaml: the case needs about"},
  };
  for (const Bad& b : cases) {
    ScratchDir dir;
    write_file(dir.file("case.yaml"), b.text);
    const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5 " + b.args);
    EXPECT_EQ(r.status, 2) << b.expect << "\n" << r.output;
    EXPECT_NE(r.output.find(b.expect), std::string::npos) << r.output;
    EXPECT_EQ(dir.entries(), 1u) << "a bad input left a file behind: " << b.expect;  // only case.yaml
  }
}

TEST(FedemRun, ExistingOutputIsNeverTouchedWithoutOverwrite) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), small_de_case(500, 500));
  write_file(dir.file("out.h5"), "precious");
  const auto before = std::filesystem::last_write_time(dir.file("out.h5"));
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("out.h5: the output file exists"), std::string::npos) << r.output;
  // A bad case with --overwrite fails at validation, before the old output is replaced.
  write_file(dir.file("bad.yaml"), replace(small_de_case(), "stress: 5000", "stress: oops"));
  EXPECT_EQ(run_fedem(dir.path().string(), "bad.yaml -o out.h5 --overwrite").status, 2);
  EXPECT_EQ(read_file(dir.file("out.h5")), "precious");
  EXPECT_EQ(std::filesystem::last_write_time(dir.file("out.h5")), before);
  EXPECT_EQ(dir.entries(), 3u);
  // --check validates only and writes nothing.
  const auto check = run_fedem(dir.path().string(), "case.yaml -o new.h5 --check");
  EXPECT_EQ(check.status, 0) << check.output;
  EXPECT_NE(check.output.find("valid; 64 particles"), std::string::npos) << check.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("new.h5")));
  // --overwrite replaces it.
  EXPECT_EQ(run_fedem(dir.path().string(), "case.yaml -o out.h5 --overwrite -q").status, 0);
  EXPECT_NE(read_file(dir.file("out.h5")), "precious");
}

TEST(FedemRun, StageOnItsLimitIsReportedNotConvergedAndFatalFails) {
  ScratchDir dir;
  // 300 steps cannot settle a falling lattice to a 1e-6 unbalanced-force ratio.
  write_file(dir.file("case.yaml"), small_de_case(300, 300, 1e-6));
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5 --summary s.json");
  EXPECT_EQ(r.status, 0) << r.output;  // not fatal: the run completes
  EXPECT_NE(r.output.find("stage 1/2 settle: NOT CONVERGED (step limit) after 300 steps"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("NOT all converged"), std::string::npos) << r.output;
  const std::string json = read_file(dir.file("s.json"));
  EXPECT_NE(json.find("\"converged\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("{\"name\": \"settle\", \"converged\": false, \"steps\": 300"), std::string::npos) << json;
  const auto fatal = run_fedem(dir.path().string(), "case.yaml -o out2.h5 --set stages[0].fatal=true -q");
  EXPECT_EQ(fatal.status, 1) << fatal.output;
  EXPECT_NE(fatal.output.find("stage 'settle' did not converge and is marked fatal"), std::string::npos) << fatal.output;
}

TEST(FedemRun, SummaryJsonAndReferenceErrors) {
  ScratchDir dir;
  // With a fixed step dt the recorded steps are exactly time / dt: a reference curve
  // steps(time) = time / dt has zero error, one shifted by +10 has RMS = max = 10.
  const double dt = 2e-6;
  std::ostringstream exact, shifted;
  exact << "# steps = time / dt, exact\ntime,steps\n";
  shifted << "# the exact curve + 10\n";
  for (int k = 1; k <= 5; ++k) {
    exact << k * 200 * dt << "," << k * 200 << "\n";
    shifted << k * 200 * dt << "," << k * 200 + 10 << "\n";
  }
  write_file(dir.file("exact.csv"), exact.str());
  write_file(dir.file("shifted.csv"), shifted.str());
  write_file(dir.file("case.yaml"), small_de_case(1000, 200) +
                                        "references:\n"
                                        "  - {name: exact, file: exact.csv, x: time, y: steps}\n"
                                        "  - {name: shifted, file: shifted.csv, x: time, y: steps}\n");
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5 --summary s.json --set run.time_step=2e-6 "
                                                "--set outputs.every_steps=100");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string json = read_file(dir.file("s.json"));
  for (const char* key : {"\"wall_seconds\"", "\"cpu_seconds\"", "\"particles\": 64", "\"elements\": 0", "\"de_steps\"",
                          "\"stages\"", "\"converged\"", "\"errors\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(json, m, std::regex("\"exact\": \\{\"points\": 5, \"rms_abs\": ([^,]+), \"max_abs\": ([^,]+),")))
      << json;
  EXPECT_LT(std::abs(std::stod(m[2])), 1e-6);  // time = steps·dt up to rounding of the time sum
  ASSERT_TRUE(std::regex_search(
      json, m, std::regex("\"shifted\": \\{\"points\": 5, \"rms_abs\": ([^,]+), \"max_abs\": ([^,]+), \"rms_rel\": ([^,]+),")))
      << json;
  EXPECT_NEAR(std::stod(m[1]), 10.0, 1e-6);
  EXPECT_NEAR(std::stod(m[2]), 10.0, 1e-6);
  EXPECT_NEAR(std::stod(m[3]), 10.0 / 1010.0, 1e-9);  // relative to max |y_ref|
  EXPECT_NE(r.output.find("shifted"), std::string::npos);  // the table on screen
}

}  // namespace
