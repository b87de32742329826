#!/usr/bin/env bash
# Installs everything sherd needs to build, test, benchmark and fuzz, from
# Debian 12 packages, and the 3D viewer's npm packages (web/package-lock.json:
# three.js, esbuild, and playwright-core + pngjs for the browser test) from
# the npm registry. Idempotent: what is already present is skipped.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libtbb-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev libnanoflann-dev
  libopenvdb-dev libboost-iostreams-dev
  clang libclang-rt-14-dev
  libpng-dev zlib1g-dev libfreetype-dev fonts-dejavu-core
  nodejs chromium
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# npm: Debian's package, unless a Node.js that brings its own is installed.
if ! command -v npm >/dev/null; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends npm
fi
# The viewer's packages, exactly as locked; again only when the lock changed.
web="$(dirname "$0")/../web"
if [ ! -f "$web/node_modules/.package-lock.json" ] || [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
fi
