#include "fedem/fe/mesh.hpp"

#include <algorithm>
#include <unordered_map>

#include "fedem/core/error.hpp"

namespace fedem::fe {

void Mesh::validate() const {
  const auto ne = elements.size();
  if (!member.empty() && member.size() != ne) throw InputError("mesh: member tags do not match the element count");
  if (!member_index.empty() && member_index.size() != ne)
    throw InputError("mesh: member indices do not match the element count");
  // Corner k of a hex8 and its three neighbours along +ξ, +η, +ζ (or their reverse).
  static constexpr std::array<std::array<int, 4>, 8> kCorner{{{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                                               {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}}};
  for (std::size_t e = 0; e < ne; ++e) {
    for (Index n : elements[e])
      if (n < 0 || n >= node_count())
        throw InputError("mesh: element " + std::to_string(e) + " references node " + std::to_string(n) +
                         " which does not exist");
    for (const auto& c : kCorner) {
      const Vec3& o = nodes[static_cast<std::size_t>(elements[e][static_cast<std::size_t>(c[0])])];
      const Vec3 a = nodes[static_cast<std::size_t>(elements[e][static_cast<std::size_t>(c[1])])] - o;
      const Vec3 b = nodes[static_cast<std::size_t>(elements[e][static_cast<std::size_t>(c[2])])] - o;
      const Vec3 h = nodes[static_cast<std::size_t>(elements[e][static_cast<std::size_t>(c[3])])] - o;
      if (a.cross(b).dot(h) <= 0.0)
        throw InputError("mesh: element " + std::to_string(e) +
                         " is inverted or degenerate (non-positive corner Jacobian); check the node order");
    }
  }
  for (const auto& [name, set] : node_sets)
    for (Index n : set)
      if (n < 0 || n >= node_count()) throw InputError("mesh: node set '" + name + "' references a missing node");
  for (const auto& [name, set] : element_sets)
    for (Index e : set)
      if (e < 0 || e >= element_count())
        throw InputError("mesh: element set '" + name + "' references a missing element");
}

std::vector<ExteriorFace> exterior_faces(const Mesh& mesh) {
  // Key a face by its sorted node ids; a face seen twice is interior.
  struct Key {
    std::array<Index, 4> n;
    bool operator==(const Key& o) const { return n == o.n; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::size_t h = 1469598103934665603ULL;
      for (Index v : k.n) h = (h ^ static_cast<std::size_t>(v)) * 1099511628211ULL;
      return h;
    }
  };
  std::unordered_map<Key, int, Hash> count;
  count.reserve(mesh.elements.size() * 6);
  auto key_of = [&](Index e, int f) {
    Key k;
    for (int i = 0; i < 4; ++i)
      k.n[static_cast<std::size_t>(i)] = mesh.elements[static_cast<std::size_t>(e)][static_cast<std::size_t>(kHex8Faces[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)])];
    std::sort(k.n.begin(), k.n.end());
    return k;
  };
  for (Index e = 0; e < mesh.element_count(); ++e)
    for (int f = 0; f < 6; ++f) ++count[key_of(e, f)];
  std::vector<ExteriorFace> out;
  for (Index e = 0; e < mesh.element_count(); ++e)
    for (int f = 0; f < 6; ++f)
      if (count[key_of(e, f)] == 1) {
        ExteriorFace face{e, f, {}};
        for (int i = 0; i < 4; ++i)
          face.nodes[static_cast<std::size_t>(i)] = mesh.elements[static_cast<std::size_t>(e)][static_cast<std::size_t>(kHex8Faces[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)])];
        out.push_back(face);
      }
  return out;
}

void append_mesh(Mesh& into, const Mesh& part, const std::string& prefix) {
  const Index node_base = into.node_count(), element_base = into.element_count();
  into.nodes.insert(into.nodes.end(), part.nodes.begin(), part.nodes.end());
  for (Hex8 e : part.elements) {
    for (Index& n : e) n += node_base;
    into.elements.push_back(e);
  }
  // A mesh without member tags gets kNone for all its elements before the new ones are added.
  into.member.resize(static_cast<std::size_t>(element_base), MemberTag::kNone);
  into.member_index.resize(static_cast<std::size_t>(element_base), -1);
  for (Index e = 0; e < part.element_count(); ++e) {
    const auto k = static_cast<std::size_t>(e);
    into.member.push_back(k < part.member.size() ? part.member[k] : MemberTag::kNone);
    into.member_index.push_back(k < part.member_index.size() ? part.member_index[k] : -1);
  }
  for (const auto& [name, nodes] : part.node_sets) {
    std::vector<Index>& set = into.node_sets[prefix + name];
    for (Index n : nodes) set.push_back(n + node_base);
  }
  for (const auto& [name, elements] : part.element_sets) {
    std::vector<Index>& set = into.element_sets[prefix + name];
    for (Index e : elements) set.push_back(e + element_base);
  }
  std::string whole = prefix;
  if (!whole.empty() && whole.back() == '.') whole.pop_back();
  std::vector<Index>& all = into.element_sets[whole];
  for (Index e = 0; e < part.element_count(); ++e) all.push_back(e + element_base);
}

}  // namespace fedem::fe
