#!/usr/bin/env bash
# The plane-strain slice of the footing cases (cases/footing_N*.yaml are 3 grid pitches thick in
# y, 81.8 mm, instead of the container's 0.3 m): does the slice width change the settlement curve?
# error_vs_runtime.sh on cases/ci/footing_N0.yaml (30× D50, about 20 s of CPU at 2 pitches)
# at widths of 11 pitches (the whole 0.3 m strip, taken as the finest run), 6, 3 (the paper
# cases' slice) and 2 (the CI cases' slice), for several samples (seeds): the error of a slice
# against the full width is to be read against the scatter between samples of one width.
#
# Usage: benchmarks/error_vs_runtime/footing_slice_width.sh [-o DIR] [--sets "KEY=VALUE ..."] [SEED...]
#   --sets   fedem-run --set overrides added to every run, e.g. the paper cases' 20× D50:
#            --sets "sample.generate.mean_radius=5.1e-3 sample.generate.radius_spread=1.0e-3"
#   SEED...  the samples (sample.generate.seed; default 6 7 8)
# Writes DIR/seed<S>/ (error_vs_runtime.sh's table.md, table.csv, runs) and DIR/settlement.md:
# the stage-end settlements of every width and seed side by side, with the mean and the spread
# (max - min) over the seeds at each width.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
python="${PYTHON:-/usr/bin/python3}"
out="footing_slice_width" extra=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -o) out="$2"; shift 2 ;;
    --sets) extra="$2"; shift 2 ;;
    *) break ;;
  esac
done
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(6 7 8)

# width_sets PITCHES: the --set overrides of a slice of PITCHES grid pitches (27.27 mm each): the
# box, the side wall y_max, the walls' points at mid-width, the footing's area B × W (B = 76 mm)
# and the stress column at mid-width.
width_sets() {
  local w h
  w="$(awk -v p="$1" 'BEGIN { printf "%.6f", p * 0.3 / 11 }')"
  h="$(awk -v w="$w" 'BEGIN { printf "%.6f", w / 2 }')"
  echo "sample.generate.box_max=[0.3,$w,0.32] walls[0].point=[0.15,$h,0] walls[1].point=[0,$h,0.1]" \
    "walls[2].point=[0.3,$h,0.1] walls[4].point=[0.15,$w,0.1] walls[5].point=[0.15,$h,0.17]" \
    "walls[5].area=$(awk -v w="$w" 'BEGIN { printf "%.6e", 0.076 * w }') outputs.stress_cells[0].point=[0.15,$h,0.15]"
}

for seed in "${seeds[@]}"; do
  "$here/error_vs_runtime.sh" -o "$out/seed$seed" --finest W11 --x stage --y footing_settlement \
    "$root/cases/ci/footing_N0.yaml" \
    "W11: sample.generate.seed=$seed $extra $(width_sets 11)" \
    "W6: sample.generate.seed=$seed $extra $(width_sets 6)" \
    "W3: sample.generate.seed=$seed $extra $(width_sets 3)" \
    "W2: sample.generate.seed=$seed $extra $(width_sets 2)"
done
"$python" "$here/slice_width_table.py" "$out" "${seeds[@]}" --sets "$extra" > "$out/settlement.md"
cat "$out/settlement.md"
