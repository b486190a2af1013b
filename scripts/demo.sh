#!/usr/bin/env bash
# Installs the dependencies, builds Facet and runs its main job on generated data: a simulated
# SwissRanger SR-3000 looks into a room; Facet finds its planes and turns them into a compact
# polygon model. Outputs go to OUTDIR (default out/demo).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target facet
facet=./build/apps/facet/facet
out=${1:-out/demo}
mkdir -p "$out"
$facet simulate --sensor sr3000 --scene room --frames 3 --seed 1 -o "$out"
$facet info "$out/frame_000000.pcd"
$facet planes "$out/frame_000000.pcd" --labels-out "$out/labels_000000.pcd" -o "$out/planes_000000.json"
$facet eval segmentation --pred "$out/labels_000000.pcd" --gt "$out/frame_000000.pcd" --gt-field plane_id
$facet model "$out/frame_000000.pcd" -o "$out/model_000000.ply" --polygons "$out/polygons_000000.json"
echo "demo: outputs in $out (frames, labels, planes JSON, model PLY, polygons JSON)"
