#pragma once
/// Independent reference for the FE tests: the static problem K u = f with some dofs prescribed,
/// solved directly by Eigen's sparse Cholesky (SimplicialLDLT) on the free dofs.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <stdexcept>
#include <vector>

namespace fedem::fe::testing {

/// u with u_c = prescribed values at dofs where `fixed` is true and K_ff u_f = f_f − K_fc u_c.
template <class Matrix>
Eigen::VectorXd direct_solve(const Matrix& k, const Eigen::VectorXd& f, const std::vector<bool>& fixed,
                             const Eigen::VectorXd& prescribed) {
  const auto n = static_cast<int>(k.rows());
  std::vector<int> compact(static_cast<std::size_t>(n), -1);
  int nf = 0;
  for (int i = 0; i < n; ++i)
    if (!fixed[static_cast<std::size_t>(i)]) compact[static_cast<std::size_t>(i)] = nf++;
  Eigen::VectorXd rhs(nf);
  for (int i = 0; i < n; ++i)
    if (compact[static_cast<std::size_t>(i)] >= 0) rhs(compact[static_cast<std::size_t>(i)]) = f(i);
  std::vector<Eigen::Triplet<double>> t;
  const Eigen::SparseMatrix<double> kc = k;  // column-major copy
  for (int c = 0; c < kc.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(kc, c); it; ++it) {
      const int r = compact[static_cast<std::size_t>(it.row())];
      if (r < 0) continue;
      const int cc = compact[static_cast<std::size_t>(c)];
      if (cc >= 0)
        t.emplace_back(r, cc, it.value());
      else
        rhs(r) -= it.value() * prescribed(c);
    }
  Eigen::SparseMatrix<double> kff(nf, nf);
  kff.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(kff);
  if (solver.info() != Eigen::Success) throw std::runtime_error("direct_solve: factorisation failed");
  const Eigen::VectorXd uf = solver.solve(rhs);
  Eigen::VectorXd u = prescribed;
  for (int i = 0; i < n; ++i)
    if (compact[static_cast<std::size_t>(i)] >= 0) u(i) = uf(compact[static_cast<std::size_t>(i)]);
  return u;
}

}  // namespace fedem::fe::testing
