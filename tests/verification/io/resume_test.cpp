// Interrupt and resume: a run stopped between two steps (the SIGINT path: checkpoint, exit 130)
// and continued with --resume writes an output whose every dataset is bitwise identical to an
// uninterrupted run's (the summary's timings excepted), for DE-only, FE-only and coupled cases.
// The resumed run builds its scene from the checkpoint: it neither reads its sample file nor
// prepares (deposits, packs) its sample again.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

#include "unit/cli/cli_support.hpp"
#include "unit/io/small_coupled_case.hpp"

namespace {

using fedem::test::run_fedem;
using fedem::test::ScratchDir;
using fedem::test::small_de_case;
using fedem::test::write_file;

/// Raw bytes of every dataset under `group` (strings read as text), by path.
std::map<std::string, std::string> datasets(const std::string& file, const std::string& group) {
  std::map<std::string, std::string> out;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return out;
  struct Ctx {
    hid_t file;
    std::string group;
    std::map<std::string, std::string>* out;
  } ctx{f, group, &out};
  auto visit = [](hid_t loc, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    auto* c = static_cast<Ctx*>(data);
    if (info->type != H5O_TYPE_DATASET) return 0;
    const hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
    const hid_t type = H5Dget_type(d);
    const hid_t space = H5Dget_space(d);
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    std::string bytes;
    if (H5Tis_variable_str(type) > 0) {
      std::vector<char*> s(n);
      if (n) H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
      for (char* p : s) bytes += std::string(p ? p : "") + '\0';
      if (n) H5Dvlen_reclaim(type, space, H5P_DEFAULT, s.data());
    } else {
      const hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
      bytes.resize(n * H5Tget_size(native));
      if (n) H5Dread(d, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
      H5Tclose(native);
    }
    (*c->out)[c->group + "/" + name] = bytes;
    H5Sclose(space);
    H5Tclose(type);
    H5Dclose(d);
    return 0;
  };
  const hid_t g = H5Gopen2(f, group.c_str(), H5P_DEFAULT);
  H5Ovisit(g, H5_INDEX_NAME, H5_ITER_INC, visit, &ctx);
  H5Gclose(g);
  H5Fclose(f);
  return out;
}

/// A long attribute of `group` (−1 if absent).
long long_attribute(const std::string& file, const std::string& group, const std::string& name) {
  long value = -1;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return value;
  const hid_t g = H5Gopen2(f, group.c_str(), H5P_DEFAULT);
  if (g >= 0 && H5Aexists(g, name.c_str()) > 0) {
    const hid_t a = H5Aopen(g, name.c_str(), H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_LONG, &value);
    H5Aclose(a);
  }
  if (g >= 0) H5Gclose(g);
  H5Fclose(f);
  return value;
}

/// Run uninterrupted and interrupted-at-`step` + resumed; compare everything bitwise.
/// `files`: further files the case reads (name, text). `before_resume` runs between the
/// interrupted run and the resume; with `resumed_output`, the resume is not quiet and its screen
/// output is stored there.
/// `cut`: the option that interrupts the run (a step, or a number of deposited layers).
void expect_resume_identical_after(const std::string& case_text, const std::string& cut_option, const std::string& extra = "",
                                   const std::vector<std::pair<std::string, std::string>>& files = {},
                                   const std::function<void(const ScratchDir&)>& before_resume = {},
                                   std::string* resumed_output = nullptr) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), case_text);
  for (const auto& [name, text] : files) write_file(dir.file(name), text);
  const auto full = run_fedem(dir.path().string(), "case.yaml -o full.h5 -q " + extra);
  ASSERT_EQ(full.status, 0) << full.output;
  const auto cut = run_fedem(dir.path().string(), "case.yaml -o cut.h5 -q " + cut_option + " " + extra);
  ASSERT_EQ(cut.status, 130) << cut.output;
  ASSERT_TRUE(std::filesystem::exists(dir.file("cut.h5.checkpoint")));
  // Without --resume the interrupted output (or a preparation's checkpoint) is protected like
  // any other output.
  const auto again = run_fedem(dir.path().string(), "case.yaml -o cut.h5 -q");
  EXPECT_EQ(again.status, 2) << again.output;
  ASSERT_TRUE(std::filesystem::exists(dir.file("cut.h5.checkpoint")));
  if (before_resume) before_resume(dir);
  const auto resumed = run_fedem(dir.path().string(), std::string("case.yaml -o cut.h5 ") + (resumed_output ? "" : "-q ") +
                                                          "--resume " + extra);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  if (resumed_output) *resumed_output = resumed.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("cut.h5.checkpoint")));  // removed once finished
  // The summary's run time is the sum over both processes, and says so.
  EXPECT_EQ(long_attribute(dir.file("full.h5"), "/summary", "processes"), 1);
  EXPECT_EQ(long_attribute(dir.file("cut.h5"), "/summary", "processes"), 2);
  for (const char* group : {"/series", "/stages", "/snapshots"}) {
    const auto a = datasets(dir.file("full.h5"), group), b = datasets(dir.file("cut.h5"), group);
    ASSERT_FALSE(a.empty()) << group;
    ASSERT_EQ(a.size(), b.size()) << group;
    for (const auto& [name, bytes] : a) {
      ASSERT_TRUE(b.count(name)) << name;
      EXPECT_TRUE(bytes == b.at(name)) << name << " differs after resume";
    }
  }
  // The resumed case must be the same case (its files as written first: `before_resume` may
  // have changed them).
  for (const auto& [name, text] : files) write_file(dir.file(name), text);
  EXPECT_EQ(run_fedem(dir.path().string(), "case.yaml -o full.h5 -q --overwrite --test-interrupt-at-step 10 " + extra).status, 130);
  const auto other = run_fedem(dir.path().string(), "case.yaml -o full.h5 -q --resume --set run.local_damping=0.3 " + extra);
  EXPECT_EQ(other.status, 2) << other.output;
  EXPECT_NE(other.output.find("the case differs from the one the checkpoint was written for"), std::string::npos) << other.output;
}

