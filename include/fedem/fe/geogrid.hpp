#pragma once
/// Biaxial geogrid generator: longitudinal ribs, transverse ribs and junctions meshed as one
/// conforming hex8 brick mesh (paper §3.1 Figure 3, §4.1 Figure 10).
///
/// Local frame of the grid (before placement):
///   x ∈ [0, length]  along the longitudinal members (the pull direction); x = 0 is the clamp end
///                    (the mesh starts at x = −clamp_length when there is a clamp lead)
///   y ∈ [0, width]   across the grid, along the transverse members
///   z               through the thickness, z = 0 on the mid-plane
///
///   y ^      L = longitudinal member (runs along x), T = transverse member (runs along y),
///     |      J = junction (the plan square where they cross, size junction_length × junction_width)
///     |  ----J-----J-----J----   <- longitudinal member 1
///     |      T     T     T
///     |  ----J-----J-----J----   <- longitudinal member 0
///     +----------------------> x   (clamp at x = 0, far end at x = length)
///
/// Pulling the grid out of the soil moves the clamp towards −x (away from the grid), which puts
/// the longitudinal members in tension.
///
/// Clamp lead (clamp_length > 0): the longitudinal members continue ahead of the front end over
/// x ∈ [−clamp_length, 0], and every node there belongs to the clamp node set, so the lead moves as
/// one rigid body with the clamp (the paper's "non-deformable clamp", §3.1). A pullout grid whose
/// front end lies inside the box uses it to run through the front wall as the specimen does in the
/// experiment: without it the end face approaches the wall as it is pulled and can crush the sand
/// caught between them. Its elements are tagged MemberTag::kClamp (member_index: the longitudinal
/// member they continue) and listed in the element set "clamp_lead", so section forces, member
/// profiles and the "longitudinal" sets see the grid only. The sand's friction on the lead's faces
/// is part of the clamp force (the reaction of the clamp nodes) and of the frictional resistance;
/// the lead is left out of `length`, of the nominal strain and of tensile_stiffness_estimate.
///
/// Members are evenly pitched and centred in their pitch: longitudinal member j sits at
/// y_j = (j + ½) width / n_L and transverse member i at x_i = (i + ½) length / n_T, so the
/// longitudinal members end in stubs at x = 0 and x = length and the transverse members in stubs at
/// y = 0 and y = width, as a specimen cut from a roll.
///
/// Meshing: the plan is cut by every member and junction edge into a tensor grid of cells, each
/// cell is a longitudinal, transverse, junction or empty (aperture) cell; through the thickness the
/// grid is cut at ±t/2 of every member kind present. An element is a tensor cell inside its
/// member's thickness, so every node is shared by all elements around it (conforming) even when the
/// junctions are thicker than the ribs.
///
/// Rib dimensions of the presets (the paper gives none; see docs/geogrid.md): one thickness of
/// 0.76 mm for ribs and junctions (the minimum rib thickness on Tensar's BX1100 data sheet, BX1100
/// being, from memory and unchecked, the North American name of SS-1; the paper's "over 1300 finite elements" and "20,000 interface elements" for the pullout grid
/// match one element through a uniform thickness). The rib width (the same for both rib
/// directions) is then set so that the in-air tensile index test on the preset mesh, with the
/// paper's modulus, gives the product stiffness: b = 4.53 mm for SS-1 (E = 2.8 GPa, 285.6 kN/m at
/// 3 %) and b = 4.38 mm for SS-0 (E = 1.4 GPa, 182 kN/m at 2 %); the analytic estimate
/// E n_L b t / W alone would give 5.03 and 4.66 mm, the difference being the stiffening of the
/// junctions by the transverse ribs on this mesh (tests/verification/fe/tensile_index_test.cpp).
#include "fedem/core/types.hpp"
#include "fedem/fe/mesh.hpp"

