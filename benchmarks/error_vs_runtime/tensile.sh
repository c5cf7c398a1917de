#!/usr/bin/env bash
# error_vs_runtime.sh on the in-air tensile cases (FE only): mesh resolution and relaxation
# settings of cases/tensile_SS1.yaml (or SS0). FE-only cases have no particles and no coupling, so
# the knobs are the mesh (elements along / across a rib, through the thickness), the residual
# tolerance of the stages and the fictitious mass scale s (Δt / stable bound = 1/√s, the FE
# counterpart of the time-step safety factor). The finest run is a refined mesh at a tight
# residual. Usage: benchmarks/error_vs_runtime/tensile.sh [SS1|SS0] [-o DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
grid="${1:-SS1}"
shift || true
exec "$here/error_vs_runtime.sh" "$@" --finest finest "$root/cases/tensile_$grid.yaml" \
  "finest: fe.geogrid.elements_along=8 fe.geogrid.elements_across=2 fe.geogrid.elements_through_thickness=2 stages[*].tolerances.fe_residual=1e-7" \
  "refined_2x8: fe.geogrid.elements_along=8 fe.geogrid.elements_across=2" \
  "paper: " \
  "paper_res1e-5: stages[*].tolerances.fe_residual=1e-5" \
  "paper_res1e-4: stages[*].tolerances.fe_residual=1e-4" \
  "paper_res1e-3: stages[*].tolerances.fe_residual=1e-3" \
  "paper_mass2: fe.mass_scale=2" \
  "paper_mass4: fe.mass_scale=4" \
  "coarse_2along: fe.geogrid.elements_along=2"
