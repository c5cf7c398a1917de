#pragma once
/// Small coupled scenes for the coupling tests: a DE solver with one sand-like material and a
/// relaxation solver on a box mesh.
#include <cmath>
#include <memory>
#include <vector>

#include "fedem/coupling/coupled_solver.hpp"
#include "fedem/de/solver.hpp"
#include "fedem/fe/relaxation_solver.hpp"
#include "unit/coupling/box_mesh.hpp"

namespace fedem::coupling::test {

/// DE solver with one material of modulus e [Pa] and density rho [kg/m³].
inline int add_sand(de::Solver& s, double e = 1e8, double rho = 2640.0, double friction = 0.54) {
  de::Material m;
  m.name = "sand";
  m.density = rho;
  m.young_modulus = e;
  m.stiffness_ratio = 0.1;
  m.friction = friction;
  return s.materials().add(m);
}

/// Nodes of `mesh` whose coordinate `axis` equals `value` (to 1e-12 m).
inline std::vector<Index> nodes_at(const fe::Mesh& mesh, int axis, double value) {
  std::vector<Index> out;
  for (Index n = 0; n < mesh.node_count(); ++n)
    if (std::abs(mesh.nodes[static_cast<std::size_t>(n)][axis] - value) < 1e-12) out.push_back(n);
  return out;
}

/// Sum of the FE reactions over all nodes [N].
inline Vec3 total_reaction(const fe::RelaxationSolver& fe) {
  Vec3 r = Vec3::Zero();
  for (Index n = 0; n < fe.node_count(); ++n) r += fe.reactions().segment<3>(3 * n);
  return r;
}

}  // namespace fedem::coupling::test
