#pragma once
/// Fixed-width packs of doubles (GCC/Clang vector extensions) for kernels that run W
/// independent items side by side: each lane does exactly the IEEE operations the scalar code
/// does, in the same order, so a lane's result is bitwise the scalar one. (No FMA is formed:
/// the portable build has none, and packs only use +, −, ×, ÷, √, compares and selects.)
/// Branches of the scalar code become selects: both sides are computed, the lane keeps the one
/// its condition picks.
#include <cmath>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// Packs are passed only to always-inlined functions, so no pack crosses a call boundary and
// GCC's note that 32-byte packs change the calling convention without AVX does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fedem::lanes {

template <int W>
struct Pack {
  typedef double D __attribute__((vector_size(8 * W)));        // W doubles
  typedef std::int64_t M __attribute__((vector_size(8 * W)));  // W masks (all bits set = true)
};

/// √x per lane (correctly rounded, as std::sqrt).
template <class D>
[[gnu::always_inline]] inline D sqrt(const D& x) {
#if defined(__SSE2__)
  if constexpr (sizeof(D) == 16) {
    return reinterpret_cast<D>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x)));
  } else if constexpr (sizeof(D) == 32) {
    // Four lanes: only inside functions compiled for AVX (target attribute or -mavx).
    D r;
    asm("vsqrtpd %1, %0" : "=x"(r) : "x"(x));
    return r;
  } else if constexpr (sizeof(D) == 64) {
    // Eight lanes: only inside functions compiled for AVX-512F (target attribute).
    D r;
    asm("vsqrtpd %1, %0" : "=v"(r) : "v"(x));
    return r;
  } else if constexpr (sizeof(D) % 16 == 0) {
    D r{};
    for (unsigned h = 0; h < sizeof(D) / 16; ++h) {
      const __m128d v = _mm_set_pd(x[2 * h + 1], x[2 * h]);
      const __m128d s = _mm_sqrt_pd(v);
      r[2 * h] = _mm_cvtsd_f64(s);
      r[2 * h + 1] = _mm_cvtsd_f64(_mm_unpackhi_pd(s, s));
    }
    return r;
  } else
#endif
  {
    D r{};
    for (unsigned l = 0; l < sizeof(D) / sizeof(double); ++l) r[l] = std::sqrt(x[l]);
    return r;
  }
}

/// |x| per lane (clears the sign bit, as std::abs).
template <class D>
[[gnu::always_inline]] inline D abs(const D& x) {
  using M = decltype(x < x);
  return reinterpret_cast<D>(reinterpret_cast<M>(x) & (M{} + INT64_MAX));
}

/// Lane-wise `cond ? a : b` (cond from a comparison of packs).
template <class M, class D>
[[gnu::always_inline]] inline D select(const M& cond, const D& a, const D& b) {
  return reinterpret_cast<D>((reinterpret_cast<M>(a) & cond) | (reinterpret_cast<M>(b) & ~cond));
}

/// Whether any lane of a mask is set.
template <class M>
[[gnu::always_inline]] inline bool any(const M& m) {
  auto r = m[0];
  for (unsigned l = 1; l < sizeof(M) / sizeof(r); ++l) r |= m[l];
  return r != 0;
}

/// A 3-vector of packs: lane l holds one item's vector.
template <class D>
struct V3 {
  D x, y, z;
};

template <class D>
[[gnu::always_inline]] inline V3<D> operator+(const V3<D>& a, const V3<D>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class D>
[[gnu::always_inline]] inline V3<D> operator-(const V3<D>& a, const V3<D>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class D>
[[gnu::always_inline]] inline V3<D> operator-(const V3<D>& a) { return {-a.x, -a.y, -a.z}; }
/// s × a (scalar pack first, as Eigen's `s * v`).
template <class D>
[[gnu::always_inline]] inline V3<D> operator*(const D& s, const V3<D>& a) { return {s * a.x, s * a.y, s * a.z}; }
/// a / s per component.
template <class D>
[[gnu::always_inline]] inline V3<D> operator/(const V3<D>& a, const D& s) { return {a.x / s, a.y / s, a.z / s}; }
/// a · b summed as Eigen sums a 3-vector: (a_x b_x + a_y b_y) + a_z b_z.
template <class D>
[[gnu::always_inline]] inline D dot(const V3<D>& a, const V3<D>& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
template <class D>
[[gnu::always_inline]] inline D squared_norm(const V3<D>& a) { return (a.x * a.x + a.y * a.y) + a.z * a.z; }
template <class D>
[[gnu::always_inline]] inline V3<D> cross(const V3<D>& a, const V3<D>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class M, class D>
[[gnu::always_inline]] inline V3<D> select(const M& cond, const V3<D>& a, const V3<D>& b) {
  return {select(cond, a.x, b.x), select(cond, a.y, b.y), select(cond, a.z, b.z)};
}

}  // namespace fedem::lanes

#pragma GCC diagnostic pop
