#!/usr/bin/env python3
"""The instruction-count guard: counts the instructions a small render of four examples executes
(valgrind's callgrind; deterministic, unlike timings on a shared machine) and compares them with
the committed baseline, bench/icount-baseline.json.

Each scene renders at 256 x 256, 1 sample a pixel, on one thread, to a PNG, with the binary of
the `icount` preset (AVX2 code: valgrind 3.19 cannot run AVX-512). Two counts are kept a scene:
`total`, the whole process (start, parse and compile, render, PNG encode), and `render`, the
renderer's call alone (CpuRenderer::render, inclusive). The check fails when either exceeds the
baseline by more than the tolerance (3 %). A change that is meant to cost more updates the
baseline in the same commit (--update) and says why in its message; one that makes a count
fall by more than the tolerance is told to update it too, so that the guard stays tight.

Usage:
  cmake --preset icount && cmake --build --preset icount
  bench/icount.py [--raymarch build-icount/raymarch] [--update] [--tolerance 3]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = {  # name: scene file, relative to the repository
    "mandelbulb": "bench/headline.yaml",
    "menger": "examples/menger.yaml",
    "mandelbox": "examples/mandelbox.yaml",
    "csg": "examples/csg.yaml",
}
SIZE = ["--width", "256", "--height", "256", "--spp", "1", "--threads", "1"]
RENDER_FN = re.compile(r"rm::CpuRenderer::render\(")


def compiler_of(binary):
    """The C++ compiler id and version the binary's build folder was configured with."""
    cache = os.path.join(os.path.dirname(os.path.abspath(binary)), "CMakeCache.txt")
    try:
        text = open(cache).read()
    except OSError:
        return "unknown"
    ident = re.search(r"^CMAKE_CXX_COMPILER_ID:\w+=(.*)$", text, re.M)
    ver = re.search(r"^CMAKE_CXX_COMPILER_VERSION:\w+=(.*)$", text, re.M)
    if not ident:  # the id is not cached: ask the compiler
        comp = re.search(r"^CMAKE_CXX_COMPILER:\w+=(.*)$", text, re.M)
        if comp:
            out = subprocess.run([comp.group(1), "--version"], capture_output=True, text=True)
            return out.stdout.split("\n")[0].strip()
        return "unknown"
    return f"{ident.group(1)} {ver.group(1) if ver else ''}".strip()


def count(binary, scene, tmp):
    """(total, render, DE evaluations) of one render under callgrind."""
    out = os.path.join(tmp, "cg.out")
    stats = os.path.join(tmp, "stats.json")
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", binary, "render",
           os.path.join(ROOT, scene), *SIZE, "-q", "-o", os.path.join(tmp, "out.png"),
           "--stats-json", stats]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"icount: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    total = None
    for line in open(out):
        if line.startswith("totals:") or line.startswith("summary:"):
            total = int(line.split()[1])
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out],
                         capture_output=True, text=True).stdout
    render = None
    for line in ann.split("\n"):
        if RENDER_FN.search(line):
            render = int(line.split()[0].replace(",", ""))
            break
    if total is None or render is None:
        sys.exit(f"icount: no {'total' if total is None else 'CpuRenderer::render'} count in "
                 f"callgrind's output for {scene}")
    evals = json.load(open(stats))["de_evaluations"]["total"]
    return total, render, evals


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--raymarch", default=os.path.join(ROOT, "build-icount", "raymarch"))
    p.add_argument("--baseline", default=os.path.join(ROOT, "bench", "icount-baseline.json"))
    p.add_argument("--update", action="store_true", help="write the counts as the new baseline")
    p.add_argument("--tolerance", type=float, default=3.0, help="percent (default 3)")
    args = p.parse_args()
    compiler = compiler_of(args.raymarch)
    counts = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, scene in SCENES.items():
            total, render, evals = count(args.raymarch, scene, tmp)
            counts[name] = {"total": total, "render": render, "de_evaluations": evals}
    base = None
    if os.path.exists(args.baseline):
        base = json.load(open(args.baseline))
    print(f"{'scene':<11} {'total':>14} {'render':>14} {'outside the render':>19}  vs baseline")
    failed, stale = [], []
    for name, c in counts.items():
        cmp = ""
        if base and name in base.get("scenes", {}):
            b = base["scenes"][name]
            parts = []
            for key in ("total", "render"):
                change = 100.0 * (c[key] / b[key] - 1.0)
                parts.append(f"{key} {change:+.2f} %")
                if change > args.tolerance:
                    failed.append(f"{name} {key} {change:+.2f} %")
                elif change < -args.tolerance:
                    stale.append(f"{name} {key} {change:+.2f} %")
            cmp = ", ".join(parts)
        print(f"{name:<11} {c['total']:>14,} {c['render']:>14,} {c['total'] - c['render']:>19,}  {cmp}")
    if args.update:
        with open(args.baseline + ".tmp", "w") as f:
            json.dump({"compiler": compiler, "size": " ".join(SIZE), "tolerance_percent":
                       args.tolerance, "scenes": counts}, f, indent=2)
            f.write("\n")
        os.replace(args.baseline + ".tmp", args.baseline)
        print(f"wrote {os.path.relpath(args.baseline, ROOT)}; commit it with the reason")
        return 0
    if base is None:
        sys.exit(f"icount: no baseline at {args.baseline} (make one with --update)")
    if base.get("compiler") != compiler:
        print(f"icount: the baseline was counted with {base.get('compiler')}, this build uses "
              f"{compiler}: the counts are not comparable, nothing checked")
        return 0
    if stale:
        print("icount: cheaper than the baseline by more than the tolerance: " + "; ".join(stale)
              + ". Run bench/icount.py --update and commit the new baseline so the guard stays tight.")
    if failed:
        print("icount: more instructions than the baseline allows (+%g %%): %s.\nIf the cost is "
              "meant, run bench/icount.py --update and commit bench/icount-baseline.json with the "
              "reason in the commit message." % (args.tolerance, "; ".join(failed)))
        return 1
    print(f"icount: within {args.tolerance:g} % of the baseline")
    return 0


if __name__ == "__main__":
    sys.exit(main())
