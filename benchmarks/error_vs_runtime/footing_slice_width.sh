#!/usr/bin/env bash
# The plane-strain slice of the footing cases (cases/footing_N*.yaml are 3 grid pitches thick in
# y, 81.8 mm, instead of the container's 0.3 m): does the slice width change the settlement curve?
# error_vs_runtime.sh on a CI footing case (30× D50, about 20 s of CPU for N = 0 at 2 pitches)
# at widths of 11 pitches (the whole 0.3 m strip, taken as the finest run), 6, 3 (the paper
# cases' slice) and 2 (the CI cases' slice), for several samples (seeds): the error of a slice
# against the full width is to be read against the scatter between samples of one width.
#
# Usage: benchmarks/error_vs_runtime/footing_slice_width.sh [-o DIR] [--case CASE.yaml]
#            [--widths "11 6 3 2"] [--sets "KEY=VALUE ..."] [SEED...]
#   --case    cases/ci/footing_N0.yaml (default), footing_N1.yaml or footing_N2.yaml: a case with
#             a grid gets the grid's width and member count across y too
#   --widths  the slice widths in grid pitches (default 11 6 3 2; 11 must be among them)
#   --sets    fedem-run --set overrides added to every run, e.g. the paper cases' 20× D50:
#             --sets "sample.generate.mean_radius=5.1e-3 sample.generate.radius_spread=1.0e-3"
#   SEED...   the samples (sample.generate.seed; default 6 7 8)
# Writes DIR/seed<S>/ (error_vs_runtime.sh's table.md, table.csv, runs) and DIR/settlement.md:
# the stage-end settlements of every width and seed side by side, with the mean and the spread
# (max - min) over the seeds at each width.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
python="${PYTHON:-/usr/bin/python3}"
out="footing_slice_width" extra="" case_file="$root/cases/ci/footing_N0.yaml" widths="11 6 3 2"
while [[ $# -gt 0 ]]; do
  case "$1" in
    -o) out="$2"; shift 2 ;;
    --case) case_file="$2"; shift 2 ;;
    --widths) widths="$2"; shift 2 ;;
    --sets) extra="$2"; shift 2 ;;
    *) break ;;
  esac
done
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(6 7 8)

# width_sets PITCHES: the --set overrides of a slice of PITCHES grid pitches (27.27 mm each): the
# box, the side wall y_max, the walls' points at mid-width, the footing's area B × W (B = 76 mm)
# and the stress column at mid-width; in a case with a grid, the grid's width and members across.
grid=0
grep -q '^fe:' "$case_file" && grid=1
width_sets() {
  local w h
  w="$(awk -v p="$1" 'BEGIN { printf "%.6f", p * 0.3 / 11 }')"
  h="$(awk -v w="$w" 'BEGIN { printf "%.6f", w / 2 }')"
  local sets="sample.generate.box_max=[0.3,$w,0.32] walls[0].point=[0.15,$h,0] walls[1].point=[0,$h,0.1]"
  sets+=" walls[2].point=[0.3,$h,0.1] walls[4].point=[0.15,$w,0.1] walls[5].point=[0.15,$h,0.17]"
  sets+=" walls[5].area=$(awk -v w="$w" 'BEGIN { printf "%.6e", 0.076 * w }') outputs.stress_cells[0].point=[0.15,$h,0.15]"
  [[ $grid -eq 0 ]] || sets+=" fe.geogrid.width=$w fe.geogrid.longitudinal_count=$1"
  echo "$sets"
}

for seed in "${seeds[@]}"; do
  variants=()
  for p in $widths; do variants+=("W$p: sample.generate.seed=$seed $extra $(width_sets "$p")"); done
  "$here/error_vs_runtime.sh" -o "$out/seed$seed" --finest W11 --x stage --y footing_settlement \
    "$case_file" "${variants[@]}"
done
"$python" "$here/slice_width_table.py" "$out" "${seeds[@]}" --case "$case_file" --sets "$extra" > "$out/settlement.md"
cat "$out/settlement.md"
