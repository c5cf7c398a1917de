#include "fedem/coupling/resistance_split.hpp"

#include <map>
#include <utility>

#include "fedem/core/error.hpp"

namespace fedem::coupling {

ResistanceSplit split_resistance(const FacetSet& facets, std::span<const FacetContactRecord> contacts,
                                 const Vec3& pull_direction, double alignment) {
  if (!(pull_direction.norm() > 0.0)) throw InputError("split_resistance: pull_direction must be non-zero");
  if (!(alignment > 0.0 && alignment <= 1.0)) throw InputError("split_resistance: alignment must be in (0, 1]");
  const Vec3 d = pull_direction.normalized();
  ResistanceSplit out;
  std::map<std::pair<int, int>, MemberForce> members;
  for (const FacetContactRecord& c : contacts) {
    const Vec3 on_grid = -c.force;
    out.total += on_grid;
    // The quad's normal: its first facet's (all four share the quad's orientation).
    const Vec3& face_normal = facets.normal(4 * c.quad);
    const fe::MemberTag tag = facets.quad_member(c.quad);
    const bool bearing_face = tag == fe::MemberTag::kTransverse && std::abs(face_normal.dot(d)) >= alignment;
    const double along = on_grid.dot(d);
    if (bearing_face) {
      const double normal_part = -c.normal_force * c.normal.dot(d);  // −F_N n along d
      out.bearing += normal_part;
      out.friction += along - normal_part;
    } else {
      out.friction += along;
    }
    MemberForce& m = members[{static_cast<int>(tag), facets.quad_member_index(c.quad)}];
    m.tag = tag;
    m.index = facets.quad_member_index(c.quad);
    m.force += on_grid;
    ++m.contacts;
  }
  for (const auto& [key, m] : members) out.members.push_back(m);
  return out;
}

}  // namespace fedem::coupling