void expect_resume_identical(const std::string& case_text, long step, const std::string& extra = "",
                             const std::vector<std::pair<std::string, std::string>>& files = {},
                             const std::function<void(const ScratchDir&)>& before_resume = {},
                             std::string* resumed_output = nullptr) {
  expect_resume_identical_after(case_text, "--test-interrupt-at-step " + std::to_string(step), extra, files, before_resume,
                                resumed_output);
}

/// `layers` layers of the footing sand (Table 2, 10.2 mm spheres) rained into a 50 × 50 mm plan
/// (clouds capped at `cap` m), settled for `settle` steps, then pressed by a servo lid (the box
/// top at `lid` m) for `press` steps.
std::string footing_sand_deposit_case(int layers, double cap, double lid, long settle, long press) {
  std::ostringstream o;
  o << "run: {threads: 1}\n"
       "materials:\n"
       "  particle: {young_modulus: 3.8e7, stiffness_ratio: 0.25, friction_angle: 34.216, rolling_stiffness: 0.01,\n"
       "             rolling_limit: 0.1, density: 2650}\n"
       "  wall: {young_modulus: 3.8e7}\n"
       "sample:\n"
       "  source: generate\n"
       "  generate: {method: deposit, box_min: [0, 0, 0], box_max: [0.05, 0.05, "
    << cap
    << "], distribution: normal,\n"
       "             mean_radius: 5.1e-3, radius_spread: 1.0e-3, seed: 2, deposit: {layers: "
    << layers
    << ", layer_thickness: 0.025}}\n"
       "box: {min: [0, 0, 0], max: [0.05, 0.05, "
    << lid
    << "]}\n"
       "stages:\n"
       "  - {name: settle, limits: {max_steps: "
    << settle
    << "}, check_every: 500}\n"
       "  - name: press\n"
       "    walls: [{wall: z_max, control: servo, stress: 5000}]\n"
       "    limits: {max_steps: "
    << press
    << "}\n"
       "    check_every: 500\n"
       "outputs: {every_steps: 250}\n";
  return o.str();
}

TEST(Resume, DeCaseInterruptedInsideTheSecondStage) {
  // The settle stage converges after 2000-odd steps; 3333 is inside the servo stage, between
  // records, with contacts and shear history.
  expect_resume_identical(small_de_case(20000, 6000), 3333);
}

TEST(Resume, DeCaseInterruptedInsideTheFirstStage) {
  expect_resume_identical(small_de_case(20000, 3000), 777);
}

