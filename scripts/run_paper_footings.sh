#!/usr/bin/env bash
# The paper-scale strip footings N = 0, 1, 2 (cases/footing_N*.yaml, about 5 h of CPU each),
# run or resumed, one thread each, in FOLDER (default results/paper_footings).
#
#  - Every run writes its checkpoint every 10 minutes (--checkpoint-every), so run this script
#    again after a stop of any kind: a finished case is left alone, an interrupted one resumes
#    from its checkpoint, bit for bit.
#  - The three share a deposit cache (FOLDER/beds, about 1.5 GB): N = 0 rains the 36 layers and
#    stores its bed after each; N = 2 starts once the 34-layer bed is there and N = 1 once the
#    35-layer bed is (the layers under their grids), instead of raining them again.
#
#  - Once all three have finished, the paper's footing statements (§4.2, Figs. 11-13:
#    tests/regression/paper_statements_test.cpp, the tests CI runs on the cases/ci outputs) are
#    checked on these outputs: FOLDER/statements.txt (a failure prints the figures).
#
# Usage: bash scripts/run_paper_footings.sh [FOLDER]   (after scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
folder="${1:-results/paper_footings}"
beds="$folder/beds"
run="${FEDEM_RUN:-./build/bin/fedem-run}"
mkdir -p "$folder"

# run_case NAME: start, resume, or skip (finished: an output without a checkpoint).
run_case() {
  local name=$1 out="$folder/$1.h5"
  local args=(--threads 1 --checkpoint-every 10 --deposit-cache "$beds" -o "$out" --summary "$folder/$name.json")
  if [[ -f "$out.checkpoint" ]]; then
    echo "$name: resuming from $out.checkpoint"
    OMP_WAIT_POLICY=passive "$run" "cases/$name.yaml" "${args[@]}" --resume > "$folder/$name.$(date +%Y%m%d-%H%M%S).log" 2>&1
  elif [[ -f "$out" ]]; then
    echo "$name: $out exists without a checkpoint (finished, or stopped without one): left alone"
  else
    echo "$name: starting"
    OMP_WAIT_POLICY=passive "$run" "cases/$name.yaml" "${args[@]}" > "$folder/$name.$(date +%Y%m%d-%H%M%S).log" 2>&1
  fi
}

# wait_for_bed LAYERS: until N = 0's bed of that many layers is in the cache (or N = 0 stopped).
wait_for_bed() {
  until compgen -G "$beds/deposit-*-$1.h5" > /dev/null; do
    kill -0 "$n0" 2> /dev/null || { echo "N = 0 stopped before its $1-layer bed: rerun this script"; return 1; }
    sleep 30
  done
}

run_case footing_N0 & n0=$!
for pair in "footing_N2 34" "footing_N1 35"; do
  set -- $pair
  if [[ -f "$folder/$1.h5.checkpoint" || -f "$folder/$1.h5" ]]; then run_case "$1" &
  else (wait_for_bed "$2" && run_case "$1") & fi
done
wait

# The statements, once the three outputs are final (no checkpoint beside any): the test binary
# reads DIR/<case>/out.h5.
for name in footing_N0 footing_N1 footing_N2; do
  if [[ ! -f "$folder/$name.h5" || -f "$folder/$name.h5.checkpoint" ]]; then
    echo "$name has not finished: rerun this script"
    exit 1
  fi
  mkdir -p "$folder/statements/$name"
  ln -sf "../../$name.h5" "$folder/statements/$name/out.h5"
done
statements="${FEDEM_STATEMENTS:-./build/bin/test_regression_paper_statements}"
FEDEM_REGRESSION_DIR="$folder/statements" "$statements" \
  --gtest_filter='FootingStatements.*:FootingSettlementOrder.*:FootingGridOrder.*' > "$folder/statements.txt" 2>&1 || true
grep -E '^\[  (PASSED|FAILED) ' "$folder/statements.txt" || true
echo "done: $folder (logs *.log, summaries *.json, the paper's statements in statements.txt)"
