#!/usr/bin/env python3
"""How far the fast default render is from the reference mode (`--reference`: every approximating
optimisation off), example by example: the share of pixels that differ by more than 8 and more
than 2 of 255 levels in any channel, and the largest mean shift of a channel (default minus
reference, in levels). With --each, the same for each optimisation switched off alone
(`--disable NAME` against the default), which says which one moves the picture. With --self, the
reference mode against itself with 20 % shorter steps (render.step_factor x 0.8): how much the
picture of a scene moves when only the places its steps land change.

Usage: bench/reference-diff.py [--raymarch BIN] [--width 96] [--spp 32] [--each] [--self] [SCENE ...]
(default: every examples/*.yaml). Needs numpy and Pillow (the test command's build/venv has them).
"""
import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FEATURES = ["bounds", "polynomial", "relaxation", "tetra-normals", "shadow-exit", "prepass"]


def render(args, scene, out, extra):
    subprocess.run([args.raymarch, "render", scene, "--width", str(args.width), "--spp",
                    str(args.spp), "-q", "-o", out] + extra, check=True)
    return np.asarray(Image.open(out).convert("RGB")).astype(np.int32)


def step_factor(scene):
    """The scene's render.step_factor (1 when it has none)."""
    m = re.search(r"^\s*step_factor:\s*([0-9.eE+-]+)", open(scene).read(), re.M)
    return float(m.group(1)) if m else 1.0


def compare(a, b):
    d = np.abs(a - b).max(axis=2)
    shift = (a - b).mean(axis=(0, 1))
    return 100.0 * (d > 8).mean(), 100.0 * (d > 2).mean(), float(shift[np.abs(shift).argmax()])


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("scenes", nargs="*")
    p.add_argument("--raymarch", default=os.path.join(ROOT, "build", "raymarch"))
    p.add_argument("--width", type=int, default=96)
    p.add_argument("--spp", type=int, default=32)
    p.add_argument("--each", action="store_true", help="also each optimisation alone")
    p.add_argument("--self", action="store_true",
                   help="also the reference mode against itself with 20 %% shorter steps")
    args = p.parse_args()
    scenes = args.scenes or sorted(glob.glob(os.path.join(ROOT, "examples", "*.yaml")))
    head = f"{'scene':<28} {'> 8 levels':>10} {'> 2 levels':>10} {'shift':>7}"
    if args.self:
        head += f"  {'self > 8':>9} {'shift':>7}"
    if args.each:
        head += "  " + "  ".join(f"{f:>13}" for f in FEATURES) + "   (> 8 levels, each alone)"
    print(head)
    worst = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            name = os.path.basename(scene)[:-5]
            a = render(args, scene, os.path.join(tmp, "a.png"), [])
            b = render(args, scene, os.path.join(tmp, "b.png"), ["--reference"])
            over8, over2, shift = compare(a, b)
            worst = max(worst, over8)
            line = f"{name:<28} {over8:>9.2f}% {over2:>9.2f}% {shift:>+7.2f}"
            if args.self:
                c = render(args, scene, os.path.join(tmp, "c.png"),
                           ["--reference", "--set", f"render.step_factor={0.8 * step_factor(scene):.4f}"])
                s8, _, sshift = compare(c, b)
                line += f"  {s8:>8.2f}% {sshift:>+7.2f}"
            if args.each:
                for f in FEATURES:
                    c = render(args, scene, os.path.join(tmp, "c.png"), ["--disable", f])
                    line += f"  {compare(a, c)[0]:>12.2f}%"
            print(line, flush=True)
    print(f"worst: {worst:.2f} % of pixels more than 8 levels from the reference mode")
    return 0


if __name__ == "__main__":
    sys.exit(main())
