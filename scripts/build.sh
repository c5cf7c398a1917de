#!/usr/bin/env bash
# Configure and build fedem (Release) into build/; every executable lands in build/bin.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
