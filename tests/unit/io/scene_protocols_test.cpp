// Coupled scenes and the footing protocol, built from case text through the library's API.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fedem/core/error.hpp"
#include "fedem/io/case_loader.hpp"
#include "fedem/scene/mesh_clearance.hpp"
#include "fedem/scene/scene.hpp"
#include "fedem/scene/stage_runner.hpp"

namespace {

using fedem::Vec3;

// A 6 × 3 cm grid strip (2 longitudinal, 3 transverse members) at mid-height of a loose
// lattice of 1 mm spheres.
const char* const kCoupled =
    "materials:\n"
    "  particle: {young_modulus: 1.0e8, friction_angle: 30, density: 2650}\n"
    "  wall: {young_modulus: 1.0e8}\n"
    "  interface: {young_modulus: 1.0e8, friction_angle: 40}\n"
    "  structure: {young_modulus: 1.0e9}\n"
    "sample:\n"
    "  source: generate\n"
    "  generate: {box_min: [0, 0, 0], box_max: [0.07, 0.03, 0.012], mean_radius: 1.0e-3}\n"
    "box: {min: [0, 0, 0], max: [0.07, 0.03, 0.03]}\n"
    "fe:\n"
    "  mesh: geogrid\n"
    "  geogrid: {length: 0.06, width: 0.03, longitudinal_count: 2, transverse_count: 3, elements_along: 2,\n"
    "            origin: [0.005, 0, 0.006]}\n"
    "  fixed: [{set: far_end}]\n"
    "coupling: {n_substeps: 4}\n"
    "stages: [{name: pull, clamp: {velocity: 0.01, displacement: 1.0e-4, direction: [-1, 0, 0]},\n"
    "          limits: {max_steps: 400}}]\n";

/// Records rows and stage ends in memory.
struct MemoryRecorder : fedem::scene::Recorder {
  std::vector<std::vector<double>> rows;
  std::vector<fedem::scene::StageResult> stages;
  void record(const std::vector<double>& row) override { rows.push_back(row); }
  void stage_end(int, const fedem::scene::StageResult& r, const fedem::scene::Scene&, bool) override { stages.push_back(r); }
};

int column(const fedem::scene::Scene& s, const std::string& name) {
  for (std::size_t k = 0; k < s.series().size(); ++k)
    if (s.series()[k].name == name) return static_cast<int>(k);
  return -1;
}

TEST(CoupledScene, BuildsFacetsAndClearsTheSpheresInsideTheGrid) {
  const auto c = fedem::io::load_case_text(kCoupled, "coupled.yaml");
  fedem::scene::Scene s(c);
  ASSERT_TRUE(s.has_de());
  ASSERT_TRUE(s.has_fe());
  ASSERT_TRUE(s.has_coupling());
  EXPECT_TRUE(s.has_facets());
  // Every exterior quad split in four triangles (Eq. 11).
  EXPECT_EQ(s.coupled().facets().facet_count(),
            4 * static_cast<fedem::Index>(fedem::fe::exterior_faces(c.mesh->mesh).size()));
  // The lattice layer at the grid's height is cut where the ribs are; no survivor reaches into
  // an element (checked here by brute force against every element's box).
  EXPECT_GT(s.cleared_spheres(), 0);
  const auto& p = s.de().particles();
  const auto& mesh = c.mesh->mesh;
  for (std::size_t i = 0; i < p.radius.size(); ++i)
    for (const auto& e : mesh.elements) {
      Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
      for (auto n : e) {
        lo = lo.cwiseMin(mesh.nodes[static_cast<std::size_t>(n)]);
        hi = hi.cwiseMax(mesh.nodes[static_cast<std::size_t>(n)]);
      }
      const Vec3 d = (lo - p.position[i]).cwiseMax(Vec3::Zero()).cwiseMax(p.position[i] - hi);
      ASSERT_GE(d.norm(), p.radius[i]) << "sphere " << i;
    }
  // The coupled series exist and the DE-only ones are still there.
  for (const char* n : {"facet_contacts", "friction_resistance", "bearing_resistance", "clamp_force", "wall_z_min_stress"})
    EXPECT_GE(column(s, n), 0) << n;
}

TEST(CoupledScene, KeepsEverySphereWhenAskedNotToClear) {
  std::string text = kCoupled;
  text.replace(text.find("coupling: {n_substeps: 4}"), 25, "coupling: {n_substeps: 4, sample_placement: keep}");
  const auto c = fedem::io::load_case_text(text, "coupled.yaml");
  fedem::scene::Scene s(c);
  EXPECT_EQ(s.cleared_spheres(), 0);
}

TEST(CoupledScene, ClampStageCountsDeStepsAndReachesItsDisplacement) {
  // 400 DE steps at n = 4 are 100 FE steps; the clamp (1 cm/s) needs 1e-4 m / 0.01 m/s = 10 ms.
  std::string text = kCoupled;
  text.replace(text.find("limits: {max_steps: 400}"), 24, "limits: {max_steps: 400}, check_every: 40");
  const auto c = fedem::io::load_case_text(text + "outputs: {every_steps: 100, series: [steps, clamp_displacement]}\n",
                                           "coupled.yaml");
  fedem::scene::Scene s(c);
  MemoryRecorder rec;
  fedem::scene::StageRunner runner(s, rec);
  runner.run(nullptr);
  ASSERT_EQ(rec.stages.size(), 1u);
  EXPECT_EQ(rec.stages[0].steps, 400);
  EXPECT_EQ(s.steps(), 400);
  EXPECT_EQ(s.fe().step_count(), 100);
  // Records every 100 DE steps (25 FE steps) and at the stage end.
  ASSERT_EQ(rec.rows.size(), 5u);
  EXPECT_EQ(rec.rows[0][0], 100.0);
  const double t = s.time(), target = 1e-4;
  const double expected = std::min(target, 0.01 * t);
  EXPECT_NEAR(rec.rows.back()[1], expected, 0.01 * s.fe().time_step() + 1e-12);
}

TEST(CoupledScene, SampleAndMeshWithoutCouplingIsRefused) {
  std::string text = kCoupled;
  text.replace(text.find("coupling: {n_substeps: 4}\n"), 26, "");
  try {
    fedem::io::load_case_text(text, "coupled.yaml");
    FAIL() << "accepted";
  } catch (const fedem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coupling"), std::string::npos) << e.what();
  }
}

// A footing wall just above a settled-to-be lattice of 1 mm spheres, all under gravity.
const char* const kFooting =
    "materials:\n"
    "  particle: {young_modulus: 1.0e8, friction_angle: 30, density: 2650}\n"
    "  wall: {young_modulus: 1.0e8, friction_angle: 30}\n"
    "sample:\n"
    "  source: generate\n"
    "  generate: {box_min: [0, 0, 0], box_max: [0.012, 0.012, 0.012], mean_radius: 1.0e-3, radius_spread: 0.15e-3, seed: 3}\n"
    "box: {min: [0, 0, 0], max: [0.012, 0.012, 0.03]}\n"
    "walls: [{name: footing, point: [0, 0, 0.0125], normal: [0, 0, -1], area: 1.44e-4, max_speed: 0.2}]\n"
    "footing: {wall: footing}\n";

TEST(FootingProtocol, PressureStageHoldsItsPressureAndSettles) {
  const std::string text = std::string(kFooting) +
                           "stages:\n"
                           "  - {name: settle, limits: {max_steps: 60000}, check_every: 500}\n"
                           "  - {name: load, footing: {pressure: 20.0e3}, limits: {max_steps: 200000}, check_every: 500}\n"
                           "outputs: {series: [footing_pressure, footing_settlement]}\n";
  const auto c = fedem::io::load_case_text(text, "footing.yaml");
  fedem::scene::Scene s(c);
  ASSERT_FALSE(s.has_fe());
  MemoryRecorder rec;
  fedem::scene::StageRunner runner(s, rec);
  runner.run(nullptr);
  ASSERT_EQ(rec.stages.size(), 2u);
  ASSERT_TRUE(rec.stages[1].converged) << rec.stages[1].reason;
  const auto& last = rec.rows.back();
  EXPECT_NEAR(last[0], 20.0e3, 0.02 * 20.0e3);  // the stage's servo tolerance
  EXPECT_GT(last[1], 0.0);                       // it moved down onto the sample
}

TEST(FootingProtocol, VelocityStageStopsAtItsSettlement) {
  // The footing moves 2 mm at 5 cm/s. The push stage's unbalanced-force tolerance is set so
  // large that the DE balance never holds it up: what is tested is that the stage cannot end
  // before the footing has reached its settlement (0.04 s of travel), and that the footing
  // then stops within one step's travel of the target.
  const std::string text = std::string(kFooting) +
                           "stages:\n"
                           "  - {name: settle, limits: {max_steps: 20000}, check_every: 500}\n"
                           "  - {name: push, footing: {velocity: 0.05, settlement: 2.0e-3}, limits: {max_steps: 200000},\n"
                           "     tolerances: {unbalanced_force: 1.0e9}, check_every: 100}\n"
                           "outputs: {series: [footing_settlement]}\n";
  const auto c = fedem::io::load_case_text(text, "footing.yaml");
  fedem::scene::Scene s(c);
  MemoryRecorder rec;
  fedem::scene::StageRunner runner(s, rec);
  runner.run(nullptr);
  ASSERT_EQ(rec.stages.size(), 2u);
  EXPECT_TRUE(rec.stages[1].converged) << rec.stages[1].reason;
  const double dt = s.de().time_step();  // Δt of the last steps (the automatic step is re-chosen at rebuilds)
  const double duration = rec.stages[1].end_time - rec.stages[0].end_time;
  EXPECT_GE(duration, 2.0e-3 / 0.05 * (1.0 - 1e-9));
  EXPECT_LE(duration, 2.0e-3 / 0.05 + 101 * dt);  // ended at the first check after the target
  const double settlement = rec.rows.back()[0];
  EXPECT_GE(settlement, 2.0e-3);
  EXPECT_LE(settlement, 2.0e-3 + 0.05 * dt * 1.000001);
  EXPECT_FALSE(s.target_pending());
}

TEST(FootingProtocol, BadFootingInputIsRefusedWithItsKeyPath) {
  const std::string stages = "stages: [{name: load, footing: {pressure: 1.0e3, velocity: 0.1}}]\n";
  try {
    fedem::io::load_case_text(std::string(kFooting) + stages, "footing.yaml");
    FAIL() << "accepted";
  } catch (const fedem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stages[0].footing"), std::string::npos) << e.what();
  }
  std::string no_section = kFooting;
  no_section.replace(no_section.find("footing: {wall: footing}\n"), 25, "");
  try {
    fedem::io::load_case_text(no_section + "stages: [{name: load, footing: {pressure: 1.0e3}}]\n", "footing.yaml");
    FAIL() << "accepted";
  } catch (const fedem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stages[0].footing"), std::string::npos) << e.what();
  }
  std::string wrong_wall = kFooting;
  wrong_wall.replace(wrong_wall.find("footing: {wall: footing}"), 24, "footing: {wall: roof}");
  try {
    fedem::io::load_case_text(wrong_wall + "stages: [{name: load, footing: {pressure: 1.0e3}}]\n", "footing.yaml");
    FAIL() << "accepted";
  } catch (const fedem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("footing.wall"), std::string::npos) << e.what();
  }
}

}  // namespace
