// fedem-reference exports a recorded curve as a reference CSV with its provenance header, the
// case loader reads it back exactly, and a user's own CSV (e.g. digitised from the paper) named
// in a case gets its error and tolerance verdict reported the same way.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "fedem/io/output_reader.hpp"

namespace {

using fedem::test::read_file;
using fedem::test::run_fedem;
using fedem::test::ScratchDir;
using fedem::test::small_tensile_case;
using fedem::test::write_file;

int run_export(const std::string& dir, const std::string& args, std::string* output = nullptr) {
  const std::string log = dir + "/export.log";
  const std::string cmd = "cd '" + dir + "' && '" FEDEM_REFERENCE_EXE "' " + args + " > '" + log + "' 2>&1";
  const int raw = std::system(cmd.c_str());
  if (output) *output = read_file(log);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::vector<std::pair<double, double>> csv_points(const std::string& text) {
  std::vector<std::pair<double, double>> p;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.find_first_of("0123456789") != 0) continue;
    const auto comma = line.find(',');
    p.emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
  }
  return p;
}

TEST(FedemReference, ExportsStageEndsWithProvenanceAndReadsBackExactly) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), small_tensile_case());
  const auto run = run_fedem(dir.path().string(), "case.yaml -o out.h5 -q");
  ASSERT_EQ(run.status, 0) << run.output;

  // The tensile measures are the clamp's, divided by the grid's length and width.
  const fedem::io::OutputFile f(dir.file("out.h5"));
  const auto strain = f.series("clamp_strain").values, fpw = f.series("clamp_force_per_width").values;
  const auto disp = f.series("clamp_displacement").values, force = f.series("clamp_force").values;
  ASSERT_EQ(strain.size(), disp.size());
  ASSERT_GT(strain.size(), 4u);  // records within the stages as well as at their ends
  for (std::size_t i = 0; i < strain.size(); ++i) {
    EXPECT_DOUBLE_EQ(strain[i], disp[i] / 0.1);
    EXPECT_DOUBLE_EQ(fpw[i], force[i] / 0.06);
  }
  EXPECT_EQ(f.series("clamp_force_per_width").units, "N/m");
  const auto ends = fedem::io::stage_end_rows(f.series("stage").values);
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_DOUBLE_EQ(disp[ends[0]], 5.0e-4);  // the stage ends at its clamp increment
  EXPECT_DOUBLE_EQ(disp[ends[1]], 1.0e-3);

  std::string log;
  ASSERT_EQ(run_export(dir.path().string(),
                       "out.h5 --x clamp_strain --y clamp_force_per_width -o ref.csv --rerun 'case.yaml' "
                       "--commit 0123abcd --note 'a test'", &log), 0) << log;
  const std::string csv = read_file(dir.file("ref.csv"));
  for (const char* line : {"# source: fedem's own run", "# case: case.yaml\n", "# command: fedem-run case.yaml\n",
                           "# rerun: case.yaml\n", "# commit: 0123abcd\n", "# run time: wall ", "FE steps",
                           "# points: 2 stage ends of ", "# x: clamp_strain\n", "# y: clamp_force_per_width\n",
                           "# note: a test\n", "elements, 0 particles", "clamp_strain,clamp_force_per_width\n"})
    EXPECT_NE(csv.find(line), std::string::npos) << line << "\n" << csv;
  const auto points = csv_points(csv);
  ASSERT_EQ(points.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(points[k].first, strain[ends[k]]);  // shortest round-trip text: exact
    EXPECT_EQ(points[k].second, fpw[ends[k]]);
  }

  // An existing reference is not replaced without --overwrite, and nothing else is written.
  EXPECT_EQ(run_export(dir.path().string(), "out.h5 --x clamp_strain --y clamp_force_per_width -o ref.csv", &log), 2);
  EXPECT_NE(log.find("--overwrite"), std::string::npos) << log;
  EXPECT_EQ(read_file(dir.file("ref.csv")), csv);
  // A series that was not recorded is named in the error.
  EXPECT_EQ(run_export(dir.path().string(), "out.h5 --x clamp_strain --y no_such -o other.csv", &log), 2);
  EXPECT_NE(log.find("no series 'no_such'"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir.file("other.csv")));

  // The same case against its own exported curve: zero error (runs are deterministic).
  write_file(dir.file("case2.yaml"),
             small_tensile_case("references:\n"
                                "  - {name: own, file: ref.csv, x: clamp_strain, y: clamp_force_per_width, tolerance: 1.0e-12,\n"
                                "     model_points: stage_ends}\n"));
  // fedem-run lists it (what scripts/regenerate_reference.sh reads), resolved against the case's
  // folder: here the current one; from the parent folder, sub/ref.csv.
  const auto listed = run_fedem(dir.path().string(), "case2.yaml --list-references");
  ASSERT_EQ(listed.status, 0) << listed.output;
  EXPECT_EQ(listed.output, "own\tref.csv\tclamp_strain\tclamp_force_per_width\n");
  const std::string sub = dir.path().filename().string();
  const auto from_parent = run_fedem(dir.path().parent_path().string(), "'" + sub + "/case2.yaml' --list-references");
  EXPECT_EQ(from_parent.output, "own\t" + sub + "/ref.csv\tclamp_strain\tclamp_force_per_width\n");
  const auto again = run_fedem(dir.path().string(), "case2.yaml -o out2.h5 -q --summary s.json");
  ASSERT_EQ(again.status, 0) << again.output;
  const std::string json = read_file(dir.file("s.json"));
  EXPECT_NE(json.find("\"own\": {\"points\": 2, \"rms_abs\": 0, \"max_abs\": 0,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"tolerance_measure\": \"max_rel\", \"within_tolerance\": true"), std::string::npos) << json;
}

