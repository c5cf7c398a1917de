#pragma once
/// Hexahedral (hex8) meshes: reference node coordinates, connectivity, member tags, named
/// node and element sets, and the exterior faces the FE-DE coupling turns into facets.
///
/// Node numbering (Gmsh and VTK order), natural coordinates (ξ, η, ζ) ∈ [−1, 1]³:
///
///          7 -------- 6          node  ξ   η   ζ
///         /|         /|           0   −1  −1  −1
///        4 -------- 5 |           1   +1  −1  −1
///        | |        | |           2   +1  +1  −1
///        | 3 -------|-2           3   −1  +1  −1
///        |/         |/            4   −1  −1  +1
///        0 -------- 1             5   +1  −1  +1
///      ζ                          6   +1  +1  +1
///      | η                        7   −1  +1  +1
///      |/
///      +--ξ
///
/// Local faces (kHex8Faces), corners counter-clockwise seen from outside, so the right-hand
/// normal points out of the element:
///   0: ζ = −1 {0,3,2,1}   1: ζ = +1 {4,5,6,7}   2: η = −1 {0,1,5,4}
///   3: ξ = +1 {1,2,6,5}   4: η = +1 {2,3,7,6}   5: ξ = −1 {3,0,4,7}
#include <array>
#include <map>
#include <string>
#include <vector>

#include "fedem/core/types.hpp"

namespace fedem::fe {

using Hex8 = std::array<Index, 8>;
using QuadFace = std::array<Index, 4>;

inline constexpr std::array<std::array<int, 4>, 6> kHex8Faces{{
    {0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};

/// Geogrid member an element belongs to (the pullout split of Eq. 13 needs it). kClamp: the rigid
/// clamp lead ahead of a grid's front end (fedem/fe/geogrid.hpp), held by the clamp, not a member.
enum class MemberTag : int { kNone = 0, kLongitudinal = 1, kTransverse = 2, kJunction = 3, kClamp = 4 };

struct Mesh {
  std::vector<Vec3> nodes;            ///< reference coordinates [m]
  std::vector<Hex8> elements;         ///< connectivity in the order drawn above
  std::vector<MemberTag> member;      ///< per element (kNone when not a geogrid)
  std::vector<int> member_index;      ///< per element: which longitudinal/transverse member (−1 none)
  std::map<std::string, std::vector<Index>> node_sets;     ///< e.g. "clamp", "far_end"
  std::map<std::string, std::vector<Index>> element_sets;  ///< e.g. Gmsh physical groups

  [[nodiscard]] Index node_count() const { return static_cast<Index>(nodes.size()); }
  [[nodiscard]] Index element_count() const { return static_cast<Index>(elements.size()); }
  /// Throws InputError if an element references a missing node, is inverted (negative
  /// Jacobian at a corner), or per-element arrays do not match the element count.
  void validate() const;
};

/// A face of the mesh boundary: the element it belongs to and its local face number.
struct ExteriorFace {
  Index element;
  int local_face;   ///< 0..5, see kHex8Faces
  QuadFace nodes;   ///< global node ids, counter-clockwise seen from outside
};

/// Faces that belong to exactly one element, in element order then local-face order.
std::vector<ExteriorFace> exterior_faces(const Mesh& mesh);

/// Append `part` to `into` as a disconnected piece (several geogrid layers in one mesh): its
/// nodes and elements are renumbered after those of `into`, its node and element sets are
/// named `prefix + name`, and an element set `prefix` (without trailing '.') holds all its
/// elements. Member tags and indices are kept.
void append_mesh(Mesh& into, const Mesh& part, const std::string& prefix);

}  // namespace fedem::fe
