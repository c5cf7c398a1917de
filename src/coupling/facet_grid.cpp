#include "fedem/coupling/facet_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "fedem/core/error.hpp"

namespace fedem::coupling {
namespace {

inline bool boxes_overlap(const Vec3& a_lo, const Vec3& a_hi, const Vec3& b_lo, const Vec3& b_hi) {
  return (a_lo.array() <= b_hi.array()).all() && (b_lo.array() <= a_hi.array()).all();
}

}  // namespace

void FacetGrid::build(const FacetSet& facets, double cell_size, double margin) {
  if (!(cell_size > 0.0)) throw InputError("facet grid: cell_size must be > 0");
  if (!(margin >= 0.0)) throw InputError("facet grid: margin must be >= 0");
  const auto nf = static_cast<std::size_t>(facets.facet_count());
  box_min_.resize(nf);
  box_max_.resize(nf);
  if (nf == 0) {
    cell_start_.assign(1, 0);
    cell_facets_.clear();
    dims_ = {0, 0, 0};
    return;
  }
  Vec3 lo = facets.box_min(0).array() - margin, hi = facets.box_max(0).array() + margin;
  for (std::size_t f = 0; f < nf; ++f) {
    box_min_[f] = facets.box_mins()[f].array() - margin;
    box_max_[f] = facets.box_maxs()[f].array() + margin;
    lo = lo.cwiseMin(box_min_[f]);
    hi = hi.cwiseMax(box_max_[f]);
  }
  origin_ = lo;
  const Vec3 extent = hi - lo;
  // Cells: at most ~8 per facet (plus a floor for tiny meshes), so a fine cell size on a big
  // mesh cannot exhaust memory.
  const double max_cells = 8.0 * static_cast<double>(nf) + 64.0;
  double h = cell_size;
  auto cells_for = [&](double edge) {
    double prod = 1.0;
    for (int d = 0; d < 3; ++d) prod *= std::max(1.0, std::ceil(extent[d] / edge));
    return prod;
  };
  while (cells_for(h) > max_cells) h *= 1.25;
  cell_size_ = h;
  for (int d = 0; d < 3; ++d) dims_[static_cast<std::size_t>(d)] = std::max(1L, static_cast<long>(std::ceil(extent[d] / h)));
  const auto cell_count = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);

  auto cell_range = [&](const Vec3& b_lo, const Vec3& b_hi, std::array<long, 3>& c_lo, std::array<long, 3>& c_hi) {
    for (std::size_t d = 0; d < 3; ++d) {
      const long dmax = dims_[d] - 1;
      c_lo[d] = std::clamp(static_cast<long>(std::floor((b_lo[static_cast<Eigen::Index>(d)] - origin_[static_cast<Eigen::Index>(d)]) / h)), 0L, dmax);
      c_hi[d] = std::clamp(static_cast<long>(std::floor((b_hi[static_cast<Eigen::Index>(d)] - origin_[static_cast<Eigen::Index>(d)]) / h)), 0L, dmax);
    }
  };
  // Counting sort of (cell, facet) pairs; facets are visited ascending, so each cell's list is too.
  cell_start_.assign(cell_count + 1, 0);
  std::array<long, 3> a{}, b{};
  for (std::size_t f = 0; f < nf; ++f) {
    cell_range(box_min_[f], box_max_[f], a, b);
    for (long z = a[2]; z <= b[2]; ++z)
      for (long y = a[1]; y <= b[1]; ++y)
        for (long x = a[0]; x <= b[0]; ++x) ++cell_start_[static_cast<std::size_t>(x + dims_[0] * (y + dims_[1] * z)) + 1];
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_facets_.resize(static_cast<std::size_t>(cell_start_[cell_count]));
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t f = 0; f < nf; ++f) {
    cell_range(box_min_[f], box_max_[f], a, b);
    for (long z = a[2]; z <= b[2]; ++z)
      for (long y = a[1]; y <= b[1]; ++y)
        for (long x = a[0]; x <= b[0]; ++x)
          cell_facets_[static_cast<std::size_t>(fill_[static_cast<std::size_t>(x + dims_[0] * (y + dims_[1] * z))]++)] =
              static_cast<Index>(f);
  }
}

