#pragma once
/// Element-level corotational kinematics of the hex8: large rotations with small strains.
///
/// The small-strain element (f = K_e u) takes a rigid rotation by θ for a strain of order θ²/2,
/// so a member that sags under the footing by slopes of 0.2-0.5 rad shows spurious compression
/// and none of the stretch of its sag (the membrane tension that carries the load). The
/// corotational element strips each element's rigid rotation before the linear element acts:
///
///   F̄ = I + Σ_a u_a ⊗ ∇_X N_a(0)       deformation gradient at the centroid (reference frame)
///   F̄ = R U                             polar decomposition, R the element's rotation
///   u'_a = Rᵀ (X_a − X̄ + u_a − ū) − (X_a − X̄)   node a's displacement in the rotated frame
///   f_a = R (K_e u')_a                  element forces back in the global frame
///
/// (X̄, ū = the mean of the element's node coordinates and displacements). Rigid motions of any
/// size give u' = 0, so no force; in the small-displacement limit R → I and f → K_e u. The
/// stresses are K_e's small-strain stresses of u' rotated to the global frame, σ = R σ' Rᵀ.
/// Only the internal force is needed by explicit relaxation, so there is no tangent matrix.
#include "fedem/core/types.hpp"
#include "fedem/fe/hex8_element.hpp"

namespace fedem::fe {

/// The FE model's kinematics, chosen once per model (fe.kinematics in a case).
enum class Kinematics {
  kSmallStrain,   ///< linear: f = K u (DESIGN §1.3, the paper's model)
  kCorotational,  ///< element-level corotational (above): large rotations, small strains
};

/// The rotation R of the polar decomposition F = R U, U symmetric positive definite, by the
/// Newton iteration R ← (R + R⁻ᵀ) / 2 from R = F (quadratic once near R). Returns a matrix of
/// NaN if det F ≤ 0 (an inverted element has no rotation), which the caller must report.
Mat3 polar_rotation(const Mat3& f);

/// ∇_X N_a at the element's centroid ξ = 0 (row a), in the reference frame [1/m].
Hex8ShapeGradients hex8_centroid_gradients(const Hex8Coordinates& x);

/// An element's rotated frame: R and the nodal displacements u' in it.
struct CorotatedElement {
  Mat3 rotation;
  Hex8Vector local_displacement;  ///< u' [m], node-major
};

/// The rotated frame of an element from its reference coordinates relative to their mean
/// (column a = X_a − X̄), its centroid gradients and its displacements u (node-major).
CorotatedElement corotate(const Hex8Coordinates& relative, const Hex8ShapeGradients& centroid_gradients,
                          const Hex8Vector& u);
/// The same from the reference coordinates themselves (computes the relative ones and gradients).
CorotatedElement corotate(const Hex8Coordinates& x, const Hex8Vector& u);

/// Element forces in the global frame [N]: R (K_e u')_a for every node a.
Hex8Vector corotated_force(const Hex8Matrix& k, const CorotatedElement& c);

/// x − its column mean (the coordinates relative to the element's node centroid) [m].
Hex8Coordinates relative_to_mean(const Hex8Coordinates& x);

/// σ = R σ' Rᵀ for every Gauss point (Voigt [xx, yy, zz, xy, yz, zx], columns) [Pa].
Hex8GaussStress rotate_gauss_stress(const Hex8GaussStress& local, const Mat3& r);

/// Element forces [N] for displacements u: K_e u (small strain) or R K_e u' (corotational).
/// Throws InstabilityError for an inverted element in the corotational case.
Hex8Vector hex8_internal_force(const Hex8Coordinates& x, const Hex8Matrix& k, const Hex8Vector& u,
                               Kinematics kinematics);

/// Gauss-point stresses [Pa] for displacements u under the given kinematics (hex8_gauss_stress
/// of u, or of u' rotated back). Throws InstabilityError for an inverted corotational element.
Hex8GaussStress hex8_gauss_stress(const Hex8Coordinates& x, const Mat6& d, const Hex8Vector& u,
                                  Hex8Formulation formulation, Kinematics kinematics);

}  // namespace fedem::fe
