#include "fedem/de/particles.hpp"

#include <cmath>

#include "fedem/core/error.hpp"
#include "fedem/de/material.hpp"

namespace fedem::de {

Index ParticleSet::add(const Vec3& x, double r, int material_id, const MaterialTable& materials) {
  if (!(r > 0.0) || !std::isfinite(r)) throw InputError("particle radius must be finite and > 0");
  if (material_id < 0 || material_id >= materials.size()) throw InputError("particle material id out of range");
  const double m = sphere_mass(r, materials[material_id].density);
  position.push_back(x);
  velocity.push_back(Vec3::Zero());
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(sphere_inertia(m, r));
  material.push_back(material_id);
  flags.push_back(kFree);
  id.push_back(static_cast<GlobalId>(id.size()));
  return size() - 1;
}

void ParticleSet::set_radius(Index i, double r, const MaterialTable& materials) {
  const auto k = static_cast<std::size_t>(i);
  radius[k] = r;
  mass[k] = sphere_mass(r, materials[material[k]].density);
  inertia[k] = sphere_inertia(mass[k], r);
}

void ParticleSet::reserve(Index n) {
  const auto k = static_cast<std::size_t>(n);
  position.reserve(k); velocity.reserve(k); angular_velocity.reserve(k);
  force.reserve(k); torque.reserve(k); radius.reserve(k); mass.reserve(k);
  inertia.reserve(k); material.reserve(k); flags.reserve(k); id.reserve(k);
}

namespace {
template <class T>
void permute(std::vector<T>& v, const std::vector<Index>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[static_cast<std::size_t>(order[k])];
  v.swap(out);
}
}  // namespace

void ParticleSet::reorder(const std::vector<Index>& order) {
  FEDEM_VERIFY(order.size() == radius.size(), "reorder: permutation size differs from particle count");
  permute(position, order); permute(velocity, order); permute(angular_velocity, order);
  permute(force, order); permute(torque, order); permute(radius, order); permute(mass, order);
  permute(inertia, order); permute(material, order); permute(flags, order); permute(id, order);
}

void ParticleSet::clear() { *this = ParticleSet{}; }

}  // namespace fedem::de
