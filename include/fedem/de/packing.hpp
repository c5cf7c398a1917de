#pragma once
/// Dense packing to a target porosity in a box of smooth walls by radius expansion
/// (DESIGN §1.2), without gravity:
///
///  1. the spheres are placed at random, without overlaps, at radii s₀ r_i (s₀ < 1 chosen so
///     the loose solid fraction is `initial_solid_fraction`);
///  2. the common radius factor s grows by at most `growth_rate` per step, slowed in
///     proportion as the mean wall stress approaches `jamming_stress`. When the sample
///     jams before the target (stress at the limit and the unbalanced-force ratio below
///     `jamming_ratio`, or stalled for `jamming_steps`), the particle friction is multiplied
///     by `friction_reduction` so the grains slide into a denser arrangement under the wall
///     stress, and growth resumes. A jam without friction ends the packing unconverged: the
///     target lies below the frictionless jamming porosity of that box (walls loosen the
///     packing next to them, so a box of a few diameters cannot be as dense as a large one);
///  3. growth stops as soon as the porosity of the measurement region (the box, or the box
///     shrunk by `measurement_margin` on every side to leave out the looser layer along the
///     walls) is at or below the target. If the radii were drawn to fill (1 − n) of the box
///     (SizeDistribution::sample_volume) and the region is the whole box, that happens at
///     s ≈ 1; with a margin, at some s < 1, which the report gives. Then the particles'
///     friction is restored to its material value and the sample relaxes until the
///     unbalanced-force ratio is below `equilibrium_tolerance`.
///
/// Gravity is off throughout (the solver's gravity and damping are restored on return): the
/// sample is an isotropic, weightless packing held by the walls at about `jamming_stress`.
/// Walls should be frictionless (a wall material of friction 0, as the paper's smooth rigid
/// box). While friction is reduced, the rolling limit η_r is reduced by the same factor (a
/// rolling moment capped above the sliding limit would hold what friction no longer holds).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/de/sample_metrics.hpp"

namespace fedem::de {

class Solver;

/// A snapshot passed to PackingSettings::progress during the run.
struct PackingProgress {
  long step = 0;                  ///< steps since the start of packing
  bool relaxing = false;          ///< false while growing, true once the target is reached
  double radius_factor = 0.0;     ///< s
  double porosity = 0.0;          ///< porosity of the measurement region at the current radii
  double mean_wall_stress = 0.0;  ///< [Pa]
  double unbalanced_force_ratio = 0.0;
  double friction_factor = 1.0;   ///< current friction over the material's
};

struct PackingSettings {
  double target_porosity = 0.39;        ///< porosity n to reach (0.39 for the pullout sand) [-]
  double measurement_margin = 0.0;      ///< distance of the measurement region from the walls [m]
  double initial_solid_fraction = 0.30; ///< solid fraction of the random loose placement [-]
  int placement_attempts = 2000;        ///< random tries per sphere before giving up
  std::uint64_t seed = 1;               ///< placement seed
  double growth_rate = 5e-5;            ///< largest relative growth of s per step [-]
  int growth_interval = 10;             ///< steps between radius updates (each rebuilds lists)
  double jamming_stress = 5e3;          ///< mean wall stress at which growth stops [Pa]
  double jamming_ratio = 0.05;          ///< unbalanced-force ratio below which a stall is a jam
  long jamming_steps = 2000;            ///< a stall this long is a jam whatever the ratio
  double initial_friction_factor = 1.0; ///< friction during growth at the start, over the material's
  double friction_reduction = 0.5;      ///< friction factor applied at each jam, in (0, 1)
  double min_friction_factor = 1e-3;    ///< below this the friction is set to zero
  double equilibrium_tolerance = 0.01;  ///< unbalanced-force ratio of the relaxed sample
  double local_damping = -1.0;          ///< damping during preparation; < 0 keeps the solver's
  long max_steps = 2'000'000;           ///< limit on growth plus relaxation steps
  long progress_interval = 0;           ///< steps between progress calls (0: never)
  std::function<void(const PackingProgress&)> progress;  ///< optional observer
};

/// Outcome of pack_box (all measured at the end).
struct PackingReport {
  double porosity = 0.0;               ///< porosity of the measurement region (porosity())
  double box_porosity = 0.0;           ///< porosity of the whole box
  double radius_factor = 0.0;          ///< final radii over the radii asked for, s
  double unbalanced_force_ratio = 0.0;
  CoordinationStatistics coordination;
  double mean_wall_stress = 0.0;       ///< mean compressive normal stress on the six walls [Pa]
  double growth_friction_factor = 1.0; ///< friction factor in force when s reached 1
  int friction_reductions = 0;
  long growth_steps = 0;
  long relaxation_steps = 0;
  bool converged = false;              ///< target reached and sample relaxed within max_steps
  std::string message;                 ///< why it did not converge ("" if it did)
  double time_step = 0.0;              ///< Δt at the end [s]
  double time_step_bound = 0.0;        ///< its stability bound [s]
};

/// Add six fixed plane walls bounding `box` (normals inward) of material `wall_material`, each
/// with its face area set so Wall::normal_stress() is the stress on that face. With
/// `with_top` false the +z face is left open (deposition). Returns the first wall's index;
/// the order is −x, +x, −y, +y, −z, +z.
Index add_box_walls(Solver& solver, const Box& box, int wall_material, bool with_top = true);

/// Mean compressive normal stress over walls [first, last) of a solver [Pa].
double mean_wall_stress(const Solver& solver, Index first, Index last);

/// Pack spheres of radii `radii` [m] (material `material`) into `box` as described above.
/// The solver must hold no particles and no walls; its materials must contain `material` and
/// `wall_material`. On return the solver holds the packed sample and the box walls, and is
/// initialised and ready to step. Throws InputError on bad settings, or when the loose
/// placement fails (lower `initial_solid_fraction`).
PackingReport pack_box(Solver& solver, const Box& box, const std::vector<double>& radii, int material,
                       int wall_material, const PackingSettings& settings = {});

}  // namespace fedem::de
