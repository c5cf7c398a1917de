#pragma once
/// Small scenes shared by the DE verification and stability tests (not a test file itself).
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "fedem/core/parallel.hpp"
#include "fedem/de/solver.hpp"

namespace fedem::de::test {

/// Scenes of up to a few hundred spheres run on one thread: their kernels are too small to
/// share, and on a loaded machine each parallel region's barrier costs more than the work
/// (measured 15x slower with 2 threads under load). Results do not depend on the thread
/// count; thread_determinism_test covers that.
inline void use_one_thread_for_small_scene() { set_thread_count(1); }

/// A contact-law material with the pullout sand's density and the given parameters.
inline Material grain(const std::string& name, double young_modulus, double friction, double alpha = 0.1,
                      double beta_r = 0.0, double eta_r = 0.0) {
  Material m;
  m.name = name;
  m.density = 2640.0;
  m.young_modulus = young_modulus;
  m.stiffness_ratio = alpha;
  m.friction = friction;
  m.rolling_stiffness = beta_r;
  m.rolling_limit = eta_r;
  return m;
}

/// A fixed plane wall through `point` with inward normal `normal`.
inline Wall plane(const std::string& name, const Vec3& point, const Vec3& normal, int material) {
  Wall w;
  w.name = name;
  w.point = point;
  w.normal = normal.normalized();
  w.material = material;
  return w;
}

/// Five walls of an open box [0, lx] × [0, ly] × [0, ∞): the floor (index 0) then four sides.
inline void add_open_box(Solver& s, double lx, double ly, int floor_material, int side_material) {
  s.add_wall(plane("floor", Vec3::Zero(), Vec3::UnitZ(), floor_material));
  s.add_wall(plane("x-", Vec3::Zero(), Vec3::UnitX(), side_material));
  s.add_wall(plane("x+", Vec3(lx, 0.0, 0.0), -Vec3::UnitX(), side_material));
  s.add_wall(plane("y-", Vec3::Zero(), Vec3::UnitY(), side_material));
  s.add_wall(plane("y+", Vec3(0.0, ly, 0.0), -Vec3::UnitY(), side_material));
}

/// The thread tests' bed: sand and wall materials (E = 1 MPa), the 0.30 × 0.15 m open box and
/// 3 × 24 × 48 spheres of radius 3 mm ± 50 µm (drawn from u, uniform in [−1, 1], with rng) on a
/// 6 mm lattice; rng is left where the draws end.
inline void add_small_sand_layer(Solver& s, std::mt19937_64& rng, std::uniform_real_distribution<double>& u) {
  const int sand = s.materials().add(grain("sand", 1e6, 0.54, 0.1, 0.05, 0.1));
  const int wall = s.materials().add(grain("wall", 1e6, 0.3));
  add_open_box(s, 0.30, 0.15, sand, wall);
  for (int iz = 0; iz < 3; ++iz)
    for (int iy = 0; iy < 24; ++iy)
      for (int ix = 0; ix < 48; ++ix)
        s.particles().add(0.006 * Vec3(ix + 0.6, iy + 0.6, iz + 0.55), 0.003 + 5e-5 * u(rng), sand, s.materials());
}

/// Spheres with radii uniform in [r_lo, r_hi] on a jittered cubic lattice of spacing
/// 2.1 r_hi filling [0, lx] × [0, ly] from z = 0 up, `count` in all; no two overlap and none
/// crosses the box faces. Deterministic for a seed.
inline void add_lattice_bed(Solver& s, int count, double lx, double ly, double r_lo, double r_hi, int material,
                            unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double h = 2.1 * r_hi;
  const int nx = static_cast<int>(lx / h), ny = static_cast<int>(ly / h);
  for (int k = 0; k < count; ++k) {
    const int ix = k % nx, iy = (k / nx) % ny, iz = k / (nx * ny);
    const double r = r_lo + (r_hi - r_lo) * u(rng);
    const double play = 0.5 * h - r;  // the sphere may move this far from its site and stay inside
    const Vec3 site((ix + 0.5) * h, (iy + 0.5) * h, (iz + 0.5) * h);
    const Vec3 jitter(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    s.particles().add(site + 1.9 * play * jitter, r, material, s.materials());
  }
}

/// Kinetic energy plus gravitational potential energy −Σ m g·x [J].
inline double mechanical_energy(const Solver& s) {
  const ParticleSet& p = s.particles();
  double pe = 0.0;
  for (Index i = 0; i < p.size(); ++i)
    pe -= p.mass[static_cast<std::size_t>(i)] * s.settings().gravity.dot(p.position[static_cast<std::size_t>(i)]);
  return s.kinetic_energy() + pe;
}

/// Total weight |Σ m g| of the free particles [N].
inline double total_weight(const Solver& s) {
  double m = 0.0;
  for (Index i = 0; i < s.particles().size(); ++i)
    if (!(s.particles().flags[static_cast<std::size_t>(i)] & kFixed)) m += s.particles().mass[static_cast<std::size_t>(i)];
  return m * s.settings().gravity.norm();
}

}  // namespace fedem::de::test
