// The strip footing's set-up (paper §4.1), through the library API: load_case_text → Scene.
//  - Split placement of a deposited sample around a grid layer: the sand under the grid is the
//    undivided deposit's first layers (the same spheres, bit for bit) levelled at the grid's
//    lower face, the sand above lies on the grid's upper face, nothing reaches into the grid's
//    thickness, and the top is levelled at the deposit's nominal height.
//  - A split deposit stopped by a checkpoint after any of its layers (in the slab under the grid,
//    at the slab's end, in the slab above) and resumed from the checkpoint file is the
//    uninterrupted deposit, bit for bit (fedem-run --checkpoint-every, Ctrl-C while raining).
//  - With a store of settled beds (fedem-run --deposit-cache), the undivided deposit's bed after
//    2 layers is the split deposit's lower slab: the split sample started from it is the one that
//    rains its own, bit for bit; the slab above the grid is neither stored nor looked up.
//  - rain_through placement: the slab above the grid is rained onto the grid's elements and the
//    sand under them, and fills the apertures; resumed after any layer it is bit for bit the
//    uninterrupted deposit, as split's.
//  - A footing placed on the surface touches the nearest sphere under it and overlaps none
//    (checked with the wall's own nearest-point geometry); its base has its own friction.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "fedem/core/error.hpp"
#include "fedem/io/case_loader.hpp"
#include "fedem/io/checkpoint.hpp"
#include "fedem/scene/scene.hpp"

using fedem::Index;
using fedem::Vec3;

namespace {

// Spheres of mean diameter 6 mm rained in 12 mm layers into a 50 × 50 mm plan; 3 layers, levelled
// at 36 mm. A grid (0.76 mm thick, mid-plane z = 24 mm) cuts it into 2 layers below, 1 above.
const std::string kMaterials = R"(
materials:
  particle: {young_modulus: 1.0e7, stiffness_ratio: 0.25, friction_angle: 30, density: 2650}
  wall: {young_modulus: 1.0e7, stiffness_ratio: 0.25}
  interface: {young_modulus: 1.0e7, stiffness_ratio: 0.25, friction_angle: 20}
  structure: {young_modulus: 1.4e9}
)";
std::string sample(int layers) {
  return R"(
sample:
  source: generate
  generate:
    method: deposit
    box_min: [0, 0, 0]
    box_max: [0.05, 0.05, 0.1]
    distribution: normal
    mean_radius: 3.0e-3
    radius_spread: 0.4e-3
    seed: 11
    deposit: {layers: )" +
         std::to_string(layers) + R"(, layer_thickness: 0.012, cloud_solid_fraction: 0.4, level: true}
walls:
  - {name: floor, point: [0, 0, 0], normal: [0, 0, 1]}
  - {name: footing, point: [0.025, 0.025, 0.06], normal: [0, 0, -1], axis: [1, 0, 0], half_u: 0.01, area: 1.0e-3}
footing: {wall: footing, friction_angle: 20, place_on_surface: true}
stages:
  - {name: settle, limits: {max_steps: 1}}
  - {name: load, footing: {pressure: 1.0e3}, limits: {max_steps: 1}}
)";
}
std::string grid(const std::string& placement) {
  return R"(
fe:
  mesh: geogrid
  geogrid: {length: 0.05, width: 0.05, longitudinal_count: 2, transverse_count: 2, elements_along: 2,
            longitudinal_width: 4.0e-3, transverse_width: 4.0e-3, origin: [0, 0, 0.024]}
coupling: {n_substeps: 4, sample_placement: )" +
         placement + "}\n";
}
const std::string kGrid = grid("split");
constexpr double kGridLo = 0.024 - 0.38e-3, kGridHi = 0.024 + 0.38e-3;

