#pragma once
/// Interface facets (paper §2.3, DESIGN §1.4): every exterior quadrilateral face of a hex8
/// mesh split into four triangles around a temporary centre node (Eq. 11)
///
///     x0 = ¼ (x_1 + x_2 + x_3 + x_4),
///
/// refreshed from the current nodal positions. Facet k of a quad is the triangle
/// (x_k, x_{k+1 mod 4}, x0), corners in fe::kHex8Faces order, so its right-hand normal points
/// out of the element like the quad's:
///
///     3 ----------- 2
///     | \   f2    / |
///     |   \     /   |        facet id = 4 · quad id + k
///     | f3  x0   f1 |        edge 0 of facet k (x_k x_{k+1}) is the quad's outer edge,
///     |   /     \   |        edges 1, 2 are the internal half-diagonals
///     | /   f0    \ |
///     0 ----------- 1
///
/// Each quad carries its element, local face, member tag and member index, and a surface
/// patch id: quads of the same member (tag and index) that share a node belong to one patch,
/// the connected surface one contact per sphere is formed against (facet_contact_geometry.hpp).
/// Storage is a structure of arrays, per quad and per facet. A mesh without elements builds no
/// facets.
#include <span>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/coupling/quad_face.hpp"
#include "fedem/fe/mesh.hpp"

namespace fedem::coupling {

class FacetSet {
 public:
  /// Facets of the mesh's exterior faces at its reference node positions. The mesh is assumed
  /// valid (fe::Mesh::validate). An empty mesh gives an empty set.
  void build(const fe::Mesh& mesh);

  /// Move the facets to the current nodal positions (global node ids, size ≥ the mesh's node
  /// count): corners, centre nodes (Eq. 11), normals and bounding boxes. Allocates nothing.
  void refresh(const std::vector<Vec3>& node_positions);
  /// The same for the listed quads only (ids < quad_count(), any order): their four facets,
  /// centre node, normals and boxes; the other quads keep their geometry. Bitwise the same
  /// result for a quad as refresh(). Allocates nothing.
  void refresh_quads(const std::vector<Vec3>& node_positions, std::span<const Index> quads);

  [[nodiscard]] bool empty() const { return quad_nodes_.empty(); }
  [[nodiscard]] Index quad_count() const { return static_cast<Index>(quad_nodes_.size()); }
  [[nodiscard]] Index facet_count() const { return 4 * quad_count(); }
  [[nodiscard]] Index patch_count() const { return patch_count_; }

  // ---- Per quad (exterior face of the mesh) -----------------------------------------------
  [[nodiscard]] const fe::QuadFace& quad_nodes(Index q) const { return quad_nodes_[at(q)]; }
  [[nodiscard]] Index quad_element(Index q) const { return quad_element_[at(q)]; }
  [[nodiscard]] int quad_local_face(Index q) const { return quad_local_face_[at(q)]; }
  [[nodiscard]] fe::MemberTag quad_member(Index q) const { return quad_member_[at(q)]; }
  [[nodiscard]] int quad_member_index(Index q) const { return quad_member_index_[at(q)]; }
  [[nodiscard]] Index quad_patch(Index q) const { return quad_patch_[at(q)]; }
  /// Centre node x0 of Eq. 11 [m].
  [[nodiscard]] const Vec3& quad_centre(Index q) const { return centre_[at(q)]; }
  /// Current corner positions in kHex8Faces order [m].
  [[nodiscard]] QuadCorners quad_corners(Index q) const {
    const std::size_t f = 4 * at(q);
    return {v0_[f], v0_[f + 1], v0_[f + 2], v0_[f + 3]};
  }

  // ---- Per facet -------------------------------------------------------------------------
  [[nodiscard]] static Index facet_quad(Index f) { return f / 4; }
  /// k: the facet is the triangle (x_k, x_{k+1}, x0) of its quad.
  [[nodiscard]] static int facet_corner(Index f) { return static_cast<int>(f % 4); }
  [[nodiscard]] Index facet_element(Index f) const { return quad_element(facet_quad(f)); }
  [[nodiscard]] int facet_local_face(Index f) const { return quad_local_face(facet_quad(f)); }
  [[nodiscard]] fe::MemberTag facet_member(Index f) const { return quad_member(facet_quad(f)); }
  [[nodiscard]] int facet_member_index(Index f) const { return quad_member_index(facet_quad(f)); }
  [[nodiscard]] Index facet_patch(Index f) const { return facet_patch_[at(f)]; }
  /// Triangle corners: vertex(f, 0) = x_k, vertex(f, 1) = x_{k+1}, vertex(f, 2) = x0 [m].
  [[nodiscard]] const Vec3& vertex(Index f, int j) const {
    return j == 0 ? v0_[at(f)] : j == 1 ? v1_[at(f)] : centre_[at(facet_quad(f))];
  }
  /// Unit outward normal (the quad's diagonal normal for a zero-area facet; zero if the whole
  /// quad has collapsed).
  [[nodiscard]] const Vec3& normal(Index f) const { return normal_[at(f)]; }
  [[nodiscard]] const Vec3& box_min(Index f) const { return box_min_[at(f)]; }
  [[nodiscard]] const Vec3& box_max(Index f) const { return box_max_[at(f)]; }

  /// Per-facet arrays, for kernels that loop over all facets.
  [[nodiscard]] const std::vector<Vec3>& normals() const { return normal_; }
  [[nodiscard]] const std::vector<Vec3>& box_mins() const { return box_min_; }
  [[nodiscard]] const std::vector<Vec3>& box_maxs() const { return box_max_; }
  [[nodiscard]] const std::vector<Index>& facet_patches() const { return facet_patch_; }

 private:
  static std::size_t at(Index i) { return static_cast<std::size_t>(i); }
  void check_positions(const std::vector<Vec3>& node_positions) const;
  void refresh_quad(std::size_t q, const std::vector<Vec3>& node_positions);

  Index node_count_ = 0;
  Index patch_count_ = 0;
  // Per quad.
  std::vector<fe::QuadFace> quad_nodes_;
  std::vector<Index> quad_element_;
  std::vector<int> quad_local_face_;
  std::vector<fe::MemberTag> quad_member_;
  std::vector<int> quad_member_index_;
  std::vector<Index> quad_patch_;
  std::vector<Vec3> centre_;
  // Per facet.
  std::vector<Index> facet_patch_;
  std::vector<Vec3> v0_, v1_;  // x_k, x_{k+1}
  std::vector<Vec3> normal_;
  std::vector<Vec3> box_min_, box_max_;
};

}  // namespace fedem::coupling
