#pragma once
/// Narrow phase of one sphere against the FE surface: from the candidate facets near a
/// sphere, the contacts it makes, one per surface patch it touches (DESIGN §1.4, issue 4).
///
/// ## What a contact is
/// A patch (FacetSet) is the connected exterior surface of one member. Against one patch a
/// sphere makes at most ONE contact, at the point of the patch closest to its centre x:
///
///     p = argmin over the patch's candidate facets of |x − closest_point(facet)|,
///     d = |x − p|,   n = (x − p) / d,   Δ_N = r − d.
///
/// The distance to a surface is continuous, and on a convex surface (a member's box, smooth
/// or creased at edges and vertices) its closest point is unique and moves continuously, so
/// Δ_N and n are continuous as the sphere slides from facet to facet: over a shared edge or
/// vertex, and across the internal diagonals of a split quad, where the two facets give the
/// same p. The face normal is never used for the direction, only to tell the side (below).
///
/// Where a patch is concave (a bent member's inner side, the valley of a warped quad's
/// diagonal) the closest point jumps across the valley's bisector: Δ_N stays continuous, n
/// turns by at most the valley's crease angle, and a sphere pressed into such a valley still
/// gets one contact (the force is not doubled).
///
/// A sphere touching two patches (two members: a junction, the corner where a rib meets a bar)
/// gets one contact with each, so each member receives its own force (Eq. 13) and a sphere in a
/// concave corner between members is pushed out of both faces. Where two members' surfaces
/// continue into each other (a rib's top running flush into a junction's top), the contact of a
/// patch is dropped when its closest point lies on the surface of another touched patch that is
/// closer to the centre (a smaller r − Δ_N; the lower patch id on a tie): that closest point is
/// then not a local minimum of the distance over the whole surface, so without the rule the
/// sphere would feel a second, spurious contact at the seam. Exactly one of the two survives on
/// the seam itself, with the same p, Δ_N and n as the other would have had. When the sphere
/// crosses a seam, the new patch's contact names the old one (FacetContact::inherits_from) so the
/// caller hands the tangential history over; within a patch the contact, and its history, simply
/// continue from facet to facet.
///
/// ## Side history (no slipping through a thin member)
/// Each contact returns its normal, and the caller hands it back on the next step as the side
/// the sphere is on (PatchSide). Without a stored side, the centre is behind the surface when
/// its closest point lies inside a facet's face and (x − p)·n_facet < 0; a closest point on a
/// facet edge or vertex counts as outside, so that the rim of an open patch (a junction, whose
/// sides are all shared with ribs) never makes a false inside contact. The price: a new contact
/// whose centre is already inside a member and projects exactly onto a facet edge or vertex is
/// taken as outside; once a side is stored the side decides. When the
/// centre is behind, or when the closest direction points against the stored side (the centre
/// has passed through a member thinner than the step's travel), the contact is taken against
/// the facets that face the stored side (n_facet · side > 0), and the sphere is pushed back out
/// the way it came: n = −(x − p)/d, Δ_N = r + d. A new contact (no stored side) needs d < r; a
/// new contact whose centre is already behind the surface is pushed out through the nearest
/// face.
///
/// ## Contact point and Eq. 12
/// p lies on a facet of a quad; its natural coordinates (ξ, η) on the bilinear quad face (from
/// the sub-triangle's estimate, refined by Newton, quad_face.hpp) give the nodal shares
/// F_i = N_i(ξ, η) F of Eq. 12 and the face velocity at p, v_B = Σ N_i v_i.
///
/// ## Stiffness of a sphere-facet contact (Eq. 5)
/// K_N = 2 E_s r_s E_f r_f / (E_s r_s + E_f r_f) with the facet side taking the sphere's own
/// radius, r_f = r_s = r, so K_N = 2 r E_s E_f / (E_s + E_f), and K_N = E r when the particle and
/// interface moduli are equal. This is what fedem's rigid walls do (wall.hpp) and what YADE does
/// for walls (Ig2_Wall_Sphere_ScGeom sets both radii to the sphere's); YADE's facet geometry
/// instead gives the facet a fictitious radius 2r (K_N = 4/3 E r at equal moduli). fedem uses r
/// because a facet is locally a flat wall: a sphere resting on a flat FE surface then has the
/// same stiffness as on a rigid wall of the same modulus, independent of how the surface is
/// meshed or of the facet's size, and the lever of Eqs. 9-10 is r̄ = r.
/// See facet_contact_parameters and facet_contact_kinematics below.
#include <span>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/coupling/closest_point.hpp"
#include "fedem/coupling/facet_set.hpp"
#include "fedem/de/contact_law.hpp"

