#pragma once
/// Dense samples for a case (`sample.generate.method: pack | deposit`, DESIGN §1.2): packed to
/// a target porosity by radius expansion (de::pack_box, the pullout sand at n = 0.39), or
/// deposited under gravity in layers (de::deposit_layers, the footing sand rained in 25 mm
/// layers). Both run in a preparation solver of their own with smooth walls around the
/// generation box (frictionless: walls only confine, paper §3.2), then the spheres' positions
/// and radii are handed to the scene, which starts them with fresh contacts (no tangential
/// history) inside its own walls.
#include <string>

#include "fedem/de/material.hpp"
#include "fedem/de/particles.hpp"
#include "fedem/de/size_distribution.hpp"
#include "fedem/scene/case_description.hpp"

namespace fedem::scene {

/// What the preparation reached (all measured at its end).
struct SamplePreparationReport {
  PackingMethod method = PackingMethod::kLattice;
  double porosity = 0.0;       ///< pack: of the measurement region; deposit: of the bed below surface − d_max [-]
  double surface = 0.0;        ///< deposit: bed surface, highest sphere top [m]
  double unbalanced_force_ratio = 0.0;
  long steps = 0;              ///< DE steps of the preparation
  long levelled = 0;           ///< deposit: spheres removed above the level (deposit.level, split slabs)
  bool converged = true;       ///< pack: target reached and relaxed; deposit: every layer settled
  std::string message;         ///< why not converged ("" if it did)
};

/// The diameter distribution of a pack or deposit generation: normal (mean 2 r̄, standard
/// deviation 2 s, truncated at ±2σ as the lattice's radii) or a sieve curve times the up-scaling
/// factor. Throws InputError for a uniform distribution (pack and deposit draw by volume).
de::SizeDistribution diameter_distribution(const SampleGeneration& g);

/// Expected number of spheres of a pack or deposit generation (memory estimate).
long prepared_particle_count(const SampleGeneration& g);

/// Prepare the sample and append its spheres (material `material_id` of `materials`) to
/// `particles`. `run` gives the damping and time-step settings; gravity is used by deposit.
SamplePreparationReport prepare_dense_sample(const SampleGeneration& g, const de::Material& particle, const RunSettings& run,
                                             int material_id, const de::MaterialTable& materials,
                                             de::ParticleSet& particles);

}  // namespace fedem::scene