TEST(Resume, FeCaseInterruptedWhileTheClampMoves) {
  const std::string fe_case =
      "materials:\n"
      "  structure: {young_modulus: 1.0e9, poisson_ratio: 0.3}\n"
      "fe:\n"
      "  mesh: geogrid\n"
      "  geogrid: {length: 0.06, width: 0.03, longitudinal_count: 2, transverse_count: 3, elements_along: 2}\n"
      "  fixed: [{set: far_end}]\n"
      "stages:\n"
      "  - name: pull\n"
      "    clamp: {velocity: 1.0e-6, displacement: 1.0e-4, direction: [-1, 0, 0]}\n"
      "    tolerances: {fe_residual: 1.0e-6}\n"
      "    limits: {max_steps: 3000}\n"
      "    check_every: 10\n"
      "outputs: {every_steps: 20, profiles: [{name: centre, point: [0, 0.0075, 0], direction: [1, 0, 0], tolerance: 1.0}]}\n";
  expect_resume_identical(fe_case, 5);
}

TEST(Resume, TriaxialCaseInterruptedWhileShearingKeepsItsStrainReference) {
  // ~220 spheres consolidated by servo walls (about 30,000 steps), then strained by the top
  // wall; the strains are measured from the cell at the start of the shear stage, a reference
  // the checkpoint must carry (a fresh scene has the initial cell's).
  const std::string triaxial_case =
      "run: {threads: 1, gravity: [0, 0, 0]}\n"
      "materials:\n"
      "  particle: {young_modulus: 1.0e8, stiffness_ratio: 0.1, friction_angle: 28.369, density: 2640}\n"
      "  wall: {young_modulus: 1.0e8}\n"
      "sample:\n"
      "  source: generate\n"
      "  generate: {box_min: [0, 0, 0], box_max: [0.04, 0.04, 0.04], distribution: uniform, mean_radius: 2.5e-3,\n"
      "             radius_spread: 0.3e-3, seed: 3}\n"
      "box: {min: [0, 0, 0], max: [0.04, 0.04, 0.04]}\n"
      "triaxial: {from_stage: shear}\n"
      "stages:\n"
      "  - name: consolidate\n"
      "    walls:\n"
      "      - {wall: x_max, control: servo, stress: 20.0e3}\n"
      "      - {wall: y_max, control: servo, stress: 20.0e3}\n"
      "      - {wall: z_max, control: servo, stress: 20.0e3}\n"
      "    tolerances: {unbalanced_force: 0.02, servo_stress: 0.01}\n"
      "    limits: {max_steps: 300000}\n"
      "  - name: shear\n"
      "    walls: [{wall: z_max, control: velocity, velocity: [0, 0, -0.02]}]\n"
      "    duration: 0.03\n"
      "outputs: {every_steps: 500}\n";
  expect_resume_identical(triaxial_case, 34567);
}

TEST(Resume, CoupledCaseInterruptedWhileTheGridSlidesUnderTheSpheres) {
  // Step 1300 is inside the pull stage (it starts at 800), between two records (every 60), with
  // sliding sphere-facet contacts; the checkpoint holds their histories and the broad phase.
  expect_resume_identical(fedem::test::small_coupled_case("sample.txt"), 1300, "",
                          {{"sample.txt", fedem::test::small_coupled_sample()}});
}

TEST(Resume, CoupledCaseResumesWithoutReadingItsSampleFile) {
  // Between the interrupt and the resume the sample file is spoiled (as many lines, none a
  // sphere): a run that read it would stop on bad input (checked below); the resume, which takes
  // its spheres from the checkpoint, must not notice.
  const std::string sample = fedem::test::small_coupled_sample();
  std::string spoiled;
  for (auto k = std::count(sample.begin(), sample.end(), '\n'); k > 0; --k) spoiled += "not a sphere\n";
  const auto spoil = [&](const ScratchDir& dir) {
    write_file(dir.file("sample.txt"), spoiled);
    const auto fresh = run_fedem(dir.path().string(), "case.yaml -o fresh.h5 -q");
    EXPECT_EQ(fresh.status, 2) << "a run reading the spoiled sample file did not fail: " << fresh.output;
  };
  expect_resume_identical(fedem::test::small_coupled_case("sample.txt"), 1300, "",
                          {{"sample.txt", fedem::test::small_coupled_sample()}}, spoil);
}

