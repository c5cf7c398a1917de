// The ultimate bearing capacity in fedem-run's summary (screen, --summary JSON, /summary
// attributes) on a small pressure-controlled footing: a 20 kPa increment that the lattice
// carries, then an increment it cannot reach within its stage (docs/bearing_capacity.md).
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "fedem/io/output_reader.hpp"
#include "unit/cli/cli_support.hpp"

namespace {

using fedem::test::read_file;
using fedem::test::run_fedem;
using fedem::test::ScratchDir;
using fedem::test::write_file;

// A footing wall just above a lattice of 1 mm spheres under gravity (as in the footing protocol
// tests of tests/unit/io/scene_protocols_test.cpp), loaded by pressure increments.
const char* const kFootingCase =
    "run: {threads: 1}\n"
    "materials:\n"
    "  particle: {young_modulus: 1.0e8, friction_angle: 30, density: 2650}\n"
    "  wall: {young_modulus: 1.0e8, friction_angle: 30}\n"
    "sample:\n"
    "  source: generate\n"
    "  generate: {box_min: [0, 0, 0], box_max: [0.012, 0.012, 0.012], mean_radius: 1.0e-3, radius_spread: 0.15e-3, seed: 3}\n"
    "box: {min: [0, 0, 0], max: [0.012, 0.012, 0.03]}\n"
    "walls: [{name: footing, point: [0, 0, 0.0125], normal: [0, 0, -1], area: 1.44e-4, max_speed: 0.2}]\n"
    "footing: {wall: footing}\n"
    "outputs: {every_steps: 500, snapshots: false, series: [stage, footing_pressure, footing_settlement]}\n"
    "stages:\n"
    "  - {name: settle, limits: {max_steps: 60000}, check_every: 500}\n"
    "  - {name: q 20 kPa, footing: {pressure: 20.0e3}, limits: {max_steps: 200000}, check_every: 500}\n";

/// Stage-end value of `series` in stage `stage` of an output.
double stage_end(const fedem::io::OutputFile& f, const std::string& series, long stage) {
  const std::vector<double> st = f.series("stage").values, v = f.series(series).values;
  for (std::size_t row : fedem::io::stage_end_rows(st))
    if (static_cast<long>(st[row]) == stage) return v[row];
  ADD_FAILURE() << "no stage " << stage;
  return NAN;
}

TEST(BearingCapacityCli, HeldIncrementsReportNone) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), kFootingCase);
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5 --summary s.json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("bearing capacity none (the pressure-settlement curve shows no failure)"), std::string::npos)
      << r.output;
  EXPECT_NE(read_file(dir.file("s.json")).find("\"ultimate_bearing_capacity\": null"), std::string::npos);
  const fedem::io::OutputFile f(dir.file("out.h5"));
  EXPECT_NEAR(stage_end(f, "footing_pressure", 1), 20e3, 0.02 * 20e3);  // it was carried
  EXPECT_TRUE(std::isnan(f.summary("bearing_capacity")));
  EXPECT_EQ(f.summary_text("bearing_capacity_criterion"), "none");
  EXPECT_EQ(f.summary("bearing_capacity_stage"), -1.0);
}

