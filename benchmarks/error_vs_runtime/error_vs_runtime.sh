#!/usr/bin/env bash
# Error against run time: run one case at several resolutions (--set variants), then tabulate and
# plot each run's error against the finest run and against every reference curve the case names,
# against its wall time. Not run by CI (runs take as long as the variants ask for).
#
#   benchmarks/error_vs_runtime/error_vs_runtime.sh [options] CASE.yaml VARIANT...
#
# VARIANT is "LABEL" (the case as it is) or "LABEL: key=value key=value ..." (fedem-run --set
# overrides, separated by spaces; "stages[*].key=value" is expanded to every stage). Options:
#   -o DIR            output folder (default: error_vs_runtime_<case name>)
#   --x X --y Y       the curve compared with the finest run (default: the case's first reference)
#   --points P        stage-ends (default: the converged stage-end states) or all (every record)
#   --finest LABEL    the run taken as converged (default: the first variant)
#   --threads N       fedem-run --threads (default 1, so runs do not compete for the 2 cores)
#   --keep            keep existing run outputs in DIR instead of running them again
# Writes DIR/<label>.h5 and .json (each run), DIR/table.csv, DIR/table.md and
# DIR/error_vs_runtime.png (analyse.py, Debian's /usr/bin/python3 with python3-h5py and
# python3-matplotlib). Wall times depend on the machine's load: the table records the load
# average at the start of every run.
#
# The same script serves any case: for a pullout or footing case, vary e.g.
#   "coarse: sample.generate.mean_radius=..." "safety: run.time_step_safety=0.2" "n4: coupling.n_substeps=4"
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
run="${FEDEM_RUN:-$root/build/bin/fedem-run}"
python="${PYTHON:-/usr/bin/python3}"
out="" x="" y="" points="stage-ends" finest="" threads=1 keep=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    -o) out="$2"; shift 2 ;;
    --x) x="$2"; shift 2 ;;
    --y) y="$2"; shift 2 ;;
    --points) points="$2"; shift 2 ;;
    --finest) finest="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "error_vs_runtime: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[[ $# -ge 2 ]] || { echo "usage: $0 [options] CASE.yaml VARIANT... (--help)" >&2; exit 2; }
[[ -x "$run" ]] || { echo "error_vs_runtime: $run not built (scripts/build.sh)" >&2; exit 2; }
case_file="$1"
shift
name="$(basename "$case_file" .yaml)"
out="${out:-error_vs_runtime_$name}"
mkdir -p "$out"
if [[ -z "$x" || -z "$y" ]]; then
  first="$("$run" "$case_file" --list-references | head -n 1)"
  [[ -n "$first" ]] || { echo "error_vs_runtime: the case names no reference; give --x and --y" >&2; exit 2; }
  x="$(cut -f3 <<< "$first")"
  y="$(cut -f4 <<< "$first")"
fi
stages="$("$run" "$case_file" --check | sed -n 's/.* \([0-9]*\) stages,.*/\1/p')"

runs="$out/runs.tsv"
printf 'label\tsets\th5\tjson\tload\n' > "$runs"
for variant in "$@"; do
  label="${variant%%:*}"
  sets=""
  [[ "$variant" == *:* ]] && sets="${variant#*:}"
  sets="${sets#"${sets%%[![:space:]]*}"}"  # without leading spaces
  args=()
  for kv in $sets; do
    if [[ "$kv" == stages\[\*\].* ]]; then
      for ((s = 0; s < stages; ++s)); do args+=(--set "stages[$s].${kv#stages\[\*\].}"); done
    else
      args+=(--set "$kv")
    fi
  done
  h5="$out/$label.h5" json="$out/$label.json"
  if [[ $keep -eq 0 || ! -f "$json" ]]; then
    load="$(cut -d' ' -f1 /proc/loadavg)"
    echo "error_vs_runtime: $label: fedem-run $case_file ${args[*]:-} (load $load)"
    OMP_NUM_THREADS="$threads" OMP_WAIT_POLICY=passive \
      "$run" "$case_file" "${args[@]}" --threads "$threads" -o "$h5" --summary "$json" --overwrite --quiet
    echo "$load" > "$out/$label.load"
  else  # a kept run: the load at its own start, if it was recorded
    load="$(cat "$out/$label.load" 2>/dev/null || echo '?')"
  fi
  printf '%s\t%s\t%s\t%s\t%s\n' "$label" "$sets" "$label.h5" "$label.json" "$load" >> "$runs"
done
"$python" "$here/analyse.py" "$out" --x "$x" --y "$y" --points "$points" ${finest:+--finest "$finest"} \
  --case "$case_file"
