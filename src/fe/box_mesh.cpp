#include "fedem/fe/box_mesh.hpp"

#include <string>

#include "fedem/core/error.hpp"

namespace fedem::fe {

Mesh make_box_mesh(int nx, int ny, int nz, const Vec3& size, const Vec3& origin) {
  if (nx < 1 || ny < 1 || nz < 1)
    throw InputError("box mesh: element counts (" + std::to_string(nx) + ", " + std::to_string(ny) + ", " +
                     std::to_string(nz) + ") must all be >= 1");
  if (!(size.minCoeff() > 0.0)) throw InputError("box mesh: every edge length must be > 0");
  Mesh m;
  const auto id = [&](int i, int j, int k) { return static_cast<Index>(i + (nx + 1) * (j + (ny + 1) * k)); };
  m.nodes.reserve(static_cast<std::size_t>((nx + 1) * (ny + 1) * (nz + 1)));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        m.nodes.push_back(origin + Vec3(size.x() * i / nx, size.y() * j / ny, size.z() * k / nz));
        auto& sets = m.node_sets;
        if (i == 0) sets["x_min"].push_back(id(i, j, k));
        if (i == nx) sets["x_max"].push_back(id(i, j, k));
        if (j == 0) sets["y_min"].push_back(id(i, j, k));
        if (j == ny) sets["y_max"].push_back(id(i, j, k));
        if (k == 0) sets["z_min"].push_back(id(i, j, k));
        if (k == nz) sets["z_max"].push_back(id(i, j, k));
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        m.elements.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                              id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
  m.member.assign(m.elements.size(), MemberTag::kNone);
  m.member_index.assign(m.elements.size(), -1);
  return m;
}

}  // namespace fedem::fe
