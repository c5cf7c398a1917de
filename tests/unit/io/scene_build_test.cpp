// A scene builds only what its case declares (DESIGN §2), checked through the library's API.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "fedem/de/material.hpp"
#include "fedem/io/case_loader.hpp"
#include "fedem/io/sample_hdf5.hpp"
#include "fedem/scene/sample_generator.hpp"
#include "fedem/scene/scene.hpp"
#include "fedem/scene/stage_runner.hpp"

namespace {

const char* const kDeOnly =
    "materials:\n"
    "  particle: {young_modulus: 1.0e8, friction_angle: 30}\n"
    "  wall: {young_modulus: 1.0e8}\n"
    "sample:\n"
    "  source: generate\n"
    "  generate: {box_min: [0, 0, 0], box_max: [0.01, 0.01, 0.01], mean_radius: 1.0e-3}\n"
    "box: {min: [0, 0, 0], max: [0.01, 0.01, 0.02]}\n"
    "stages: [{name: settle, limits: {max_steps: 10}}]\n";

const char* const kFeOnly =
    "materials:\n"
    "  structure: {young_modulus: 1.0e9}\n"
    "fe:\n"
    "  mesh: geogrid\n"
    "  geogrid: {length: 0.06, width: 0.03, longitudinal_count: 2, transverse_count: 3, elements_along: 2}\n"
    "  fixed: [{set: far_end}]\n"
    "stages: [{name: pull, clamp: {velocity: 1.0e-6, displacement: 1.0e-5}, limits: {max_steps: 10}}]\n";

TEST(SceneBuild, DeOnlyCaseBuildsNoFeAndNoFacets) {
  const auto c = fedem::io::load_case_text(kDeOnly, "de.yaml");
  fedem::scene::Scene s(c);
  ASSERT_TRUE(s.has_de());
  EXPECT_FALSE(s.has_fe());
  EXPECT_FALSE(s.has_facets());
  EXPECT_EQ(s.de().particles().size(), fedem::scene::lattice_particle_count(*c.sample->generate));
  EXPECT_EQ(s.de().walls().size(), 6u);
  // No rolling resistance declared: the solver runs the law without its rolling branch.
  EXPECT_FALSE(s.de().rolling_enabled());
  // Recorded series: DE and wall quantities only, nothing of an FE model.
  for (const auto& info : s.series()) {
    EXPECT_EQ(info.name.find("fe_"), std::string::npos) << info.name;
    EXPECT_EQ(info.name.find("clamp"), std::string::npos) << info.name;
  }
}

TEST(SceneBuild, RollingResistanceIsBuiltOnlyWhenDeclared) {
  std::string text = kDeOnly;
  text.replace(text.find("friction_angle: 30}"), 19, "friction_angle: 30, rolling_stiffness: 0.5, rolling_limit: 0.1}");
  const auto c = fedem::io::load_case_text(text, "de.yaml");
  fedem::scene::Scene s(c);
  EXPECT_TRUE(s.de().rolling_enabled());
}

TEST(SceneBuild, FeOnlyCaseBuildsNoParticles) {
  const auto c = fedem::io::load_case_text(kFeOnly, "fe.yaml");
  fedem::scene::Scene s(c);
  EXPECT_FALSE(s.has_de());
  EXPECT_TRUE(s.has_fe());
  EXPECT_FALSE(s.has_facets());
  EXPECT_EQ(s.fe().node_count(), c.mesh->mesh.node_count());
  // far_end (fixed) and clamp (moved by the stage) are the constrained sets.
  EXPECT_EQ(s.constrained_sets(), (std::vector<std::string>{"far_end", "clamp"}));
  for (const auto& info : s.series()) EXPECT_EQ(info.name.find("wall_"), std::string::npos) << info.name;
}

TEST(SceneBuild, FileSamplesBuildTheirSpheres) {
  const auto dir = std::filesystem::temp_directory_path() / ("fedem_scene_samples_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<fedem::Vec3> x{{0.002, 0.002, 0.002}, {0.005, 0.002, 0.002}, {0.002, 0.0055, 0.003}};
  const std::vector<double> r{1.0e-3, 1.1e-3, 0.9e-3};
  {
    std::ofstream t(dir / "sample.txt");
    t.precision(17);
    t << "# x y z r\n";
    for (std::size_t i = 0; i < x.size(); ++i) t << x[i].x() << " " << x[i].y() << " " << x[i].z() << " " << r[i] << "\n";
  }
  fedem::de::MaterialTable mats;
  fedem::de::Material m;
  m.young_modulus = 1e8;
  mats.add(m);
  fedem::de::ParticleSet p;
  for (std::size_t i = 0; i < x.size(); ++i) p.add(x[i], r[i], 0, mats);
  fedem::io::write_sample_hdf5((dir / "sample.h5").string(), p);
  for (const char* source : {"source: text\n  file: sample.txt\n", "source: hdf5\n  file: sample.h5\n"}) {
    std::string text = kDeOnly;
    const auto a = text.find("  source: generate\n"), b = text.find("box:");
    text.replace(a, b - a, std::string("  ") + source);
    auto c = fedem::io::load_case_text(text, "case.yaml", {}, dir.string());
    EXPECT_EQ(c.sample->particle_count_hint, 3) << source;
    fedem::io::read_sample_data(c);
    fedem::scene::Scene s(c);
    ASSERT_EQ(s.de().particles().size(), 3) << source;
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(s.de().particles().position[i], x[i]) << source;  // bit exact round trip
      EXPECT_EQ(s.de().particles().radius[i], r[i]) << source;
    }
  }
  std::filesystem::remove_all(dir);
}

/// Records rows and stage ends in memory.
struct MemoryRecorder : fedem::scene::Recorder {
  std::vector<std::vector<double>> rows;
  std::vector<fedem::scene::StageResult> stages;
  void record(const std::vector<double>& row) override { rows.push_back(row); }
  void stage_end(int, const fedem::scene::StageResult& r, const fedem::scene::Scene&, bool) override { stages.push_back(r); }
};

TEST(SceneBuild, FeClampStageStopsAtItsDisplacementAndBalances) {
  // Tension of the little grid: the clamp moves 10 µm then holds until the residual ratio is
  // below 1e-8. At equilibrium the clamp and far-end reactions along x cancel (no other load),
  // and the clamp displacement is exactly the target.
  std::string text = kFeOnly;
  text.replace(text.find("displacement: 1.0e-5}"), 21, "displacement: 1.0e-5, direction: [-1, 0, 0]}");
  text.replace(text.find("limits: {max_steps: 10}"), 23,
               "tolerances: {fe_residual: 1.0e-8}, limits: {max_steps: 5000}, check_every: 10");
  const auto c = fedem::io::load_case_text(text + "outputs: {series: [clamp_displacement, clamp_force, set_far_end_force_x]}\n",
                                           "fe.yaml");
  fedem::scene::Scene s(c);
  MemoryRecorder rec;
  fedem::scene::StageRunner runner(s, rec);
  ASSERT_EQ(runner.run(nullptr), fedem::scene::StageRunner::Outcome::kFinished);
  ASSERT_EQ(rec.stages.size(), 1u);
  EXPECT_TRUE(rec.stages[0].converged) << rec.stages[0].reason;
  const auto& last = rec.rows.back();
  EXPECT_DOUBLE_EQ(last[0], 1e-5);  // clamp displacement along the pull direction (−x)
  EXPECT_GT(last[1], 0.0);          // the clamp pulls the grid towards −x ...
  EXPECT_GT(last[2], 0.0);          // ... and the far end holds it towards +x
  // Σ reactions_x = Σ over free dofs of the residual_x (K has the rigid translation in its null
  // space), bounded by √(free dofs) × 1e-8 × ‖K x‖ ≈ 1e-6 of the force here: allow 1e-5.
  EXPECT_NEAR(last[1], last[2], 1e-5 * last[1]);
}

}  // namespace

