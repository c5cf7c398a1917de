#include "fedem/de/neighbor_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "fedem/core/error.hpp"
#include "fedem/core/parallel.hpp"

namespace fedem::de {

void CellGrid::find_pairs(const std::vector<Vec3>& positions, const std::vector<double>& radii, double skin,
                          std::vector<Index>& pair_a, std::vector<Index>& pair_b, Index first_ghost) {
  const auto n = static_cast<Index>(positions.size());
  pair_a.clear();
  pair_b.clear();
  if (n < 2) return;
  if (first_ghost < 0) first_ghost = n;

  Vec3 lo = positions[0], hi = positions[0];
  double r_max = 0.0;
  double coordinate_sum = 0.0;  // NaN or inf if any coordinate is: min/max alone skip NaNs
  for (Index i = 0; i < n; ++i) {
    lo = lo.cwiseMin(positions[static_cast<std::size_t>(i)]);
    hi = hi.cwiseMax(positions[static_cast<std::size_t>(i)]);
    coordinate_sum += positions[static_cast<std::size_t>(i)].sum();
    r_max = std::max(r_max, radii[static_cast<std::size_t>(i)]);
  }
  if (!std::isfinite(coordinate_sum) || !lo.allFinite() || !hi.allFinite())
    throw InstabilityError("neighbour search: a particle position is not finite (the run went unstable)");

  // A cell holds the largest interaction distance, so neighbours are in the 27 cells around.
  // Sparse scenes get larger cells so the grid never has many more cells than particles.
  cell_size_ = 2.0 * r_max + skin;
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(cell_size_));
  while ((extent / cell_size_).array().ceil().prod() > 8.0 * n + 64.0) cell_size_ *= 1.26;
  const std::array<Index, 3> dims{static_cast<Index>(extent.x() / cell_size_) + 1,
                                  static_cast<Index>(extent.y() / cell_size_) + 1,
                                  static_cast<Index>(extent.z() / cell_size_) + 1};
  const auto cell_count = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  const double inv = 1.0 / cell_size_;
  auto coord = [&](double x, double l, Index d) { return std::min(d - 1, static_cast<Index>((x - l) * inv)); };

  // Counting sort of particles by cell (x fastest): deterministic.
  cell_of_.resize(static_cast<std::size_t>(n));
  cell_start_.assign(cell_count + 1, 0);
  for (Index i = 0; i < n; ++i) {
    const Vec3& x = positions[static_cast<std::size_t>(i)];
    const Index c = coord(x.x(), lo.x(), dims[0]) +
                    dims[0] * (coord(x.y(), lo.y(), dims[1]) + dims[1] * coord(x.z(), lo.z(), dims[2]));
    cell_of_[static_cast<std::size_t>(i)] = c;
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  sorted_.resize(static_cast<std::size_t>(n));
  {
    std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (Index i = 0; i < n; ++i) sorted_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[static_cast<std::size_t>(i)])]++)] = i;
  }

  // Each thread takes a contiguous range of i (static schedule) and appends its pairs in i
  // order; concatenating the thread buffers in thread order gives the same list for any
  // thread count.
  // Small scenes search on one thread: a parallel region would cost more than it shares.
  const int threads = n > 4096 ? thread_count() : 1;
  thread_a_.resize(static_cast<std::size_t>(threads));
  thread_b_.resize(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads)
  {
#ifdef _OPENMP
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
#else
    const std::size_t t = 0;
#endif
    auto& out_a = thread_a_[t];
    auto& out_b = thread_b_[t];
    out_a.clear();
    out_b.clear();
    std::vector<Index> mine;
    mine.reserve(32);
#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) {
      const Vec3 xi = positions[static_cast<std::size_t>(i)];
      const double ri = radii[static_cast<std::size_t>(i)] + skin;
      const Index c = cell_of_[static_cast<std::size_t>(i)];
      const Index cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
      mine.clear();
      for (Index dz = std::max<Index>(0, cz - 1); dz <= std::min(dims[2] - 1, cz + 1); ++dz)
        for (Index dy = std::max<Index>(0, cy - 1); dy <= std::min(dims[1] - 1, cy + 1); ++dy)
          for (Index dx = std::max<Index>(0, cx - 1); dx <= std::min(dims[0] - 1, cx + 1); ++dx) {
            const auto cell = static_cast<std::size_t>(dx + dims[0] * (dy + dims[1] * dz));
            for (Index k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
              const Index j = sorted_[static_cast<std::size_t>(k)];
              if (j <= i || (i >= first_ghost && j >= first_ghost)) continue;
              const double reach = ri + radii[static_cast<std::size_t>(j)];
              if ((positions[static_cast<std::size_t>(j)] - xi).squaredNorm() < reach * reach) mine.push_back(j);
            }
          }
      std::sort(mine.begin(), mine.end());
      for (Index j : mine) {
        out_a.push_back(i);
        out_b.push_back(j);
      }
    }
  }
  std::size_t total = 0;
  for (const auto& v : thread_a_) total += v.size();
  pair_a.reserve(total);
  pair_b.reserve(total);
  for (std::size_t t = 0; t < thread_a_.size(); ++t) {
    pair_a.insert(pair_a.end(), thread_a_[t].begin(), thread_a_[t].end());
    pair_b.insert(pair_b.end(), thread_b_[t].begin(), thread_b_[t].end());
  }
}

}  // namespace fedem::de
