#pragma once
/// Closest point of a triangle to a point (the sphere centre): the narrow-phase primitive of
/// the sphere-facet contact (DESIGN §1.4). Returns the point, its barycentric coordinates and
/// the feature (Voronoi region) it lies in.
///
/// Triangle (v0, v1, v2); edge k joins v_k and v_{k+1 mod 3}:
///
///              v2
///             /  \            edge 0: v0 -> v1
///     edge 2 /    \ edge 1    edge 1: v1 -> v2
///           /      \          edge 2: v2 -> v0
///         v0 ------ v1
///            edge 0
///
/// For a facet of a split quad (FacetSet), v0 v1 is the quad's outer edge and v2 its centre
/// node, so edge 0 is shared with the neighbouring quad and edges 1, 2 are internal diagonals.
///
/// Robustness: the vertex and edge tests are sign tests on dot products, so a point exactly on
/// a vertex is classified as that vertex, and (for inputs whose products are exact, e.g. small
/// integers) a point exactly on an edge as that edge. A degenerate triangle (repeated vertices,
/// collinear, or a sliver whose area is below ~1e-12 of its edge lengths squared) is treated as
/// the union of its three edges, so no division by a vanishing area ever happens.
#include <algorithm>
#include <array>

#include "fedem/core/types.hpp"

namespace fedem::coupling {

/// Feature of a triangle that holds the closest point.
enum class TriangleRegion : int {
  kFace = 0,     ///< interior: all barycentric coordinates > 0 (non-degenerate triangle)
  kEdge0 = 1,    ///< open edge v0 v1
  kEdge1 = 2,    ///< open edge v1 v2
  kEdge2 = 3,    ///< open edge v2 v0
  kVertex0 = 4,
  kVertex1 = 5,
  kVertex2 = 6,
};

inline constexpr TriangleRegion edge_region(int k) { return static_cast<TriangleRegion>(1 + k); }
inline constexpr TriangleRegion vertex_region(int k) { return static_cast<TriangleRegion>(4 + k); }
inline constexpr bool is_edge(TriangleRegion r) { return r >= TriangleRegion::kEdge0 && r <= TriangleRegion::kEdge2; }
inline constexpr bool is_vertex(TriangleRegion r) { return r >= TriangleRegion::kVertex0; }

struct TriangleClosestPoint {
  Vec3 point;          ///< closest point on the triangle [m], global frame
  Vec3 barycentric;    ///< (u, v, w) ≥ 0, u + v + w = 1, point = u v0 + v v1 + w v2
  TriangleRegion region;
};

namespace detail {

/// Closest point of segment a + t (b − a), t ∈ [0, 1]; a zero-length segment returns a.
inline double segment_parameter(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  if (dd == 0.0) return 0.0;  // repeated vertex: the segment is the point a
  return std::clamp((p - a).dot(d) / dd, 0.0, 1.0);
}

/// Degenerate triangle: the closest point over its three edges (first minimum wins ties).
inline TriangleClosestPoint closest_point_on_edges(const Vec3& p, const std::array<Vec3, 3>& v) {
  TriangleClosestPoint best{v[0], Vec3(1.0, 0.0, 0.0), TriangleRegion::kVertex0};
  double best_d2 = (p - v[0]).squaredNorm();
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3;
    const double t = segment_parameter(p, v[static_cast<std::size_t>(k)], v[static_cast<std::size_t>(k1)]);
    const Vec3 q = v[static_cast<std::size_t>(k)] + t * (v[static_cast<std::size_t>(k1)] - v[static_cast<std::size_t>(k)]);
    const double d2 = (p - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      Vec3 bc = Vec3::Zero();
      bc[k] = 1.0 - t;
      bc[k1] = t;
      const TriangleRegion region = t == 0.0 ? vertex_region(k) : t == 1.0 ? vertex_region(k1) : edge_region(k);
      best = {q, bc, region};
    }
  }
  return best;
}

}  // namespace detail

/// Closest point of triangle (v0, v1, v2) to p, with its barycentric coordinates and region.
/// Region tests follow the Voronoi regions of the vertices, then the edges, then the face.
inline TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& v0, const Vec3& v1, const Vec3& v2) {
  const Vec3 ab = v1 - v0;
  const Vec3 ac = v2 - v0;
  const Vec3 bc = v2 - v1;
  // Degenerate when |ab × ac|² ≤ ε² · (longest edge)⁴: zero area, collinear, repeated vertices.
  const double scale = std::max({ab.squaredNorm(), ac.squaredNorm(), bc.squaredNorm()});
  constexpr double kDegenerate = 1e-24;  // ε = 1e-12 on the area relative to the edge squared
  if (ab.cross(ac).squaredNorm() <= kDegenerate * scale * scale) return detail::closest_point_on_edges(p, {v0, v1, v2});

  // Vertex v0.
  const Vec3 ap = p - v0;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {v0, Vec3(1.0, 0.0, 0.0), TriangleRegion::kVertex0};
  // Vertex v1.
  const Vec3 bp = p - v1;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {v1, Vec3(0.0, 1.0, 0.0), TriangleRegion::kVertex1};
  // Edge 0 (v0 v1): vc = (ab × ac)·(ap × bp) has the sign of the area opposite v2.
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);  // d1 − d3 = |ab|² > 0 here
    return {v0 + t * ab, Vec3(1.0 - t, t, 0.0), TriangleRegion::kEdge0};
  }
  // Vertex v2.
  const Vec3 cp = p - v2;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {v2, Vec3(0.0, 0.0, 1.0), TriangleRegion::kVertex2};
  // Edge 2 (v2 v0).
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);  // d2 − d6 = |ac|² > 0 here; t runs from v0 to v2
    return {v0 + t * ac, Vec3(1.0 - t, 0.0, t), TriangleRegion::kEdge2};
  }
  // Edge 1 (v1 v2).
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));  // sum = |bc|² > 0 here
    return {v1 + t * bc, Vec3(0.0, 1.0 - t, t), TriangleRegion::kEdge1};
  }
  // Face: va, vb, vc > 0 and their sum is |ab × ac|² > 0 (non-degenerate).
  const double inv = 1.0 / (va + vb + vc);
  const double v = vb * inv;
  const double w = vc * inv;
  return {v0 + v * ab + w * ac, Vec3(1.0 - v - w, v, w), TriangleRegion::kFace};
}

}  // namespace fedem::coupling
