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
import math
import os
import re
import subprocess
import sys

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


def slope(points):
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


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
    w, h, m, left = 600, 400, 64, 88
    ns = [n for pts in series.values() for n, _ in pts]
    ts = [t for pts in series.values() for _, t in pts]
    x0, x1 = math.floor(math.log10(min(ns))), math.ceil(math.log10(max(ns)))
    y0, y1 = math.floor(math.log10(min(ts))), math.ceil(math.log10(max(ts)))
    X = lambda n: left + (math.log10(n) - x0) / (x1 - x0) * (w - left - m)
    Y = lambda t: h - m - (math.log10(t) - y0) / (y1 - y0) * (h - 2 * m)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>']
    for k in range(x0, x1 + 1):
        out.append(f'<line x1="{X(10**k):.1f}" y1="{m}" x2="{X(10**k):.1f}" y2="{h-m}" stroke="#ddd"/>')
        out.append(f'<text x="{X(10**k):.1f}" y="{h-m+18}" text-anchor="middle">{10**k:g}</text>')
    for k in range(y0, y1 + 1):
        out.append(f'<line x1="{left}" y1="{Y(10**k):.1f}" x2="{w-m}" y2="{Y(10**k):.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left-8}" y="{Y(10**k)+4:.1f}" text-anchor="end">{10**k:g} ms</text>')
    out.append(f'<text x="{w/2}" y="{h-18}" text-anchor="middle">ranged lights (log)</text>')
    out.append(f'<text x="{w/2}" y="22" text-anchor="middle">16 spheres, 1024 x 1024, Phong: ms per frame, 2 cores (gl: llvmpipe)</text>')
    legend = 0
    for name, _, _, _, colour in CONFIGS:
        pts = sorted(series.get(name, []))
        if not pts:
            continue
        out.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>' % (colour, " ".join(f"{X(n):.1f},{Y(t):.1f}" for n, t in pts)))
        for n, t in pts:
            out.append(f'<circle cx="{X(n):.1f}" cy="{Y(t):.1f}" r="3" fill="{colour}"/>')
        k = f", k = {slope(pts):.2f}" if len(pts) > 1 else ""
        out.append(f'<text x="{left+8}" y="{m+14+15*legend}" fill="{colour}">{name}{k}</text>')
        legend += 1
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
