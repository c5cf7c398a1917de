#pragma once
/// Gravitational deposition in layers (DESIGN §1.2; the footing sand was rained in 25 mm
/// layers, paper §4). For each layer:
///
///  1. draw diameters whose solid volume fills `layer_thickness` of the box's plan area at
///     `expected_porosity`, and place them at random, without overlaps, as a loose cloud of
///     solid fraction `cloud_solid_fraction` starting `release_gap` above the bed surface;
///  2. let them fall under the solver's gravity onto the bed and settle until the
///     unbalanced-force ratio is below `equilibrium_tolerance` (checked only after the free-fall
///     time of the cloud's top, and only while some sphere touches, so particles still in the
///     air cannot pass as settled);
///  3. call the between-layers hook, e.g. to lay a geogrid at the new surface.
#include <cstdint>
#include <functional>
#include <vector>

#include "fedem/core/types.hpp"
#include "fedem/de/sample_metrics.hpp"

namespace fedem::de {

class Solver;
class SizeDistribution;

struct DepositionSettings {
  double layer_thickness = 0.025;      ///< settled thickness aimed at per layer [m]
  double expected_porosity = 0.40;     ///< porosity used to size each layer's solid volume [-]
  double cloud_solid_fraction = 0.25;  ///< solid fraction of the released cloud [-]
  double release_gap = 0.0;            ///< cloud bottom above the bed surface [m]; 0 = d_max
  int placement_attempts = 2000;       ///< random tries per sphere
  std::uint64_t seed = 1;              ///< sizes and placement; layer k uses a seed derived from it
  int first_layer = 0;                 ///< layer k draws as layer first_layer + k of a longer deposit
  double equilibrium_tolerance = 0.01; ///< unbalanced-force ratio of a settled layer
  int check_interval = 100;            ///< steps between convergence checks
  long max_steps_per_layer = 1'000'000;
  /// Advances the scene by n DE steps; empty = solver.run(n). A coupled scene (a geogrid laid
  /// by the hook) passes its own stepper so the grid takes part in the settling.
  std::function<void(Solver&, long)> advance;
};

/// The state after one layer has settled.
struct LayerReport {
  int layer = 0;                      ///< 0-based
  Index added = 0;                    ///< spheres released in this layer
  Index particles = 0;                ///< spheres in the bed now
  double surface = 0.0;               ///< bed surface: highest sphere top z + r [m]
  double bed_porosity = 0.0;          ///< porosity of the box slab from the floor to surface − d_max
  double unbalanced_force_ratio = 0.0;
  long steps = 0;                     ///< steps this layer took
  bool settled = false;               ///< reached the tolerance within max_steps_per_layer
};

struct DepositionReport {
  std::vector<LayerReport> layers;
  bool converged = false;             ///< every layer settled
};

/// Called after each settled layer with the solver (which it may change: add walls, fix
/// particles, ...) and the layer's report.
using LayerHook = std::function<void(Solver&, const LayerReport&)>;

/// Deposit `layers` layers of spheres of material `material` into the box's plan area. The
/// floor is box.min().z; box.max().z is the height no released cloud may exceed. If the solver
/// has no walls, five fixed walls of `wall_material` are added (the box without its top).
/// Gravity is the solver's (its z component must be negative). The solver may start with
/// particles (a bed to deposit onto). Throws InputError on bad settings or when a cloud does
/// not fit under the box top.
DepositionReport deposit_layers(Solver& solver, const Box& box, const SizeDistribution& sizes, int material,
                                int wall_material, int layers, const DepositionSettings& settings = {},
                                const LayerHook& after_layer = {});

}  // namespace fedem::de
