#pragma once
/// Measurements of a granular sample: porosity in an axis-aligned box and coordination
/// numbers (all contacts, and mechanical, i.e. without rattlers).
#include <Eigen/Geometry>

#include "fedem/core/types.hpp"

namespace fedem::de {

struct ParticleSet;
class Solver;

/// Axis-aligned box [m], global frame: min() and max() corners.
using Box = Eigen::AlignedBox3d;

/// Volume of the part of the sphere (centre c, radius r) inside the box [m³].
///
/// Exact for a sphere wholly inside or outside the box and for one cut by a single face (one
/// spherical cap). A sphere cut by two or more faces (at an edge or corner) is integrated
/// slice by slice: each z-slice is a disc whose intersection with the box's rectangle has a
/// closed form, and the slices are summed by Gauss-Legendre quadrature on the pieces between
/// the heights where the disc meets an edge or a corner (relative error below about 1e-6).
double sphere_box_volume(const Vec3& c, double r, const Box& box);

/// Porosity of `box`: 1 − Σ_i V(sphere_i ∩ box) / V(box). A sphere cut by a face of the box
/// counts with the part inside it only; overlaps between spheres are not subtracted (the
/// usual DE convention: contact overlaps are a small fraction of a radius).
double porosity(const ParticleSet& particles, const Box& box);

/// Coordination numbers of the last force evaluation of a solver.
struct CoordinationStatistics {
  double coordination = 0.0;             ///< Z = 2 C / N, touching particle pairs C, walls excluded
  double mechanical_coordination = 0.0;  ///< Z_m = 2 C' / N' over the non-rattlers
  Index particles = 0;                   ///< N
  Index rattlers = 0;                    ///< N − N'
  Index pair_contacts = 0;               ///< C
  Index wall_contacts = 0;               ///< touching particle-wall contacts
};

/// Z and Z_m. A rattler is a particle with fewer than `min_contacts` touching contacts
/// (walls included: a sphere held by a wall is held) among particles that are not rattlers;
/// rattlers are removed repeatedly until none is left. The default 2 removes what cannot
/// carry load whatever the contact law (no contact, or a single contact whose force nothing
/// balances), as Thornton's mechanical coordination number does, applied until no such
/// particle is left. (4 = d + 1 would suit friction without rolling resistance; with rolling
/// resistance stable particles can have fewer.)
CoordinationStatistics coordination_statistics(const Solver& solver, int min_contacts = 2);

}  // namespace fedem::de
