#!/usr/bin/env bash
# Installs the peers that bench/ measures Facet against (PCL, OpenCV contrib, Open3D). Only the
# optional benchmarks need them; the library, the CLI and the tests never do. Idempotent, as root.
set -euo pipefail
bash "$(dirname "$0")/install-deps.sh"
packages=(libpcl-dev libopencv-dev libopencv-contrib-dev libopen3d-dev liboctomap-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && { echo "install-bench-deps: all present"; exit 0; }
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
