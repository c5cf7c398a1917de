#include "fedem/scene/box_walls.hpp"

#include "fedem/core/error.hpp"

namespace fedem::scene {

std::vector<WallSpec> box_walls(const Vec3& lo, const Vec3& hi) {
  FEDEM_VERIFY((hi.array() > lo.array()).all(), "box_walls: hi must exceed lo in every component");
  const Vec3 size = hi - lo;
  const char* names[3][2] = {{"x_min", "x_max"}, {"y_min", "y_max"}, {"z_min", "z_max"}};
  std::vector<WallSpec> walls;
  for (int axis = 0; axis < 3; ++axis) {
    const double area = size[(axis + 1) % 3] * size[(axis + 2) % 3];  // [m²]
    for (int side = 0; side < 2; ++side) {
      de::Wall w;
      w.name = names[axis][side];
      w.normal = Vec3::Zero();
      w.normal[axis] = side == 0 ? 1.0 : -1.0;
      w.point = side == 0 ? lo : hi;
      w.area = area;
      walls.push_back({w});
    }
  }
  return walls;
}

}  // namespace fedem::scene
