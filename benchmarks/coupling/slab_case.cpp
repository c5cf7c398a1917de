#include "slab_case.hpp"

#include <cstdio>

#include "fedem/core/error.hpp"
#include "fedem/de/paper_materials.hpp"
#include "fedem/fe/geogrid.hpp"
#include "fedem/scene/box_walls.hpp"
#include "fedem/scene/sample_generator.hpp"
#include "fedem/scene/sample_preparation.hpp"

namespace fedem::bench {
namespace {

constexpr double kLength = 0.2, kWidth = 0.075;  // box plan [m] (cases/ci/pullout_49kPa.yaml)
constexpr double kGridStart = 0.01684;           // first transverse member 30 mm from x = 0 [m]
constexpr int kTransverse = 6;                   // of the 19 pitches of the 0.5 m grid

}  // namespace

std::string slab_identity(const SlabParams& p) {
  char line[256];
  std::snprintf(line, sizeof line,
                "fedem-bench-coupled slab: particles %ld, mean_radius %.17g, radius_spread %.17g, seed %ld, "
                "stress %.17g, substeps %d, tolerance %.17g, fe_tolerance %.17g",
                p.particles, p.mean_radius, p.radius_spread, p.seed, p.stress, p.substeps, p.tolerance,
                p.fe_tolerance);
  return line;
}

scene::CaseDescription slab_case(const SlabParams& p) {
  scene::CaseDescription c;
  c.source = "fedem-bench-coupled";
  c.effective = slab_identity(p);
  // Table 1 (cases/pullout_49kPa.yaml): sand, smooth box, interface, SS-1 polypropylene.
  c.materials.particle = de::pullout_sand();
  c.materials.wall = de::smooth_wall(de::pullout_sand());
  de::Material iface = de::smooth_wall(de::pullout_sand());
  iface.name = "interface";
  iface.friction = 0.95;
  c.materials.interface = iface;
  c.materials.structure = scene::StructureMaterial{2.8e9, 0.3, 0.0};

  // Grid strip: SS-1 ribs, 0.76 mm thick, mid-plane at mid-height of the box.
  fe::GeogridParams g = fe::pullout_ss1_geogrid();
  g.length = kTransverse * 0.5 / 19.0;
  g.width = kWidth;
  g.longitudinal_count = 2;
  g.transverse_count = kTransverse;

  // Sample: normal radii truncated at ±2σ, packed to n = 0.39; the slab height per side holds
  // half the requested spheres (the expected count is linear in the height).
  scene::SampleGeneration gen;
  gen.method = scene::PackingMethod::kPack;
  gen.distribution = scene::RadiusDistribution::kNormal;
  gen.mean_radius = p.mean_radius;
  gen.radius_spread = p.radius_spread;
  gen.seed = p.seed;
  gen.pack.target_porosity = 0.39;
  gen.box_max = Vec3(kLength, kWidth, 1.0);
  const double per_metre = static_cast<double>(scene::prepared_particle_count(gen));  // spheres per m of height
  const double slab = 0.5 * static_cast<double>(p.particles) / per_metre;             // [m]
  const double d_max = 2.0 * scene::largest_radius(gen);
  if (slab < d_max)
    throw InputError("--particles " + std::to_string(p.particles) + ": the slabs would be thinner than the largest sphere (at least " +
                     std::to_string(static_cast<long>(2.0 * d_max * per_metre) + 1) + " spheres)");
  const double height = 2.0 * slab + g.junction_thickness;
  gen.box_max.z() = height;
  g.origin = Vec3(kGridStart, 0.0, 0.5 * height);

  scene::SampleSpec sample;
  sample.source = scene::SampleSource::kGenerate;
  sample.generate = gen;
  sample.particle_count_hint = scene::prepared_particle_count(gen);
  c.sample = sample;
  c.walls = scene::box_walls(Vec3::Zero(), gen.box_max);

  scene::MeshSpec mesh;
  mesh.source = scene::MeshSource::kGeogrid;
  mesh.geogrid = g;
  mesh.mesh = fe::make_geogrid(g);
  mesh.fixed.push_back({mesh.clamp_set, fe::kAllDofs});  // held as in the pullout's consolidation
  c.mesh = std::move(mesh);
  scene::CouplingSpec cs;
  cs.n_substeps = p.substeps;
  cs.sample_placement = scene::CouplingSpec::Placement::kSplit;
  c.coupling = cs;

  // Consolidation: σ_v on the bottom and top walls, until every measure is under its tolerance.
  scene::StageSpec st;
  st.name = "consolidate";
  for (int side = 0; side < 2; ++side) {
    scene::WallAction a;
    a.wall_index = scene::box_wall_index(2, side);
    a.wall = c.walls[static_cast<std::size_t>(a.wall_index)].wall.name;
    a.control = de::WallControl::kServo;
    a.stress = p.stress;
    st.walls.push_back(a);
  }
  st.tolerances = {.unbalanced_force = p.tolerance, .fe_residual = p.fe_tolerance, .servo_stress = 0.02};
  st.limits.max_steps = p.max_settle_steps;
  st.check_every = 1000;
  st.snapshot = false;
  c.stages.push_back(st);
  c.outputs.series = {"time"};  // nothing is recorded (a recorder that drops rows)
  c.outputs.every_steps = 1L << 40;
  c.outputs.snapshots = false;
  return c;
}

}  // namespace fedem::bench
