#pragma once
/// Small structured hex8 meshes for the coupling tests.
#include <array>
#include <functional>

#include "fedem/fe/mesh.hpp"

namespace fedem::coupling::test {

/// nx × ny × nz bricks filling [o, o + size], node (i, j, k) at index i + (nx+1)(j + (ny+1) k),
/// elements in x-fastest order, nodes in the order of fe/mesh.hpp. Every element is given
/// `tag` and `index`.
inline fe::Mesh box_mesh(int nx, int ny, int nz, const Vec3& o, const Vec3& size,
                         fe::MemberTag tag = fe::MemberTag::kNone, int index = -1) {
  fe::Mesh m;
  auto id = [&](int i, int j, int k) { return static_cast<Index>(i + (nx + 1) * (j + (ny + 1) * k)); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.nodes.push_back(o + Vec3(size.x() * i / nx, size.y() * j / ny, size.z() * k / nz));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        m.elements.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                              id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
        m.member.push_back(tag);
        m.member_index.push_back(index);
      }
  return m;
}

/// Append mesh b to mesh a (node ids of b shifted), optionally merging nodes of b that coincide
/// with nodes of a (so the two share a conforming interface).
inline void append_mesh(fe::Mesh& a, const fe::Mesh& b, bool merge_coincident) {
  std::vector<Index> map(b.nodes.size());
  for (std::size_t n = 0; n < b.nodes.size(); ++n) {
    Index found = -1;
    if (merge_coincident)
      for (std::size_t m = 0; m < a.nodes.size() && found < 0; ++m)
        if ((a.nodes[m] - b.nodes[n]).norm() < 1e-12) found = static_cast<Index>(m);
    if (found < 0) {
      found = static_cast<Index>(a.nodes.size());
      a.nodes.push_back(b.nodes[n]);
    }
    map[n] = found;
  }
  for (std::size_t e = 0; e < b.elements.size(); ++e) {
    fe::Hex8 h;
    for (std::size_t i = 0; i < 8; ++i) h[i] = map[static_cast<std::size_t>(b.elements[e][i])];
    a.elements.push_back(h);
    a.member.push_back(b.member[e]);
    a.member_index.push_back(b.member_index[e]);
  }
}

}  // namespace fedem::coupling::test