namespace fedem::fe {

/// Geometry and meshing of a biaxial geogrid. Lengths in m.
struct GeogridParams {
  double length = 0.5;                  ///< extent along x (longitudinal members) [m]
  double width = 0.3;                   ///< extent along y (transverse members) [m]
  int longitudinal_count = 8;           ///< number of longitudinal members n_L (along x)
  int transverse_count = 19;            ///< number of transverse members n_T (along y)
  double longitudinal_width = 4.53e-3;  ///< plan width (along y) of a longitudinal rib [m]
  double longitudinal_thickness = 0.76e-3;  ///< thickness (along z) of a longitudinal rib [m]
  double transverse_width = 4.53e-3;    ///< plan width (along x) of a transverse rib [m]
  double transverse_thickness = 0.76e-3;    ///< thickness (along z) of a transverse rib [m]
  /// Junction plan size along x and y [m]; each at least the width of the rib crossing that way
  /// (junction_length ≥ transverse_width, junction_width ≥ longitudinal_width). Zero means
  /// "the crossing of the two ribs" (transverse_width, longitudinal_width).
  double junction_length = 0.0;
  double junction_width = 0.0;
  double junction_thickness = 0.76e-3;  ///< thickness (along z) of a junction [m]
  /// Length of the rigid clamp lead ahead of the front end, local x ∈ [−clamp_length, 0] [m];
  /// 0 = none, the clamp holds the end face x = 0 only. See the header comment.
  double clamp_length = 0.0;
  int elements_across = 1;              ///< elements across a rib width (and a junction)
  int elements_along = 4;               ///< elements along a rib segment between two junctions
  int elements_through_thickness = 1;   ///< elements in each slab between thickness levels
  Vec3 origin = Vec3::Zero();           ///< global position of the local point (0, 0, 0) [m]
  /// Rotation from the local grid frame to the global frame: its columns are the global
  /// directions of local x, y, z. Must be orthonormal with determinant +1.
  Mat3 orientation = Mat3::Identity();

  /// Throws InputError naming the parameter when a value is out of range.
  void validate() const;
};

/// Pullout grid of the paper (§3.1, Tensar SS-1): 8 longitudinal × 19 transverse members on
/// 500 × 300 mm, clamp at the front end (x = 0). Rib dimensions: see the header comment.
GeogridParams pullout_ss1_geogrid();

/// Footing grid of the paper (§4.1, Tensar SS-0): 11 longitudinal × 21 transverse members on
/// 760 × 300 mm. Rib dimensions: see the header comment.
GeogridParams footing_ss0_geogrid();

/// Local x of the centre line of transverse member i (0 ≤ i < n_T) [m].
double transverse_member_x(const GeogridParams& params, int i);
/// Local y of the centre line of longitudinal member j (0 ≤ j < n_L) [m].
double longitudinal_member_y(const GeogridParams& params, int j);

/// Analytic in-air tensile stiffness J [N/m] (force per unit width / strain) of the grid pulled
/// along x between its two ends: every longitudinal line is a chain of bars in series, the rib
/// segments with area longitudinal_width × longitudinal_thickness and the junctions with area
/// junction_width × junction_thickness; transverse members carry no longitudinal load and
/// Poisson coupling is ignored. J = n_L E length / (width Σ_k l_k / A_k). With one thickness and
/// junctions the size of the rib crossing it is E n_L A_L / width.
double tensile_stiffness_estimate(const GeogridParams& params, double youngs_modulus);

/// Builds the grid mesh. Every element carries a MemberTag and a member_index: the longitudinal
/// member j, the transverse member i, or for a junction the junction number i·n_L + j.
/// Element sets: "longitudinal", "transverse", "junction". Node sets:
///   "clamp"   all nodes at x ≤ 0: the front end face x = 0, where the clamp holds the grid,
///             and every node of the clamp lead when clamp_length > 0
///   "far_end" all nodes on x = length
///   "longitudinal_<j>" all nodes of the elements of longitudinal member j (profiles, Fig. 6)
/// and, with a clamp lead, the element set "clamp_lead".
/// Node sets and elements are in ascending id order. The result passes Mesh::validate().
Mesh make_geogrid(const GeogridParams& params);

}  // namespace fedem::fe
