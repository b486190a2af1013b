#!/usr/bin/env bash
# Compression rates of `facet model` (seed 000 table III) as a markdown table: one row per input
# file, convex (seed 000) and concave outlines, with triangles, compression 1 − 3·T/N and the RMS
# point-to-model distance.
#
#   scripts/compression-table.sh FILE...      (FACET: the binary, default build/apps/facet/facet)
set -euo pipefail
facet=${FACET:-build/apps/facet/facet}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| input | points | planes | convex: triangles | compression | rms mm | concave: polygons | triangles | compression | rms mm |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for f in "$@"; do
  "$facet" model "$f" --outline convex -o "$tmp/c.ply" --json > "$tmp/c.json"
  "$facet" model "$f" -o "$tmp/k.ply" --json > "$tmp/k.json"
  python3 - "$f" "$tmp/c.json" "$tmp/k.json" <<'PY'
import json, sys, os
name, c, k = sys.argv[1], json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
short = "/".join(name.split("/")[-3:])
print(f"| {short} | {k['input_points']} | {k['planes']} | {c['triangles']} | {c['compression_rate']:.3f} | "
      f"{1000*c['rms_error_m']:.1f} | {k['polygons']} | {k['triangles']} | {k['compression_rate']:.3f} | {1000*k['rms_error_m']:.1f} |")
PY
done
