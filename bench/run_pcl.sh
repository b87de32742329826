#!/usr/bin/env bash
# sherd against PCL's region growing on a 1M-vertex real-derived mesh:
# brick_part02.labelled.ply subdivided three times with noise of 0.05 ℓ
# (sherd_bench_subdivide; 985k vertices, shuffled). One warm-up of each, then
# PAIRS interleaved A/B pairs of whole processes under /usr/bin/time (the
# order inside a pair alternates, as the machine's speed drifts): `sherd
# segment` from reading to the files written, against
# sherd_bench_pcl_region_growing (read, PCL normals, PCL region growing), of
# which region growing alone is the time the runner prints. Ratios are per
# pair, then the median. Installs Debian's libpcl-dev when it is missing.
# Prints the markdown table of bench/README.md.
#   bash bench/run_pcl.sh [BUILD_DIR] [PAIRS=5]
# The real scans are read from SHERD_REAL_DATA (default ../shared/data/real).
set -euo pipefail
build=${1:-build}
pairs=${2:-5}
real=${SHERD_REAL_DATA:-../shared/data/real}/brick_part02.labelled.ply
if ! dpkg -s libpcl-dev >/dev/null 2>&1; then
  echo "installing libpcl-dev (about 480 packages)" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends libpcl-dev >/dev/null
fi
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSHERD_BUILD_BENCH=ON >/dev/null
cmake --build "$build" --target sherd_cli sherd_bench_subdivide sherd_bench_pcl_region_growing >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mesh=$work/brick_part02_x3.ply
"$build/sherd_bench_subdivide" "$real" "$mesh" 3 0.05 >/dev/null

sherd_run() {  # OUT_PREFIX
  /usr/bin/time -f '%e %M' -o "$1.time" "$build/sherd" segment -q "$mesh" -o "$1.dir" >/dev/null
}
pcl_run() {  # OUT_PREFIX
  /usr/bin/time -f '%e %M' -o "$1.time" "$build/sherd_bench_pcl_region_growing" "$mesh" >"$1.out"
}
sherd_run "$work/warm_sherd"
pcl_run "$work/warm_pcl"
for i in $(seq 1 "$pairs"); do
  if ((i % 2)); then sherd_run "$work/sherd$i"; pcl_run "$work/pcl$i"
  else pcl_run "$work/pcl$i"; sherd_run "$work/sherd$i"; fi
done
load=$(cut -d' ' -f1-3 /proc/loadavg)
python3 - "$work" "$pairs" "$load" <<'PY'
import glob, json, os, statistics, sys
work, pairs, load = sys.argv[1], int(sys.argv[2]), sys.argv[3]
med = statistics.median
def time(prefix):
    wall, kb = open(prefix + ".time").read().split()[-2:]
    return float(wall), int(kb) / 1024
def pcl(prefix):
    return {k: float(v) for k, v in (line.split() for line in open(prefix + ".out"))}
s = [time(f"{work}/sherd{i}") for i in range(1, pairs + 1)]
p = [time(f"{work}/pcl{i}") for i in range(1, pairs + 1)]
o = [pcl(f"{work}/pcl{i}") for i in range(1, pairs + 1)]
report = json.load(open(glob.glob(f"{work}/sherd1.dir/*.json")[0]))
n = report["mesh"]["vertices"]
faces = f"{report['summary']['faces']} faces ({report['summary']['fracture_faces']} fracture)"
sw = [w for w, _ in s]
pw = [w for w, _ in p]
rg = [r["region_growing_s"] for r in o]
nr = [r["normals_s"] for r in o]
rd = [r["read_s"] for r in o]
span = lambda xs: f"{min(xs):.2f}–{max(xs):.2f}"
print(f"{n:,} vertices, {pairs} pairs after a warm-up, load average {load}")
print()
print("| | median wall (min–max) | peak RSS (max) | speed-up of sherd (per pair, median; min–max) | found |")
print("|---|---|---|---|---|")
print(f"| `sherd segment`, whole process | **{med(sw):.2f} s** ({span(sw)}) | {max(m for _, m in s):.0f} MiB | — | {faces} |")
ratio = [b / a for a, b in zip(sw, pw)]
print(f"| PCL runner, whole process | {med(pw):.2f} s ({span(pw)}) | {max(m for _, m in p):.0f} MiB | "
      f"**{med(ratio):.1f}×** ({min(ratio):.1f}–{max(ratio):.1f}) | {int(o[0]['clusters'])} clusters ≥ 50 points |")
ratio = [b / a for a, b in zip(sw, rg)]
print(f"| PCL `RegionGrowing::extract` alone | {med(rg):.2f} s ({span(rg)}) | — | "
      f"**{med(ratio):.1f}×** ({min(ratio):.1f}–{max(ratio):.1f}) | {int(o[0]['clustered_points']):,} points clustered, "
      f"largest {int(o[0]['largest_cluster']):,} |")
print(f"| PCL `NormalEstimationOMP` (k = 30) | {med(nr):.2f} s ({span(nr)}) | — | — | |")
print(f"| reading the PLY in the runner (sherd's reader) | {med(rd):.2f} s | — | — | |")
PY
