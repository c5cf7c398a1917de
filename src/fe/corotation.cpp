#include "fedem/fe/corotation.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "fedem/core/error.hpp"

namespace fedem::fe {

namespace {

/// Voigt [xx, yy, zz, xy, yz, zx] ↔ the symmetric tensor.
Mat3 tensor_of(const Eigen::Matrix<double, 6, 1>& v) {
  Mat3 s;
  s << v(0), v(3), v(5), v(3), v(1), v(4), v(5), v(4), v(2);
  return s;
}

Eigen::Matrix<double, 6, 1> voigt_of(const Mat3& s) {
  Eigen::Matrix<double, 6, 1> v;
  v << s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(1, 2), s(2, 0);
  return v;
}

CorotatedElement checked_corotation(const Hex8Coordinates& x, const Hex8Vector& u) {
  CorotatedElement c = corotate(x, u);
  if (!c.rotation.allFinite())
    throw InstabilityError("corotational hex8: the element is inverted (det F <= 0 at its centroid)");
  return c;
}

}  // namespace

Mat3 polar_rotation(const Mat3& f) {
  if (!(f.determinant() > 0.0)) return Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
  Mat3 r = f;
  // Near a rotation the change squares each iteration: 4-5 iterations for strains of a few %
  // (measured on 10,000 random states). The bound is ~50 ulps of the entries' sum (|R_ij| ≤ 1),
  // above the round-off floor a tighter one can stall on; the error then is at round-off.
  for (int k = 0; k < 30; ++k) {
    const Mat3 next = 0.5 * (r + r.inverse().transpose());
    const double change = (next - r).cwiseAbs().sum();
    r = next;
    if (change <= 1.0e-14) break;
  }
  return r;
}

Hex8ShapeGradients hex8_centroid_gradients(const Hex8Coordinates& x) {
  const Hex8ShapeGradients dn = hex8_shape_derivatives(Vec3::Zero());
  const Mat3 j = x * dn;
  return dn * j.inverse();
}

Hex8Coordinates relative_to_mean(const Hex8Coordinates& x) { return x.colwise() - x.rowwise().mean(); }

CorotatedElement corotate(const Hex8Coordinates& relative, const Hex8ShapeGradients& centroid_gradients,
                          const Hex8Vector& u) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 8>> ua(u.data());
  const Mat3 f = Mat3::Identity() + ua * centroid_gradients;
  CorotatedElement c;
  c.rotation = polar_rotation(f);
  const Vec3 mean = ua.rowwise().mean();
  Eigen::Map<Eigen::Matrix<double, 3, 8>> local(c.local_displacement.data());
  local.noalias() = c.rotation.transpose() * (relative + (ua.colwise() - mean)) - relative;
  return c;
}

CorotatedElement corotate(const Hex8Coordinates& x, const Hex8Vector& u) {
  return corotate(relative_to_mean(x), hex8_centroid_gradients(x), u);
}

Hex8Vector corotated_force(const Hex8Matrix& k, const CorotatedElement& c) {
  Hex8Vector f = k * c.local_displacement;
  for (int a = 0; a < 8; ++a) f.segment<3>(3 * a) = c.rotation * f.segment<3>(3 * a).eval();
  return f;
}

Hex8GaussStress rotate_gauss_stress(const Hex8GaussStress& local, const Mat3& r) {
  Hex8GaussStress s;
  for (int g = 0; g < 8; ++g) s.col(g) = voigt_of(r * tensor_of(local.col(g)) * r.transpose());
  return s;
}

Hex8Vector hex8_internal_force(const Hex8Coordinates& x, const Hex8Matrix& k, const Hex8Vector& u,
                               Kinematics kinematics) {
  if (kinematics == Kinematics::kSmallStrain) return k * u;
  return corotated_force(k, checked_corotation(x, u));
}

Hex8GaussStress hex8_gauss_stress(const Hex8Coordinates& x, const Mat6& d, const Hex8Vector& u,
                                  Hex8Formulation formulation, Kinematics kinematics) {
  if (kinematics == Kinematics::kSmallStrain) return hex8_gauss_stress(x, d, u, formulation);
  const CorotatedElement c = checked_corotation(x, u);
  return rotate_gauss_stress(hex8_gauss_stress(x, d, c.local_displacement, formulation), c.rotation);
}

}  // namespace fedem::fe
