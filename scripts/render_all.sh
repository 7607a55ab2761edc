#!/usr/bin/env bash
# Renders every scene the repository holds (scenes/, bench/scenes/, tests/mesa/scenes/, the fuzz
# seeds, the embedded default) with every backend and shading override, and writes `glint shaders`
# and `glint info` for each, into OUT. For refactors that must not change an image: run it before
# and after, then `diff -r BEFORE AFTER` (or cmp each file) must report nothing.
#   scripts/render_all.sh BUILD_DIR OUT_DIR
set -u
build=${1:?usage: render_all.sh BUILD_DIR OUT_DIR}
out=${2:?usage: render_all.sh BUILD_DIR OUT_DIR}
glint="$build/glint"
root="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$out"
scenes=("")
for f in "$root"/scenes/*.json "$root"/bench/scenes/*.json "$root"/tests/mesa/scenes/*.json "$root"/fuzz/corpus/scene_json/*.json; do
  scenes+=("$f")
done
for s in "${scenes[@]}"; do
  if [ -z "$s" ]; then name=default; else name=$(basename "$(dirname "$s")")_$(basename "$s" .json); fi
  for backend in raster gl; do
    for shading in "" flat gouraud phong; do
      tag="$name.$backend${shading:+.$shading}"
      args=(render ${s:+"$s"} --backend "$backend" -o "$out/$tag.png")
      [ -n "$shading" ] && args+=(--shading "$shading")
      "$glint" "${args[@]}" > /dev/null 2> "$out/$tag.err" || echo "exit $?" >> "$out/$tag.err"
    done
  done
  if [ -n "$s" ]; then
    "$glint" info "$s" > "$out/$name.info" 2>&1
    mkdir -p "$out/$name.shaders"
    "$glint" shaders "$s" -o "$out/$name.shaders" > /dev/null 2>&1
  fi
done
echo "rendered ${#scenes[@]} scenes into $out"
