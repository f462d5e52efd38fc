#!/usr/bin/env python3
"""Whole-render benchmark: renders scenes with `raymarch render --stats-json` and prints one table.

Each scene is rendered --repeat times (default 3); the table gives, per scene, the median render
time and the rates derived from it:

    scene  resolution  time (median)  spread  Mpixel/s  DE evals/s  steps/px  lane util.

spread is (max - min) / median of the render times; lane util. is the stats' lane_utilization
(active lanes / lane slots over all marching steps), blank for a binary that does not report it.

Ablation mode (--ablation) measures what each optimisation buys: for every name in the --disable
list (default: every name the binary's --disable accepts) it renders the headline scene with all
features and with that one disabled, alternating (all, without, all, without, ...) so that drift
on a shared machine hits both alike, and prints the median over the pairs of
time(without) / time(all), i.e. the speed-up the optimisation gives (and the same ratio for the DE
evaluations).

Baseline mode (--baseline BIN) compares two builds side by side: each scene is rendered by BIN and
by this binary, alternating, and the table gives the median over the pairs of
time(baseline) / time(this), the speed-up of this build over the baseline.

Examples:
    bench/render-bench.py                              # default scene list, 3 runs each
    bench/render-bench.py --width 640 --height 480 --repeat 5 --csv results.csv
    bench/render-bench.py examples/menger.yaml --disable simd
    bench/render-bench.py --ablation --repeat 5        # every optimisation on bench/headline.yaml
    bench/render-bench.py --ablation --disable bounds,relaxation
    bench/render-bench.py --baseline /tmp/old/raymarch --repeat 9   # speed-up over another build

Python 3 standard library only.
"""

import argparse
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HEADLINE = os.path.join(REPO, "bench", "headline.yaml")
EXAMPLES = ["mandelbulb", "menger", "mandelbox", "quaternion_julia"]


class RenderError(Exception):
    pass


def default_scenes():
    scenes = [HEADLINE] if os.path.isfile(HEADLINE) else []
    return scenes + [os.path.join(REPO, "examples", name + ".yaml") for name in EXAMPLES]


def find_raymarch():
    for d in ("build", "build-bench"):
        path = os.path.join(REPO, d, "raymarch")
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    return shutil.which("raymarch")


def short_name(scene):
    rel = os.path.relpath(scene, REPO)
    return rel if not rel.startswith("..") else scene


def known_features(raymarch):
    """The names the binary's --disable accepts, from its help text (None if it has no --disable)."""
    try:
        out = subprocess.run([raymarch, "render", "--help"], capture_output=True, text=True,
                             timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired):
        return None
    m = re.search(r"--disable\s+[A-Z]+:\{([^}]*)\}", out)
    if m:
        return [n.strip() for n in m.group(1).split(",") if n.strip()]
    return [] if "--disable" in out else None


def explain_failure(args, cmd, proc, disable):
    """A clear message for a failed render, naming the likely cause."""
    err = (proc.stderr or "").strip()
    lines = [f"raymarch failed (exit {proc.returncode}): {' '.join(cmd)}"]
    if disable:
        known = known_features(args.raymarch)
        if known is None:
            lines.append(f"  this raymarch ({args.raymarch}) has no --disable option at all: it "
                         "predates the optimisation switches; build a newer one or drop --disable")
        else:
            unknown = [n for n in disable if n not in known]
            if unknown:
                lines.append(f"  this raymarch does not know the feature(s) {', '.join(unknown)} "
                             f"(it knows: {', '.join(known) or 'none'}); build a newer one or drop "
                             "them from --disable")
    if err:
        lines.append("  raymarch said: " + err.replace("\n", "\n    "))
    return "\n".join(lines)


def render(args, scene, disable, tmpdir, tag, binary=None):
    """One render (by `binary`, default args.raymarch); returns the parsed --stats-json."""
    out_png = os.path.join(tmpdir, tag + ".png")
    stats = os.path.join(tmpdir, tag + ".json")
    if os.path.exists(stats):
        os.remove(stats)
    cmd = [binary or args.raymarch, "render", scene, "-o", out_png, "--quiet", "--stats-json",
           stats]
    if args.width:
        cmd += ["--width", str(args.width)]
    if args.height:
        cmd += ["--height", str(args.height)]
    if args.threads:
        cmd += ["--threads", str(args.threads)]
    if disable:
        cmd += ["--disable", ",".join(disable)]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout)
    except subprocess.TimeoutExpired:
        raise RenderError(f"raymarch timed out after {args.timeout} s: {' '.join(cmd)}")
    except OSError as e:
        raise RenderError(f"cannot run {args.raymarch}: {e}")
    if proc.returncode != 0:
        raise RenderError(explain_failure(args, cmd, proc, disable))
    try:
        with open(stats) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise RenderError(f"raymarch wrote no readable --stats-json ({e}): {' '.join(cmd)}")


