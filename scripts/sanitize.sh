#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (GCC), in build-asan/.
# Leak checking is on for glint's own tests. The Mesa differential, GL backend and viewer window
# tests (labels mesa, gl, view) run with leak checking off: the system's OpenGL driver is
# dlopen'ed and unloaded, so the few allocations it never frees are reported from "<unknown module>" and cannot be
# suppressed by name; address and undefined-behaviour checks stay on for them.
set -euo pipefail
cd "$(dirname "$0")/.."
# -O2 -g1: optimised as the release build, with line tables only (reports name file and line;
# full debug info would double the build's time on CI's two cores).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DGLINT_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="-O2 -g1 -DNDEBUG -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build build-asan -j2
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Two tests are left out: they check what a terminal shows while a long bench or render runs
# (seconds of rendering under a pseudo-terminal), paths the other CLI tests run under the sanitizers.
skip='Cli.BenchShowsItsTasksOnATerminalAndNothingWithQuiet|Cli.RenderOnATerminalNamesItsTasksAndKeepsWarningsOnTheirOwnLines'
ASAN_OPTIONS=detect_leaks=1 ctest --test-dir build-asan --output-on-failure -j2 -LE 'mesa|gl|view' -E "$skip"
# Clustered and deferred lighting over every scene file: the as-written and Phong cases run all of
# their C++ (cluster lists, tables, G-buffer) under the sanitizers; the flat and Gouraud ones run
# the same C++ again, differing only in the generated GLSL, which the sanitizers do not see.
ASAN_OPTIONS=detect_leaks=0 ctest --test-dir build-asan --output-on-failure -j2 -L 'mesa|gl|view' \
  -E 'ClusteredVsForward.ImagesAgree/.*_(flat|gouraud)_'
