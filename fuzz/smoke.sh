#!/usr/bin/env bash
# A short run of every libFuzzer target over its seed corpus (default 30 s each); fails on any
# crash, sanitizer report, timeout or out-of-memory. Usage: fuzz/smoke.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DGLINT_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGLINT_BUILD_TESTS=OFF -DGLINT_BUILD_BENCH=OFF
targets=$(sed -n 's/^foreach(target \(.*\))$/\1/p' fuzz/CMakeLists.txt)
for t in $targets; do cmake --build build-fuzz -j2 --target "${t}_fuzz"; done
for t in $targets; do
  work=$(mktemp -d)
  echo "fuzz: ${t}_fuzz for ${seconds}s"
  ./build-fuzz/fuzz/${t}_fuzz -max_total_time="$seconds" -rss_limit_mb=4096 -timeout=20 -max_len=65536 \
    -artifact_prefix="$work/" "$work" "fuzz/corpus/$t" 2>&1 | tail -n 3
  rm -rf "$work"
done