TEST(FedemReference, UserCurveIsComparedAndItsToleranceReported) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), small_tensile_case());
  ASSERT_EQ(run_fedem(dir.path().string(), "case.yaml -o out.h5 -q").status, 0);
  const fedem::io::OutputFile f(dir.file("out.h5"));
  const auto strain = f.series("clamp_strain").values, fpw = f.series("clamp_force_per_width").values;
  const auto ends = fedem::io::stage_end_rows(f.series("stage").values);
  // A user's curve in the form a digitiser writes: comments, a names line, points 5 % above
  // the model at both stage ends: max |Δy| = 0.05 y_end, relative to max y_ref = 1.05 y_end.
  std::ostringstream user;
  user.precision(17);
  user << "# digitised by a user from a figure (here: the model + 5 %)\nstrain,force per width\n";
  for (std::size_t r : ends) user << strain[r] << ", " << 1.05 * fpw[r] << "\n";
  write_file(dir.file("digitised.csv"), user.str());
  write_file(dir.file("case2.yaml"),
             small_tensile_case("references:\n"
                                "  - {name: user, file: digitised.csv, x: clamp_strain, y: clamp_force_per_width,\n"
                                "     tolerance: 0.04, model_points: stage_ends}\n"
                                "  - {name: user_abs, file: digitised.csv, x: clamp_strain, y: clamp_force_per_width,\n"
                                "     tolerance: 1.0e9, tolerance_measure: max_abs, model_points: stage_ends}\n"));
  const auto r = run_fedem(dir.path().string(), "case2.yaml -o out2.h5 --summary s.json");
  ASSERT_EQ(r.status, 0) << r.output;  // an exceeded tolerance is reported, not a failed run
  const std::string json = read_file(dir.file("s.json"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(json, m, std::regex("\"user\": \\{\"points\": 2, [^}]*\"max_rel\": ([^,]+), "
                                                    "\"tolerance\": 0.04[0-9]*, \"tolerance_measure\": \"max_rel\", "
                                                    "\"within_tolerance\": false\\}")))
      << json;
  EXPECT_NEAR(std::stod(m[1]), 0.05 / 1.05, 1e-9);
  EXPECT_NE(json.find("\"tolerance_measure\": \"max_abs\", \"within_tolerance\": true"), std::string::npos) << json;
  EXPECT_NE(r.output.find("max_rel <= 0.04: EXCEEDED"), std::string::npos) << r.output;
}

