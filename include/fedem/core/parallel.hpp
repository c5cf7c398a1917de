#pragma once
/// Thread control and deterministic reductions. Reductions whose result feeds back into the
/// state (wall forces, convergence measures that end a stage) must not depend on the thread
/// count, so sums are taken over fixed-size blocks and the block sums added in block order.
#include <algorithm>
#include <cstddef>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace fedem {

/// Number of threads parallel kernels use.
inline int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// Set the number of threads used by parallel kernels (ignored without OpenMP).
inline void set_thread_count(int n) {
#ifdef _OPENMP
  omp_set_num_threads(std::max(1, n));
#else
  (void)n;
#endif
}

/// Sum of term(i) for i in [0, n), bitwise independent of the thread count.
/// `term` must be a pure function of i. Blocks of 2048 terms are summed in parallel, then
/// the block sums are added in order.
template <class T, class Term>
T deterministic_sum(std::ptrdiff_t n, T zero, Term term) {
  constexpr std::ptrdiff_t kBlock = 2048;
  const std::ptrdiff_t blocks = (n + kBlock - 1) / kBlock;
  if (blocks <= 1) {
    T s = zero;
    for (std::ptrdiff_t i = 0; i < n; ++i) s += term(i);
    return s;
  }
  std::vector<T> partial(static_cast<std::size_t>(blocks), zero);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks; ++b) {
    T s = zero;
    const std::ptrdiff_t end = std::min(n, (b + 1) * kBlock);
    for (std::ptrdiff_t i = b * kBlock; i < end; ++i) s += term(i);
    partial[static_cast<std::size_t>(b)] = s;
  }
  T s = zero;
  for (const T& p : partial) s += p;
  return s;
}

}  // namespace fedem
