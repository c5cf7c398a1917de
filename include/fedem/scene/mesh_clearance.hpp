#pragma once
/// Clearing a sample around an FE mesh: a sample packed or deposited without the structure
/// (the pullout sand, the footing sand) has spheres where the geogrid now sits. They are
/// removed before the first step, so that no contact starts with a large overlap.
#include "fedem/de/material.hpp"
#include "fedem/de/particles.hpp"
#include "fedem/fe/mesh.hpp"

namespace fedem::scene {

/// Remove every sphere that reaches into the axis-aligned bounding box of an element (reference
/// coordinates): exact for the generator's box-shaped geogrid elements, conservative for a
/// distorted Gmsh element. Surviving spheres keep their order, radius and material; velocities
/// and forces are reset (call before the solver's initialize()). Returns the number removed.
Index remove_spheres_overlapping(const fe::Mesh& mesh, const de::MaterialTable& materials, de::ParticleSet& particles);

}  // namespace fedem::scene
