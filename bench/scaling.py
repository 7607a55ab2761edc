#!/usr/bin/env python3
"""The scaling plot of docs/PERFORMANCE.md (issue 14): ms per frame against triangles and against
resolution, for glint's raster backend and Mesa's llvmpipe (legacy fixed function, with the malloc
tuning of docs/PERFORMANCE.md, llvmpipe at its best), Gouraud, 8 lights, 2 threads each.

  triangles:  one sphere of 4^s * 4 triangles (s = 4 .. 9: 1,024 to 1,048,576) at 1024 x 1024,
              the lights and material of bench/scenes/spheres.json;
  resolution: bench/scenes/spheres.json (49,152 triangles) at 128^2 .. 2048^2.

Each point is the median of the rounds' medians (`glint bench` and `mesa_bench` each take the
median of --frames frames after a warm-up); the rounds interleave glint and llvmpipe point by
point. Prints Markdown tables (with the fitted exponent k of time ∝ x^k) and writes the SVG.

  cmake --build build --target glint mesa_bench
  bench/scaling.py build docs/images/scaling.svg [--rounds 3] [--frames 20]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import loglog_svg  # noqa: E402
from loglog_svg import slope  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TUNED = "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456"
SIZES = [128, 256, 512, 1024, 2048]
LEVELS = [4, 5, 6, 7, 8, 9]


def ms(cmd, env=None):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout
    return float(re.findall(r"^ms_per_frame=([0-9.]+)", out, re.M)[-1])


def glint(build, scene, frames, size):
    return ms([os.path.join(build, "glint"), "bench", scene, "--threads", "2", "--frames", str(frames), "--shading",
               "gouraud", "--width", str(size), "--height", str(size), "-q"])


def llvmpipe(build, scene, frames, size):
    env = dict(os.environ, GLIBC_TUNABLES=TUNED, LP_NUM_THREADS="2")
    return ms([os.path.join(build, "bench", "llvmpipe", "mesa_bench"), scene, "--frames", str(frames), "--shading",
               "gouraud", "--width", str(size), "--height", str(size)], env)


def sphere_scene(level, directory):
    base = json.load(open(os.path.join(ROOT, "bench", "scenes", "spheres.json")))
    material = base["objects"][0]["material"]
    base["objects"] = [{"name": "sphere", "shape": {"type": "sphere", "radius": 3.0, "subdivisions": level},
                        "material": material}]
    path = os.path.join(directory, f"sphere_{level}.json")
    json.dump(base, open(path, "w"))
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("svg", nargs="?")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--frames", type=int, default=20)
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="glint-scaling-")
    spheres = os.path.join(ROOT, "bench", "scenes", "spheres.json")
    cases = [("triangles", 4 ** level * 4, sphere_scene(level, tmp), 1024) for level in LEVELS]
    cases += [("pixels", size * size, spheres, size) for size in SIZES]
    times = {}
    for r in range(args.rounds):
        for axis, x, scene, size in cases:
            for name, run in (("glint", glint), ("llvmpipe", llvmpipe)):
                t = run(args.build, scene, args.frames, size)
                times.setdefault((axis, name, x), []).append(t)
                print(f"round {r + 1}: {axis} {x} {name} {t:.3f} ms", file=sys.stderr)
    series = {}
    for (axis, name, x), ts in times.items():
        series.setdefault((axis, name), []).append((x, statistics.median(ts), min(ts), max(ts)))
    for axis, what in (("triangles", "triangles (one sphere, 1024 x 1024)"), ("pixels", "pixels (12 spheres, 49,152 triangles)")):
        print(f"\n| {what} | glint (ms) | llvmpipe tuned (ms) | llvmpipe / glint |")
        print("|---:|---:|---:|---:|")
        g = {x: (t, lo, hi) for x, t, lo, hi in series[(axis, "glint")]}
        l = {x: (t, lo, hi) for x, t, lo, hi in series[(axis, "llvmpipe")]}
        for x in sorted(g):
            print(f"| {x:,} | {g[x][0]:.2f} ({g[x][1]:.2f}–{g[x][2]:.2f}) | {l[x][0]:.2f} ({l[x][1]:.2f}–{l[x][2]:.2f}) | {l[x][0] / g[x][0]:.2f} |")
        for name in ("glint", "llvmpipe"):
            pts = [(x, t) for x, t, _, _ in series[(axis, name)]]
            print(f"{name}: k = {slope(pts):.2f} (time ∝ {axis}^k)")
    if args.svg:
        colours = {"glint": "#c0392b", "llvmpipe": "#2471a3"}
        panels = []
        for i, (axis, title, xlabel) in enumerate((
                ("triangles", "one sphere, 1024 x 1024, Gouraud, 8 lights, 2 threads", "triangles (log)"),
                ("pixels", "12 spheres (49,152 triangles), Gouraud, 8 lights, 2 threads", "pixels (log)"))):
            lines = []
            for name in ("glint", "llvmpipe"):
                pts = [(x, t) for x, t, _, _ in series[(axis, name)]]
                label = "glint raster" if name == "glint" else "Mesa llvmpipe (malloc tuned)"
                lines.append((f"{label}, k = {slope(pts):.2f}", colours[name], pts))
            panels.append(loglog_svg.panel(lines, (600 * i, 0, 600, 400), title, xlabel,
                                           lambda k: f"{10**k:,}", lambda k: f"{10**k:g} ms"))
        loglog_svg.write(args.svg, 1200, 400, panels)


if __name__ == "__main__":
    main()
