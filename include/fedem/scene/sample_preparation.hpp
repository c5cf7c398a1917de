#pragma once
/// Dense samples for a case (`sample.generate.method: pack | deposit`, DESIGN §1.2): packed to
/// a target porosity by radius expansion (de::pack_box, the pullout sand at n = 0.39), or
/// deposited under gravity in layers (de::deposit_layers, the footing sand rained in 25 mm
/// layers). Both run in a preparation solver of their own with smooth walls around the
/// generation box (frictionless: walls only confine, paper §3.2), then the spheres' positions
/// and radii are handed to the scene, which starts them with fresh contacts (no tangential
/// history) inside its own walls.
#include <functional>
#include <string>
#include <vector>

#include "fedem/de/deposition.hpp"
#include "fedem/de/material.hpp"
#include "fedem/de/particles.hpp"
#include "fedem/de/sample_metrics.hpp"
#include "fedem/de/size_distribution.hpp"
#include "fedem/de/solver_state.hpp"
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

/// A deposit stopped between two settled layers: what continues it bit for bit (checkpoints of
/// a long preparation). Each layer draws from a seed of its own index, so the preparation
/// solver's state and the counters are all there is.
struct DepositProgress {
  int layers_done = 0;      ///< layers settled so far
  long steps = 0;           ///< DE steps of those layers
  bool converged = true;    ///< every one of them settled
  de::LayerReport last;     ///< the report of the last of them (a deposit that ends with it reports it)
  de::SolverState solver;   ///< the preparation solver after the last of them
};

/// What determines a deposit's bed after each of its layers, as text: the generation (its plan,
/// floor, sizes, seed and raining settings, not its layer count, level or cloud cap, which do not
/// change the layers rained so far), the particle material, the run's stepping settings and the
/// fedem version. Two slabs with the same key rain the same first layers, bit for bit: a split
/// deposit's lower slab (coupling.sample_placement split) and the undivided deposit of the same
/// sand (the footing cases N = 0, 1, 2). Empty for a slab that starts on a grid (first_layer > 0).
std::string deposit_bed_key(const SampleGeneration& g, const de::Material& particle, const RunSettings& run);

/// Optional hooks of a deposit preparation. `resume` continues an earlier preparation of the same
/// generation from its progress; `after_layer` is called after every settled layer with the
/// counters (`solver` left empty) and the preparation solver, whose save_state() completes
/// them. `after_layer` may throw to stop the preparation (fedem-run's checkpoint and interrupt).
struct DepositHooks {
  const DepositProgress* resume = nullptr;
  std::function<void(const DepositProgress& counters, const de::Solver& preparation)> after_layer;
};

/// The grid a deposit slab is rained onto with coupling.sample_placement rain_through, as the
/// test's sand was rained onto the grid laid on the levelled sand (paper §4.1): the grid's
/// elements as rigid blocks, and the sand already placed under it, held fixed. The falling sand
/// meets the ribs and, through the apertures (74 % of the SS-0 grid's plan), the sand below.
/// Raining onto a smooth plane at the grid's upper face instead (split) leaves a band of loose
/// sand about one sphere diameter thick at every grid.
struct RainThrough {
  std::vector<de::Box> grid;  ///< the grid's elements (their bounding boxes) [m]
  double grid_bottom = 0.0;   ///< z of the grid's lower face, where the sand under it was levelled [m]
};

/// Prepare the sample and append its spheres (material `material_id` of `materials`) to
/// `particles`. `run` gives the damping and time-step settings; gravity is used by deposit.
/// `hooks` apply to deposits only (a pack has no point between which to stop). A deposit with
/// `rain` is rained onto its grid: the spheres of `particles` within two largest diameters under
/// the grid's lower face take part, fixed, and its elements are smooth blocks (the box floor lies
/// under the held spheres).
SamplePreparationReport prepare_dense_sample(const SampleGeneration& g, const de::Material& particle, const RunSettings& run,
                                             int material_id, const de::MaterialTable& materials,
                                             de::ParticleSet& particles, const DepositHooks& hooks = {},
                                             const RainThrough* rain = nullptr);

}  // namespace fedem::scene
