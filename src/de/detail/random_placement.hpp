#pragma once
/// Random sequential placement of spheres without overlaps (private to sample preparation).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "fedem/core/error.hpp"
#include "fedem/core/types.hpp"
#include "fedem/de/sample_metrics.hpp"
#include "fedem/de/size_distribution.hpp"

namespace fedem::de::detail {

/// Places spheres one after another at uniformly random centres inside `region` (each sphere
/// wholly inside it), rejecting any position that overlaps an obstacle or an earlier sphere.
/// Obstacles are spheres already present (e.g. a settled bed); they may lie anywhere.
class RandomPlacer {
 public:
  /// `max_radius` bounds every radius placed or used as an obstacle [m].
  RandomPlacer(const Box& region, double max_radius);
  /// Register an obstacle sphere.
  void add_obstacle(const Vec3& x, double r);
  /// Try `attempts` random centres for a sphere of radius r; on success record it and return
  /// true with its centre in `x`.
  bool place(double r, int attempts, std::mt19937_64& rng, Vec3& x);

 private:
  [[nodiscard]] bool free_at(const Vec3& x, double r) const;
  void insert(const Vec3& x, double r);
  [[nodiscard]] std::size_t cell_index(const Eigen::Vector3i& c) const;
  [[nodiscard]] Eigen::Vector3i cell_of(const Vec3& x) const;

  Box region_;
  double cell_ = 0.0;
  Eigen::Vector3i dims_;
  std::vector<std::vector<Index>> cells_;
  std::vector<Vec3> centres_;
  std::vector<double> radii_;
};

// ---- implementation ----

inline RandomPlacer::RandomPlacer(const Box& region, double max_radius) : region_(region) {
  FEDEM_VERIFY(max_radius > 0.0 && !region.isEmpty(), "RandomPlacer: empty region or non-positive radius");
  cell_ = 2.0 * max_radius;  // two spheres closer than r_i + r_j lie in neighbouring cells
  const Vec3 extent = region.sizes();
  for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::ceil(extent[k] / cell_)));
  cells_.resize(static_cast<std::size_t>(dims_.x()) * static_cast<std::size_t>(dims_.y()) * static_cast<std::size_t>(dims_.z()));
}

inline Eigen::Vector3i RandomPlacer::cell_of(const Vec3& x) const {
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k)
    c[k] = std::clamp(static_cast<int>(std::floor((x[k] - region_.min()[k]) / cell_)), 0, dims_[k] - 1);
  return c;
}

inline std::size_t RandomPlacer::cell_index(const Eigen::Vector3i& c) const {
  return (static_cast<std::size_t>(c.z()) * static_cast<std::size_t>(dims_.y()) + static_cast<std::size_t>(c.y())) *
             static_cast<std::size_t>(dims_.x()) +
         static_cast<std::size_t>(c.x());
}

inline void RandomPlacer::insert(const Vec3& x, double r) {
  cells_[cell_index(cell_of(x))].push_back(static_cast<Index>(centres_.size()));
  centres_.push_back(x);
  radii_.push_back(r);
}

inline void RandomPlacer::add_obstacle(const Vec3& x, double r) {
  // Obstacles far outside the region cannot touch a sphere placed inside it.
  if (region_.exteriorDistance(x) > r + cell_) return;
  insert(x, r);
}

inline bool RandomPlacer::free_at(const Vec3& x, double r) const {
  // Two spheres that overlap are closer than 2 r_max = one cell edge, so the 27 cells around
  // x hold every candidate. Obstacles just outside the region sit clamped in its boundary
  // cells, which neighbour their true cells, so they are found too.
  const Eigen::Vector3i c = cell_of(x);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
        if ((n.array() < 0).any() || (n.array() >= dims_.array()).any()) continue;
        for (Index k : cells_[cell_index(n)]) {
          const double reach = r + radii_[static_cast<std::size_t>(k)];
          if ((centres_[static_cast<std::size_t>(k)] - x).squaredNorm() < reach * reach) return false;
        }
      }
  return true;
}

inline bool RandomPlacer::place(double r, int attempts, std::mt19937_64& rng, Vec3& x) {
  const Vec3 lo = region_.min() + Vec3::Constant(r);
  const Vec3 span = region_.sizes() - Vec3::Constant(2.0 * r);
  if ((span.array() < 0.0).any()) return false;
  for (int a = 0; a < attempts; ++a) {
    for (int k = 0; k < 3; ++k) x[k] = lo[k] + uniform01(rng) * span[k];
    if (free_at(x, r)) {
      insert(x, r);
      return true;
    }
  }
  return false;
}

}  // namespace fedem::de::detail