namespace fedem::coupling {

/// The side of a patch a sphere was on at the previous step: that contact's normal.
struct PatchSide {
  Index patch;
  Vec3 normal;  ///< unit, from the surface to the sphere
};

/// Geometry of one sphere-patch contact (global frame).
struct FacetContact {
  Index patch = -1;           ///< surface patch touched
  Index facet = -1;           ///< facet holding the closest point
  Index quad = -1;            ///< parent quad face (FacetSet quad id) for Eq. 12
  TriangleRegion region = TriangleRegion::kFace;  ///< feature of `facet` holding the point
  Vec3 normal = Vec3::Zero(); ///< unit normal from the facet to the sphere (n of DESIGN)
  double overlap = 0.0;       ///< Δ_N > 0 [m]: r − d, or r + d when pushed back out
  Vec3 facet_point = Vec3::Zero();  ///< closest point p on the facet [m]
  double xi = 0.0, eta = 0.0; ///< natural coordinates of p on the quad face
  bool natural_converged = false;   ///< false: (ξ, η) is the sub-triangle estimate
  bool behind = false;        ///< the centre is behind the surface and is being pushed back
  /// A new contact that replaces, across a seam, the contact the sphere had with this patch id
  /// at the previous step: the caller moves that contact's history (tangential force, rolling
  /// angle) here, so the history follows the sphere from member to member. −1: none.
  Index inherits_from = -1;
};

/// Finds the contacts of one sphere; holds scratch buffers so repeated calls do not allocate
/// once they have grown. One instance per thread.
class SphereFacetNarrowPhase {
 public:
  /// centre, radius: the sphere [m]. candidates: facet ids near it (any order, duplicates
  /// allowed; a list ordered by (patch, facet) without duplicates skips a sort). sides: its
  /// contacts' normals of the previous step, at most one per patch. out: cleared, then one
  /// contact per patch touched (Δ_N > 0), sorted by patch id. Closest points are computed only
  /// for facets whose bounding box could hold a minimum (the result is that of all candidates).
  void find(const FacetSet& facets, const Vec3& centre, double radius, std::span<const Index> candidates,
            std::span<const PatchSide> sides, std::vector<FacetContact>& out);

 private:
  struct Candidate {
    Index patch;
    Index facet;
    Index slot;   // its closest point in evaluated_, −1 while not computed
    double gap2;  // squared distance from the centre to the facet's box [m²]
  };
  struct Evaluated {
    TriangleClosestPoint closest;
    double distance;  // |x − p| [m]
    bool outside;     // (x − p) · n_facet ≥ 0, or p on an edge or vertex
  };
  struct Tentative {          // per contact before the seam rule
    std::size_t begin, end;   // its patch's candidates: candidates_[begin, end)
    std::size_t candidate;    // the candidate holding its closest point
    bool had_side;            // its patch had a stored side
  };
  std::vector<Candidate> candidates_;
  std::vector<Evaluated> evaluated_;
  std::vector<Tentative> tentative_;
  std::vector<Index> dropped_by_;  // per tentative contact: the seam contact that replaces it
};

/// Contact parameters of a sphere-facet contact (Eqs. 5, 6, 9, 10): the facet takes the
/// sphere's radius (see above). e_particle, e_interface [Pa]; r the sphere's radius [m];
/// alpha = K_T/K_N, friction = tan φ, beta_r, eta_r of the interface material.
inline de::ContactParameters facet_contact_parameters(double e_particle, double e_interface, double r, double alpha,
                                                      double friction, double beta_r, double eta_r) {
  return de::make_contact_parameters(e_particle, r, e_interface, r, alpha, friction, beta_r, eta_r);
}

/// The DE law's pair kinematics for a sphere-facet contact. v, omega: the sphere's velocity
/// and spin; facet_velocity: Σ N_i v_i at (ξ, η) (quad_velocity). The facet has no spin of its
/// own. The lever from the centre to the contact is taken to the facet point p (not the
/// mid-overlap point of the sphere-sphere formula), so the force on the sphere and its Eq. 12
/// reaction on the nodes act along one line and the pair conserves angular momentum.
inline de::ContactGeometry facet_contact_kinematics(const FacetContact& c, const Vec3& centre, double radius,
                                                    const Vec3& v, const Vec3& omega, const Vec3& facet_velocity) {
  const Vec3 v_sphere_at_p = v + omega.cross(c.facet_point - centre);
  return {c.normal, c.overlap, v_sphere_at_p - facet_velocity, omega, 0.5 * omega.dot(c.normal), radius};
}

}  // namespace fedem::coupling
