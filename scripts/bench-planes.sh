#!/usr/bin/env bash
# The planes benchmark (bench/planes): Facet and its peers on the same frames, pinned to one core,
# tables written to OUT (default bench-results/) as planes.md and planes.json.
#
#   scripts/bench-planes.sh [OUT]
#
# Peers linked into the benchmark: those scripts/install-bench-deps.sh installs (PCL, Open3D,
# OpenCV-contrib). CAPE (github pedropro/CAPE) is not in Debian and is never built by this
# repository: build it yourself outside the repository with a driver that follows the contract in
# bench/planes/planes_bench.cpp (--dump-frames), and pass the driver as CAPE_DRIVER=/path/to/driver.
# CORE picks the core (default 0); every program of one run uses the same core.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-bench-results}
core=${CORE:-0}
cmake --preset bench > /dev/null
cmake --build --preset bench --target facet_bench_planes
bin=build-bench/bench/facet_bench_planes
extra=()
if [ -n "${CAPE_DRIVER:-}" ]; then
  frames=$(mktemp -d)
  trap 'rm -rf "$frames"' EXIT
  taskset -c "$core" "$bin" --dump-frames "$frames"
  # A driver that fails on a frame (CAPE needs cells that divide the image) leaves it out.
  taskset -c "$core" "$CAPE_DRIVER" "$frames" --rounds 7 || echo "bench-planes: CAPE driver failed; frames without its results are left out" >&2
  extra=(--external "cape=$frames")
fi
taskset -c "$core" "$bin" --out "$out" "${extra[@]}"
