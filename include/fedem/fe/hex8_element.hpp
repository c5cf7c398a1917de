#pragma once
/// The 8-node trilinear hexahedron (hex8): shape functions, Jacobian, strain-displacement
/// matrix, 24×24 stiffness with 2×2×2 Gauss points, lumped mass and Gauss-point stress.
/// Every kernel works on fixed-size Eigen matrices and allocates nothing.
///
/// Node numbering (that of fedem/fe/mesh.hpp, Gmsh and VTK), natural coordinates ξ = (ξ, η, ζ):
///
///          7 -------- 6        N_i(ξ) = ⅛ (1 + ξ ξ_i)(1 + η η_i)(1 + ζ ζ_i)
///         /|         /|        (ξ_i, η_i, ζ_i) = corner i's signs:
///        4 -------- 5 |          0 (−−−) 1 (+−−) 2 (++−) 3 (−+−)
///        | |        | |          4 (−−+) 5 (+−+) 6 (+++) 7 (−++)
///        | 3 -------|-2
///        |/         |/         Gauss point g (g = 0..7) sits at corner g's signs / √3,
///        0 -------- 1          weight 1, so Gauss point g is the one nearest node g.
///
/// Conventions:
///  - Element dofs are node-major: u = [u0x u0y u0z  u1x u1y u1z  …  u7z] (24 entries).
///  - Jacobian J_ij = ∂x_i/∂ξ_j (rows: global x, y, z; columns: ξ, η, ζ); ∂N/∂x = J⁻ᵀ ∂N/∂ξ.
///  - Voigt order [xx, yy, zz, xy, yz, zx], engineering shear strain γ_xy = ∂u_x/∂y + ∂u_y/∂x
///    (see fedem/fe/elastic_material.hpp); B (6×24) maps element dofs to that strain.
#include <Eigen/Core>

#include "fedem/core/types.hpp"
#include "fedem/fe/elastic_material.hpp"

namespace fedem::fe {

using Hex8Coordinates = Eigen::Matrix<double, 3, 8>;  ///< column i = node i, global frame [m]
using Hex8Vector = Eigen::Matrix<double, 24, 1>;      ///< element dofs, node-major
using Hex8Matrix = Eigen::Matrix<double, 24, 24>;
using Hex8ShapeValues = Eigen::Matrix<double, 8, 1>;
using Hex8ShapeGradients = Eigen::Matrix<double, 8, 3>;  ///< row i = ∇N_i (natural or global)
using StrainDisplacement = Eigen::Matrix<double, 6, 24>;
using Hex8GaussStress = Eigen::Matrix<double, 6, 8>;  ///< column g = σ at Gauss point g [Pa]

/// Element formulation, chosen once per model.
enum class Hex8Formulation {
  /// Fully integrated trilinear brick (the paper's element). Locks in bending of thin members.
  kStandard,
  /// Wilson-Taylor incompatible modes: the 9 bubble modes (1−ξ²), (1−η²), (1−ζ²) per
  /// displacement component, their gradients taken with the centre Jacobian J₀ and scaled by
  /// det J₀ / det J (Taylor's correction, so the patch test passes on distorted meshes), and
  /// condensed statically at element level. Exact for pure bending of a rectangular brick.
  kIncompatibleModes,
};

inline constexpr double kHex8GaussCoordinate = 0.57735026918962576451;  ///< 1/√3

/// Signs (ξ_i, η_i, ζ_i) of corner i.
Vec3 hex8_corner(int i);
/// Natural coordinates of Gauss point g (corner g's signs / √3).
inline Vec3 hex8_gauss_point(int g) { return kHex8GaussCoordinate * hex8_corner(g); }

/// Shape functions N_i(ξ). They sum to 1 (partition of unity).
Hex8ShapeValues hex8_shape_functions(const Vec3& xi);
/// Natural derivatives ∂N_i/∂ξ_j (row i, column j).
Hex8ShapeGradients hex8_shape_derivatives(const Vec3& xi);
/// Jacobian J = ∂x/∂ξ at ξ for the nodes x (J_ij = ∂x_i/∂ξ_j).
Mat3 hex8_jacobian(const Hex8Coordinates& x, const Vec3& xi);
/// Strain-displacement matrix from global shape-function gradients ∂N_i/∂x_j.
StrainDisplacement hex8_strain_displacement(const Hex8ShapeGradients& dn_dx);

/// Element stiffness K_e = ∫ Bᵀ D B dV [N/m], 2×2×2 Gauss points; for kIncompatibleModes the
/// condensed K_uu − K_uα K_αα⁻¹ K_αu. Throws InputError if det J ≤ 0 at a Gauss point.
Hex8Matrix hex8_stiffness(const Hex8Coordinates& x, const Mat6& d,
                          Hex8Formulation formulation = Hex8Formulation::kStandard);

/// Lumped nodal masses [kg] by row-sum lumping of the consistent mass matrix:
/// m_i = ρ ∫ N_i dV (2×2×2 Gauss), so Σ m_i = ρ V exactly and every node of a
/// parallelepiped gets ρV/8. The same mass acts in x, y and z.
Hex8ShapeValues hex8_lumped_mass(const Hex8Coordinates& x, double density);

/// Element volume ∫ dV [m³] (2×2×2 Gauss, exact for a trilinear map).
double hex8_volume(const Hex8Coordinates& x);

/// Stress σ = D (B u + G α) [Pa] at the 8 Gauss points for element displacements u [m]
/// (α = the condensed incompatible-mode amplitudes, zero for kStandard).
Hex8GaussStress hex8_gauss_stress(const Hex8Coordinates& x, const Mat6& d, const Hex8Vector& u,
                                  Hex8Formulation formulation = Hex8Formulation::kStandard);

}  // namespace fedem::fe
