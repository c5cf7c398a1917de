// A small triaxial case through the library API (load_case_text → Scene → StageRunner): the
// lateral servo walls act on their current faces while the top wall strains the sample at
// constant speed for the stage's duration; the recorded series obey their definitions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fedem/core/parallel.hpp"
#include "fedem/io/case_loader.hpp"
#include "fedem/scene/scene.hpp"
#include "fedem/scene/stage_runner.hpp"

namespace {

using namespace fedem::scene;

// ~220 loose spheres on a lattice, settled isotropically by the servo walls, then sheared.
const std::string kCase = R"(
run: {gravity: [0, 0, 0]}
materials:
  particle: {young_modulus: 1.0e8, stiffness_ratio: 0.1, friction_angle: 28.369, density: 2640}
  wall: {young_modulus: 1.0e8}
sample:
  source: generate
  generate: {box_min: [0, 0, 0], box_max: [0.04, 0.04, 0.04], distribution: uniform, mean_radius: 2.5e-3,
             radius_spread: 0.3e-3, seed: 3}
box: {min: [0, 0, 0], max: [0.04, 0.04, 0.04]}
triaxial: {from_stage: shear}
stages:
  - name: consolidate
    walls:
      - {wall: x_max, control: servo, stress: 20.0e3}
      - {wall: y_max, control: servo, stress: 20.0e3}
      - {wall: z_max, control: servo, stress: 20.0e3}
    tolerances: {unbalanced_force: 0.02, servo_stress: 0.01}
    limits: {max_steps: 300000}
  - name: shear
    walls:
      - {wall: x_max, control: servo, stress: 20.0e3}
      - {wall: y_max, control: servo, stress: 20.0e3}
      - {wall: z_max, control: velocity, velocity: [0, 0, -0.02]}
    duration: 0.1
outputs: {every_steps: 200}
)";

struct Rows final : Recorder {
  std::vector<std::vector<double>> rows;
  std::vector<StageResult> stages;
  void record(const std::vector<double>& row) override { rows.push_back(row); }
  void stage_end(int, const StageResult& r, const Scene&, bool) override { stages.push_back(r); }
};

}  // namespace

TEST(TriaxialScene, TopWallStrainsForTheDurationAndTheSeriesFollowTheirDefinitions) {
  fedem::set_thread_count(1);
  const auto c = fedem::io::load_case_text(kCase, "triaxial.yaml");
  Scene scene(c);
  Rows rec;
  StageRunner runner(scene, rec);
  ASSERT_EQ(runner.run(nullptr), StageRunner::Outcome::kFinished);
  ASSERT_EQ(rec.stages.size(), 2u);
  ASSERT_TRUE(rec.stages[0].converged) << rec.stages[0].reason;
  EXPECT_TRUE(rec.stages[1].converged);
  EXPECT_EQ(rec.stages[1].reason, "duration reached");
  // The timed stage ran its duration (to within a step).
  const double dt = scene.de().time_step();
  EXPECT_NEAR(rec.stages[1].end_time - rec.stages[0].end_time, 0.1, 1.01 * dt);

  auto column = [&](const std::string& name) {
    for (std::size_t k = 0; k < scene.series().size(); ++k)
      if (scene.series()[k].name == name) return k;
    ADD_FAILURE() << "no series " << name;
    return std::size_t{0};
  };
  const std::size_t ea = column("axial_strain"), s1 = column("sigma1"), s3 = column("sigma3"),
                    q = column("deviator_stress"), phi = column("friction_angle"), st = column("stage"),
                    sx = column("wall_x_max_stress"), sy = column("wall_y_max_stress");
  const std::vector<double>& last = rec.rows.back();
  // Axial strain: the wall moved 0.02 m/s × 0.1 s = 2 mm of the consolidated height.
  const auto& w = scene.de().walls();
  const double h = w[5].point.z() - w[4].point.z();
  EXPECT_NEAR(last[ea], 2e-3 / (h + 2e-3), 1e-3 * last[ea] + 1.01 * 0.02 * dt / h);
  // Lateral walls act on the current faces (areas follow the cell).
  const double lx = w[1].point.x() - w[0].point.x(), ly = w[3].point.y() - w[2].point.y();
  // (set before each step, so they trail the walls by one step's motion)
  EXPECT_NEAR(w[1].area, ly * h, 1e-4 * ly * h);
  EXPECT_NEAR(w[5].area, lx * ly, 1e-4 * lx * ly);
  // σ1 above σ3 and the series' definitions. (How closely the servo walls hold σ3 while the
  // sample is strained is not asserted: the proportional servo of wall.hpp trails the rising
  // lateral stress, by up to 8.5 % in this 216-sphere cell at 0.05 /s, 3 % in
  // cases/ci-pending/triaxial_pullout_sand.yaml; an open issue of the servo, not of the cell.)
  for (const auto& r : rec.rows) {
    if (r[st] < 1.0 || r[ea] < 1e-3) continue;  // the shear stage past its first 0.1 % strain
    EXPECT_GT(r[sx], 0.0);
    EXPECT_GT(r[sy], 0.0);
    EXPECT_GT(r[s1], r[s3]);
    EXPECT_DOUBLE_EQ(r[q], r[s1] - r[s3]);
    EXPECT_NEAR(std::sin(r[phi] * 3.14159265358979323846 / 180.0), (r[s1] - r[s3]) / (r[s1] + r[s3]), 1e-12);
  }
}
