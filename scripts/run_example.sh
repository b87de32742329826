#!/usr/bin/env bash
# Installs the dependencies, builds sherd, makes one synthetic broken brick
# (abraded and noisy, with its true labels) and segments it.
# Results: out/example/results/ (open the .segmented.ply in MeshLab).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# Configured as scripts/run_tests.sh configures it, so that running both
# builds every object once.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSHERD_WERROR=ON -DSHERD_VIEWER=ON -DSHERD_BUILD_PYTHON=ON >/dev/null
cmake --build build --target sherd_cli sherd_synth_cli
rm -rf out/example
./build/sherd synth -o out/example/fragments --objects brick --levels abraded+noisy --count 1 --seed 1
./build/sherd segment out/example/fragments -o out/example/results
./build/sherd eval out/example/fragments out/example/results
echo
echo "Results are in $(pwd)/out/example/results/:"
ls out/example/results
