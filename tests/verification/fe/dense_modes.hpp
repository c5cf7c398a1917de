#pragma once
/// Independent reference for step-bound tests: the eigenvalues of M⁻¹K over the free dofs by a
/// dense symmetric eigen-solve of M^{-1/2} K_ff M^{-1/2} (small meshes only).
#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

namespace fedem::fe::testing {

/// Ascending eigenvalues λ of K_ff φ = λ M_ff φ, M diagonal (per dof), `fixed` the constrained dofs.
template <class Matrix>
Eigen::VectorXd free_eigenvalues(const Matrix& k, const Eigen::VectorXd& mass, const std::vector<bool>& fixed) {
  const Eigen::MatrixXd kd = Eigen::MatrixXd(k);
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < kd.rows(); ++i)
    if (!fixed[static_cast<std::size_t>(i)]) free.push_back(i);
  const auto n = static_cast<Eigen::Index>(free.size());
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      a(i, j) = kd(free[static_cast<std::size_t>(i)], free[static_cast<std::size_t>(j)]) /
                std::sqrt(mass(free[static_cast<std::size_t>(i)]) * mass(free[static_cast<std::size_t>(j)]));
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues();
}

}  // namespace fedem::fe::testing
