#!/usr/bin/env python3
"""Python-side throughput of dualpeg.classify (vectorised over an (N, 3) array, one core).

Usage: PYTHONPATH=build/python python3 benchmarks/bench_python.py [--reps 5] [--json FILE]
Prints wrenches/s (median over repetitions) per mode, from the process's CPU time
(what one core delivers; the machine is shared, so wall time also counts time the
process waited for a core — printed too); target >= 3e7 wrenches/s.
"""
import argparse
import json
import statistics
import sys
import time

import numpy as np

import dualpeg

# 10^5 wrenches: a 100 s trace at 1 kHz (its outputs are reused from the heap);
# 2*10^6: arrays far beyond the caches, fresh pages for the outputs every call.
SIZES = (100_000, 2_000_000)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--json")
    args = ap.parse_args()
    rng = np.random.default_rng(1)
    rows = []
    for n in SIZES:
        # the distribution of benchmarks/bench_model.cpp's classify_wrench
        w = np.column_stack([50 * rng.uniform(-1, 1, n), 10 + 5 * rng.uniform(-1, 1, n),
                             300 * rng.uniform(-1, 1, n)])
        reps = max(1, 2_000_000 // n)  # calls per timing, so each timing covers 2*10^6 wrenches
        for mode in dualpeg.MODES:
            region = dualpeg.diagram(mode).region
            prev = dualpeg.classify(region, w)  # warm-up
            # fresh output arrays every call, and the previous call's reused (out=)
            for how, out in (("fresh", None), ("out=", prev)):
                cpu, wall = [], []
                for _ in range(args.reps):
                    c0, t0 = time.process_time(), time.perf_counter()
                    for _ in range(reps):
                        dualpeg.classify(region, w, out=out)
                    cpu.append((time.process_time() - c0) / reps)
                    wall.append((time.perf_counter() - t0) / reps)
                c, t = statistics.median(cpu), statistics.median(wall)
                rows.append({"mode": mode, "wrenches": n, "outputs": how, "cpu_seconds": c, "wall_seconds": t,
                             "wrenches_per_cpu_s": n / c, "wrenches_per_wall_s": n / t})
                print(f"python classify N={n:<8d} {mode:18s} {how:5s} {n / c / 1e6:6.1f} M wrenches/s of CPU "
                      f"time ({c * 1e9 / n:.1f} ns each; wall {n / t / 1e6:.1f} M/s)", file=sys.stderr)
    if args.json:
        json.dump({"python_classify": rows}, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
