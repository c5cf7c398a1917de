#pragma once
/// Structured hex8 mesh of a rectangular box: bars, plates and cantilevers for tests and
/// benchmarks, and simple structures a case may declare.
#include "fedem/core/types.hpp"
#include "fedem/fe/mesh.hpp"

namespace fedem::fe {

/// Box [origin, origin + size] cut into nx × ny × nz equal bricks [m].
/// Node (i, j, k) has id i + (nx+1) (j + (ny+1) k); elements are numbered the same way.
/// Node sets: "x_min", "x_max", "y_min", "y_max", "z_min", "z_max" (the nodes on each face).
/// Throws InputError for a non-positive count or size.
Mesh make_box_mesh(int nx, int ny, int nz, const Vec3& size, const Vec3& origin = Vec3::Zero());

}  // namespace fedem::fe