TEST(FedemReference, RowsOfAReferenceComparison) {
  const std::vector<double> stage = {0, 0, 0, 1, 1, 2, 2, 2};
  EXPECT_EQ(fedem::io::reference_rows(stage, false, 0), (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(fedem::io::reference_rows(stage, true, 0), (std::vector<std::size_t>{2, 4, 7}));
  EXPECT_EQ(fedem::io::reference_rows(stage, false, 1), (std::vector<std::size_t>{3, 4, 5, 6, 7}));
  EXPECT_EQ(fedem::io::reference_rows(stage, true, 2), (std::vector<std::size_t>{7}));
}

// A reference restricted to the stages from one on (a triaxial's strain restarts at the shear
// stage: cases/ci/triaxial_pullout_sand.yaml) is exported and compared from that stage on only.
// Here x is the time (rising through the held clamp, where the clamp strain stands still and
// "first bracketing segment" would pick the first arrival): the identical run scores zero.
TEST(FedemReference, FromStageExportsAndComparesTheLaterStagesOnly) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), small_tensile_case());
  ASSERT_EQ(run_fedem(dir.path().string(), "case.yaml -o out.h5 -q").status, 0);
  const fedem::io::OutputFile f(dir.file("out.h5"));
  EXPECT_EQ(f.stage_names(), (std::vector<std::string>{"a", "b"}));
  const auto stage = f.series("stage").values, time = f.series("time").values;
  const auto rows = fedem::io::reference_rows(stage, false, 1);
  ASSERT_GT(rows.size(), 2u);

  std::string log;
  ASSERT_EQ(run_export(dir.path().string(),
                       "out.h5 --x time --y clamp_force_per_width --points all --from-stage b -o ref.csv", &log),
            0)
      << log;
  const std::string csv = read_file(dir.file("ref.csv"));
  EXPECT_NE(csv.find("# from stage: b\n"), std::string::npos) << csv;
  const auto points = csv_points(csv);
  ASSERT_EQ(points.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(points[k].first, time[rows[k]]);
  EXPECT_GT(points.front().first, time[fedem::io::stage_end_rows(stage).front()]);  // after stage a's end
  EXPECT_EQ(run_export(dir.path().string(), "out.h5 --x clamp_strain --y clamp_force_per_width --from-stage c -o c.csv", &log),
            2);
  EXPECT_NE(log.find("no finished stage named 'c'"), std::string::npos) << log;

  write_file(dir.file("case2.yaml"),
             small_tensile_case("references:\n"
                                "  - {name: own, file: ref.csv, x: time, y: clamp_force_per_width, tolerance: 1.0e-12,\n"
                                "     from_stage: b}\n"));
  const auto again = run_fedem(dir.path().string(), "case2.yaml -o out2.h5 -q --summary s.json");
  ASSERT_EQ(again.status, 0) << again.output;
  const std::string json = read_file(dir.file("s.json"));
  EXPECT_NE(json.find("\"own\": {\"points\": " + std::to_string(rows.size()) + ", \"rms_abs\": 0, \"max_abs\": 0,"),
            std::string::npos)
      << json;
  // Points of stage a are compared without from_stage and left out with it.
  const auto force = f.series("clamp_force_per_width").values;
  std::ostringstream early;
  early.precision(17);
  early << "time,force\n" << time[1] << "," << force[1] << "\n" << time[2] << "," << force[2] << "\n";
  write_file(dir.file("early.csv"), early.str());
  write_file(dir.file("case4.yaml"),
             small_tensile_case("references:\n"
                                "  - {name: all_stages, file: early.csv, x: time, y: clamp_force_per_width}\n"
                                "  - {name: from_b, file: early.csv, x: time, y: clamp_force_per_width, from_stage: b}\n"));
  ASSERT_LT(time[2], time[fedem::io::stage_end_rows(stage).front()]);
  ASSERT_EQ(run_fedem(dir.path().string(), "case4.yaml -o out4.h5 -q --summary s4.json").status, 0);
  const std::string json4 = read_file(dir.file("s4.json"));
  EXPECT_NE(json4.find("\"all_stages\": {\"points\": 2, \"rms_abs\": 0,"), std::string::npos) << json4;
  EXPECT_NE(json4.find("\"from_b\": {\"points\": 0,"), std::string::npos) << json4;

  // A stage the case does not have is an input error naming the key.
  write_file(dir.file("case3.yaml"),
             small_tensile_case("references:\n"
                                "  - {name: own, file: ref.csv, x: clamp_strain, y: clamp_force_per_width, from_stage: c}\n"));
  const auto bad = run_fedem(dir.path().string(), "case3.yaml -o out3.h5 -q");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("references[0].from_stage"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("no stage named 'c'"), std::string::npos) << bad.output;
}

}  // namespace