def evals_total(s):
    de = s.get("de_evaluations", {})
    return de.get("total", 0) if isinstance(de, dict) else de


def summarise(scene, runs):
    times = [r["render_seconds"] for r in runs]
    t = statistics.median(times)
    first = runs[0]
    pixels = first.get("pixels", first.get("width", 0) * first.get("height", 0))
    lane = [r["lane_utilization"] for r in runs if "lane_utilization" in r]
    return {
        "scene": short_name(scene),
        "resolution": f"{first.get('width', '?')}x{first.get('height', '?')}",
        "runs": len(runs),
        "time_s": t,
        "spread": (max(times) - min(times)) / t if t > 0 else 0.0,
        "mpixel_per_s": pixels / t / 1e6 if t > 0 else 0.0,
        "de_evals_per_s": statistics.median(evals_total(r) / r["render_seconds"] for r in runs),
        "steps_per_pixel": statistics.median(r.get("steps_per_pixel", 0.0) for r in runs),
        "lane_utilization": statistics.median(lane) if lane else None,
        "times": times,
    }


def print_table(headers, rows):
    if not rows:
        print("(no results)")
        return
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h)
              for i, h in enumerate(headers)]
    fmt = "  ".join(("{:<%d}" if i == 0 else "{:>%d}") % w for i, w in enumerate(widths))
    print(fmt.format(*headers))
    print("  ".join("-" * w for w in widths))
    for r in rows:
        print(fmt.format(*r))


def fmt_rate(x):
    for div, unit in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if abs(x) >= div:
            return f"{x / div:.3g}{unit}"
    return f"{x:.3g}"


def run_scenes(args, scenes, tmpdir):
    rows, failures = [], 0
    for i, scene in enumerate(scenes):
        runs = []
        try:
            for k in range(args.repeat):
                print(f"[{i + 1}/{len(scenes)}] {short_name(scene)} run {k + 1}/{args.repeat}",
                      file=sys.stderr, flush=True)
                runs.append(render(args, scene, args.disable, tmpdir, f"s{i}"))
        except RenderError as e:
            print(e, file=sys.stderr)
            failures += 1
            continue
        rows.append(summarise(scene, runs))
    title = "render benchmark"
    if args.disable:
        title += " with --disable " + ",".join(args.disable)
    print(f"\n{title}: {args.raymarch}, median of {args.repeat} run(s)")
    print_table(
        ["scene", "resolution", "time (s)", "spread", "Mpixel/s", "DE evals/s", "steps/px",
         "lane util."],
        [[r["scene"], r["resolution"], f"{r['time_s']:.3f}", f"{100 * r['spread']:.1f}%",
          f"{r['mpixel_per_s']:.3f}", fmt_rate(r["de_evals_per_s"]), f"{r['steps_per_pixel']:.2f}",
          "" if r["lane_utilization"] is None else f"{100 * r['lane_utilization']:.1f}%"]
         for r in rows])
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["scene", "resolution", "runs", "time_s_median", "spread", "mpixel_per_s",
                        "de_evals_per_s", "steps_per_pixel", "lane_utilization", "disable",
                        "times_s"])
            for r in rows:
                w.writerow([r["scene"], r["resolution"], r["runs"], f"{r['time_s']:.6f}",
                            f"{r['spread']:.4f}", f"{r['mpixel_per_s']:.4f}",
                            f"{r['de_evals_per_s']:.1f}", f"{r['steps_per_pixel']:.4f}",
                            "" if r["lane_utilization"] is None else f"{r['lane_utilization']:.4f}",
                            ",".join(args.disable), " ".join(f"{t:.6f}" for t in r["times"])])
    return failures