bool FacetGrid::valid(const FacetSet& facets) const {
  const auto nf = static_cast<std::size_t>(facets.facet_count());
  if (nf != box_min_.size()) return false;
  for (std::size_t f = 0; f < nf; ++f)
    if (!((facets.box_mins()[f].array() >= box_min_[f].array()).all() &&
          (facets.box_maxs()[f].array() <= box_max_[f].array()).all()))
      return false;
  return true;
}

template <class Visit>
void FacetGrid::visit(const Vec3& lo, const Vec3& hi, Visit&& visit_facet) const {
  if (box_min_.empty()) return;
  const double h = cell_size_;
  std::array<long, 3> a{}, b{};
  for (std::size_t d = 0; d < 3; ++d) {
    const auto e = static_cast<Eigen::Index>(d);
    const double l = std::floor((lo[e] - origin_[e]) / h), u = std::floor((hi[e] - origin_[e]) / h);
    if (u < 0.0 || l > static_cast<double>(dims_[d] - 1)) return;  // the query misses the grid
    a[d] = std::max(0L, static_cast<long>(l));
    b[d] = std::min(dims_[d] - 1, static_cast<long>(u));
  }
  for (long z = a[2]; z <= b[2]; ++z)
    for (long y = a[1]; y <= b[1]; ++y)
      for (long x = a[0]; x <= b[0]; ++x) {
        const auto cell = static_cast<std::size_t>(x + dims_[0] * (y + dims_[1] * z));
        for (Index k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
          const Index f = cell_facets_[static_cast<std::size_t>(k)];
          const auto fi = static_cast<std::size_t>(f);
          if (!boxes_overlap(lo, hi, box_min_[fi], box_max_[fi])) continue;
          // A facet spanning several cells is reported once: in the cell holding the lower
          // corner of its overlap with the query box.
          const Vec3 corner = lo.cwiseMax(box_min_[fi]);
          bool home = true;
          const std::array<long, 3> here{x, y, z};
          for (std::size_t d = 0; d < 3 && home; ++d) {
            const auto e = static_cast<Eigen::Index>(d);
            const long c = std::clamp(static_cast<long>(std::floor((corner[e] - origin_[e]) / h)), 0L, dims_[d] - 1);
            home = c == here[d];
          }
          if (home) visit_facet(f);
        }
      }
}

void FacetGrid::find_candidates(const std::vector<Vec3>& positions, const std::vector<double>& radii, double skin,
                                std::vector<Index>& offset, std::vector<Index>& facet) const {
  const auto n = static_cast<std::ptrdiff_t>(positions.size());
  offset.assign(static_cast<std::size_t>(n) + 1, 0);
  if (box_min_.empty() || n == 0) {
    facet.clear();
    return;
  }
  const Vec3 grid_lo = origin_;
  const Vec3 grid_hi = origin_ + cell_size_ * Vec3(static_cast<double>(dims_[0]), static_cast<double>(dims_[1]),
                                                   static_cast<double>(dims_[2]));
  // Pass 1: count per sphere; pass 2: fill each sphere's own slice, then sort it.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto s = static_cast<std::size_t>(i);
    const double reach = radii[s] + skin;
    // A sphere whose box misses the grid's box has no candidates: one test, no cell walk.
    if (((positions[s].array() + reach) < grid_lo.array()).any() ||
        ((positions[s].array() - reach) > grid_hi.array()).any())
      continue;
    Index count = 0;
    visit(positions[s].array() - reach, positions[s].array() + reach, [&](Index) { ++count; });
    offset[s + 1] = count;
  }
  for (std::size_t s = 0; s < static_cast<std::size_t>(n); ++s) offset[s + 1] += offset[s];
  facet.resize(static_cast<std::size_t>(offset.back()));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto s = static_cast<std::size_t>(i);
    if (offset[s] == offset[s + 1]) continue;  // no candidates (most spheres away from the grid)
    const double reach = radii[s] + skin;
    auto out = static_cast<std::size_t>(offset[s]);
    visit(positions[s].array() - reach, positions[s].array() + reach, [&](Index f) { facet[out++] = f; });
    std::sort(facet.begin() + offset[s], facet.begin() + offset[s + 1]);
  }
}

}  // namespace fedem::coupling