TEST(BearingCapacityCli, IncrementNotCarriedBracketsTheCapacity) {
  // 20 MPa in 100 steps: the footing, capped at 0.2 m/s, travels ~2 µm; the increment is not
  // carried, and q_u is bracketed by the 20 kPa held before it and the 20 MPa target.
  ScratchDir dir;
  write_file(dir.file("case.yaml"), std::string(kFootingCase) +
                                        "  - {name: q 20 MPa, footing: {pressure: 20.0e6}, limits: {max_steps: 100}}\n");
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5 --summary s.json");
  ASSERT_EQ(r.status, 0) << r.output;
  const fedem::io::OutputFile f(dir.file("out.h5"));
  const double held = stage_end(f, "footing_pressure", 1), held_s = stage_end(f, "footing_settlement", 1);
  ASSERT_LT(stage_end(f, "footing_pressure", 2), 0.98 * 20e6);
  EXPECT_EQ(f.summary_text("bearing_capacity_criterion"), "runaway");
  EXPECT_EQ(f.summary("bearing_capacity"), held);
  EXPECT_EQ(f.summary("bearing_capacity_settlement"), held_s);
  EXPECT_EQ(f.summary("bearing_capacity_stage"), 1.0);
  EXPECT_EQ(f.summary("bearing_capacity_failed_stage"), 2.0);
  EXPECT_EQ(f.summary("bearing_capacity_failed_pressure"), 20e6);
  const std::string json = read_file(dir.file("s.json"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(json, m,
                                std::regex("\"ultimate_bearing_capacity\": \\{\"pressure\": ([^,]+), \"settlement\": ([^,]+), "
                                           "\"stage\": \"q 20 kPa\", \"criterion\": \"runaway\", \"failed_stage\": "
                                           "\"q 20 MPa\", \"failed_pressure\": ([^}]+)\\}")))
      << json;
  EXPECT_EQ(std::stod(m[1]), held);  // 17 significant digits: the same double
  EXPECT_EQ(std::stod(m[2]), held_s);
  EXPECT_EQ(std::stod(m[3]), 20e6);
  EXPECT_NE(r.output.find("kPa <= q_u < 2e+04 kPa (stage 'q 20 MPa' not carried"), std::string::npos) << r.output;
}

// footing.max_settlement: once the footing has settled past it at a stage end, the run ends,
// finished, and says how many stages it did not run. The stages it ran are those of the run
// without the limit, bit for bit.
TEST(BearingCapacityCli, RunEndsOnceTheFootingSettledPastMaxSettlement) {
  ScratchDir dir;
  write_file(dir.file("base.yaml"), kFootingCase);
  const auto base = run_fedem(dir.path().string(), "base.yaml -o base.h5 -q");
  ASSERT_EQ(base.status, 0) << base.output;
  const double settled = stage_end(fedem::io::OutputFile(dir.file("base.h5")), "footing_settlement", 1);
  ASSERT_GT(settled, 0.0);

  std::string text = std::string(kFootingCase) +
                     "  - {name: q 30 kPa, footing: {pressure: 30.0e3}, limits: {max_steps: 200000}, check_every: 500}\n"
                     "  - {name: q 40 kPa, footing: {pressure: 40.0e3}, limits: {max_steps: 200000}, check_every: 500}\n";
  text.replace(text.find("footing: {wall: footing}"), 24,
               "footing: {wall: footing, max_settlement: " + std::to_string(0.5 * settled) + "}");
  write_file(dir.file("limited.yaml"), text);
  const auto r = run_fedem(dir.path().string(), "limited.yaml -o out.h5 --summary s.json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("the last 2 stages were not run"), std::string::npos) << r.output;
  EXPECT_NE(read_file(dir.file("s.json")).find("\"stages_not_run\": 2"), std::string::npos);
  const fedem::io::OutputFile f(dir.file("out.h5"));
  EXPECT_EQ(f.summary("stages"), 2.0);
  EXPECT_EQ(f.summary("stages_not_run"), 2.0);
  const std::vector<double> stage = f.series("stage").values;
  EXPECT_EQ(stage.back(), 1.0) << "a stage after the footing passed max_settlement was run";
  EXPECT_EQ(stage_end(f, "footing_settlement", 1), settled);
}

TEST(BearingCapacityCli, CaseWithoutFootingHasNone) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), fedem::test::small_de_case(1000, 200));
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5 --summary s.json -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read_file(dir.file("s.json")).find("\"ultimate_bearing_capacity\": null"), std::string::npos);
  EXPECT_FALSE(fedem::io::OutputFile(dir.file("out.h5")).has_summary_attribute("bearing_capacity"));
}

}  // namespace
