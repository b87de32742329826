#!/usr/bin/env bash
# The resolution sweep: the same fragments at several resolutions, scored
# against their true labels, with the time and peak memory of segmenting
# each. Synthetic: `sherd synth` abraded+noisy, 2 per object (seed 11), at
# each size — abrasion, noise and the smallest facet are sizes of the
# fragment, so every size is the same physical fragment with the same facets. Real: brick_part02.labelled.ply subdivided
# 1–3 times with noise of 0.05 of its edge length (sherd_bench_subdivide).
# Prints the markdown tables of bench/README.md.
#   bash bench/run_resolution.sh [BUILD_DIR] [SETS_DIR] [SIZES...]
# SETS_DIR keeps the generated sets between runs (generating the 1M set
# takes about 4 minutes here, the 4M set about an hour). Extra flags for `sherd segment` in
# SHERD_FLAGS, e.g. SHERD_FLAGS="--analysis-vertices 20000".
set -euo pipefail
build=${1:-build}
sets=${2:-out/resolution}
shift 2 || shift $#
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10000 20000 50000 200000 1000000)
real=${SHERD_REAL_DATA:-../shared/data/real}/brick_part02.labelled.ply
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSHERD_BUILD_BENCH=ON >/dev/null
cmake --build "$build" --target sherd_cli sherd_synth_cli sherd_bench_subdivide >/dev/null
mkdir -p "$sets"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Segments every mesh of SET one process at a time under /usr/bin/time,
# scores the set and prints one table row; with LENGTH, typed outline recall
# is also scored within LENGTH in the mesh's units (one physical tolerance
# at every size).
row() {
  local label=$1 set=$2 length=${3:-0}
  rm -rf "$work/pred" "$work/times"
  mkdir -p "$work/pred" "$work/times"
  for f in "$set"/*.ply; do
    /usr/bin/time -f '%e %M' -o "$work/times/$(basename "$f").t" \
      "$build/sherd" segment -q "$f" -o "$work/pred" ${SHERD_FLAGS:-} >/dev/null
  done
  "$build/sherd" eval "$set" "$work/pred" --json "$work/scores.json" >/dev/null
  "$build/sherd" eval "$set" "$work/pred" --edge-tolerance-length "$length" --json "$work/fixed.json" >/dev/null
  python3 - "$label" "$work/scores.json" "$work/times" "$work/pred" "$work/fixed.json" <<'PY'
import glob, json, os, statistics, sys
label, scores, times, pred, fixed = sys.argv[1:6]
rows = [f["scores"] for f in json.load(open(scores))["fragments"]]
fixed_rows = [f["scores"] for f in json.load(open(fixed))["fragments"]]
n = len(rows)
mean = lambda k: sum(r[k] for r in rows) / n
within = sum(abs(r["faces_found"] - r["faces_true"]) <= 1 for r in rows) / n
walls, peaks = [], []
for t in glob.glob(os.path.join(times, "*.t")):
    wall, kb = open(t).read().split()[-2:]
    walls.append(float(wall)); peaks.append(int(kb) / 1024)
vertices = statistics.median(r["vertices"] for r in rows)
h = statistics.median(json.load(open(p))["scale"]["analysis_edge_length"] / json.load(open(p))["mesh"]["mean_edge_length"]
                      for p in glob.glob(os.path.join(pred, "*.json")))
print(f"| {label} | {n} | {vertices:,.0f} | {h:.2f} | {mean('fracture_balanced_accuracy'):.3f} | "
      f"{mean('adjusted_rand_index'):.3f} | {mean('outline_recall'):.3f} | {mean('typed_outline_recall'):.3f} | "
      f"{sum(r['typed_outline_recall'] for r in fixed_rows) / n:.3f} | {100 * within:.0f} % | "
      f"{statistics.median(walls):.2f} s | {max(peaks):.0f} MiB |")
PY
}

header='| set | fragments | median vertices | analysis edge / ℓ | fracture bAcc | ARI | outline recall | typed outline recall | typed, within 2 ℓ₀ | faces ±1 | time per fragment (median) | peak RSS (max) |'
rule='|---|---|---|---|---|---|---|---|---|---|---|---|'
# 2 ℓ₀: twice the mean edge of the fragment meshed at its reference
# resolution (ℓ scales as 1/√vertices), the median over the set; for the
# brick, twice the scan's own.
reference_tolerance() {
  python3 - "$1/manifest.json" <<'PY'
import json, statistics, sys
f = json.load(open(sys.argv[1]))["fragments"]
print(2 * statistics.median(x["mean_edge_length"] * (x["vertices"] / x["params"]["reference_vertices"]) ** 0.5 for x in f))
PY
}
echo "$header"
echo "$rule"
for n in "${sizes[@]}"; do
  [ -f "$sets/synth$n/manifest.json" ] ||
    "$build/sherd" synth -o "$sets/synth$n" --levels abraded+noisy --count 2 --seed 11 --vertices "$n" >/dev/null
  row "synthetic, $n" "$sets/synth$n" "$(reference_tolerance "$sets/synth$n")"
done
if [ -f "$real" ]; then
  echo
  echo "$header"
  echo "$rule"
  for level in 0 1 2 3; do
    dir="$sets/brick_x$level"
    if [ ! -f "$dir/brick_part02.ply" ]; then
      mkdir -p "$dir"
      if [ "$level" = 0 ]; then cp "$real" "$dir/brick_part02.ply"
      else "$build/sherd_bench_subdivide" "$real" "$dir/brick_part02.ply" "$level" 0.05 >/dev/null; fi
    fi
    row "brick_part02, subdivided $level×" "$dir" "${brick_tolerance:-0}"
    # 2 ℓ₀ of the scan as it is, from the level-0 scores (0 above: the same).
    [ "$level" != 0 ] || brick_tolerance=$(python3 -c \
      'import json, sys; print(2 * json.load(open(sys.argv[1]))["fragments"][0]["scores"]["mean_edge_length"])' \
      "$work/scores.json")
  done
else
  echo "(real scan not found at $real: set SHERD_REAL_DATA to the folder holding brick_part02.labelled.ply)"
fi
