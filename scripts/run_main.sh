#!/usr/bin/env bash
# The main job: install what is missing, build, run the demonstration.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
./build/bin/fedem-run --demo pullout-sand
