#!/usr/bin/env python3
"""Under a competing load (issue 14): each renderer's frame with two threads and with one, alone and
beside a busy `yes > /dev/null`, with the CPU each side got while it ran. glint's raster backend
(`glint bench`) against Mesa llvmpipe (`mesa_bench`, legacy fixed function, with the malloc tuning of
docs/PERFORMANCE.md; LP_NUM_THREADS=2, and 0 for one thread), 12 spheres (bench/scenes/spheres.json),
Gouraud, 1024 x 1024. The rounds interleave every case; each entry is the median of the rounds (each
run itself the median of its frames after a warm-up) with the min-max.

CPU used: the renderer's user + system time over the run's wall time (scene loading included, a few
percent of the run); yes's CPU: its ticks in /proc over the same window.

  cmake --build build --target glint mesa_bench
  bench/load.py build [--rounds 5]

The last lines give, per renderer, the second thread's gain T1/T2 and the loaded frame against T2 and
against T1.
"""
import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TUNED = "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456"
SCENE = "bench/scenes/spheres.json"


def timed(cmd, env=None):
    """(ms per frame, CPU used / wall) of one run."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env, cwd=ROOT).stdout
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return float(re.findall(r"^ms_per_frame=([0-9.]+)", out, re.M)[-1]), cpu / wall


def ticks(pid):
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return int(fields[11]) + int(fields[12])  # utime, stime


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    size = ["--width", "1024", "--height", "1024"]
    cases = [(name, threads, load) for load in (False, True) for threads in (2, 1) for name in ("glint", "llvmpipe")]
    results = {}
    for r in range(args.rounds):
        for case in cases:
            name, threads, load = case
            if name == "glint":
                cmd = [os.path.join(args.build, "glint"), "bench", SCENE, "--threads", str(threads), "--frames", "200",
                       "--shading", "gouraud", "-q"] + size
                env = None
            else:
                cmd = [os.path.join(args.build, "bench", "llvmpipe", "mesa_bench"), SCENE, "--frames", "80",
                       "--shading", "gouraud"] + size
                env = dict(os.environ, GLIBC_TUNABLES=TUNED, LP_NUM_THREADS=str(threads if threads > 1 else 0))
            yes = subprocess.Popen(["yes"], stdout=subprocess.DEVNULL) if load else None
            try:
                if yes:
                    time.sleep(0.05)
                    yes_start, start = ticks(yes.pid), time.monotonic()
                ms, share = timed(cmd, env)
                yes_share = ((ticks(yes.pid) - yes_start) / os.sysconf("SC_CLK_TCK") / (time.monotonic() - start)
                             if yes else 0.0)
            finally:
                if yes:
                    yes.kill()
                    yes.wait()
            results.setdefault(case, []).append((ms, share, yes_share))
        print(f"round {r + 1} of {args.rounds} done", file=sys.stderr)

    def median(case, k=0):
        return statistics.median(x[k] for x in results[case])

    print("| renderer | threads | competing yes | ms per frame (min–max) | CPU used | yes's CPU |")
    print("|---|---:|---|---:|---:|---:|")
    for case in cases:
        ms = [x[0] for x in results[case]]
        name, threads, load = case
        yes_cpu = f"{median(case, 2):.2f}" if load else "–"
        print(f"| {name} | {threads} | {'yes' if load else 'no'} | {median(case):.2f} ({min(ms):.2f}–{max(ms):.2f}) | "
              f"{median(case, 1):.2f} | {yes_cpu} |")
    for name in ("glint", "llvmpipe"):
        t2, t1, loaded = median((name, 2, False)), median((name, 1, False)), median((name, 2, True))
        print(f"{name}: second thread's gain T1/T2 {t1 / t2:.2f}; loaded / T2 {loaded / t2:.2f}; loaded / T1 {loaded / t1:.2f}")


if __name__ == "__main__":
    main()
