#include "fedem/coupling/facet_set.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

#include "fedem/core/error.hpp"

namespace fedem::coupling {
namespace {

/// Union-find with path halving; the representative of a set is its smallest member.
Index find_root(std::vector<Index>& parent, Index i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    auto& p = parent[static_cast<std::size_t>(i)];
    p = parent[static_cast<std::size_t>(p)];
    i = p;
  }
  return i;
}

void unite(std::vector<Index>& parent, Index a, Index b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a < b) std::swap(a, b);
  parent[static_cast<std::size_t>(a)] = b;
}

}  // namespace

void FacetSet::build(const fe::Mesh& mesh) {
  *this = FacetSet{};
  if (mesh.elements.empty()) return;
  node_count_ = mesh.node_count();
  const std::vector<fe::ExteriorFace> faces = fe::exterior_faces(mesh);
  const std::size_t nq = faces.size();
  quad_nodes_.resize(nq);
  quad_element_.resize(nq);
  quad_local_face_.resize(nq);
  quad_member_.resize(nq);
  quad_member_index_.resize(nq);
  for (std::size_t q = 0; q < nq; ++q) {
    const auto e = static_cast<std::size_t>(faces[q].element);
    quad_nodes_[q] = faces[q].nodes;
    quad_element_[q] = faces[q].element;
    quad_local_face_[q] = faces[q].local_face;
    quad_member_[q] = mesh.member.empty() ? fe::MemberTag::kNone : mesh.member[e];
    quad_member_index_[q] = mesh.member_index.empty() ? -1 : mesh.member_index[e];
  }

  // Surface patches: quads of the same member that share a node are connected.
  std::vector<Index> parent(nq);
  std::iota(parent.begin(), parent.end(), Index{0});
  // Member ordinal of each quad, then one chain per (node, member): each quad is linked to the
  // previous quad of its member seen at each of its nodes.
  std::vector<std::pair<fe::MemberTag, int>> distinct;
  for (std::size_t q = 0; q < nq; ++q) distinct.emplace_back(quad_member_[q], quad_member_index_[q]);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  const auto member_count = static_cast<std::int64_t>(distinct.size());
  std::unordered_map<std::int64_t, Index> last_quad;
  last_quad.reserve(4 * nq);
  for (std::size_t q = 0; q < nq; ++q) {
    const auto ordinal = static_cast<std::int64_t>(
        std::lower_bound(distinct.begin(), distinct.end(), std::make_pair(quad_member_[q], quad_member_index_[q])) -
        distinct.begin());
    for (Index n : quad_nodes_[q]) {
      const auto [it, inserted] = last_quad.try_emplace(static_cast<std::int64_t>(n) * member_count + ordinal,
                                                        static_cast<Index>(q));
      if (!inserted) {
        unite(parent, it->second, static_cast<Index>(q));
        it->second = static_cast<Index>(q);
      }
    }
  }
  // Number patches in order of their first quad (deterministic for a given mesh).
  quad_patch_.assign(nq, -1);
  std::vector<Index> patch_of_root(nq, -1);
  for (std::size_t q = 0; q < nq; ++q) {
    const auto root = static_cast<std::size_t>(find_root(parent, static_cast<Index>(q)));
    if (patch_of_root[root] < 0) patch_of_root[root] = patch_count_++;
    quad_patch_[q] = patch_of_root[root];
  }

  const std::size_t nf = 4 * nq;
  centre_.resize(nq);
  facet_patch_.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) facet_patch_[f] = quad_patch_[f / 4];
  v0_.resize(nf);
  v1_.resize(nf);
  normal_.resize(nf);
  box_min_.resize(nf);
  box_max_.resize(nf);
  refresh(mesh.nodes);
}

void FacetSet::check_positions(const std::vector<Vec3>& node_positions) const {
  FEDEM_VERIFY(static_cast<Index>(node_positions.size()) >= node_count_,
               "FacetSet::refresh: " + std::to_string(node_positions.size()) + " node positions for a mesh of " +
                   std::to_string(node_count_) + " nodes");
}

void FacetSet::refresh(const std::vector<Vec3>& node_positions) {
  if (empty()) return;
  check_positions(node_positions);
  for (std::size_t q = 0; q < quad_nodes_.size(); ++q) refresh_quad(q, node_positions);
}

void FacetSet::refresh_quads(const std::vector<Vec3>& node_positions, std::span<const Index> quads) {
  if (empty() || quads.empty()) return;
  check_positions(node_positions);
  for (Index q : quads) refresh_quad(at(q), node_positions);
}

void FacetSet::refresh_quad(std::size_t q, const std::vector<Vec3>& node_positions) {
  const fe::QuadFace& n = quad_nodes_[q];
  const Vec3* x[4] = {&node_positions[static_cast<std::size_t>(n[0])], &node_positions[static_cast<std::size_t>(n[1])],
                      &node_positions[static_cast<std::size_t>(n[2])], &node_positions[static_cast<std::size_t>(n[3])]};
  const Vec3 c = 0.25 * (*x[0] + *x[1] + *x[2] + *x[3]);  // Eq. 11
  centre_[q] = c;
  // Fallback normal of the quad from its diagonals, for a zero-area facet (computed only then).
  auto quad_unit = [&]() -> Vec3 {
    const Vec3 quad_n = (*x[2] - *x[0]).cross(*x[3] - *x[1]);
    const double quad_len = quad_n.norm();
    return quad_len > 0.0 ? Vec3(quad_n / quad_len) : Vec3::Zero();
  };
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t f = 4 * q + k;
    const Vec3& a = *x[k];
    const Vec3& b = *x[(k + 1) % 4];
    v0_[f] = a;
    v1_[f] = b;
    const Vec3 nf = (b - a).cross(c - a);
    const double len = nf.norm();
    normal_[f] = len > 0.0 ? Vec3(nf / len) : quad_unit();
    box_min_[f] = a.cwiseMin(b).cwiseMin(c);
    box_max_[f] = a.cwiseMax(b).cwiseMax(c);
  }
}

}  // namespace fedem::coupling
