#!/usr/bin/env bash
# Installs every Debian package that Facet's build, tests, fuzzers and demo need. Idempotent;
# run as root on Debian 12. Nothing is downloaded from anywhere but Debian's archive.
set -euo pipefail

# The one list of packages (build, tests, fuzzers).
packages=(
  build-essential cmake ninja-build pkg-config clang libclang-rt-14-dev
  libeigen3-dev libnanoflann-dev libtbb-dev liblzf-dev libcli11-dev nlohmann-json3-dev
  libpng-dev libtiff-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmeshoptimizer-dev
  libceres-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
