#!/usr/bin/env bash
# Regenerate fedem-made reference curves on purpose (after a change that is meant to move them).
#
#   scripts/regenerate_reference.sh REF.csv
#       remake one reference from the recipe in its own header (# rerun: the fedem-run arguments,
#       # x:, # y:, # points:), run from the repository root.
#   scripts/regenerate_reference.sh CASE.yaml
#       remake every reference the case names that has a recipe (curves without one, e.g. those
#       derived from the paper's figures or digitised by a user, are left alone and listed).
#   scripts/regenerate_reference.sh --new REF.csv X Y [--points stage-ends|all] [--from-stage NAME] \
#       -- FEDEM_RUN_ARGS...
#       make a new reference: run fedem-run FEDEM_RUN_ARGS (a case path relative to the
#       repository root and its --set options; no spaces inside an argument) and export X, Y
#       (from the start of stage NAME on: the case's reference then says from_stage: NAME).
#
# The header records the case, resolution (elements, particles), command, commit, machine load
# and run time (apps/fedem-reference). Build first (scripts/build.sh); FEDEM_BUILD (default build)
# names the build folder. The commit recorded is HEAD, with "+changes" if the tree is dirty: commit
# the code change first, then regenerate, then commit the references.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
build="${FEDEM_BUILD:-build}"
run="$build/bin/fedem-run"
export_ref="$build/bin/fedem-reference"
for exe in "$run" "$export_ref"; do
  [[ -x "$exe" ]] || { echo "regenerate_reference: $exe not built (run scripts/build.sh)" >&2; exit 2; }
done

commit="$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
if ! git diff --quiet HEAD -- src include apps 2>/dev/null; then commit="$commit+changes"; fi

# make REF X Y POINTS FROM_STAGE ARGS...: run, then export (FROM_STAGE "" = every stage).
make_reference() {
  local ref="$1" x="$2" y="$3" points="$4" from_stage="$5"
  shift 5
  local from=()
  [[ -n "$from_stage" ]] && from=(--from-stage "$from_stage")
  local work
  work="$(mktemp -d)"
  local load
  load="$(cut -d' ' -f1-3 /proc/loadavg)"
  echo "regenerate_reference: $ref <- fedem-run $* (load $load)"
  OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}" \
    "$run" "$@" -o "$work/out.h5" --summary "$work/summary.json" --quiet
  "$export_ref" "$work/out.h5" --x "$x" --y "$y" --points "$points" "${from[@]}" -o "$ref" --overwrite \
    --rerun "$*" --commit "$commit" --resolution "${RESOLUTION:-the case file with the --set overrides of the command}" \
    --note "machine load (1, 5, 15 min) at the start: $load; OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}; $(nproc --all) cores"
  rm -rf "$work"
  echo "regenerate_reference: wrote $ref"
}

# RESOLUTION (environment) replaces the resolution line's text.
# header FILE KEY: the value of a '# KEY: value' header line ("" if none).
header() { sed -n "s/^# $2: //p" "$1" | head -n 1; }

from_recipe() {
  local ref="$1" rerun x y points from_stage
  rerun="$(header "$ref" rerun)"
  x="$(header "$ref" x)"
  y="$(header "$ref" y)"
  from_stage="$(header "$ref" "from stage")"
  points="$(sed -n 's/^# points: [0-9]* \(stage ends\|records\) .*/\1/p' "$ref" | head -n 1)"
  [[ "$points" == "records" ]] && points=all || points=stage-ends
  if [[ -z "$rerun" || -z "$x" || -z "$y" ]]; then
    echo "regenerate_reference: $ref has no recipe (# rerun, # x, # y): not made by fedem-reference, left alone" >&2
    return 1
  fi
  # shellcheck disable=SC2086  # the recipe is a word list by construction
  make_reference "$ref" "$x" "$y" "$points" "$from_stage" $rerun
}

case "${1:-}" in
  --new)
    shift
    [[ $# -ge 4 ]] || { echo "usage: $0 --new REF.csv X Y [--points P] [--from-stage NAME] -- FEDEM_RUN_ARGS..." >&2; exit 2; }
    ref="$1" x="$2" y="$3" points=stage-ends from_stage=""
    shift 3
    while [[ "${1:-}" == --points || "${1:-}" == --from-stage ]]; do
      if [[ "$1" == --points ]]; then points="$2"; else from_stage="$2"; fi
      shift 2
    done
    [[ "${1:-}" == "--" ]] && shift
    make_reference "$ref" "$x" "$y" "$points" "$from_stage" "$@"
    ;;
  *.csv)
    from_recipe "$1"
    ;;
  *.yaml | *.yml)
    # The case's references, listed by fedem-run (resolved paths, tab separated).
    status=0
    while IFS=$'\t' read -r name file _x _y; do
      rel="$(realpath --relative-to="$root" "$file")"
      if grep -q '^# rerun: ' "$file"; then
        from_recipe "$rel" || status=1
      else
        echo "regenerate_reference: $name ($rel) is not a fedem-made curve: left alone"
      fi
    done < <("$run" "$1" --list-references)
    exit "$status"
    ;;
  *)
    sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
    exit 2
    ;;
esac
