#include "fedem/fe/section_force.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "fedem/core/error.hpp"

namespace fedem::fe {
namespace {

Hex8Coordinates coordinates_of(const Mesh& mesh, const Hex8& element) {
  Hex8Coordinates x;
  for (int a = 0; a < 8; ++a) x.col(a) = mesh.nodes[static_cast<std::size_t>(element[static_cast<std::size_t>(a)])];
  return x;
}

Hex8Vector displacements_of(const Eigen::VectorXd& u, const Hex8& element) {
  Hex8Vector ue;
  for (int a = 0; a < 8; ++a) ue.segment<3>(3 * a) = u.segment<3>(3 * element[static_cast<std::size_t>(a)]);
  return ue;
}

/// Normal stress n·σ·n from a Voigt stress [xx, yy, zz, xy, yz, zx].
double normal_stress(const Voigt6& s, const Vec3& n) {
  return s(0) * n.x() * n.x() + s(1) * n.y() * n.y() + s(2) * n.z() * n.z() +
         2.0 * (s(3) * n.x() * n.y() + s(4) * n.y() * n.z() + s(5) * n.z() * n.x());
}

/// Elements of longitudinal member `member` with the signed distances s of their nodes.
struct MemberElements {
  std::vector<Index> elements;
  std::vector<std::array<double, 8>> s;
  double tolerance = 0.0;  ///< distance below which a node is on the plane [m]
};

MemberElements member_elements(const Mesh& mesh, int member, const SectionPlane& section) {
  MemberElements out;
  double min_extent = std::numeric_limits<double>::infinity();
  for (Index e = 0; e < mesh.element_count(); ++e) {
    const auto es = static_cast<std::size_t>(e);
    if (mesh.member.empty() || mesh.member[es] != MemberTag::kLongitudinal || mesh.member_index[es] != member)
      continue;
    std::array<double, 8> s{};
    for (std::size_t a = 0; a < 8; ++a)
      s[a] = (mesh.nodes[static_cast<std::size_t>(mesh.elements[es][a])] - section.point).dot(section.axis);
    const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
    min_extent = std::min(min_extent, *hi - *lo);
    out.elements.push_back(e);
    out.s.push_back(s);
  }
  if (out.elements.empty())
    throw InputError("section force: the mesh has no longitudinal member " + std::to_string(member));
  out.tolerance = 1e-6 * min_extent;
  return out;
}

double nodal_force(const SectionModel& model, const Eigen::VectorXd& u, int member, const SectionPlane& section) {
  const MemberElements me = member_elements(model.mesh, member, section);
  const double tol = me.tolerance;
  double behind = 0.0, ahead = 0.0;
  bool any_behind = false, any_ahead = false;
  for (std::size_t k = 0; k < me.elements.size(); ++k) {
    const auto& s = me.s[k];
    const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
    const bool touches = std::any_of(s.begin(), s.end(), [&](double v) { return std::abs(v) <= tol; });
    if (*lo < -tol && *hi > tol)
      throw InputError("section force (nodal forces): the section plane cuts element " +
                       std::to_string(me.elements[k]) + " of longitudinal member " + std::to_string(member) +
                       " between its nodes; put the section on a plane of nodes or use kGaussStress");
    if (!touches) continue;
    const Hex8& element = model.mesh.elements[static_cast<std::size_t>(me.elements[k])];
    const Hex8Coordinates x = coordinates_of(model.mesh, element);
    const Hex8Vector f =
        hex8_internal_force(x, hex8_stiffness(x, model.material.elasticity_matrix(), model.formulation),
                            displacements_of(u, element), model.kinematics);
    double sum = 0.0;
    for (std::size_t a = 0; a < 8; ++a)
      if (std::abs(s[a]) <= tol) sum += section.axis.dot(f.segment<3>(3 * static_cast<Index>(a)));
    if (*hi <= tol) {
      behind += sum;
      any_behind = true;
    } else {
      ahead += sum;
      any_ahead = true;
    }
  }
  if (any_behind) return behind;
  if (any_ahead) return -ahead;
  throw InputError("section force (nodal forces): longitudinal member " + std::to_string(member) +
                   " has no node on the section plane");
}

double gauss_stress_force(const SectionModel& model, const Eigen::VectorXd& u, int member,
                          const SectionPlane& section) {
  const MemberElements me = member_elements(model.mesh, member, section);
  const double tol = me.tolerance;
  auto force_of = [&](bool use_ahead, bool& found) {
    double total = 0.0;
    for (std::size_t k = 0; k < me.elements.size(); ++k) {
      const auto [lo, hi] = std::minmax_element(me.s[k].begin(), me.s[k].end());
      const bool cut = use_ahead ? (*lo - tol <= 0.0 && 0.0 < *hi - tol) : (*lo + tol < 0.0 && 0.0 <= *hi + tol);
      if (!cut) continue;
      found = true;
      const Hex8& element = model.mesh.elements[static_cast<std::size_t>(me.elements[k])];
      const Hex8Coordinates x = coordinates_of(model.mesh, element);
      const Hex8GaussStress stress = hex8_gauss_stress(x, model.material.elasticity_matrix(),
                                                       displacements_of(u, element), model.formulation,
                                                       model.kinematics);
      double integral = 0.0;  // ∫ σ_nn dV, Gauss weights are 1
      for (int g = 0; g < 8; ++g)
        integral += hex8_jacobian(x, hex8_gauss_point(g)).determinant() * normal_stress(stress.col(g), section.axis);
      total += integral / (*hi - *lo);  // (∫σ_nn dV / V_e) × (V_e / ℓ_e)
    }
    return total;
  };
  bool found = false;
  double p = force_of(true, found);
  if (!found) p = force_of(false, found);
  if (!found)
    throw InputError("section force (Gauss stress): the section does not cut longitudinal member " +
                     std::to_string(member));
  return p;
}

}  // namespace

double member_section_force(const SectionModel& model, const Eigen::VectorXd& u, int member,
                            const SectionPlane& section, SectionForceMethod method) {
  if (u.size() != 3 * static_cast<Eigen::Index>(model.mesh.node_count()))
    throw InputError("section force: the displacement vector has " + std::to_string(u.size()) +
                     " entries, the mesh needs 3 per node (" + std::to_string(3 * model.mesh.node_count()) + ")");
  if (std::abs(section.axis.norm() - 1.0) > 1e-9) throw InputError("section force: the axis must be a unit vector");
  return method == SectionForceMethod::kNodalForces ? nodal_force(model, u, member, section)
                                                     : gauss_stress_force(model, u, member, section);
}

int longitudinal_member_count(const Mesh& mesh) {
  int count = 0;
  for (std::size_t e = 0; e < mesh.member.size(); ++e)
    if (mesh.member[e] == MemberTag::kLongitudinal) count = std::max(count, mesh.member_index[e] + 1);
  return count;
}

double mean_longitudinal_section_force(const SectionModel& model, const Eigen::VectorXd& u,
                                       const SectionPlane& section, SectionForceMethod method) {
  const int n = longitudinal_member_count(model.mesh);
  if (n == 0) throw InputError("section force: the mesh has no longitudinal member");
  double sum = 0.0;
  for (int j = 0; j < n; ++j) sum += member_section_force(model, u, j, section, method);
  return sum / n;
}

std::vector<ProfileStation> displacement_profile_along(const Mesh& mesh, const Eigen::VectorXd& u,
                                                       const std::vector<Index>& nodes, const SectionPlane& line,
                                                       double tolerance) {
  if (u.size() != 3 * static_cast<Eigen::Index>(mesh.node_count()))
    throw InputError("displacement profile: the displacement vector does not have 3 entries per node");
  if (!(tolerance >= 0.0)) throw InputError("displacement profile: the tolerance must be zero or positive");
  std::vector<std::pair<double, Index>> order;
  order.reserve(nodes.size());
  for (Index n : nodes) {
    if (n < 0 || n >= mesh.node_count())
      throw InputError("displacement profile: node " + std::to_string(n) + " does not exist");
    order.emplace_back((mesh.nodes[static_cast<std::size_t>(n)] - line.point).dot(line.axis), n);
  }
  std::sort(order.begin(), order.end());
  std::vector<ProfileStation> out;
  double first_s = 0.0, sum_s = 0.0;
  for (const auto& [s, n] : order) {
    if (out.empty() || s - first_s > tolerance) {
      if (!out.empty()) {
        out.back().s = sum_s / out.back().node_count;
        out.back().displacement /= out.back().node_count;
      }
      out.emplace_back();
      first_s = s;
      sum_s = 0.0;
    }
    sum_s += s;
    out.back().displacement += u.segment<3>(3 * n);
    ++out.back().node_count;
  }
  if (!out.empty()) {
    out.back().s = sum_s / out.back().node_count;
    out.back().displacement /= out.back().node_count;
  }
  return out;
}

}  // namespace fedem::fe