def alternating_pairs(args, scene, label, tmpdir, tag, first, second):
    """args.repeat pairs of renders of `scene`, (first, second) each a (disable list, binary or
    None for args.raymarch); which of the two runs first alternates from pair to pair, so that a
    pair's order cannot bias it. Returns [(stats of first, stats of second), ...]."""
    pairs = []
    for k in range(args.repeat):
        print(f"{short_name(scene)}: {label}pair {k + 1}/{args.repeat}", file=sys.stderr,
              flush=True)
        order = [(0, first), (1, second)]
        if k % 2:
            order.reverse()
        got = {i: render(args, scene, dis, tmpdir, f"{tag}_{i}", binary)
               for i, (dis, binary) in order}
        pairs.append((got[0], got[1]))
    return pairs


def run_ablation(args, scenes, tmpdir):
    names = args.disable
    if not names:
        names = known_features(args.raymarch)
        if names is None:
            print(f"error: {args.raymarch} has no --disable option (it predates the optimisation "
                  "switches): nothing to ablate", file=sys.stderr)
            return 1
        if not names:
            print(f"error: cannot read the --disable names from `{args.raymarch} render --help`; "
                  "name them with --disable", file=sys.stderr)
            return 1
    rows, csv_rows, failures = [], [], 0
    for si, scene in enumerate(scenes):
        for ni, name in enumerate(names):
            try:
                pairs = alternating_pairs(args, scene, f"{name} ", tmpdir, f"a{si}_{ni}",
                                          ([], None), ([name], None))
            except RenderError as e:
                print(e, file=sys.stderr)
                failures += 1
                continue
            t_all = statistics.median(a["render_seconds"] for a, _ in pairs)
            t_without = statistics.median(b["render_seconds"] for _, b in pairs)
            ratio = statistics.median(b["render_seconds"] / a["render_seconds"] for a, b in pairs)
            ratios = [b["render_seconds"] / a["render_seconds"] for a, b in pairs]
            eval_ratio = statistics.median(
                evals_total(b) / evals_total(a) if evals_total(a) else float("nan")
                for a, b in pairs)
            res = f"{pairs[0][0].get('width', '?')}x{pairs[0][0].get('height', '?')}"
            rows.append([short_name(scene), res, name, f"{t_all:.3f}", f"{t_without:.3f}",
                         f"{ratio:.3f}x", f"{min(ratios):.3f}-{max(ratios):.3f}",
                         f"{eval_ratio:.3f}x"])
            csv_rows.append([short_name(scene), res, name, len(pairs), f"{t_all:.6f}",
                             f"{t_without:.6f}", f"{ratio:.4f}", f"{min(ratios):.4f}",
                             f"{max(ratios):.4f}", f"{eval_ratio:.4f}"])
    print(f"\nablation: {args.raymarch}, {args.repeat} alternating pair(s) per optimisation; "
          "gain = median over pairs of time(without) / time(all)")
    print_table(["scene", "resolution", "optimisation", "all (s)", "without (s)", "gain",
                 "range", "DE evals ratio"], rows)
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["scene", "resolution", "disabled", "pairs", "time_all_s_median",
                        "time_without_s_median", "gain_median", "gain_min", "gain_max",
                        "de_evals_ratio"])
            w.writerows(csv_rows)
    return failures


def run_baseline(args, scenes, tmpdir):
    """Each scene by the baseline binary and by this one, alternating (which goes first alternates
    too); ratio = median over pairs of time(baseline) / time(this): above 1, this one is faster."""
    rows, csv_rows, failures = [], [], 0
    for si, scene in enumerate(scenes):
        try:
            pairs = alternating_pairs(args, scene, "", tmpdir, f"b{si}",
                                      (args.disable, args.baseline), (args.disable, args.raymarch))
        except RenderError as e:
            print(e, file=sys.stderr)
            failures += 1
            continue
        t_base = statistics.median(a["render_seconds"] for a, _ in pairs)
        t_this = statistics.median(b["render_seconds"] for _, b in pairs)
        ratios = [a["render_seconds"] / b["render_seconds"] for a, b in pairs]
        res = f"{pairs[0][1].get('width', '?')}x{pairs[0][1].get('height', '?')}"
        rows.append([short_name(scene), res, f"{t_base:.4f}", f"{t_this:.4f}",
                     f"{statistics.median(ratios):.3f}x",
                     f"{min(ratios):.3f}-{max(ratios):.3f}"])
        csv_rows.append([short_name(scene), res, len(pairs), f"{t_base:.6f}", f"{t_this:.6f}",
                         f"{statistics.median(ratios):.4f}", f"{min(ratios):.4f}",
                         f"{max(ratios):.4f}"])
    print(f"\nbaseline {args.baseline} against {args.raymarch}, {args.repeat} alternating "
          "pair(s) per scene; speed-up = median over pairs of time(baseline) / time(this)")
    print_table(["scene", "resolution", "baseline (s)", "this (s)", "speed-up", "range"], rows)
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["scene", "resolution", "pairs", "time_baseline_s_median",
                        "time_this_s_median", "speedup_median", "speedup_min", "speedup_max"])
            w.writerows(csv_rows)
    return failures


