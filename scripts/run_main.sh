#!/usr/bin/env bash
# The main job: install what is missing, build, run the geogrid pullout test at 49 kPa
# (cases/pullout_49kPa.yaml) on two threads and draw its pullout curve (Fig. 5), the friction
# and bearing split (Fig. 8) and the displacement and tension profiles along the grid (Figs. 6
# and 7). Outputs go to results/: a run never replaces an earlier one (each gets its own name).
# About 5-10 minutes on a 2-core machine after the build (README). `--quick` runs the CI variant instead
# (cases/ci/pullout_49kPa.yaml: 0.2 m box, two pulls, about 15 s of CPU).
set -euo pipefail
case_file=cases/pullout_49kPa.yaml
if [[ "${1:-}" == "--quick" ]]; then case_file=cases/ci/pullout_49kPa.yaml; fi
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
mkdir -p results
out="results/$(basename "$case_file" .yaml)_$(date +%Y%m%d-%H%M%S).h5"
./build/bin/fedem-run "$case_file" --threads 2 -o "$out" --summary "${out%.h5}.json"
/usr/bin/python3 tools/plot_results.py "$out" --x clamp_displacement \
  --y clamp_force_per_width friction_resistance bearing_resistance
echo "main job: output $out, figures in ${out%.h5}_plots/"