TEST(FootingSample, SplitDepositKeepsTheUndividedDepositUnderTheGridLevelledAtItsFace) {
  const auto coupled_case = fedem::io::load_case_text(kMaterials + sample(3) + kGrid, "split.yaml");
  fedem::scene::Scene coupled(coupled_case);
  ASSERT_TRUE(coupled.sample_preparation().has_value());
  EXPECT_TRUE(coupled.sample_preparation()->converged) << coupled.sample_preparation()->message;
  EXPECT_GT(coupled.sample_preparation()->levelled, 0);
  EXPECT_EQ(coupled.cleared_spheres(), 0);  // nothing was left inside the grid to clear
  const auto& p = coupled.de().particles();
  Index below = 0, above = 0;
  for (Index i = 0; i < p.size(); ++i) {
    const double z = p.position[static_cast<std::size_t>(i)].z(), r = p.radius[static_cast<std::size_t>(i)];
    EXPECT_LE(z + r, 0.036) << "sphere " << i << " above the levelled top";
    if (z < 0.024) {
      EXPECT_LE(z + r, kGridLo) << "sphere " << i << " reaches into the grid from below";
      ++below;
    } else {
      // Rained onto the grid's face (a smooth wall in the preparation): at most a contact overlap.
      EXPECT_GE(z - r, kGridHi - 0.02 * r) << "sphere " << i << " reaches into the grid from above";
      ++above;
    }
  }
  EXPECT_GT(below, 0);
  EXPECT_GT(above, 0);

  // The undivided deposit of the same 2 first layers, without a grid: the spheres it has below
  // the grid's lower face are those of the split sample, in the same order, bit for bit.
  const auto alone_case = fedem::io::load_case_text(kMaterials.substr(0, kMaterials.find("  interface")) + sample(2),
                                                    "alone.yaml");
  fedem::scene::Scene alone(alone_case);
  const auto& q = alone.de().particles();
  Index kept = 0;
  for (Index i = 0; i < q.size(); ++i) {
    const Vec3& x = q.position[static_cast<std::size_t>(i)];
    if (x.z() + q.radius[static_cast<std::size_t>(i)] > kGridLo) continue;
    ASSERT_LT(kept, p.size());
    EXPECT_EQ(x, p.position[static_cast<std::size_t>(kept)]) << "sphere " << i;
    EXPECT_EQ(q.radius[static_cast<std::size_t>(i)], p.radius[static_cast<std::size_t>(kept)]);
    ++kept;
  }
  EXPECT_EQ(kept, below);
}

// rain_through: the slab above the grid is rained onto the grid's elements and the sand under
// them instead of onto a smooth plane at the grid's upper face. The sand under the grid is the
// split sample's, bit for bit (held fixed, not duplicated); spheres of the slab above reach down
// through the apertures below the grid's upper face (with split none does: the test above), and
// none reaches into an element by more than a contact overlap.
TEST(FootingSample, RainThroughFillsTheGridsAperturesFromAbove) {
  const auto split_case = fedem::io::load_case_text(kMaterials + sample(3) + kGrid, "split.yaml");
  const auto through_case = fedem::io::load_case_text(kMaterials + sample(3) + grid("rain_through"), "through.yaml");
  const fedem::scene::Scene split(split_case), through(through_case);
  ASSERT_TRUE(through.sample_preparation().has_value());
  EXPECT_TRUE(through.sample_preparation()->converged) << through.sample_preparation()->message;
  EXPECT_EQ(through.cleared_spheres(), 0);
  const auto &p = split.de().particles(), &q = through.de().particles();
  Index below = 0, in_apertures = 0;
  for (Index i = 0; i < p.size(); ++i)
    if (p.position[static_cast<std::size_t>(i)].z() < 0.024) ++below;
  // The elements' boxes (the generator's grid elements are axis-aligned boxes).
  const fedem::fe::Mesh& mesh = through_case.mesh->mesh;
  std::vector<Eigen::AlignedBox3d> elements;
  for (const auto& e : mesh.elements) {
    Eigen::AlignedBox3d b;
    for (Index n : e) b.extend(mesh.nodes[static_cast<std::size_t>(n)]);
    elements.push_back(b);
  }
  for (Index i = 0; i < q.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec3& x = q.position[k];
    const double r = q.radius[k];
    if (i < below) {
      ASSERT_EQ(x, p.position[k]) << "sphere " << i << " under the grid differs from the split sample's";
      ASSERT_EQ(r, p.radius[k]);
      continue;
    }
    // Held under the grid: the sand within two largest diameters (7.6 mm) of its lower face, with
    // the preparation's floor under it; a sphere may fill a pocket of that band, not pass it.
    EXPECT_GE(x.z() - r, kGridLo - 2 * 7.6e-3) << "sphere " << i << " of the slab above passed the sand under the grid";
    EXPECT_LE(x.z() + r, 0.036) << "sphere " << i << " above the levelled top";
    for (const auto& b : elements)
      EXPECT_GE(std::sqrt(b.squaredExteriorDistance(x)), r - 0.02 * r) << "sphere " << i << " reaches into an element";
    if (x.z() - r < kGridHi - 0.02 * r) ++in_apertures;
  }
  EXPECT_GT(q.size(), below) << "nothing was rained above the grid";
  EXPECT_GT(in_apertures, 0) << "no sphere of the slab above reaches below the grid's upper face";
}

