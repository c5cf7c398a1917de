#pragma once
/// Broad phase: a uniform cell grid over the particles' bounding box. Pairs closer than
/// r_i + r_j + skin are returned sorted by (i, j), independent of the thread count.
///
/// Built for growth past one machine: `first_ghost` marks where ghost particles (copies
/// owned by another rank) begin; pairs of two ghosts are not returned.
#include <vector>

#include "fedem/core/types.hpp"

namespace fedem::de {

class CellGrid {
 public:
  /// Find all pairs (i < j) with |x_i − x_j| < r_i + r_j + skin.
  /// positions, radii: per particle; particles at index ≥ first_ghost are ghosts.
  /// Output: pair_a[k] < pair_b[k], sorted by (a, b).
  void find_pairs(const std::vector<Vec3>& positions, const std::vector<double>& radii, double skin,
                  std::vector<Index>& pair_a, std::vector<Index>& pair_b, Index first_ghost = -1);

  /// Cell edge of the last build [m].
  [[nodiscard]] double cell_size() const { return cell_size_; }

 private:
  double cell_size_ = 0.0;
  std::vector<Index> cell_start_;  // per cell + 1, into sorted_
  std::vector<Index> sorted_;      // particle indices grouped by cell
  std::vector<Index> cell_of_;     // per particle
  std::vector<std::vector<Index>> thread_a_, thread_b_;
};

}  // namespace fedem::de
