#include "fedem/de/deposition.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "detail/random_placement.hpp"
#include "fedem/core/error.hpp"
#include "fedem/de/packing.hpp"
#include "fedem/de/size_distribution.hpp"
#include "fedem/de/solver.hpp"

namespace fedem::de {
namespace {

void check(const DepositionSettings& s, int layers) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("deposition settings: ") + what);
  };
  need(layers >= 0, "the number of layers must be >= 0");
  need(s.first_layer >= 0, "first_layer must be >= 0");
  need(s.layer_thickness > 0.0, "layer_thickness must be > 0 m");
  need(s.expected_porosity > 0.0 && s.expected_porosity < 1.0, "expected_porosity must be in (0, 1)");
  need(s.cloud_solid_fraction > 0.0 && s.cloud_solid_fraction < 0.5, "cloud_solid_fraction must be in (0, 0.5)");
  need(s.release_gap >= 0.0, "release_gap must be >= 0 m");
  need(s.placement_attempts > 0, "placement_attempts must be > 0");
  need(s.equilibrium_tolerance > 0.0, "equilibrium_tolerance must be > 0");
  need(s.check_interval > 0, "check_interval must be > 0");
  need(s.max_steps_per_layer > 0, "max_steps_per_layer must be > 0");
}

double bed_top(const ParticleSet& p, double floor) {
  double top = floor;
  for (Index i = 0; i < p.size(); ++i)
    top = std::max(top, p.position[static_cast<std::size_t>(i)].z() + p.radius[static_cast<std::size_t>(i)]);
  return top;
}

}  // namespace

DepositionReport deposit_layers(Solver& solver, const Box& box, const SizeDistribution& sizes, int material,
                                int wall_material, int layers, const DepositionSettings& s, const LayerHook& after_layer) {
  check(s, layers);
  if (box.isEmpty() || !(box.volume() > 0.0)) throw InputError("deposit_layers: the box is empty");
  const MaterialTable& mats = solver.materials();
  if (material < 0 || material >= mats.size() || wall_material < 0 || wall_material >= mats.size())
    throw InputError("deposit_layers: material id out of range");
  const double g = -solver.settings().gravity.z();
  if (!(g > 0.0)) throw InputError("deposit_layers: gravity must point down (negative z component)");
  if (solver.walls().empty()) add_box_walls(solver, box, wall_material, /*with_top=*/false);

  const double d_max = sizes.max_diameter();
  const double floor = box.min().z();
  const Vec3 size = box.sizes();
  if (!(size.x() > 2.0 * d_max && size.y() > 2.0 * d_max))
    throw InputError("deposit_layers: the box plan must be wider than two largest diameters");
  const double area = size.x() * size.y();
  // Centres are kept r from the side walls, so the cloud fills a slightly smaller plan area.
  const double cloud_area = (size.x() - d_max) * (size.y() - d_max);
  const double gap = s.release_gap > 0.0 ? s.release_gap : d_max;

  DepositionReport report;
  report.converged = true;
  ParticleSet& p = solver.particles();
  for (int layer = 0; layer < layers; ++layer) {
    const double surface = bed_top(p, floor);
    const double solid = (1.0 - s.expected_porosity) * area * s.layer_thickness;
    const std::uint64_t seed = s.seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(s.first_layer + layer + 1);
    std::vector<double> diameters = sizes.sample_volume(solid, seed);
    std::stable_sort(diameters.begin(), diameters.end(), std::greater<>());  // largest first: easiest to fit

    const double cloud_height = solid / (cloud_area * s.cloud_solid_fraction) + d_max;
    const Box cloud(Vec3(box.min().x(), box.min().y(), surface + gap),
                    Vec3(box.max().x(), box.max().y(), surface + gap + cloud_height));
    if (cloud.max().z() > box.max().z()) {
      std::ostringstream m;
      m << "deposit_layers: layer " << layer << ": the released cloud would reach z = " << cloud.max().z()
        << " m, above the box top " << box.max().z() << " m; raise the box or cloud_solid_fraction";
      throw InputError(m.str());
    }
    detail::RandomPlacer placer(cloud, 0.5 * diameters.front());
    std::mt19937_64 rng(seed ^ 0xD1B54A32D192ED03ULL);
    for (double d : diameters) {
      Vec3 x;
      if (!placer.place(0.5 * d, s.placement_attempts, rng, x)) {
        std::ostringstream m;
        m << "deposit_layers: layer " << layer << ": could not place a sphere of diameter " << d
          << " m in the cloud; lower cloud_solid_fraction (" << s.cloud_solid_fraction << ")";
        throw InputError(m.str());
      }
      p.add(x, 0.5 * d, material, mats);
    }
    solver.initialize();  // new particles: lists, skin and Δt (existing contacts keep history)

    // Nothing can be settled before the top of the cloud has fallen onto the bed.
    const double fall = cloud.max().z() - surface;
    const long min_steps = static_cast<long>(std::ceil(std::sqrt(2.0 * fall / g) / solver.time_step()));
    LayerReport lr;
    lr.layer = layer;
    lr.added = static_cast<Index>(diameters.size());
    auto advance = [&](long n) {
      if (s.advance) s.advance(solver, n);
      else solver.run(n);
    };
    long steps = 0;
    advance(min_steps);
    steps += min_steps;
    while (steps < s.max_steps_per_layer) {
      advance(s.check_interval);
      steps += s.check_interval;
      // The ratio is 0 while nothing touches (spheres still in the air, or bouncing): not settled.
      const ContactStatistics& touching = solver.contact_statistics();
      if (touching.pair_contacts + touching.wall_contacts > 0 && solver.unbalanced_force_ratio() < s.equilibrium_tolerance) {
        lr.settled = true;
        break;
      }
    }
    lr.particles = p.size();
    lr.steps = steps;
    lr.surface = bed_top(p, floor);
    lr.unbalanced_force_ratio = solver.unbalanced_force_ratio();
    const double slab_top = lr.surface - d_max;
    lr.bed_porosity = slab_top > floor ? porosity(p, Box(box.min(), Vec3(box.max().x(), box.max().y(), slab_top))) : 1.0;
    report.converged = report.converged && lr.settled;
    report.layers.push_back(lr);
    if (after_layer) after_layer(solver, lr);
  }
  return report;
}

}  // namespace fedem::de
