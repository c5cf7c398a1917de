#pragma once
/// The global stiffness operator f = K u of a hex8 mesh, as an assembled sparse matrix or as an
/// element-by-element (EBE) product, and the internal force f_int(u) of the model's kinematics
/// (K u, or the corotational element forces of fedem/fe/corotation.hpp). Element matrices are
/// computed once (linear material).
///
/// Global dofs are node-major: dof 3n + c is component c (0 = x, 1 = y, 2 = z) of node n.
///
/// Both products are deterministic for any thread count: the sparse product gives each row to
/// one thread; the EBE product writes each element's 24 local forces to that element's own slot,
/// then every node sums the slots of its elements in a fixed (element id) order.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/fe/corotation.hpp"
#include "fedem/fe/elastic_material.hpp"
#include "fedem/fe/hex8_element.hpp"
#include "fedem/fe/mesh.hpp"

namespace fedem::fe {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

/// How f = K u is evaluated. benchmarks/fe/stiffness_product_bench.cpp measures both on the
/// pullout grid refined from 1,368 to 22,040 elements. With shared element matrices (a generated
/// grid has 3 distinct bricks) the EBE product took 0.4-0.55× the CPU time of the CSR product on
/// one thread (1,368 elements: 129 vs 237 µs; 22,040: 1.7 vs 4.2 ms; a loaded 2-core machine):
/// it reads 24 displacements and writes 24 forces per element from a cache-resident matrix, where
/// CSR streams ~420 matrix entries and indices per element. With one matrix per element the EBE
/// product is memory-bound and no faster than CSR at 22,040 elements. The relaxation solver
/// therefore defaults to kElementByElement.
enum class StiffnessProduct {
  kAssembledSparse,   ///< CSR sparse matrix-vector product, one thread per row block
  kElementByElement,  ///< gather, 24×24 element product, scatter through per-element slots
};

/// Coordinates of element e's nodes (column i = node i) [m].
Hex8Coordinates element_coordinates(const Mesh& mesh, Index e);

/// Global stiffness matrix K [N/m] assembled from the element matrices of `mesh`, computed
/// element by element with hex8_stiffness (no sharing).
SparseMatrix assemble_stiffness(const Mesh& mesh, const ElasticMaterial& material,
                                Hex8Formulation formulation = Hex8Formulation::kStandard);

class StiffnessOperator {
 public:
  /// Computes the element matrices and the assembled matrix. With share_identical_elements,
  /// elements whose node coordinates relative to their node 0 agree to 1e-10 of the element size
  /// (translated copies, as a generated grid is made of) share one element matrix, which keeps
  /// the EBE product's matrices in cache. Throws InputError for a degenerate element, and for
  /// corotational kinematics with the assembled product (the rotations are per element).
  StiffnessOperator(const Mesh& mesh, const ElasticMaterial& material, Hex8Formulation formulation,
                    StiffnessProduct product, bool share_identical_elements = true,
                    Kinematics kinematics = Kinematics::kSmallStrain);

  /// f = K u for the full dof vectors (size dof_count()). `f` must not alias `u`.
  void apply(const Eigen::VectorXd& u, Eigen::VectorXd& f);
  /// The internal force f_int(u) [N] of the kinematics: K u (small strain) or Σ_e R_e K_e u'_e
  /// (corotational). Throws InstabilityError naming an inverted element (corotational).
  void internal_force(const Eigen::VectorXd& u, Eigen::VectorXd& f);

  [[nodiscard]] Index dof_count() const { return 3 * node_count_; }
  [[nodiscard]] StiffnessProduct product() const { return product_; }
  /// The assembled matrix (always built: the step bound and direct solves need it).
  [[nodiscard]] const SparseMatrix& matrix() const { return matrix_; }
  /// Σ_j |K_ij| for every row i of the assembled matrix [N/m] (Eq. 3).
  [[nodiscard]] Eigen::VectorXd absolute_row_sums() const;
  /// Per dof: Σ_j ‖K_ij‖_F over the 3×3 node blocks of its node's block row [N/m]. A block
  /// Gershgorin bound (‖·‖₂ ≤ ‖·‖_F) that no rotation of the element matrices changes, so it
  /// bounds the corotational operator's spectrum in any configuration (Eq. 3 for large rotations).
  [[nodiscard]] Eigen::VectorXd rotation_invariant_row_bounds() const;
  [[nodiscard]] Kinematics kinematics() const { return kinematics_; }
  /// Number of distinct element matrices stored (element count without sharing).
  [[nodiscard]] Index distinct_element_matrices() const { return static_cast<Index>(element_matrices_.size()); }

 private:
  void apply_sparse(const Eigen::VectorXd& u, Eigen::VectorXd& f) const;
  void apply_element_by_element(const Eigen::VectorXd& u, Eigen::VectorXd& f);
  void corotational_forces(const Eigen::VectorXd& u, Eigen::VectorXd& f);
  void sum_element_slots(Eigen::VectorXd& f) const;

  Index node_count_ = 0;
  StiffnessProduct product_;
  Kinematics kinematics_;
  std::vector<Hex8Matrix, Eigen::aligned_allocator<Hex8Matrix>> element_matrices_;
  /// Per element matrix (corotational only): X − X̄ and ∇_X N at the centroid of its shape.
  std::vector<Hex8Coordinates, Eigen::aligned_allocator<Hex8Coordinates>> element_relative_;
  std::vector<Hex8ShapeGradients, Eigen::aligned_allocator<Hex8ShapeGradients>> element_gradients_;
  std::vector<Index> matrix_of_element_;  ///< per element: index into element_matrices_
  std::vector<Hex8> connectivity_;
  std::vector<Index> incidence_start_;  ///< per node: first entry in incidence_slot_ (CSR)
  std::vector<Index> incidence_slot_;   ///< 8 e + local node, ascending e per node
  std::vector<double> element_forces_;  ///< 24 per element: EBE output slots
  SparseMatrix matrix_;
};

}  // namespace fedem::fe
