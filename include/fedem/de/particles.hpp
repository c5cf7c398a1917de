#pragma once
/// Spheres stored as a structure of arrays (STYLE §6). Every array has size(); index i is
/// the particle's local index, `id[i]` its global identity (stable under reordering and,
/// later, across MPI ranks).
#include <cstdint>
#include <vector>

#include "fedem/core/saved_fields.hpp"
#include "fedem/core/types.hpp"

namespace fedem::de {

class MaterialTable;

/// Per-particle motion flags.
enum ParticleFlags : std::uint8_t {
  kFree = 0,
  kFixed = 1,  ///< kinematic: position and velocities are not integrated, no damping
};

struct ParticleSet {
  std::vector<Vec3> position;          ///< centre [m]
  std::vector<Vec3> velocity;          ///< translational velocity at the last half step [m/s]
  std::vector<Vec3> angular_velocity;  ///< [rad/s], global frame
  std::vector<Vec3> force;             ///< resultant contact force of the current step [N]
  std::vector<Vec3> torque;            ///< resultant contact moment about the centre [N m]
  std::vector<double> radius;          ///< [m]
  std::vector<double> mass;            ///< [kg]
  std::vector<double> inertia;         ///< moment of inertia 2/5 m r² [kg m²]
  std::vector<int> material;           ///< id in the scene's MaterialTable
  std::vector<std::uint8_t> flags;     ///< ParticleFlags
  std::vector<GlobalId> id;            ///< global identity

  [[nodiscard]] Index size() const { return static_cast<Index>(radius.size()); }
  [[nodiscard]] bool empty() const { return radius.empty(); }

  /// Append a solid sphere at rest; mass and inertia follow from the material's density.
  Index add(const Vec3& x, double r, int material_id, const MaterialTable& materials);
  /// Change a radius and update mass and inertia from the material's density.
  void set_radius(Index i, double r, const MaterialTable& materials);
  /// Reserve storage for n particles.
  void reserve(Index n);
  /// Permute: new particle k is old particle order[k].
  void reorder(const std::vector<Index>& order);
  /// Remove all particles.
  void clear();

  template <class F>
  static constexpr void saved_fields(F&& f) {
    f("position", &ParticleSet::position);
    f("velocity", &ParticleSet::velocity);
    f("angular_velocity", &ParticleSet::angular_velocity);
    f("force", &ParticleSet::force);
    f("torque", &ParticleSet::torque);
    f("radius", &ParticleSet::radius);
    f("mass", &ParticleSet::mass);
    f("inertia", &ParticleSet::inertia);
    f("material", &ParticleSet::material);
    f("flags", &ParticleSet::flags);
    f("id", &ParticleSet::id);
  }
};
static_assert(lists_every_member<ParticleSet>());

/// Mass and inertia of a solid sphere of radius r and density rho.
inline double sphere_mass(double r, double rho) { return rho * (4.0 / 3.0) * 3.14159265358979323846 * r * r * r; }
inline double sphere_inertia(double m, double r) { return 0.4 * m * r * r; }

}  // namespace fedem::de
