#pragma once
/// The six walls of a rectangular box (`box:` of a case), in the order x_min, x_max, y_min,
/// y_max, z_min, z_max: each a fixed plane through a face with its unit normal into the box and
/// the face's area (what a servo wall's stress acts on). Material and control are left to the
/// caller (the scene gives them materials.wall; stages set controls).
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/scene/case_description.hpp"

namespace fedem::scene {

/// Index of a box wall in box_walls' order: axis 0, 1, 2 (x, y, z), side 0 (min) or 1 (max).
constexpr int box_wall_index(int axis, int side) { return 2 * axis + side; }

/// Requires hi > lo in every component (the caller reports bad input).
std::vector<WallSpec> box_walls(const Vec3& lo, const Vec3& hi);

}  // namespace fedem::scene
