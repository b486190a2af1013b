#!/usr/bin/env bash
# Installs the dependencies, builds Facet and runs its main job, `facet demo`: a simulated
# SwissRanger SR-3000 frame of a room and a short sequence through it (and a real SR4000 frame
# when ../shared/data has one) go through `facet run` — planes, their SegComp score against the
# simulator's ground truth, a compact polygon model, registration and a map for the sequence —
# each with a report.html. Outputs go to OUTDIR (default out/demo).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target facet
./build/apps/facet/facet demo -o "${1:-out/demo}"
