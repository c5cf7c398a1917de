#pragma once
// The scene of fedem-bench-coupled, described as a case (scene::CaseDescription) so that it is
// prepared by the same library code as cases/ci/pullout_49kPa.yaml: the pullout sand of Table 1
// packed to n = 0.39 separately in the slabs below and above a strip of the SS-1 grid
// (coupling.sample_placement: split), then consolidated by servo walls at the bottom and top
// (the air bags) until the DE unbalanced-force ratio, the servo stress error and the FE
// residual ratio are under their tolerances. Plan and grid are the CI pullout's (0.2 × 0.075 m
// box, 6 transverse × 2 longitudinal members, the first 30 mm behind the front wall); the
// slabs' height follows the requested number of spheres.
#include <string>

#include "fedem/scene/case_description.hpp"

namespace fedem::bench {

struct SlabParams {
  long particles = 4000;        ///< requested spheres, both slabs together (the pack draws by volume)
  double mean_radius = 2.55e-3; ///< [m]: 15× D50 of Silica Sand No. 5, the paper's up-scaling
  double radius_spread = 0.5e-3;  ///< standard deviation of the radius [m] (diameter 1.0 mm)
  long seed = 49;
  double stress = 49e3;         ///< σ_v of the servo walls [Pa]
  int substeps = 10;            ///< DE steps per FE step n (relaxation masses), as the pullout cases
  double tolerance = 0.01;      ///< DE unbalanced-force ratio of the settled slab
  double fe_tolerance = 1e-3;   ///< FE residual ratio of the settled slab
  long max_settle_steps = 300000;  ///< DE steps of the consolidation at most
};

/// The parameters that fix the settled state, as one line (a saved state must match it).
std::string slab_identity(const SlabParams& p);

/// The case: materials, box, grid, a packed split sample and one consolidation stage. Throws
/// InputError naming the option if the slabs would be thinner than the largest sphere.
scene::CaseDescription slab_case(const SlabParams& p);

}  // namespace fedem::bench
