#!/usr/bin/env python3
"""The radiosity growth curve for docs/PERFORMANCE.md: reads Google Benchmark JSON of
BM_RadiositySolve (bench/radiosity_bench.cpp), prints a Markdown table with the least-squares
slope of log(time) against log(elements) per solver, and writes a log-log SVG plot.

  build/bench/glint_bench --benchmark_filter=BM_RadiositySolve --benchmark_format=json > r.json
  bench/radiosity_scaling.py r.json docs/images/radiosity-scaling.svg
"""
import json
import math
import sys

NAMES = {"0": "progressive", "1": "Gauss-Seidel", "2": "hierarchical (epsilon falls)", "3": "hierarchical (depth grows)"}
COLOURS = {"progressive": "#c0392b", "Gauss-Seidel": "#2471a3", "hierarchical (epsilon falls)": "#229954", "hierarchical (depth grows)": "#8e44ad"}


def slope(points):
    xs = [math.log(e) for e, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def main():
    data = json.load(open(sys.argv[1]))
    series = {}
    for b in data["benchmarks"]:
        parts = b["name"].split("/")
        if parts[0] != "BM_RadiositySolve":
            continue
        solver = NAMES[parts[1]]
        seconds = b["real_time"] / 1000.0 if b["time_unit"] == "ms" else b["real_time"]
        series.setdefault(solver, []).append((b["elements"], seconds, "/".join(parts[1:5])))
    print("| solver | args | elements | time to converge (s) |")
    print("|---|---|---:|---:|")
    for solver, pts in series.items():
        for e, t, args in sorted(pts):
            print(f"| {solver} | {args} | {int(e):,} | {t:.2f} |")
    print()
    print("| solver | fitted exponent k (time ∝ elements^k), all points | from 10,000 elements on | last two points |")
    print("|---|---:|---:|---:|")
    for solver, pts in series.items():
        pts = sorted(pts)
        big = [(e, t) for e, t, _ in pts if e >= 1e4]
        k_big = f"{slope(big):.2f}" if len(big) >= 2 else "n/a"
        print(f"| {solver} | {slope([(e, t) for e, t, _ in pts]):.2f} | {k_big} | {slope([(e, t) for e, t, _ in pts[-2:]]):.2f} |")
    if len(sys.argv) > 2:
        write_svg(series, sys.argv[2])


def write_svg(series, path):
    w, h, m = 560, 380, 60
    es = [e for pts in series.values() for e, _, _ in pts]
    ts = [t for pts in series.values() for _, t, _ in pts]
    x0, x1 = math.floor(math.log10(min(es))), math.ceil(math.log10(max(es)))
    y0, y1 = math.floor(math.log10(min(ts))), math.ceil(math.log10(max(ts)))
    X = lambda e: m + (math.log10(e) - x0) / (x1 - x0) * (w - 2 * m)
    Y = lambda t: h - m - (math.log10(t) - y0) / (y1 - y0) * (h - 2 * m)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>']
    for k in range(x0, x1 + 1):
        out.append(f'<line x1="{X(10**k):.1f}" y1="{m}" x2="{X(10**k):.1f}" y2="{h-m}" stroke="#ddd"/>')
        out.append(f'<text x="{X(10**k):.1f}" y="{h-m+18}" text-anchor="middle">10^{k}</text>')
    for k in range(y0, y1 + 1):
        out.append(f'<line x1="{m}" y1="{Y(10**k):.1f}" x2="{w-m}" y2="{Y(10**k):.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{m-8}" y="{Y(10**k)+4:.1f}" text-anchor="end">10^{k} s</text>')
    out.append(f'<text x="{w/2}" y="{h-14}" text-anchor="middle">elements (log)</text>')
    out.append(f'<text x="{w/2}" y="20" text-anchor="middle">Cornell box: time to converge (tolerance 1e-3), 2 cores</text>')
    legend = 0
    for solver, pts in series.items():
        pts = sorted(pts)
        c = COLOURS[solver]
        out.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>' % (c, " ".join(f"{X(e):.1f},{Y(t):.1f}" for e, t, _ in pts)))
        for e, t, _ in pts:
            out.append(f'<circle cx="{X(e):.1f}" cy="{Y(t):.1f}" r="3" fill="{c}"/>')
        k = slope([(e, t) for e, t, _ in pts])
        big = [(e, t) for e, t, _ in pts if e >= 1e4]
        note = f", k = {slope(big):.2f} from 10^4 on" if len(big) >= 2 else ""
        out.append(f'<text x="{w-m-6}" y="{m+16+16*legend}" text-anchor="end" fill="{c}">{solver}: k = {k:.2f}{note}</text>')
        legend += 1
    out.append("</svg>")
    open(path, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
