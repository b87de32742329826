#!/usr/bin/env bash
# Installs the dependencies, builds sherd with warnings as errors and runs
# the whole test suite (unit, end-to-end CLI, real scans when present, the
# 3D page in headless Chromium).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSHERD_WERROR=ON -DSHERD_VIEWER=ON -DSHERD_BUILD_PYTHON=ON >/dev/null
cmake --build build
ctest --test-dir build --output-on-failure -j2
