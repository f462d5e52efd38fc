#!/usr/bin/env python3
"""Stands in for build/raymarch while tests/doc_commands.py runs the documented commands.

It runs the real binary (RM_DOC_REAL) with the same arguments. With RM_DOC_SMALL=1 (a block
marked `small`) it makes renders and scaling studies small first, so that the commands of the
docs run in seconds on a 2-core machine: image sides at most 64 pixels (the aspect kept), at
most 2 samples a pixel, one repeat, and a scene's own size scaled by 0.1 where no size is given.
Everything else (the command, the scene, the outputs, the other options) is passed on as written.
"""
import os
import sys

MAX_SIDE = 64
MAX_SPP = 2


def split(args):
    """[(option, value or None)] for '--opt value' and '--opt=value'; other words as (word, None)."""
    out, i = [], 0
    valued = {"--width", "--height", "--spp", "--repeat", "--pixels-per-thread", "--scale"}
    while i < len(args):
        a = args[i]
        if "=" in a and a.split("=", 1)[0] in valued:
            out.append(tuple(a.split("=", 1)))
        elif a in valued and i + 1 < len(args):
            out.append((a, args[i + 1]))
            i += 1
        else:
            out.append((a, None))
        i += 1
    return out


def small(args):
    words = [a for a in args if not a.startswith("-")]
    command = words[:2]
    render = command[:1] == ["render"]
    scaling = command == ["bench", "scaling"]
    if not (render or scaling):
        return args
    pairs = split(args)
    given = {k: v for k, v in pairs if v is not None}
    sides = [int(given[k]) for k in ("--width", "--height") if k in given]
    factor = min(1.0, MAX_SIDE / max(sides)) if sides else 1.0
    out = []
    for k, v in pairs:
        if v is None:
            out.append(k)
            continue
        if k in ("--width", "--height"):
            v = str(max(1, round(int(v) * factor)))
        elif k == "--spp":
            v = str(min(int(v), MAX_SPP))
        elif k == "--repeat":
            v = "1"
        elif k == "--pixels-per-thread":
            v = str(min(int(v), 64))
        out += [k, v]
    if render and not sides and "--scale" not in given:
        out += ["--scale", "0.1"]
    if render and "--spp" not in given:
        out += ["--spp", "1"]
    if scaling and not sides:
        out += ["--width", "32", "--height", "32"]
    return out


def main():
    real = os.environ["RM_DOC_REAL"]
    args = sys.argv[1:]
    if os.environ.get("RM_DOC_SMALL") == "1":
        args = small(args)
    os.execv(real, [real] + args)


if __name__ == "__main__":
    main()
