#include "fedem/fe/hex8_element.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <string>

#include "fedem/core/error.hpp"

namespace fedem::fe {

namespace {

/// Strain-displacement matrix for n "nodes" with global gradients g (row k = ∇ψ_k), dofs
/// node-major, Voigt [xx, yy, zz, xy, yz, zx] with engineering shear.
template <int N>
Eigen::Matrix<double, 6, 3 * N> strain_displacement(const Eigen::Matrix<double, N, 3>& g) {
  Eigen::Matrix<double, 6, 3 * N> b = Eigen::Matrix<double, 6, 3 * N>::Zero();
  for (int k = 0; k < N; ++k) {
    const double gx = g(k, 0), gy = g(k, 1), gz = g(k, 2);
    const int c = 3 * k;
    b(0, c) = gx;
    b(1, c + 1) = gy;
    b(2, c + 2) = gz;
    b(3, c) = gy;
    b(3, c + 1) = gx;
    b(4, c + 1) = gz;
    b(4, c + 2) = gy;
    b(5, c) = gz;
    b(5, c + 2) = gx;
  }
  return b;
}

using IncompatibleB = Eigen::Matrix<double, 6, 9>;  // G: 3 bubble modes × 3 components

/// Quantities at one Gauss point: global gradients, B, det J (throws if det J ≤ 0).
struct GaussPointData {
  StrainDisplacement b;
  double det_j;
};

GaussPointData gauss_point_data(const Hex8Coordinates& x, int g) {
  const Vec3 xi = hex8_gauss_point(g);
  const Hex8ShapeGradients dn = hex8_shape_derivatives(xi);
  const Mat3 j = x * dn;
  const double det = j.determinant();
  if (!(det > 0.0))
    throw InputError("hex8: non-positive Jacobian determinant " + std::to_string(det) + " at Gauss point " +
                     std::to_string(g) + "; the element is inverted or degenerate");
  const Hex8ShapeGradients dn_dx = dn * j.inverse();  // row i: (J⁻ᵀ ∇_ξ N_i)ᵀ
  return {strain_displacement<8>(dn_dx), det};
}

/// Incompatible-mode strain matrix G at Gauss point g with Taylor's correction:
/// ∇ψ_k = (det J₀ / det J) J₀⁻ᵀ ∇_ξ ψ_k, ψ = (1−ξ², 1−η², 1−ζ²).
IncompatibleB incompatible_b(const Mat3& j0_inv, double det_j0, double det_j, int g) {
  const Vec3 xi = hex8_gauss_point(g);
  Eigen::Matrix3d grad_nat = Eigen::Matrix3d::Zero();  // row k = ∇_ξ ψ_k
  for (int k = 0; k < 3; ++k) grad_nat(k, k) = -2.0 * xi(k);
  const Eigen::Matrix3d grad = (det_j0 / det_j) * grad_nat * j0_inv;
  return strain_displacement<3>(grad);
}

/// The blocks of the incompatible-mode element before condensation.
struct IncompatibleBlocks {
  Hex8Matrix kuu;
  Eigen::Matrix<double, 24, 9> kua;
  Eigen::Matrix<double, 9, 9> kaa;
};

IncompatibleBlocks incompatible_blocks(const Hex8Coordinates& x, const Mat6& d) {
  const Mat3 j0 = x * hex8_shape_derivatives(Vec3::Zero());
  const double det_j0 = j0.determinant();
  if (!(det_j0 > 0.0))
    throw InputError("hex8: non-positive Jacobian determinant at the element centre; the element is inverted");
  const Mat3 j0_inv = j0.inverse();
  IncompatibleBlocks k{Hex8Matrix::Zero(), Eigen::Matrix<double, 24, 9>::Zero(), Eigen::Matrix<double, 9, 9>::Zero()};
  for (int g = 0; g < 8; ++g) {
    const GaussPointData p = gauss_point_data(x, g);
    const IncompatibleB gm = incompatible_b(j0_inv, det_j0, p.det_j, g);
    const Eigen::Matrix<double, 6, 24> db = d * p.b;
    k.kuu.noalias() += p.det_j * p.b.transpose() * db;
    k.kua.noalias() += p.det_j * db.transpose() * gm;
    k.kaa.noalias() += p.det_j * gm.transpose() * d * gm;
  }
  return k;
}

}  // namespace

Vec3 hex8_corner(int i) {
  static constexpr double kSign[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                         {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  return {kSign[i][0], kSign[i][1], kSign[i][2]};
}

Hex8ShapeValues hex8_shape_functions(const Vec3& xi) {
  Hex8ShapeValues n;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c = hex8_corner(i);
    n(i) = 0.125 * (1.0 + c.x() * xi.x()) * (1.0 + c.y() * xi.y()) * (1.0 + c.z() * xi.z());
  }
  return n;
}

Hex8ShapeGradients hex8_shape_derivatives(const Vec3& xi) {
  Hex8ShapeGradients dn;
  for (int i = 0; i < 8; ++i) {
    const Vec3 c = hex8_corner(i);
    const double a = 1.0 + c.x() * xi.x(), b = 1.0 + c.y() * xi.y(), e = 1.0 + c.z() * xi.z();
    dn(i, 0) = 0.125 * c.x() * b * e;
    dn(i, 1) = 0.125 * a * c.y() * e;
    dn(i, 2) = 0.125 * a * b * c.z();
  }
  return dn;
}

Mat3 hex8_jacobian(const Hex8Coordinates& x, const Vec3& xi) { return x * hex8_shape_derivatives(xi); }

StrainDisplacement hex8_strain_displacement(const Hex8ShapeGradients& dn_dx) { return strain_displacement<8>(dn_dx); }

Hex8Matrix hex8_stiffness(const Hex8Coordinates& x, const Mat6& d, Hex8Formulation formulation) {
  if (formulation == Hex8Formulation::kIncompatibleModes) {
    const IncompatibleBlocks k = incompatible_blocks(x, d);
    const Eigen::LDLT<Eigen::Matrix<double, 9, 9>> kaa(k.kaa);
    Hex8Matrix kc = k.kuu - k.kua * kaa.solve(k.kua.transpose());
    return 0.5 * (kc + kc.transpose());  // remove the round-off asymmetry of the condensation
  }
  Hex8Matrix k = Hex8Matrix::Zero();
  for (int g = 0; g < 8; ++g) {
    const GaussPointData p = gauss_point_data(x, g);
    k.noalias() += p.det_j * p.b.transpose() * (d * p.b);
  }
  return k;
}

Hex8ShapeValues hex8_lumped_mass(const Hex8Coordinates& x, double density) {
  Hex8ShapeValues m = Hex8ShapeValues::Zero();
  for (int g = 0; g < 8; ++g) {
    const Vec3 xi = hex8_gauss_point(g);
    m += (density * hex8_jacobian(x, xi).determinant()) * hex8_shape_functions(xi);
  }
  return m;
}

double hex8_volume(const Hex8Coordinates& x) {
  double v = 0.0;
  for (int g = 0; g < 8; ++g) v += hex8_jacobian(x, hex8_gauss_point(g)).determinant();
  return v;
}

Hex8GaussStress hex8_gauss_stress(const Hex8Coordinates& x, const Mat6& d, const Hex8Vector& u,
                                  Hex8Formulation formulation) {
  Hex8GaussStress s;
  if (formulation == Hex8Formulation::kIncompatibleModes) {
    const IncompatibleBlocks k = incompatible_blocks(x, d);
    const Eigen::Matrix<double, 9, 1> alpha = -k.kaa.ldlt().solve(k.kua.transpose() * u);
    const Mat3 j0 = x * hex8_shape_derivatives(Vec3::Zero());
    const Mat3 j0_inv = j0.inverse();
    const double det_j0 = j0.determinant();
    for (int g = 0; g < 8; ++g) {
      const GaussPointData p = gauss_point_data(x, g);
      s.col(g) = d * (p.b * u + incompatible_b(j0_inv, det_j0, p.det_j, g) * alpha);
    }
    return s;
  }
  for (int g = 0; g < 8; ++g) s.col(g) = d * (gauss_point_data(x, g).b * u);
  return s;
}

}  // namespace fedem::fe
