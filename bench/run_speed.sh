#!/usr/bin/env bash
# Speed and memory of `sherd segment` from reading to written outputs, one
# process per mesh, on fragment-like meshes of 35k, 250k, 1M and 4M vertices
# in random vertex order. Each size runs once to warm up, then three times;
# the row is the run with the median wall time. Prints the markdown table of
# bench/README.md. Stage columns are the report's stage times: seed order,
# region growing, noise and thin faces run beside the roughness (and the
# scale check's converse beside seams and merging), so those columns
# overlap and sum to more than the wall time.
#   bash bench/run_speed.sh [BUILD_DIR] [SIZES...]
set -euo pipefail
build=${1:-build}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(35844 250000 1000000 4000000)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSHERD_BUILD_BENCH=ON >/dev/null
cmake --build "$build" --target sherd_cli sherd_bench_fragment >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| vertices | read | vertex order | welding+orienting | adjacency | resampling | smoothing+normals+seeds+roughness | growing … seams, scale check | carry back | edges | write | total wall | peak RSS | bytes/vertex |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  "$build/sherd_bench_fragment" "$n" "$work/frag$n.ply" >/dev/null
  "$build/sherd" segment -q "$work/frag$n.ply" -o "$work/out" >/dev/null
  for run in 1 2 3; do
    /usr/bin/time -f '%e %M' -o "$work/time$run" "$build/sherd" segment -q "$work/frag$n.ply" -o "$work/out$run" >/dev/null
  done
  median=$(for run in 1 2 3; do echo "$(cut -d' ' -f1 "$work/time$run") $run"; done | sort -n | sed -n 2p | cut -d' ' -f2)
  read -r wall rss_kb <"$work/time$median"
  python3 - "$work/out$median/frag$n.json" "$wall" "$rss_kb" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); t = r["timings_s"]; n = r["mesh"]["vertices"]
wall, rss = float(sys.argv[2]), int(sys.argv[3]) * 1024
ms = lambda *k: f"{1000 * sum(t.get(x, 0) for x in k):.0f} ms"
print(f"| {n:,} | {ms('read')} | {ms('vertex_order')} | {ms('welding', 'orienting')} | {ms('adjacency')} | {ms('resampling')} | "
      f"{ms('smoothing', 'normals', 'seed_order', 'roughness')} | "
      f"{ms('region_growing', 'noise_faces', 'thin_faces', 'threshold', 'face_types', 'rough_patches', 'seams', 'merging', 'roughness_scale')} | "
      f"{ms('carry_back', 'seam_votes')} | {ms('edges')} | {ms('write')} | {wall:.2f} s | "
      f"{rss / 2**20:.0f} MiB | {rss / n:.0f} |")
PY
done
