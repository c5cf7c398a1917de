#pragma once
/// Member section forces and displacement profiles of a geogrid mesh (paper §3.2, Figures 6-7).
///
/// A section is the plane s = (X − point)·axis = 0 through `point` with unit normal `axis`
/// (global frame, the pull direction: the grid's local x for a generated grid). X are reference
/// (undeformed) coordinates. The element forces and stresses are those of the model's kinematics
/// (small strain, or corotational: then P is the global component along `axis` of the force in
/// the rotated member, P cos θ for a member rotated by θ out of the section's normal).
///
/// The tensile force of longitudinal member j at a section, P = ∫_A σ_nn dA over the member's
/// cross-section (n = axis, tension positive), is computed in one of two ways:
///
///  kNodalForces  the section must lie on a plane of nodes of the member (the generator puts one
///                at every element boundary). P = Σ n·f_a over the nodes a on the plane, with
///                f = Σ_e K_e u_e summed over the member's elements behind the plane (s < 0):
///                the force the rest of the grid exerts on the part behind the cut. It is the
///                consistent (virtual-work) resultant of the stresses, and equals the external
///                load on the part behind the cut exactly, so at equilibrium the members' forces
///                sum to the clamp reaction. If no element of the member lies behind the plane
///                (the plane is the back face of a junction), the elements ahead are used with the
///                opposite sign.
///  kGaussStress  for every element of the member the plane cuts, the mean of σ_nn over the
///                element from its 2×2×2 Gauss-point stresses (∫ σ_nn dV / V_e) times its
///                cross-section area V_e / ℓ_e (ℓ_e = the element's extent along n). Exact for a
///                prismatic brick in uniform tension; for stress varying along the member it gives
///                the value at the element's mid-length. A plane on a node plane uses the
///                elements ahead of it (behind it at the far end).
///
/// Displacements u are node-major (dof 3n + c), as in RelaxationSolver::displacements().
#include <Eigen/Core>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/fe/corotation.hpp"
#include "fedem/fe/elastic_material.hpp"
#include "fedem/fe/hex8_element.hpp"
#include "fedem/fe/mesh.hpp"

namespace fedem::fe {

enum class SectionForceMethod {
  kNodalForces,  ///< internal nodal forces of the elements behind a node plane (exact equilibrium)
  kGaussStress,  ///< Gauss-point σ_nn averaged over each cut element × its cross-section area
};

/// The plane of a section (reference coordinates, global frame).
struct SectionPlane {
  Vec3 point = Vec3::Zero();  ///< a point of the plane [m]
  Vec3 axis = Vec3::UnitX();  ///< unit normal, the direction tension is measured along
};

/// The model a section force is evaluated on: mesh, material and element formulation.
struct SectionModel {
  const Mesh& mesh;
  const ElasticMaterial& material;
  Hex8Formulation formulation = Hex8Formulation::kStandard;
  Kinematics kinematics = Kinematics::kSmallStrain;
};

/// Tensile force P [N] of longitudinal member `member` (MemberTag::kLongitudinal elements with
/// that member_index) at the section. Throws InputError if the member has no element at the
/// section (or, for kNodalForces, no node on the plane), or if u has the wrong size.
double member_section_force(const SectionModel& model, const Eigen::VectorXd& u, int member,
                            const SectionPlane& section, SectionForceMethod method = SectionForceMethod::kNodalForces);

/// Number of longitudinal members of the mesh: 1 + the largest member_index of a longitudinal
/// element (0 if there is none).
int longitudinal_member_count(const Mesh& mesh);

/// Mean tensile force [N] over all longitudinal members at the section: the P_xx of Figure 7.
double mean_longitudinal_section_force(const SectionModel& model, const Eigen::VectorXd& u,
                                       const SectionPlane& section,
                                       SectionForceMethod method = SectionForceMethod::kNodalForces);

/// One station of a displacement profile.
struct ProfileStation {
  double s = 0.0;                     ///< (X − point)·axis [m], mean over the station's nodes
  Vec3 displacement = Vec3::Zero();   ///< mean displacement of the station's nodes [m]
  int node_count = 0;
};

/// Displacement profile along `axis` (Figure 6): the `nodes` (e.g. the generator's node set
/// "longitudinal_<j>", or every node of the grid) are sorted by s = (X − point)·axis and grouped
/// into stations of nodes whose s differ from the station's first by at most `tolerance` [m];
/// each station reports its mean s and mean displacement. Stations are in ascending s.
std::vector<ProfileStation> displacement_profile_along(const Mesh& mesh, const Eigen::VectorXd& u,
                                                       const std::vector<Index>& nodes, const SectionPlane& line,
                                                       double tolerance);

}  // namespace fedem::fe