def main():
    p = argparse.ArgumentParser(
        description="Render scenes with raymarch --stats-json and print one table of medians.",
        epilog="Default scenes: bench/headline.yaml (if present) and examples/{%s}.yaml; in "
               "--ablation mode the default is bench/headline.yaml alone." % ",".join(EXAMPLES))
    p.add_argument("scenes", nargs="*", help="scene files (default: the list below)")
    p.add_argument("--raymarch", help="the raymarch binary (default: build/raymarch, "
                   "build-bench/raymarch or raymarch on PATH)")
    p.add_argument("--repeat", type=int, default=3,
                   help="renders per scene, or alternating pairs per optimisation (default 3)")
    p.add_argument("--width", type=int, help="image width (default: each scene's own)")
    p.add_argument("--height", type=int, help="image height (default: each scene's own)")
    p.add_argument("--threads", type=int, help="render threads (default: raymarch's, all cores)")
    p.add_argument("--disable", default="",
                   help="comma-separated optimisations: passed to raymarch --disable; with "
                        "--ablation, the ones to measure (default: all the binary knows)")
    p.add_argument("--ablation", action="store_true",
                   help="measure each --disable optimisation's gain on the headline scene")
    p.add_argument("--baseline", metavar="BIN",
                   help="another raymarch binary (e.g. a build of an earlier commit): render each "
                        "scene with both, alternating, and print the speed-up of this one")
    p.add_argument("--csv", metavar="FILE", help="also write the table, unformatted, to FILE")
    p.add_argument("--timeout", type=float, default=600.0,
                   help="seconds before one render is abandoned (default 600)")
    args = p.parse_args()
    args.disable = [n.strip() for n in args.disable.split(",") if n.strip()]
    if args.repeat < 1:
        p.error("--repeat must be at least 1")
    args.raymarch = args.raymarch or find_raymarch()
    if not args.raymarch or not os.path.isfile(args.raymarch):
        p.error("no raymarch binary found: build one (cmake --build build) or pass --raymarch PATH")
    args.raymarch = os.path.abspath(args.raymarch)

    if args.scenes:
        scenes = args.scenes
    elif args.ablation:
        if not os.path.isfile(HEADLINE):
            p.error("no bench/headline.yaml: name the scene to ablate")
        scenes = [HEADLINE]
    else:
        scenes = default_scenes()
    missing = [s for s in scenes if not os.path.isfile(s)]
    if missing:
        p.error("no such scene file: " + ", ".join(missing))
    scenes = [os.path.abspath(s) for s in scenes]

    # Optimisation names this binary does not know make it fail: say so before rendering anything.
    if args.disable:
        known = known_features(args.raymarch)
        if known is None:
            print(f"error: {args.raymarch} has no --disable option (it predates the optimisation "
                  "switches): build a newer raymarch or drop --disable", file=sys.stderr)
            return 2
        unknown = [n for n in args.disable if n not in known]
        if unknown:
            msg = (f"{args.raymarch} does not know the optimisation(s) {', '.join(unknown)} "
                   f"(its --disable accepts: {', '.join(known) or 'nothing'})")
            if not args.ablation:
                print(f"error: {msg}; build a newer raymarch or drop them", file=sys.stderr)
                return 2
            print(f"warning: {msg}; measuring the others only", file=sys.stderr)
            args.disable = [n for n in args.disable if n in known]
            if not args.disable:
                return 2

    if args.baseline:
        if args.ablation:
            p.error("--baseline and --ablation are separate studies: pick one")
        if not os.path.isfile(args.baseline):
            p.error("no such baseline binary: " + args.baseline)
        args.baseline = os.path.abspath(args.baseline)
    mode = run_ablation if args.ablation else run_baseline if args.baseline else run_scenes
    with tempfile.TemporaryDirectory(prefix="render-bench-") as tmpdir:
        failures = mode(args, scenes, tmpdir)
    if failures:
        print(f"\n{failures} scene(s) or optimisation(s) failed; see the messages above",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