TEST(Resume, DepositedSampleIsRestoredNotDepositedAgain) {
  // A one-layer deposit of the footing sand (Table 2, 10.2 mm spheres; ~60 spheres) settles,
  // then a servo lid presses it; the cut at step 2500 is inside the press stage. The resumed
  // run must say that its sample came from the checkpoint, and match the uninterrupted run
  // bitwise (snapshot displacements included: their reference is the set-up's positions,
  // which the checkpoint carries).
  const std::string deposit_case = footing_sand_deposit_case(1, 0.2, 0.06, 2000, 3000);
  std::string resumed;
  expect_resume_identical(deposit_case, 2500, "", {}, {}, &resumed);
  EXPECT_NE(resumed.find("(restored from the checkpoint, not prepared again)"), std::string::npos) << resumed;
}

/// Three layers of the footing sand (10.2 mm spheres) rained into a 50 × 50 mm plan, then a
/// servo lid: about 180 spheres.
std::string three_layer_deposit_case() { return footing_sand_deposit_case(3, 0.3, 0.11, 1500, 2000); }

/// The "sample: deposited, porosity …, N DE steps" line of a run's screen output.
std::string sample_line(const std::string& output) {
  const std::size_t a = output.find("sample: deposited");
  if (a == std::string::npos) return "";
  const std::size_t b = output.find(" DE steps", a);
  return output.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

TEST(Resume, DepositInterruptedBetweenLayersContinuesItsPreparation) {
  // Interrupted after the first layer has settled, the run writes a preparation checkpoint and no
  // output; the resume rains the other two layers and runs the stages. Every dataset equals the
  // uninterrupted run's, and so do the preparation's porosity and step count.
  const std::string c = three_layer_deposit_case();
  std::string resumed;
  expect_resume_identical_after(c, "--test-interrupt-after-layers 1", "", {}, [](const ScratchDir& dir) {
    EXPECT_FALSE(std::filesystem::exists(dir.file("cut.h5"))) << "an output was written before the sample was prepared";
  }, &resumed);
  EXPECT_NE(resumed.find("(the preparation continued from its checkpoint)"), std::string::npos) << resumed;
  ScratchDir dir;
  write_file(dir.file("case.yaml"), c);
  const auto full = run_fedem(dir.path().string(), "case.yaml -o full.h5");
  ASSERT_EQ(full.status, 0) << full.output;
  EXPECT_FALSE(sample_line(full.output).empty()) << full.output;
  EXPECT_EQ(sample_line(resumed), sample_line(full.output));
}

TEST(Resume, DepositInterruptedAfterItsLastLayerReportsThatLayer) {
  // The cut after the last layer: nothing is left to rain, and the resumed preparation must
  // report the saved last layer (porosity, surface), not an empty deposit.
  const std::string c = three_layer_deposit_case();
  std::string resumed;
  expect_resume_identical_after(c, "--test-interrupt-after-layers 3", "", {}, {}, &resumed);
  ScratchDir dir;
  write_file(dir.file("case.yaml"), c);
  const auto full = run_fedem(dir.path().string(), "case.yaml -o full.h5");
  ASSERT_EQ(full.status, 0) << full.output;
  EXPECT_EQ(sample_line(resumed), sample_line(full.output));
}

TEST(DepositCache, ASecondDepositOfTheSameSandStartsFromTheStoredBed) {
  // The three-layer case stores its bed after each layer. The same sand with two layers (a
  // lower cloud cap too, which does not change the layers) then takes the 2-layer bed, and writes
  // what it writes without the cache. A bed stored under another key's file name is refused.
  ScratchDir dir;
  const std::string two = footing_sand_deposit_case(2, 0.25, 0.11, 1500, 2000);
  write_file(dir.file("three.yaml"), three_layer_deposit_case());
  write_file(dir.file("two.yaml"), two);
  ASSERT_EQ(run_fedem(dir.path().string(), "two.yaml -o plain.h5 -q").status, 0);
  ASSERT_EQ(run_fedem(dir.path().string(), "three.yaml -o three.h5 -q --deposit-cache beds").status, 0);
  std::size_t beds = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.file("beds"))) beds += e.path().extension() == ".h5";
  EXPECT_EQ(beds, 3u);
  const auto cached = run_fedem(dir.path().string(), "two.yaml -o cached.h5 --deposit-cache beds");
  ASSERT_EQ(cached.status, 0) << cached.output;
  EXPECT_NE(cached.output.find("2 of 2 layers from the deposit cache"), std::string::npos) << cached.output;
  for (const char* group : {"/series", "/stages", "/snapshots"}) {
    const auto a = datasets(dir.file("plain.h5"), group), b = datasets(dir.file("cached.h5"), group);
    ASSERT_FALSE(a.empty()) << group;
    ASSERT_EQ(a.size(), b.size()) << group;
    for (const auto& [name, bytes] : a) EXPECT_TRUE(b.count(name) && bytes == b.at(name)) << name << " differs";
  }
  // Spoil the cache: the 2-layer bed's file now holds the 3-layer case's bed of another key.
  std::string other = three_layer_deposit_case();
  other.replace(other.find("run: {threads: 1}"), 17, "run: {threads: 1, local_damping: 0.25}");
  write_file(dir.file("other.yaml"), other);
  ASSERT_EQ(run_fedem(dir.path().string(), "other.yaml -o other.h5 -q --deposit-cache others").status, 0);
  std::filesystem::path two_bed, other_bed;
  for (const auto& e : std::filesystem::directory_iterator(dir.file("beds")))
    if (e.path().string().ends_with("-2.h5")) two_bed = e.path();
  for (const auto& e : std::filesystem::directory_iterator(dir.file("others")))
    if (e.path().string().ends_with("-2.h5")) other_bed = e.path();
  ASSERT_FALSE(two_bed.empty());
  ASSERT_FALSE(other_bed.empty());
  std::filesystem::copy_file(other_bed, two_bed, std::filesystem::copy_options::overwrite_existing);
  const auto refused = run_fedem(dir.path().string(), "two.yaml -o refused.h5 -q --deposit-cache beds");
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("the bed of another deposit"), std::string::npos) << refused.output;
}

