#!/usr/bin/env python3
"""The radiosity growth curve for docs/PERFORMANCE.md: reads Google Benchmark JSON of
BM_RadiositySolve (bench/radiosity_bench.cpp), prints a Markdown table with the least-squares
slope of log(time) against log(elements) per solver, and writes a log-log SVG plot.

  build/bench/glint_bench --benchmark_filter=BM_RadiositySolve --benchmark_format=json > r.json
  bench/radiosity_scaling.py r.json docs/images/radiosity-scaling.svg
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import loglog_svg  # noqa: E402
from loglog_svg import slope  # noqa: E402

NAMES = {"0": "progressive", "1": "Gauss-Seidel", "2": "hierarchical (epsilon falls)", "3": "hierarchical (depth grows)"}
COLOURS = {"progressive": "#c0392b", "Gauss-Seidel": "#2471a3", "hierarchical (epsilon falls)": "#229954", "hierarchical (depth grows)": "#8e44ad"}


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
    lines = []
    for solver, pts in series.items():
        pts = sorted(pts)
        k = slope([(e, t) for e, t, _ in pts])
        big = [(e, t) for e, t, _ in pts if e >= 1e4]
        note = f", k = {slope(big):.2f} from 10^4 on" if len(big) >= 2 else ""
        lines.append((f"{solver}: k = {k:.2f}{note}", COLOURS[solver], [(e, t) for e, t, _ in pts]))
    loglog_svg.write(path, 560, 380, [loglog_svg.panel(
        lines, (0, 0, 560, 380), "Cornell box: time to converge (tolerance 1e-3), 2 cores", "elements (log)",
        lambda k: f"10^{k}", lambda k: f"10^{k} s", legend_right=True)])


if __name__ == "__main__":
    main()
