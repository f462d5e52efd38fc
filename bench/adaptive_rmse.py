#!/usr/bin/env python3
"""Adaptive against uniform sampling: RMSE against a reference, and render time.

For each example: a reference at --ref-spp samples (another seed, so that it is independent of
the renders measured), then uniform renders at each of --uniform-spp and adaptive renders (the
scene's render.adaptive set to each target of --targets, at most --adaptive-spp samples a pixel),
alternated run by run, --runs times each; reports the median wall time of each and the RMSE of
its 16-bit PNG's display values against the reference's, and for each adaptive render the
uniform time that gives the same RMSE (log-log interpolation between uniform renders) and the
uniform RMSE at the same time. Pure Python (reads its own PNGs); docs/PERFORMANCE.md, "Adaptive
sampling", shows its output.

Usage: bench/adaptive_rmse.py [--raymarch build/raymarch] [--width 160] [--runs 3]
       [--examples depth_of_field,materials,path_traced] [--out DIR] (see --help)
"""
import argparse
import json
import math
import os
import statistics
import struct
import subprocess
import sys
import time
import zlib


def read_png16(path):
    """The RGB samples (0..1) of a 16-bit RGB or RGBA PNG, as raymarch writes it."""
    with open(path, "rb") as f:
        data = f.read()
    pos, idat, width, height, channels = 8, b"", 0, 0, 3
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            if depth != 16 or color not in (2, 6):
                sys.exit(f"{path}: expected a 16-bit RGB(A) PNG")
            channels = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    bpp, stride = 2 * channels, 2 * channels * width
    prev = bytearray(stride)
    out = []
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for x in range(width):
            for ch in range(3):
                o = x * bpp + 2 * ch
                out.append((line[o] << 8 | line[o + 1]) / 65535.0)
        prev = line
    return out


def rmse(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a))


def render(args, example, out, spp, extra):
    """Renders to `out` (its statistics beside it): wall seconds, the command, the statistics."""
    cmd = [args.raymarch, "render", f"examples/{example}.yaml", "--width", str(args.width),
           "--spp", str(spp), "--bit-depth", "16", "-q", "-o", out] + extra
    start = time.monotonic()
    subprocess.run(cmd + ["--stats-json", out + ".json"], check=True)
    seconds = time.monotonic() - start
    with open(out + ".json") as f:
        return seconds, cmd, json.load(f)


def interpolate(xs, ys, x):
    """y at x on the log-log polyline through (xs, ys); None outside the xs measured."""
    pts = sorted(zip(xs, ys))
    if x <= 0 or min(min(xs), min(ys)) <= 0:
        return None
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x0 < x1 and x0 <= x <= x1:
            t = (math.log(x) - math.log(x0)) / (math.log(x1) - math.log(x0))
            return math.exp(math.log(y0) + t * (math.log(y1) - math.log(y0)))
    return None


def ratio(value, mine, digits):
    return f"{value:.{digits}f} ({value / mine:.2f}x)" if value else "outside the runs"


def measure(args, example):
    """One example's table (markdown) on standard output."""
    ref = os.path.join(args.out, f"{example}_ref.png")
    seconds, cmd, _ = render(args, example, ref, args.ref_spp, ["--seed", "4242"])
    print(f"\n{example}: reference {' '.join(cmd)} ({seconds:.1f} s)", flush=True)
    reference = read_png16(ref)
    runs = [("uniform", s, []) for s in map(int, args.uniform_spp.split(","))]
    runs += [("adaptive", args.adaptive_spp, ["--set", f"render.adaptive={t}"])
             for t in args.targets.split(",")]
    times, stats = {i: [] for i in range(len(runs))}, {}
    for _ in range(args.runs):  # alternate: one of each per pass
        for i, (kind, spp, extra) in enumerate(runs):
            out = os.path.join(args.out, f"{example}_{i}.png")
            seconds, _, stats[i] = render(args, example, out, spp, extra)
            times[i].append(seconds)
    rows = []
    for i, (kind, spp, extra) in enumerate(runs):
        error = rmse(read_png16(os.path.join(args.out, f"{example}_{i}.png")), reference)
        spent = stats[i].get("adaptive")  # none: uniform, or spp below min_samples
        if kind == "adaptive":
            extra = extra + [f"(mean {spent['mean_spp']:.1f} spp)" if spent else "(uniform)"]
        evaluations = stats[i]["de_evaluations"]["total"] / 1e6
        rows.append((kind, spp, " ".join(extra), statistics.median(times[i]), evaluations, error))
    uniform = [r for r in rows if r[0] == "uniform"]
    ut, uv, ue = [r[3] for r in uniform], [r[4] for r in uniform], [r[5] for r in uniform]
    print("| sampling | spp | option | median s | DE evals (M) | RMSE | uniform s at this RMSE | "
          "uniform evals at this RMSE | uniform RMSE at this time |")
    print("|---|---|---|---|---|---|---|---|---|")
    for kind, spp, extra, t, v, e in rows:
        if kind == "uniform":
            print(f"| {kind} | {spp} | | {t:.2f} | {v:.1f} | {e:.5f} | | | |")
            continue
        # Uniform error falls with time (and work): interpolate those as functions of error.
        print(f"| {kind} | ≤ {spp} | {extra} | {t:.2f} | {v:.1f} | {e:.5f} | "
              f"{ratio(interpolate(ue, ut, e), t, 2)} | {ratio(interpolate(ue, uv, e), v, 1)} | "
              f"{ratio(interpolate(ut, ue, t), e, 5)} |")
    sys.stdout.flush()


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--raymarch", default="build/raymarch")
    p.add_argument("--width", type=int, default=160)
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--ref-spp", type=int, default=1024)
    p.add_argument("--examples", default="depth_of_field,materials,path_traced")
    p.add_argument("--uniform-spp", default="16,32,64,128,256,512")
    p.add_argument("--adaptive-spp", type=int, default=256)
    p.add_argument("--targets", default="0.02,0.01,0.005,0")
    p.add_argument("--out", default="adaptive-rmse")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for example in args.examples.split(","):
        measure(args, example)


if __name__ == "__main__":
    main()
