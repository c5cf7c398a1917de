#pragma once
/// Broad phase of the sphere-facet contact: the facets binned in a uniform cell grid by their
/// bounding boxes, queried with each sphere's box (DESIGN §1.4: facets take part in the spatial
/// sorting beside the particles).
///
/// Verlet-style validity: each facet is binned with its box enlarged by a margin m. While every
/// facet's current box stays inside its binned box (`valid`), a facet within distance r + skin
/// of a sphere centre is still returned, so the grid is re-binned only when the mesh has moved
/// by about m (`valid` false), not every step. Re-binning allocates only when the grid grows.
///
/// Output is per sphere, facet ids ascending, in CSR form; it does not depend on the thread
/// count (each sphere writes its own slice).
#include <array>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/coupling/facet_set.hpp"

namespace fedem::coupling {

class FacetGrid {
 public:
  /// Bin the facets' current boxes, enlarged by `margin` ≥ 0 [m], into cubic cells of edge
  /// `cell_size` > 0 [m] (enlarged if the grid would exceed ~8 cells per facet, so memory stays
  /// proportional to the mesh). Throws InputError on a non-positive cell size or negative margin.
  void build(const FacetSet& facets, double cell_size, double margin);

  /// True while every facet's current box lies inside the box it was binned with.
  [[nodiscard]] bool valid(const FacetSet& facets) const;

  /// For each sphere i (centre positions[i], radius radii[i]), the facets whose binned box
  /// overlaps the cube x_i ± (r_i + skin): facet[offset[i] .. offset[i+1]) ascending.
  /// Every facet within r_i + skin of the centre is included while valid() holds.
  void find_candidates(const std::vector<Vec3>& positions, const std::vector<double>& radii, double skin,
                       std::vector<Index>& offset, std::vector<Index>& facet) const;

  [[nodiscard]] double cell_size() const { return cell_size_; }
  [[nodiscard]] bool empty() const { return box_min_.empty(); }

 private:
  template <class Visit>
  void visit(const Vec3& lo, const Vec3& hi, Visit&& visit_facet) const;

  double cell_size_ = 0.0;
  Vec3 origin_ = Vec3::Zero();
  std::array<long, 3> dims_{0, 0, 0};
  std::vector<Vec3> box_min_, box_max_;  // per facet: binned (enlarged) box
  std::vector<Index> cell_start_;        // per cell + 1
  std::vector<Index> cell_facets_;       // facet ids grouped by cell, ascending within a cell
  std::vector<Index> fill_;              // scratch for binning
};

}  // namespace fedem::coupling