/// A split deposit (placement split or rain_through) stopped by a checkpoint after each of its
/// layers and resumed from the checkpoint file: the uninterrupted deposit, bit for bit.
void expect_resumed_deposit_is_the_uninterrupted_one(const std::string& placement) {
  const auto c = fedem::io::load_case_text(kMaterials + sample(3) + grid(placement), placement + ".yaml");
  const fedem::scene::Scene whole(c);
  const auto& p = whole.de().particles();
  const std::string file =
      (std::filesystem::temp_directory_path() / ("fedem_split_preparation_" + std::to_string(::getpid()) + ".h5")).string();
  struct Stop {};
  // Layers 1 and 2 lie under the grid (the cut after 2 ends that slab); layer 3 is rained onto it.
  for (int cut = 1; cut <= 3; ++cut) {
    SCOPED_TRACE("cut after layer " + std::to_string(cut));
    int layers = 0;
    fedem::scene::PreparationHooks stop;
    stop.checkpoint_due = [&] { return ++layers == cut; };
    stop.checkpoint = [&](const fedem::scene::PreparationProgress& progress) {
      fedem::io::write_preparation_checkpoint(file, {c.effective, progress, {}});
      throw Stop{};
    };
    EXPECT_THROW(fedem::scene::Scene(c, stop), Stop);
    const fedem::io::PreparationCheckpoint saved = fedem::io::read_preparation_checkpoint(file, c);
    EXPECT_EQ(saved.progress.part, cut <= 2 ? 0 : 1);
    EXPECT_EQ(saved.progress.deposit.layers_done, cut <= 2 ? cut : 1);
    fedem::scene::PreparationHooks resume;
    resume.resume = &saved.progress;
    const fedem::scene::Scene resumed(c, resume);
    const auto& q = resumed.de().particles();
    ASSERT_EQ(q.size(), p.size());
    for (Index i = 0; i < p.size(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      ASSERT_EQ(q.position[k], p.position[k]) << "sphere " << i;
      ASSERT_EQ(q.radius[k], p.radius[k]) << "sphere " << i;
    }
    const auto &a = *whole.sample_preparation(), &b = *resumed.sample_preparation();
    EXPECT_EQ(b.steps, a.steps);
    EXPECT_EQ(b.porosity, a.porosity);
    EXPECT_EQ(b.surface, a.surface);
    EXPECT_EQ(b.unbalanced_force_ratio, a.unbalanced_force_ratio);
    EXPECT_EQ(b.levelled, a.levelled);
    EXPECT_EQ(b.converged, a.converged);
  }
  // The checkpoint belongs to its case: another one is refused.
  const auto other = fedem::io::load_case_text(kMaterials + sample(3) + kGrid + "run: {local_damping: 0.3}\n", "other.yaml");
  EXPECT_THROW(fedem::io::read_preparation_checkpoint(file, other), fedem::InputError);
  std::filesystem::remove(file);
}

// rain_through rains the sand: a packed sample with it is bad input, named by its key.
TEST(FootingSample, RainThroughNeedsADepositedSample) {
  std::string text = kMaterials + sample(3) + grid("rain_through");
  text.replace(text.find("method: deposit"), 15, "method: pack");
  try {
    fedem::io::load_case_text(text, "packed.yaml");
    ADD_FAILURE() << "a packed sample with rain_through was accepted";
  } catch (const fedem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coupling.sample_placement"), std::string::npos) << e.what();
  }
}

TEST(FootingSample, SplitDepositResumedFromACheckpointAfterAnyLayerIsTheUninterruptedDeposit) {
  expect_resumed_deposit_is_the_uninterrupted_one("split");
  // rain_through's slab above the grid also holds the sand under it and the grid's blocks in its
  // preparation state.
  expect_resumed_deposit_is_the_uninterrupted_one("rain_through");
}

TEST(FootingSample, SplitDepositStartsFromTheUndividedDepositsStoredBed) {
  const auto c = fedem::io::load_case_text(kMaterials + sample(3) + kGrid, "split.yaml");
  const fedem::scene::Scene own(c);
  // The undivided deposit of 3 layers, without a grid, stores its bed after every layer.
  std::map<std::pair<std::string, int>, fedem::scene::DepositProgress> store;
  fedem::scene::PreparationHooks storing;
  storing.store_bed = [&](const std::string& key, const fedem::scene::DepositProgress& bed) {
    store[{key, bed.layers_done}] = bed;
  };
  const auto alone = fedem::io::load_case_text(kMaterials.substr(0, kMaterials.find("  interface")) + sample(3), "alone.yaml");
  { const fedem::scene::Scene s(alone, storing); }
  ASSERT_EQ(store.size(), 3u);
  // The split case: its lower slab (2 layers) finds the 2-layer bed; the slab above has no key.
  std::vector<int> asked;
  fedem::scene::PreparationHooks finding;
  finding.find_bed = [&](const std::string& key, int max_layers) -> std::optional<fedem::scene::DepositProgress> {
    asked.push_back(max_layers);
    const auto it = store.find({key, max_layers});
    if (it == store.end()) return std::nullopt;
    return it->second;
  };
  const fedem::scene::Scene reused(c, finding);
  EXPECT_EQ(asked, std::vector<int>{2});
  const auto &p = own.de().particles(), &q = reused.de().particles();
  ASSERT_EQ(q.size(), p.size());
  for (Index i = 0; i < p.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    ASSERT_EQ(q.position[k], p.position[k]) << "sphere " << i;
    ASSERT_EQ(q.radius[k], p.radius[k]) << "sphere " << i;
  }
  EXPECT_EQ(reused.sample_preparation()->steps, own.sample_preparation()->steps);
  EXPECT_EQ(reused.sample_preparation()->porosity, own.sample_preparation()->porosity);
  // Another sand (seed) has another key: nothing to reuse.
  const auto other = fedem::io::load_case_text(kMaterials + sample(3) + kGrid + "run: {local_damping: 0.3}\n", "other.yaml");
  asked.clear();
  const fedem::scene::Scene fresh(other, finding);
  EXPECT_EQ(asked, std::vector<int>{2});
  EXPECT_NE(fresh.de().particles().position, p.position);
}

TEST(FootingSample, FootingPlacedOnTheSurfaceTouchesTheNearestSphereAndHasItsOwnFriction) {
  const auto c = fedem::io::load_case_text(kMaterials.substr(0, kMaterials.find("  interface")) + sample(2), "footing.yaml");
  fedem::scene::Scene s(c);
  const int k = c.footing->wall_index;
  const double z0 = s.de().walls()[static_cast<std::size_t>(k)].point.z();
  s.start_stage(c.stages[0]);  // no footing action: the footing stays where the case put it
  EXPECT_EQ(s.de().walls()[static_cast<std::size_t>(k)].point.z(), z0);
  s.start_stage(c.stages[1]);
  const fedem::de::Wall& w = s.de().walls()[static_cast<std::size_t>(k)];
  EXPECT_LT(w.point.z(), z0);
  // Gap of every sphere to the footing's rectangle (face or rim), by the wall's own geometry.
  const auto& p = s.de().particles();
  double gap = 1e300;
  for (Index i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[static_cast<std::size_t>(i)];
    if (w.distance(x) <= 0.0) continue;  // behind the plane: a finite wall does not touch it
    gap = std::min(gap, w.from_nearest_point(x).norm() - p.radius[static_cast<std::size_t>(i)]);
  }
  EXPECT_NEAR(gap, 0.0, 1e-12);
  EXPECT_EQ(s.de().materials()[w.material].friction, std::tan(20.0 * std::numbers::pi / 180.0));
  EXPECT_EQ(s.de().materials()[s.de().walls()[0].material].friction, 0.0);  // the floor keeps materials.wall
}

}  // namespace
