#pragma once
/// Split of the soil force on a geogrid into friction and transverse-member bearing (paper
/// Eq. 13: F_p = F_f + F_bt), and the contact force per member.
///
/// For every sphere-facet contact the force on the grid is −F (F the force on the sphere). Its
/// component along the pull direction d (unit) is summed:
///  - F_bt: the normal part −F_N n of contacts on quad faces of transverse members whose outward
///    normal is ±d (|n_face · d| ≥ alignment; the faces that bear against the soil as the grid
///    moves along d);
///  - F_f: everything else: the tangential part on every face and the normal part on all other
///    faces.
/// F_f + F_bt is the d-component of the total soil force on the grid, which at equilibrium
/// equals minus the clamp reaction's d-component.
#include <span>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/coupling/facet_contacts.hpp"
#include "fedem/coupling/facet_set.hpp"

namespace fedem::coupling {

/// Total contact force on one member [N], global frame.
struct MemberForce {
  fe::MemberTag tag = fe::MemberTag::kNone;
  int index = -1;  ///< the member's index (Mesh::member_index)
  Vec3 force = Vec3::Zero();
  Index contacts = 0;
};

struct ResistanceSplit {
  double friction = 0.0;             ///< F_f [N], along d
  double bearing = 0.0;              ///< F_bt [N], along d
  Vec3 total = Vec3::Zero();         ///< Σ −F over all contacts [N] (so total·d = F_f + F_bt)
  std::vector<MemberForce> members;  ///< sorted by (tag, index)
};

/// The split of Eq. 13 for the given contacts. `pull_direction` is normalised; `alignment` in
/// (0, 1] is the |cos| above which a face counts as facing the pull direction. Throws InputError
/// on a zero direction or an alignment outside (0, 1].
ResistanceSplit split_resistance(const FacetSet& facets, std::span<const FacetContactRecord> contacts,
                                 const Vec3& pull_direction = Vec3::UnitX(), double alignment = 0.9);

}  // namespace fedem::coupling
