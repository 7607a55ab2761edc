#!/usr/bin/env python3
"""The many-lights table and plot of docs/PERFORMANCE.md: ms per frame against the number of
ranged lights, for the raster backend without culling and with its tiled culling, and for the gl
backend's forward, clustered and deferred lighting (and clustered without culling), on the scenes
of scripts/many_lights.py (16 spheres on a floor at 1024 x 1024, Phong). Runs `glint bench` on
each (median of --frames frames after a warm-up, the bench command's own method), one
configuration after the other, prints a Markdown table with the fitted exponent k of
time ∝ lights^k per configuration, and writes a log-log SVG plot.

  scripts/many_lights.py --out /tmp/many_lights
  bench/many_lights_scaling.py build/glint /tmp/many_lights docs/images/many-lights-scaling.svg

A configuration slower than --slow seconds a frame is timed over one frame from there on.
"""
import argparse
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import loglog_svg  # noqa: E402
from loglog_svg import slope  # noqa: E402

COUNTS = [8, 64, 256, 1024, 4096]
# name, backend, the scene file's mode suffix, the largest light count it takes, colour
CONFIGS = [
    ("raster, every light", "raster", "clustered_nocull", 4096, "#c0392b"),
    ("raster, tiled culling", "raster", "clustered", 4096, "#e67e22"),
    ("gl forward", "gl", "forward", 64, "#7f8c8d"),
    ("gl clustered, every light", "gl", "clustered_nocull", 4096, "#8e44ad"),
    ("gl clustered", "gl", "clustered", 4096, "#2471a3"),
    ("gl deferred", "gl", "deferred", 4096, "#229954"),
]


def bench(glint, scene, backend, frames):
    out = subprocess.run([glint, "bench", scene, "--backend", backend, "--frames", str(frames), "-q"],
                         check=True, capture_output=True, text=True).stdout
    return float(re.search(r"ms_per_frame=([0-9.]+)", out).group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("glint")
    ap.add_argument("scenes")
    ap.add_argument("svg", nargs="?")
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--slow", type=float, default=2.0)
    args = ap.parse_args()
    series = {}
    for name, backend, mode, most, _ in CONFIGS:
        frames = args.frames
        for n in COUNTS:
            if n > most:
                continue
            scene = os.path.join(args.scenes, "lights_%d_%s.json" % (n, mode))
            ms = bench(args.glint, scene, backend, frames)
            if ms > args.slow * 1000.0:
                frames = 1
            series.setdefault(name, []).append((n, ms))
            print(f"{name}: {n} lights {ms:.1f} ms", file=sys.stderr)
    print("| lights | " + " | ".join(name for name, *_ in CONFIGS) + " |")
    print("|---:|" + "---:|" * len(CONFIGS))
    for n in COUNTS:
        cells = []
        for name, *_ in CONFIGS:
            t = dict(series.get(name, [])).get(n)
            cells.append("–" if t is None else (f"{t:.0f}" if t >= 100 else f"{t:.1f}"))
        print(f"| {n} | " + " | ".join(cells) + " |")
    print("| k (time ∝ lights^k) | " + " | ".join(f"{slope(series[name]):.2f}" if len(series.get(name, [])) > 1 else "–"
                                                for name, *_ in CONFIGS) + " |")
    if args.svg:
        write_svg(series, args.svg)


def write_svg(series, path):
    lines = []
    for name, _, _, _, colour in CONFIGS:
        pts = series.get(name, [])
        if pts:
            k = f", k = {slope(pts):.2f}" if len(pts) > 1 else ""
            lines.append((name + k, colour, pts))
    loglog_svg.write(path, 600, 400, [loglog_svg.panel(
        lines, (0, 0, 600, 400), "16 spheres, 1024 x 1024, Phong: ms per frame, 2 cores (gl: llvmpipe)",
        "ranged lights (log)", lambda k: f"{10**k:g}", lambda k: f"{10**k:g} ms")])


if __name__ == "__main__":
    main()