namespace {

TEST(SceneBuild, FeDampingSeriesRecordsTheRelaxationDamping) {
  // fe_damping is the c of the step just taken: the set value with fixed damping, and with
  // adaptive damping a value in [0, 2/Δt] (the cap of the adaptive rule).
  const std::string series = "outputs: {every_steps: 1, series: [steps, fe_damping]}\n";
  {
    std::string text = kFeOnly;
    const std::string fixed_set = "  fixed: [{set: far_end}]\n";
    text.insert(text.find(fixed_set) + fixed_set.size(), "  damping: fixed\n  damping_coefficient: 123.5\n");
    const auto c = fedem::io::load_case_text(text + series, "fixed.yaml");
    fedem::scene::Scene s(c);
    MemoryRecorder rec;
    fedem::scene::StageRunner runner(s, rec);
    ASSERT_EQ(runner.run(nullptr), fedem::scene::StageRunner::Outcome::kFinished);
    ASSERT_GE(rec.rows.size(), 10u);
    for (const auto& row : rec.rows) EXPECT_EQ(row[1], 123.5) << "at step " << row[0];
  }
  const auto c = fedem::io::load_case_text(std::string(kFeOnly) + series, "adaptive.yaml");
  fedem::scene::Scene s(c);
  MemoryRecorder rec;
  fedem::scene::StageRunner runner(s, rec);
  ASSERT_EQ(runner.run(nullptr), fedem::scene::StageRunner::Outcome::kFinished);
  const double cap = 2.0 / s.fe().time_step();
  bool moved = false;
  for (const auto& row : rec.rows) {
    EXPECT_GE(row[1], 0.0);
    EXPECT_LE(row[1], cap * (1 + 1e-12));
    moved = moved || row[1] > 0.0;
  }
  EXPECT_TRUE(moved) << "the adaptive damping stayed 0 while the clamp moved";
}

}  // namespace
