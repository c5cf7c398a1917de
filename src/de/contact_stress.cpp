#include "fedem/de/contact_stress.hpp"

#include "fedem/de/solver.hpp"

namespace fedem::de {

CellStress contact_stress(const Solver& solver, const Box& cell) {
  const ParticleSet& p = solver.particles();
  CellStress out;
  const ContactList& pairs = solver.pair_contacts();
  for (Index c = 0; c < pairs.size(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (pairs.normal_stiffness[k] <= 0.0) continue;
    const auto a = static_cast<std::size_t>(pairs.a[k]), b = static_cast<std::size_t>(pairs.b[k]);
    const Vec3 l = p.position[a] - p.position[b];  // branch vector, B to A [m]
    const double dist = l.norm();
    const double overlap = p.radius[a] + p.radius[b] - dist;
    const Vec3 x_c = p.position[a] - (p.radius[a] - 0.5 * overlap) / dist * l;  // contact point
    if (!cell.contains(x_c)) continue;
    out.stress += pairs.force[k] * l.transpose();
    ++out.contacts;
  }
  const ContactList& walls = solver.wall_contacts();
  for (Index c = 0; c < walls.size(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (walls.normal_stiffness[k] <= 0.0) continue;
    const auto a = static_cast<std::size_t>(walls.a[k]);
    const Wall& w = solver.walls()[static_cast<std::size_t>(walls.b[k])];
    // The contact point is taken on the wall's plane (the centre's projection): then a cell
    // bounded by walls averages exactly to their tractions (σ V = Σ F ⊗ x over the boundary).
    const Vec3 l = w.distance(p.position[a]) * w.normal;  // contact point to centre [m]
    if (!cell.contains(Vec3(p.position[a] - l))) continue;
    out.stress += walls.force[k] * l.transpose();
    ++out.contacts;
  }
  out.stress /= cell.volume();
  return out;
}

}  // namespace fedem::de
