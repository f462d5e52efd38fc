#!/usr/bin/env python3
"""The estimators' achieved GFLOP/s against the peak (docs/PERFORMANCE.md, "Peak fraction per
estimator"): runs raymarch_bench's distance-estimator cases in rounds (each round every case once,
so that a load change on a shared machine touches every case alike), and prints the medians as a
markdown table: evaluations/s, lane iterations/s, GFLOP/s (the useful flops, counted by the
counting lane type) and the fractions of per-core peaks (raymarch_peak_bench: 213 GFLOP/s on the
Intel guest, 288 on the AMD EPYC guest).

  bench/peak-fraction.py [--bench build/bench/raymarch_bench] [--rounds 3] [--peak 288 --peak 213]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

# Distance estimators alone (bounds off), and the streaming experiment.
DEFAULT_FILTER = r"BM_Fractal/[a-z_]+ / [-a-z_]+ / nobounds|BM_BulbStream"


def load():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def run_round(bench, pattern, min_time, cpu):
    cmd = [bench, f"--benchmark_filter={pattern}", f"--benchmark_min_time={min_time}",
           "--benchmark_format=json"]
    if cpu is not None:
        cmd = ["taskset", "-c", str(cpu)] + cmd
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)["benchmarks"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bench", default="build/bench/raymarch_bench")
    ap.add_argument("--filter", default=DEFAULT_FILTER)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--min-time", default="0.2")
    ap.add_argument("--cpu", type=int, default=1, help="pin to this CPU (-1: no pinning)")
    ap.add_argument("--peak", type=float, action="append",
                    help="GFLOP/s per core (raymarch_peak_bench's 512-bit best, 1 thread); "
                         "repeat for more columns (default: 213, the Intel guest's)")
    args = ap.parse_args()
    peaks = args.peak or [213.0]
    if not os.path.exists(args.bench):
        sys.exit(f"{args.bench}: not built (cmake --build build --target raymarch_bench)")
    cpu = None if args.cpu < 0 else args.cpu
    runs = {}
    order = []
    for r in range(args.rounds):
        before = load()
        for b in run_round(args.bench, args.filter, args.min_time, cpu):
            if b.get("error_occurred"):
                sys.exit(f"{b['name']}: {b.get('error_message')}")
            if b["name"] not in runs:
                order.append(b["name"])
            runs.setdefault(b["name"], []).append(b)
        print(f"round {r + 1}: load average {before} before, {load()} after", file=sys.stderr)
    cols = " | ".join(f"% of {p:g}" for p in peaks)
    print(f"| case | flops/eval | it/eval | M eval/s | G lane-it/s | GFLOP/s | {cols} | "
          f"lane occupancy | GFLOP/s range |")
    print("|---|---|---|---|---|---|" + "---|" * len(peaks) + "---|---|")
    for name in order:
        rs = runs[name]
        med = lambda key: statistics.median(b[key] for b in rs)
        g = [b["GFLOP"] for b in rs]
        occ = f"{med('lane_occ'):.2f}" if "lane_occ" in rs[0] else ""
        label = (name.replace("BM_Fractal/", "").replace("BM_BulbStreamFast/", "stream, no divider ")
                 .replace("BM_BulbStream/", "stream "))
        pct = " | ".join(f"{100 * med('GFLOP') / p:.1f}" for p in peaks)
        print(f"| {label} | {rs[0]['flops/eval']:.0f} | {rs[0]['it/eval']:.2f} | "
              f"{med('items_per_second') / 1e6:.1f} | {med('Glane-it'):.3f} | {med('GFLOP'):.1f} | "
              f"{pct} | {occ} | {min(g):.1f}-{max(g):.1f} |")


if __name__ == "__main__":
    main()
