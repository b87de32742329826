#!/usr/bin/env bash
# Builds the libFuzzer targets of the mesh readers (clang, AddressSanitizer,
# UndefinedBehaviorSanitizer) in build-fuzz and runs each one for SECONDS
# (default 20) on a copy of its seed corpus fuzz/corpus/<format>/, so that the
# repository is never modified. Exits non-zero on any finding: a crash, a
# sanitizer report, a non-sherd exception, an input that runs over 10 s or
# allocates over 512 MiB. The logs and the inputs that failed are kept in the
# printed temporary folder.
#
#   fuzz/run_fuzzers.sh [SECONDS]      JOBS=n sets the build parallelism (2)
set -euo pipefail

seconds=${1:-20}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build-fuzz
targets=(ply obj off stl)

if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSHERD_BUILD_FUZZ=ON -DSHERD_BUILD_TESTS=OFF
fi
cmake --build "$build" -j "${JOBS:-2}" --target "${targets[@]/%/_fuzz}"

work=$(mktemp -d "${TMPDIR:-/tmp}/sherd-fuzz.XXXXXX")
failed=()
for format in "${targets[@]}"; do
  cp -r "$root/fuzz/corpus/$format" "$work/$format-corpus"
  mkdir -p "$work/$format-findings"
  echo "== ${format}_fuzz for ${seconds} s"
  if "$build/fuzz/${format}_fuzz" "$work/$format-corpus" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -malloc_limit_mb=512 -max_len=16384 -dict="$root/fuzz/corpus/$format.dict" \
      -artifact_prefix="$work/$format-findings/" -print_final_stats=1 >"$work/$format.log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE' "$work/$format.log" || true
  else
    failed+=("$format")
    tail -n 40 "$work/$format.log"
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "FINDINGS in: ${failed[*]} (logs and inputs in $work)"
  exit 1
fi
rm -rf "$work"
echo "no findings"
