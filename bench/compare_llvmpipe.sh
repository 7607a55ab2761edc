#!/usr/bin/env bash
# Runs glint and Mesa llvmpipe (legacy fixed function, VBOs) on the benchmark scenes at equal
# thread counts and prints one line per case. Usage: bench/compare_llvmpipe.sh [BUILD_DIR] [THREADS] [FRAMES]
set -euo pipefail
build=${1:-build}
threads=${2:-2}
frames=${3:-50}
cd "$(dirname "$0")/.."
median() { sed -n 's/.*ms_per_frame=\([0-9.]*\).*/\1/p' | tail -n 1; }
echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
echo "threads=$threads frames=$frames size=1024x1024"
# llvmpipe frees and re-faults its vertex buffers every frame under glibc's default trim policy;
# the *_tuned columns raise glibc's trim and mmap thresholds for the llvmpipe process only.
tuned=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456
printf '%-10s %-8s %9s %12s %14s %13s %10s %10s\n' scene shading glint_ms llvmpipe_ms llvmpipe+read llvmpipe_tuned ratio ratio_tuned
for scene in torus spheres textured_teapot; do
  for shading in gouraud flat phong; do
    g=$("$build/glint" bench "bench/scenes/$scene.json" --threads "$threads" --frames "$frames" --shading "$shading" | median)
    if [ "$shading" = phong ]; then
      printf '%-10s %-8s %9s %12s %14s %13s %10s %10s\n' "$scene" "$shading" "$g" - - - - -
      continue
    fi
    out=$(LP_NUM_THREADS=$threads "$build/bench/llvmpipe/mesa_bench" "bench/scenes/$scene.json" --frames "$frames" --shading "$shading")
    m=$(echo "$out" | grep -v with_readpixels | median)
    r=$(echo "$out" | grep with_readpixels | median)
    t=$(GLIBC_TUNABLES=$tuned LP_NUM_THREADS=$threads "$build/bench/llvmpipe/mesa_bench" "bench/scenes/$scene.json" \
          --frames "$frames" --shading "$shading" | grep -v with_readpixels | median)
    ratio=$(awk -v a="$m" -v b="$g" 'BEGIN { printf "%.2f", a / b }')
    ratioT=$(awk -v a="$t" -v b="$g" 'BEGIN { printf "%.2f", a / b }')
    printf '%-10s %-8s %9s %12s %14s %13s %10s %10s\n' "$scene" "$shading" "$g" "$m" "$r" "$t" "$ratio" "$ratioT"
  done
done
