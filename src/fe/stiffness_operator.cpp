#include "fedem/fe/stiffness_operator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>

#include "fedem/core/error.hpp"

namespace fedem::fe {

namespace {

// Below these sizes a loop runs on one thread: a parallel region costs a few microseconds, more
// than a small mesh's product. Results do not depend on it (each item writes its own slot).
constexpr std::ptrdiff_t kParallelElements = 256;
constexpr std::ptrdiff_t kParallelRows = 4096;

/// CSR assembly of Σ_e K_e over the node-node adjacency of the mesh: row 3n + i holds the
/// columns 3m + j of every node m sharing an element with n, in ascending order; element
/// contributions are added in element order (deterministic). `ke(e)` returns element e's matrix.
template <class ElementMatrix>
SparseMatrix assemble(const std::vector<Hex8>& conn, Index nodes, ElementMatrix ke) {
  std::vector<std::vector<Index>> adjacent(static_cast<std::size_t>(nodes));
  for (const Hex8& c : conn)
    for (Index a : c)
      for (Index b : c) adjacent[static_cast<std::size_t>(a)].push_back(b);
  for (auto& list : adjacent) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  const Index rows = 3 * nodes;
  std::vector<int> outer(static_cast<std::size_t>(rows) + 1, 0);
  for (Index n = 0; n < nodes; ++n)
    for (int i = 0; i < 3; ++i)
      outer[static_cast<std::size_t>(3 * n + i) + 1] =
          outer[static_cast<std::size_t>(3 * n + i)] +
          3 * static_cast<int>(adjacent[static_cast<std::size_t>(n)].size());
  std::vector<int> inner(static_cast<std::size_t>(outer.back()));
  for (Index n = 0; n < nodes; ++n) {
    const auto& list = adjacent[static_cast<std::size_t>(n)];
    for (int i = 0; i < 3; ++i) {
      int k = outer[static_cast<std::size_t>(3 * n + i)];
      for (Index m : list)
        for (int j = 0; j < 3; ++j) inner[static_cast<std::size_t>(k++)] = 3 * m + j;
    }
  }
  std::vector<double> values(inner.size(), 0.0);
  for (std::size_t e = 0; e < conn.size(); ++e) {
    const Hex8Matrix& k = ke(e);
    const Hex8& c = conn[e];
    for (int a = 0; a < 8; ++a) {
      const auto& list = adjacent[static_cast<std::size_t>(c[static_cast<std::size_t>(a)])];
      for (int b = 0; b < 8; ++b) {
        const auto slot =
            static_cast<int>(std::lower_bound(list.begin(), list.end(), c[static_cast<std::size_t>(b)]) - list.begin());
        for (int i = 0; i < 3; ++i) {
          double* row =
              values.data() + outer[static_cast<std::size_t>(3 * c[static_cast<std::size_t>(a)] + i)] + 3 * slot;
          for (int j = 0; j < 3; ++j) row[j] += k(3 * a + i, 3 * b + j);
        }
      }
    }
  }
  return SparseMatrix(Eigen::Map<const SparseMatrix>(rows, rows, static_cast<Index>(values.size()), outer.data(),
                                                     inner.data(), values.data()));
}

/// Shape key of an element: node coordinates relative to node 0 in units of 1e-10 × its size.
using ShapeKey = std::array<long long, 22>;

ShapeKey shape_key(const Hex8Coordinates& x) {
  Eigen::Matrix<double, 3, 7> rel;
  for (int i = 1; i < 8; ++i) rel.col(i - 1) = x.col(i) - x.col(0);
  const double size = rel.cwiseAbs().maxCoeff();
  // Quantum of the comparison: a power of two near 1e-10 × size, so equal sizes give equal quanta.
  const double quantum = std::exp2(std::round(std::log2(1e-10 * size)));
  ShapeKey k{};
  for (int i = 0; i < 21; ++i) k[static_cast<std::size_t>(i)] = std::llround(rel(i % 3, i / 3) / quantum);
  k[21] = std::llround(std::log2(quantum));
  return k;
}

}  // namespace

Hex8Coordinates element_coordinates(const Mesh& mesh, Index e) {
  Hex8Coordinates x;
  const Hex8& conn = mesh.elements[static_cast<std::size_t>(e)];
  for (int i = 0; i < 8; ++i) x.col(i) = mesh.nodes[static_cast<std::size_t>(conn[static_cast<std::size_t>(i)])];
  return x;
}

SparseMatrix assemble_stiffness(const Mesh& mesh, const ElasticMaterial& material, Hex8Formulation formulation) {
  Hex8Matrix k;
  return assemble(mesh.elements, mesh.node_count(), [&](std::size_t e) -> const Hex8Matrix& {
    k = hex8_stiffness(element_coordinates(mesh, static_cast<Index>(e)), material.elasticity_matrix(), formulation);
    return k;
  });
}

StiffnessOperator::StiffnessOperator(const Mesh& mesh, const ElasticMaterial& material, Hex8Formulation formulation,
                                     StiffnessProduct product, bool share_identical_elements, Kinematics kinematics)
    : node_count_(mesh.node_count()), product_(product), kinematics_(kinematics), connectivity_(mesh.elements) {
  if (kinematics == Kinematics::kCorotational && product == StiffnessProduct::kAssembledSparse)
    throw InputError("corotational kinematics needs the element-by-element product (rotations are per element)");
  const auto ne = static_cast<std::size_t>(mesh.element_count());
  matrix_of_element_.resize(ne);
  std::map<ShapeKey, Index> seen;
  for (Index e = 0; e < mesh.element_count(); ++e) {
    const Hex8Coordinates x = element_coordinates(mesh, e);
    if (share_identical_elements) {
      const auto [it, inserted] = seen.try_emplace(shape_key(x), static_cast<Index>(element_matrices_.size()));
      matrix_of_element_[static_cast<std::size_t>(e)] = it->second;
      if (!inserted) continue;
    } else {
      matrix_of_element_[static_cast<std::size_t>(e)] = static_cast<Index>(element_matrices_.size());
    }
    try {
      element_matrices_.push_back(hex8_stiffness(x, material.elasticity_matrix(), formulation));
      if (kinematics == Kinematics::kCorotational) {
        element_relative_.push_back(relative_to_mean(x));
        element_gradients_.push_back(hex8_centroid_gradients(x));
      }
    } catch (const InputError& err) {
      throw InputError("element " + std::to_string(e) + ": " + err.what());
    }
  }

  matrix_ = assemble(connectivity_, node_count_, [&](std::size_t e) -> const Hex8Matrix& {
    return element_matrices_[static_cast<std::size_t>(matrix_of_element_[e])];
  });

  // Node → (element, local node) incidence in ascending element order (fixed summation order).
  incidence_start_.assign(static_cast<std::size_t>(node_count_) + 1, 0);
  for (const Hex8& c : connectivity_)
    for (Index n : c) ++incidence_start_[static_cast<std::size_t>(n) + 1];
  for (std::size_t n = 0; n < static_cast<std::size_t>(node_count_); ++n)
    incidence_start_[n + 1] += incidence_start_[n];
  incidence_slot_.resize(ne * 8);
  std::vector<Index> fill(incidence_start_.begin(), incidence_start_.end() - 1);
  for (std::size_t e = 0; e < ne; ++e)
    for (int a = 0; a < 8; ++a)
      incidence_slot_[static_cast<std::size_t>(
          fill[static_cast<std::size_t>(connectivity_[e][static_cast<std::size_t>(a)])]++)] =
          static_cast<Index>(8 * e) + a;
  element_forces_.assign(ne * 24, 0.0);
}

Eigen::VectorXd StiffnessOperator::absolute_row_sums() const {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(dof_count());
  for (int r = 0; r < matrix_.outerSize(); ++r)
    for (SparseMatrix::InnerIterator it(matrix_, r); it; ++it) s(r) += std::abs(it.value());
  return s;
}

Eigen::VectorXd StiffnessOperator::rotation_invariant_row_bounds() const {
  Eigen::VectorXd bound = Eigen::VectorXd::Zero(dof_count());
  for (Index n = 0; n < node_count_; ++n) {
    // Block row n of K: Frobenius norms of its 3×3 blocks, gathered column block by column block.
    std::map<Index, double> block_squares;
    for (int c = 0; c < 3; ++c)
      for (SparseMatrix::InnerIterator it(matrix_, static_cast<int>(3 * n + c)); it; ++it)
        block_squares[static_cast<Index>(it.col() / 3)] += it.value() * it.value();
    double sum = 0.0;
    for (const auto& [node, square] : block_squares) sum += std::sqrt(square);
    bound.segment<3>(3 * n).setConstant(sum);
  }
  return bound;
}

void StiffnessOperator::internal_force(const Eigen::VectorXd& u, Eigen::VectorXd& f) {
  if (kinematics_ == Kinematics::kSmallStrain) {
    apply(u, f);
    return;
  }
  FEDEM_VERIFY(u.size() == dof_count(), "stiffness operator: displacement vector has the wrong size");
  f.resize(dof_count());
  corotational_forces(u, f);
}

void StiffnessOperator::apply(const Eigen::VectorXd& u, Eigen::VectorXd& f) {
  FEDEM_VERIFY(u.size() == dof_count(), "stiffness operator: displacement vector has the wrong size");
  f.resize(dof_count());
  if (product_ == StiffnessProduct::kAssembledSparse)
    apply_sparse(u, f);
  else
    apply_element_by_element(u, f);
}

void StiffnessOperator::apply_sparse(const Eigen::VectorXd& u, Eigen::VectorXd& f) const {
  const int rows = static_cast<int>(matrix_.outerSize());
  const int* start = matrix_.outerIndexPtr();
  const int* col = matrix_.innerIndexPtr();
  const double* val = matrix_.valuePtr();
  const double* x = u.data();
  double* y = f.data();
#pragma omp parallel for schedule(static) if (rows >= kParallelRows)
  for (int r = 0; r < rows; ++r) {
    double s = 0.0;
    for (int k = start[r]; k < start[r + 1]; ++k) s += val[k] * x[col[k]];
    y[r] = s;
  }
}

void StiffnessOperator::apply_element_by_element(const Eigen::VectorXd& u, Eigen::VectorXd& f) {
  const auto ne = static_cast<std::ptrdiff_t>(connectivity_.size());
  const double* x = u.data();
  double* slots = element_forces_.data();
#pragma omp parallel for schedule(static) if (ne >= kParallelElements)
  for (std::ptrdiff_t e = 0; e < ne; ++e) {
    const Hex8& c = connectivity_[static_cast<std::size_t>(e)];
    Hex8Vector ue;
    for (int a = 0; a < 8; ++a)
      ue.segment<3>(3 * a) = Eigen::Map<const Eigen::Vector3d>(x + 3 * c[static_cast<std::size_t>(a)]);
    Eigen::Map<Hex8Vector>(slots + 24 * e).noalias() =
        element_matrices_[static_cast<std::size_t>(matrix_of_element_[static_cast<std::size_t>(e)])] * ue;
  }
  sum_element_slots(f);
}

void StiffnessOperator::corotational_forces(const Eigen::VectorXd& u, Eigen::VectorXd& f) {
  const auto ne = static_cast<std::ptrdiff_t>(connectivity_.size());
  const double* x = u.data();
  double* slots = element_forces_.data();
  std::ptrdiff_t inverted = -1;  // the largest inverted element id, if any
#pragma omp parallel for schedule(static) if (ne >= kParallelElements) reduction(max : inverted)
  for (std::ptrdiff_t e = 0; e < ne; ++e) {
    const Hex8& c = connectivity_[static_cast<std::size_t>(e)];
    Hex8Vector ue;
    for (int a = 0; a < 8; ++a)
      ue.segment<3>(3 * a) = Eigen::Map<const Eigen::Vector3d>(x + 3 * c[static_cast<std::size_t>(a)]);
    const auto m = static_cast<std::size_t>(matrix_of_element_[static_cast<std::size_t>(e)]);
    const CorotatedElement r = corotate(element_relative_[m], element_gradients_[m], ue);
    if (!r.rotation.allFinite()) inverted = std::max(inverted, e);
    Eigen::Map<Hex8Vector>(slots + 24 * e) = corotated_force(element_matrices_[m], r);
  }
  if (inverted >= 0)
    throw InstabilityError("corotational hex8: element " + std::to_string(inverted) +
                           " is inverted (det F <= 0 at its centroid): the FE displacements are unphysical");
  sum_element_slots(f);
}

void StiffnessOperator::sum_element_slots(Eigen::VectorXd& f) const {
  const double* slots = element_forces_.data();
  const Index nn = node_count_;
  double* y = f.data();
#pragma omp parallel for schedule(static) if (nn >= kParallelRows / 3)
  for (Index n = 0; n < nn; ++n) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (Index k = incidence_start_[static_cast<std::size_t>(n)]; k < incidence_start_[static_cast<std::size_t>(n) + 1];
         ++k)
      s += Eigen::Map<const Eigen::Vector3d>(slots + 3 * incidence_slot_[static_cast<std::size_t>(k)]);
    Eigen::Map<Eigen::Vector3d>(y + 3 * n) = s;
  }
}

}  // namespace fedem::fe
