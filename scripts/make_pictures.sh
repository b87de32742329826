#!/usr/bin/env bash
# Remakes the README's pictures, docs/example.png and docs/brick_part02.png,
# with `sherd segment --render`: the synthetic brick of run_example.sh and
# the real scan brick_part02 (from ../shared/data/real, when present).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/run_example.sh >/dev/null  # makes out/example/fragments
rm -rf out/pictures
./build/sherd segment out/example/fragments -o out/pictures/example --render -q
cp "out/pictures/example/brick_abraded+noisy_0.png" docs/example.png
real=../shared/data/real/brick_part02.obj
if [ -f "$real" ]; then
  ./build/sherd segment "$real" -o out/pictures/real --render -q
  cp out/pictures/real/brick_part02.png docs/brick_part02.png
fi
ls -l docs/*.png