TEST(Resume, SigtermStopsTheRunWithACheckpointAsCtrlCDoes) {
  // A batch system's SIGTERM, sent one second into a run of about five: wherever it lands (a
  // deposited layer, a stage), the run exits 130 with its checkpoint, and the resume writes what
  // the uninterrupted run writes.
  ScratchDir dir;
  write_file(dir.file("case.yaml"), footing_sand_deposit_case(3, 0.3, 0.11, 1500, 200000));
  ASSERT_EQ(run_fedem(dir.path().string(), "case.yaml -o full.h5 -q").status, 0);
  const std::string cmd = "cd '" + dir.path().string() + "' && ('" FEDEM_RUN_EXE
                          "' case.yaml -o cut.h5 -q > cut.log 2>&1 & p=$!; sleep 1; kill -TERM $p; wait $p; echo $? > status)";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(fedem::test::read_file(dir.file("status")), "130\n") << fedem::test::read_file(dir.file("cut.log"));
  ASSERT_TRUE(std::filesystem::exists(dir.file("cut.h5.checkpoint")));
  const auto resumed = run_fedem(dir.path().string(), "case.yaml -o cut.h5 -q --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  for (const char* group : {"/series", "/stages", "/snapshots"}) {
    const auto a = datasets(dir.file("full.h5"), group), b = datasets(dir.file("cut.h5"), group);
    ASSERT_FALSE(a.empty()) << group;
    ASSERT_EQ(a.size(), b.size()) << group;
    for (const auto& [name, bytes] : a) EXPECT_TRUE(b.count(name) && bytes == b.at(name)) << name << " differs";
  }
}

TEST(Resume, PeriodicCheckpointsLeaveTheRunUnchanged) {
  // --checkpoint-every with a period shorter than a step: a checkpoint after every layer, one
  // before the first stage, and one at every convergence check; the run goes on each time and
  // must write what a run without them writes, and leave no checkpoint behind.
  ScratchDir dir;
  write_file(dir.file("case.yaml"), three_layer_deposit_case());
  ASSERT_EQ(run_fedem(dir.path().string(), "case.yaml -o plain.h5 -q").status, 0);
  const auto periodic = run_fedem(dir.path().string(), "case.yaml -o periodic.h5 -q --checkpoint-every 1e-9");
  ASSERT_EQ(periodic.status, 0) << periodic.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("periodic.h5.checkpoint")));
  for (const char* group : {"/series", "/stages", "/snapshots"}) {
    const auto a = datasets(dir.file("plain.h5"), group), b = datasets(dir.file("periodic.h5"), group);
    ASSERT_FALSE(a.empty()) << group;
    ASSERT_EQ(a.size(), b.size()) << group;
    for (const auto& [name, bytes] : a) EXPECT_TRUE(b.count(name) && bytes == b.at(name)) << name << " differs";
  }
  const auto bad = run_fedem(dir.path().string(), "case.yaml -o other.h5 -q --checkpoint-every 0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--checkpoint-every must be > 0"), std::string::npos) << bad.output;
}

}  // namespace
