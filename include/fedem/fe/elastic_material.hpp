#pragma once
/// Isotropic linear elasticity for the FE geogrid (paper Tables 1 and 2: E, ν).
///
/// Voigt order used everywhere in fedem::fe:  [xx, yy, zz, xy, yz, zx]
/// Strains are engineering strains: γ_xy = ∂u_x/∂y + ∂u_y/∂x (twice the tensor component),
/// so σ = D ε with the 6×6 matrix below and the strain energy density is ½ εᵀ D ε.
#include <Eigen/Core>

namespace fedem::fe {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Voigt6 = Eigen::Matrix<double, 6, 1>;  ///< stress [Pa] or strain [-] in Voigt order

/// Isotropic linear elastic solid. The constructor checks the ranges and precomputes D.
class ElasticMaterial {
 public:
  /// @param young_modulus E [Pa], > 0
  /// @param poisson_ratio ν [-], 0 ≤ ν < 0.5
  /// @param density ρ [kg/m³], ≥ 0 (needed only for physical masses)
  /// Throws fedem::InputError naming the parameter out of range.
  ElasticMaterial(double young_modulus, double poisson_ratio, double density = 0.0);

  [[nodiscard]] double young_modulus() const { return young_modulus_; }
  [[nodiscard]] double poisson_ratio() const { return poisson_ratio_; }
  [[nodiscard]] double density() const { return density_; }
  [[nodiscard]] double shear_modulus() const { return young_modulus_ / (2.0 * (1.0 + poisson_ratio_)); }
  /// Elasticity matrix D [Pa] in the Voigt order above (engineering shear strain):
  /// D = λ 1⊗1 + 2μ I on the normal block, μ on the shear diagonal, λ = Eν/((1+ν)(1−2ν)).
  [[nodiscard]] const Mat6& elasticity_matrix() const { return d_; }

 private:
  double young_modulus_;
  double poisson_ratio_;
  double density_;
  Mat6 d_;
};

}  // namespace fedem::fe
