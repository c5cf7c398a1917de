#pragma once
/// Loose samples for a settling stage: one sphere per cell of a cubic lattice, radii drawn from
/// a distribution, centres jittered within the lattice gap so that no two spheres overlap.
/// Deterministic for a seed (std::mt19937_64, whose sequence the standard fixes, and our own
/// transforms of its output).
#include "fedem/de/particles.hpp"
#include "fedem/scene/case_description.hpp"

namespace fedem::scene {

/// Largest and smallest radius the distribution can draw [m] (normal: truncated at ±2σ).
double largest_radius(const SampleGeneration& g);
double smallest_radius(const SampleGeneration& g);

/// Number of lattice sites in the box (spacing 2 r_max (1 + lattice_gap)); saturates at 2^62.
long lattice_particle_count(const SampleGeneration& g);

/// Append the sample to `particles` with material `material_id`.
void generate_lattice_sample(const SampleGeneration& g, int material_id, const de::MaterialTable& materials,
                             de::ParticleSet& particles);

}  // namespace fedem::scene
