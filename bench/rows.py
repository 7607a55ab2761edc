#!/usr/bin/env python3
"""The comparison table of docs/PERFORMANCE.md (issue 14): glint's raster backend against Mesa
llvmpipe on the issue's rows, in interleaved rounds (every case once per round, one after the
other), each entry the median of the rounds' medians with their min–max. llvmpipe runs with the
malloc tuning of docs/PERFORMANCE.md (llvmpipe at its best); fixed-function GL has no per-fragment
lighting, so the Phong rows compare with the gl backend's generated GLSL on llvmpipe.

  cmake --build build --target glint mesa_bench
  bench/rows.py build [--baseline OLD_BUILD] [--rounds 3] [--frames 30]

--baseline adds a column for another build of glint (the one before a change), in the same rounds.
The last row runs with a competing `yes > /dev/null` (one busy process on the machine).
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TUNED = "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456"


def ms(cmd, env=None):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env, cwd=ROOT).stdout
    return float(re.findall(r"^ms_per_frame=([0-9.]+)", out, re.M)[-1])


def big_sphere(directory):
    base = json.load(open(os.path.join(ROOT, "bench", "scenes", "spheres.json")))
    base["objects"] = [{"name": "sphere", "shape": {"type": "sphere", "radius": 3.0, "subdivisions": 9},
                        "material": base["objects"][0]["material"]}]
    path = os.path.join(directory, "sphere_1m.json")
    json.dump(base, open(path, "w"))
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--baseline")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--frames", type=int, default=30)
    args = ap.parse_args()
    sphere = big_sphere(tempfile.mkdtemp(prefix="glint-rows-"))
    torus, spheres = "bench/scenes/torus.json", "bench/scenes/spheres.json"
    # label, scene, shading, size, threads (glint; llvmpipe's LP_NUM_THREADS is threads, 0 for 1), other side
    rows = [
        ("torus 2,304 tris, 3 lights, Gouraud", torus, "gouraud", 1024, 2, "llvmpipe"),
        ("12 spheres 49k tris, 8 lights, Gouraud", spheres, "gouraud", 1024, 2, "llvmpipe"),
        ("torus at 256², Gouraud", torus, "gouraud", 256, 2, "llvmpipe"),
        ("one sphere of 1M tris, 8 lights, Gouraud", sphere, "gouraud", 1024, 2, "llvmpipe"),
        ("12 spheres, Gouraud, 1 thread each", spheres, "gouraud", 1024, 1, "llvmpipe"),
        ("one sphere of 1M tris, Gouraud, 1 thread each", sphere, "gouraud", 1024, 1, "llvmpipe"),
        ("torus, flat", torus, "flat", 1024, 2, "llvmpipe"),
        ("12 spheres, flat", spheres, "flat", 1024, 2, "llvmpipe"),
        ("torus, Phong (against the gl backend)", torus, "phong", 1024, 2, "gl"),
        ("12 spheres, Phong (against the gl backend)", spheres, "phong", 1024, 2, "gl"),
        ("scenes/shadows.json, Phong (against the gl backend)", "scenes/shadows.json", "phong", 0, 2, "gl"),
        ("12 spheres, Gouraud, under a competing yes(1)", spheres, "gouraud", 1024, 2, "llvmpipe"),
    ]
    builds = [("glint", args.build)] + ([("baseline", args.baseline)] if args.baseline else [])
    times = {}
    for r in range(args.rounds):
        for row in rows:
            label, scene, shading, size, threads, other = row
            size_args = ["--width", str(size), "--height", str(size)] if size else []
            load = subprocess.Popen(["yes"], stdout=subprocess.DEVNULL) if "yes(1)" in label else None
            try:
                for name, build in builds:
                    t = ms([os.path.join(build, "glint"), "bench", scene, "--threads", str(threads), "--frames",
                            str(args.frames), "--shading", shading, "-q"] + size_args)
                    times.setdefault((label, name), []).append(t)
                env = dict(os.environ, GLIBC_TUNABLES=TUNED, LP_NUM_THREADS=str(threads if threads > 1 else 0))
                if other == "gl":
                    t = ms([os.path.join(args.build, "glint"), "bench", scene, "--backend", "gl", "--frames",
                            str(args.frames), "--shading", shading, "-q"] + size_args, env)
                else:
                    t = ms([os.path.join(args.build, "bench", "llvmpipe", "mesa_bench"), scene, "--frames", str(args.frames),
                            "--shading", shading] + size_args, env)
                times.setdefault((label, "other"), []).append(t)
            finally:
                if load:
                    load.kill()
            print(f"round {r + 1}: {label}: " + ", ".join(f"{k[1]} {v[-1]:.3f}" for k, v in times.items() if k[0] == label),
                  file=sys.stderr)

    def cell(label, name):
        ts = times[(label, name)]
        return statistics.median(ts), f"{statistics.median(ts):.2f} ({min(ts):.2f}–{max(ts):.2f})"

    head = "| case | glint (ms) |" + (" glint before (ms) |" if args.baseline else "") + " other (ms) | other / glint |"
    print(head)
    print("|---|---:|" + ("---:|" if args.baseline else "") + "---:|---:|")
    for label, *_ , other in rows:
        g, gs = cell(label, "glint")
        o, os_ = cell(label, "other")
        base = f" {cell(label, 'baseline')[1]} |" if args.baseline else ""
        kind = "gl backend" if other == "gl" else "tuned llvmpipe"
        print(f"| {label} | {gs} |{base} {os_} ({kind}) | **{o / g:.2f}** |")


if __name__ == "__main__":
    main()
