#include "fedem/scene/sample_generator.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "fedem/de/material.hpp"

namespace fedem::scene {
namespace {

/// Uniform in [0, 1) from the top 53 bits.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double draw_radius(const SampleGeneration& g, std::mt19937_64& rng) {
  if (g.distribution == RadiusDistribution::kUniform) return g.mean_radius + g.radius_spread * (2.0 * unit(rng) - 1.0);
  if (g.radius_spread == 0.0) return g.mean_radius;
  for (;;) {  // Box-Muller, rejecting beyond 2σ
    const double u1 = 1.0 - unit(rng), u2 = unit(rng);
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
    if (std::abs(z) <= 2.0) return g.mean_radius + g.radius_spread * z;
  }
}

long sites(double extent, double r_max, double spacing) {
  if (extent < 2.0 * r_max) return 0;
  return static_cast<long>(std::floor((extent - 2.0 * r_max) / spacing)) + 1;
}

}  // namespace

double largest_radius(const SampleGeneration& g) {
  return g.mean_radius + (g.distribution == RadiusDistribution::kNormal ? 2.0 : 1.0) * g.radius_spread;
}
double smallest_radius(const SampleGeneration& g) {
  return g.mean_radius - (g.distribution == RadiusDistribution::kNormal ? 2.0 : 1.0) * g.radius_spread;
}

long lattice_particle_count(const SampleGeneration& g) {
  const double r = largest_radius(g), s = 2.0 * r * (1.0 + g.lattice_gap);
  const Vec3 e = g.box_max - g.box_min;
  const double n = static_cast<double>(sites(e.x(), r, s)) * static_cast<double>(sites(e.y(), r, s)) *
                   static_cast<double>(sites(e.z(), r, s));
  return n > 0x1.0p62 ? (1L << 62) : static_cast<long>(n);
}

void generate_lattice_sample(const SampleGeneration& g, int material_id, const de::MaterialTable& materials,
                             de::ParticleSet& particles) {
  const double r_max = largest_radius(g), s = 2.0 * r_max * (1.0 + g.lattice_gap);
  const Vec3 e = g.box_max - g.box_min;
  const long nx = sites(e.x(), r_max, s), ny = sites(e.y(), r_max, s), nz = sites(e.z(), r_max, s);
  // Jitter each component by at most half the gap: neighbours stay ≥ 2 r_max apart.
  const double jitter = 0.5 * g.lattice_gap * r_max;
  std::mt19937_64 rng(static_cast<std::uint64_t>(g.seed));
  particles.reserve(particles.size() + static_cast<Index>(nx * ny * nz));
  for (long k = 0; k < nz; ++k)
    for (long j = 0; j < ny; ++j)
      for (long i = 0; i < nx; ++i) {
        const double r = draw_radius(g, rng);
        Vec3 x = g.box_min + Vec3::Constant(r_max) + s * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
        for (int a = 0; a < 3; ++a) x[a] += jitter * (2.0 * unit(rng) - 1.0);
        particles.add(x, r, material_id, materials);
      }
}

}  // namespace fedem::scene
