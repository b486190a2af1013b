#!/usr/bin/env bash
# Installs the dependencies, builds Facet and runs its main job on generated data:
# simulate a SwissRanger SR-3000 looking into a room and summarise what it saw.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target facet
out=${1:-out/demo}
./build/apps/facet/facet simulate --sensor sr3000 --scene room --frames 3 --seed 1 -o "$out"
./build/apps/facet/facet info "$out/frame_000000.pcd"
