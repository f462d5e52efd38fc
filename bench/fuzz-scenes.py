#!/usr/bin/env python3
"""Hostile-input run: mutations of every example scene, rendered by a raymarch binary (best the
sanitizer build, scripts/test-sanitizers.sh builds it as build-debug/raymarch), each checked for:

  * a crash (death by a signal) or a hang (more than --timeout seconds, default 10);
  * a sanitizer report (AddressSanitizer, LeakSanitizer, UndefinedBehaviorSanitizer);
  * an exit status outside the documented ones for a scene (0, 1, 3, 4, 5);
  * a scene error (status 1) whose message does not name FILE:LINE:COLUMN (or the --set option);
  * files left behind: temporaries, or an image although the run failed.

Mutations, chosen at random per file (seeded, so a run can be repeated): numbers scaled by up
to 1000 either way (often still a valid scene, rendered with odd values), numbers replaced by
extreme values (1e39, 3.3e38, -0, 1e-50, nan, .inf, 0x10, huge integers, negative ones), lines
deleted, duplicated or swapped, characters deleted, inserted or flipped, YAML specials inserted
(anchors and aliases, self-references, tags, quotes, nulls, flow brackets), keys renamed, nesting
deepened, and random --set options on the command line.

With --fract, the files mutated are Mandelbulber settings files instead (tests/mandelbulber/
and, with --fract-dir DIR, the .fract files there, such as /usr/share/mandelbulber2/examples),
by the mutations above that apply to their text and their own: numbers written with decimal
commas or out of range, formula numbers at random (known, unknown, huge), the hybrid mode and
iteration counts switched, colours that are not hexadecimal, section headers broken, keys given
twice, control bytes, and very long lines.

Usage: bench/fuzz-scenes.py [--raymarch build-debug/raymarch] [--count 5000] [--seed 1]
                            [--jobs 2] [--keep DIR] [--fract [--fract-dir DIR]]
Prints a summary (counts by outcome, the slowest runs, every failure with its file kept in --keep).
Python 3 standard library only.
"""

import argparse
import collections
import concurrent.futures
import glob
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

EXTREMES = ["1e39", "-1e39", "3.3e38", "3.4028235e38", "1e-50", "-0", "0", "nan", ".nan", ".inf",
            "-.inf", "0x10", "010", "1e999", "99999999999999999999", "-1", "-2147483649",
            "2147483648", "1e9", "1e-38", "2.9e38", "1e30", "65537", "32769", "0.0000001",
            "\"64\"", "'1'", "!!int 3", "!foo 2", "~", "[]", "{}", "[1, 2]", "true", "yes"]
SPECIALS = ["&a ", "*a", "&b ", "*b", "!x ", "!!str ", "~", "? ", "- ", "[", "]", "{", "}", ",",
            ": ", "\"", "'", "#", "|", ">", "\t", "<<: *a", "%YAML 1.2", "---", "...", "\\u0000"]
SET_KEYS = ["camera.fov", "camera.position", "render.width", "render.spp", "lights[0].intensity",
            "lights[3].color", "object.mandelbulb.power", "render.exposure", "materials.x.color",
            "environment.fog.density", "render.max_steps", "object", "render", "lights",
            "camera.up", "render.seed", "object.union[0].sphere.radius", "camera..fov", "[0]"]
NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d+)?(e[+-]?\d+)?(?![\w.])")
KEY = re.compile(r"^(\s*-?\s*)([a-z_]+):", re.M)


def mutate(text, rng):
    ops = rng.choice([1, 1, 1, 2, 3])
    for _ in range(ops):
        kind = rng.choice(["scale", "scale", "scale", "scale", "scale", "number", "number",
                           "delete_line", "dup_line", "swap_lines", "char", "special", "key",
                           "nest", "alias_cycle"])
        lines = text.split("\n")
        if kind in ("scale", "number", "delete_line", "dup_line", "swap_lines"):
            text = mutate_once(text, rng, kind)  # "scale": a plausible but unusual value
        elif kind == "char" and text:
            i = rng.randrange(len(text))
            op = rng.choice(["del", "ins", "flip"])
            if op == "del":
                text = text[:i] + text[i + 1:]
            elif op == "ins":
                text = text[:i] + chr(rng.randint(32, 126)) + text[i:]
            else:
                text = text[:i] + chr(ord(text[i]) ^ (1 << rng.randrange(7))) + text[i + 1:]
        elif kind == "special" and text:
            i = rng.randrange(len(text))
            text = text[:i] + rng.choice(SPECIALS) + text[i:]
        elif kind == "key":
            keys = list(KEY.finditer(text))
            if keys:
                m = rng.choice(keys)
                new = rng.choice(["widht", "object", "objects", "union", "sphere", "material",
                                  "translate", "", "render", "lights", "type", "x"])
                text = text[:m.start(2)] + new + text[m.end(2):]
        elif kind == "nest":
            depth = rng.choice([10, 60, 150, 700])
            text += "\nobject: " + "{union: [" * depth + "{sphere: {}}" + "]}" * depth + "\n"
        elif kind == "alias_cycle":
            text = text.replace("object:", rng.choice([
                "object: &a {union: [{sphere: {}}, *a]}\nunused:",
                "object: &a\n  union: [*a]\nunused:",
                "x0: &x0 {union: [{sphere: {}}, {sphere: {}}]}\n"
                "x1: &x1 {union: [*x0, *x0, *x0, *x0, *x0, *x0, *x0, *x0]}\n"
                "x2: &x2 {union: [*x1, *x1, *x1, *x1, *x1, *x1, *x1, *x1]}\n"
                "x3: &x3 {union: [*x2, *x2, *x2, *x2, *x2, *x2, *x2, *x2]}\n"
                "x4: &x4 {union: [*x3, *x3, *x3, *x3, *x3, *x3, *x3, *x3]}\nobject: *x4\nunused:"]), 1)
    return text


FRACT_VALUE = re.compile(r"^([A-Za-z0-9_]+) (.*);$", re.M)


def mutate_fract(text, rng):
    ops = rng.choice([1, 1, 2, 3])
    for _ in range(ops):
        kind = rng.choice(["scale", "number", "number", "formula", "formula", "hybrid", "value",
                           "delete_line", "dup_line", "swap_lines", "char", "section", "control",
                           "long", "comma"])
        lines = text.split("\n")
        values = list(FRACT_VALUE.finditer(text))
        if kind in ("scale", "number", "char", "delete_line", "dup_line", "swap_lines"):
            text = mutate_once(text, rng, kind)
        elif kind == "formula":
            n = rng.choice([0, 1, 2, 3, 4, 5, 7, 8, 10, 11, 16, 19, 37, 61, 103, 132, 1055,
                            rng.randrange(2000), 99999999999, -1])
            slot = rng.randrange(1, 10)
            text = re.sub(r"^formula_%d .*;$" % slot, "", text, flags=re.M)
            text = text.replace("[main_parameters]\n", "[main_parameters]\nformula_%d %d;\n" % (slot, n), 1)
        elif kind == "hybrid":
            extra = rng.choice(["hybrid_fractal_enable true;", "N %d;" % rng.choice([0, 1, 7, 999, 5000]),
                                "formula_iterations_%d %d;" % (rng.randrange(1, 10), rng.randrange(-2, 40)),
                                "repeat_from %d;" % rng.randrange(-1, 12), "boolean_operators true;",
                                "julia_mode true;", "delta_DE_method 1;", "delta_DE_function 9;",
                                "perspective_type fish_eye;", "legacy_coordinate_system true;"])
            text = text.replace("[main_parameters]\n", "[main_parameters]\n" + extra + "\n", 1)
        elif kind == "value" and values:
            m = rng.choice(values)
            new = rng.choice(["", "abc", "ffff ffff", "1 2", "1 2 3 4", "true", "nan", "1e999",
                              "fffff 0 0", "-0", "0,0,0", ";", "x" * 300])
            text = text[:m.start(2)] + new + text[m.end(2):]
        elif kind == "comma" and values:
            m = rng.choice(values)
            text = text[:m.start(2)] + m.group(2).replace(".", ",") + text[m.end(2):]
        elif kind == "section" and lines:
            i = rng.randrange(len(lines))
            lines.insert(i, rng.choice(["[fractal_1]", "[main_parameters]", "[", "[]", "[frames]",
                                        "[fractal_99]", "# Mandelbulber settings file"]))
            text = "\n".join(lines)
        elif kind == "control" and text:
            i = rng.randrange(len(text))
            text = text[:i] + rng.choice(["\x00", "\x01", "\x7f", "\xff", "\r"]) + text[i:]
        elif kind == "long":
            text += "\nsome_key " + "7" * rng.choice([100, 70000]) + ";\n"
    return text


def mutate_once(text, rng, kind):
    lines = text.split("\n")
    if kind == "scale":
        matches = list(NUMBER.finditer(text))
        if matches:
            m = rng.choice(matches)
            v = float(m.group(0)) * rng.choice([-1, 1]) * 10 ** rng.uniform(-3, 3)
            text = text[:m.start()] + f"{v:.6g}" + text[m.end():]
    elif kind == "number":
        matches = list(NUMBER.finditer(text))
        if matches:
            m = rng.choice(matches)
            text = text[:m.start()] + rng.choice(EXTREMES) + text[m.end():]
    elif kind == "delete_line" and len(lines) > 1:
        del lines[rng.randrange(len(lines))]
        text = "\n".join(lines)
    elif kind == "dup_line" and lines:
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
        text = "\n".join(lines)
    elif kind == "swap_lines" and len(lines) > 1:
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        text = "\n".join(lines)
    elif kind == "char" and text:
        i = rng.randrange(len(text))
        text = text[:i] + chr(rng.randint(32, 126)) + text[i + 1:]
    return text


def random_sets(rng):
    sets = []
    for _ in range(rng.choice([0, 0, 0, 1, 2])):
        sets += ["--set", rng.choice(SET_KEYS) + "=" + rng.choice(EXTREMES + ["30", "[0, 1, 2]",
                                                                              "{radius: 2}"])]
    return sets


LINE_REF = re.compile(r"^(.+):(\d+):(\d+): error: ", re.M)
OPTION_REF = re.compile(r"^--(set|width|height|spp|max-steps|seed|exposure|scale|preview|alpha)"
                        r"\b.*?: error: ", re.M)
SANITIZER = re.compile(r"AddressSanitizer|LeakSanitizer|runtime error:|UndefinedBehaviorSanitizer")


def run_one(args, index, source, text, extra):
    work = tempfile.mkdtemp(prefix=f"fuzz{index}-", dir=args.tmp)
    scene = os.path.join(work, "scene.fract" if args.fract else "scene.yaml")
    with open(scene, "w", errors="replace") as f:
        f.write(text)
    out = os.path.join(work, "out")
    os.mkdir(out)
    cmd = [args.raymarch, "render", scene, "--width", "24", "--height", "18", "--spp", "1",
           "--threads", "1", "-q", "-o", os.path.join(out, "x.png"), "--stats-json",
           os.path.join(out, "x.json")] + (["--max-steps", "200"] if args.fract else []) + extra
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, timeout=args.timeout)
        rc, err = p.returncode, p.stderr.decode(errors="replace") + p.stdout.decode(errors="replace")
    except subprocess.TimeoutExpired:
        rc, err = "timeout", ""
    seconds = time.monotonic() - t0
    problems = []
    if rc == "timeout":
        problems.append(f"hang (over {args.timeout} s)")
    elif rc < 0:
        problems.append(f"killed by signal {-rc}")
    elif rc not in (0, 1, 3, 4, 5):
        problems.append(f"exit status {rc}")
    if SANITIZER.search(err):
        problems.append("sanitizer report")
    if rc == 1 and not (LINE_REF.search(err) or OPTION_REF.search(err) or
                        "cannot open the scene file" in err):
        problems.append("an error without a line reference")
    left = sorted(os.listdir(out))
    expected = ["x.json", "x.png"] if rc in (0, 4) else []
    if left != expected:
        problems.append(f"files left: {left} (expected {expected})")
    first = err.strip().split("\n")[0] if err.strip() else ""
    kept = None
    if problems and args.keep:
        os.makedirs(args.keep, exist_ok=True)
        kept = os.path.join(args.keep, f"case{index}" + (".fract" if args.fract else ".yaml"))
        shutil.copy(scene, kept)
    shutil.rmtree(work, ignore_errors=True)
    return {"index": index, "source": source, "rc": rc, "seconds": seconds, "problems": problems,
            "first": first, "extra": extra, "kept": kept}


def category(first):
    m = re.match(r"^.+?:\d+:\d+: error: (.*)$", first) or re.match(r"^--.*?: error: (.*)$", first)
    msg = m.group(1) if m else first
    msg = re.sub(r"'[^']*'", "'...'", msg)
    msg = re.sub(r"-?\d[\d.e+-]*", "N", msg)
    msg = re.sub(r"^[\w\[\].]+(\.\.\.)?[\w\[\].]*: ", "", msg)
    return msg[:70]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--raymarch", default=os.path.join(REPO, "build-debug", "raymarch"))
    ap.add_argument("--count", type=int, default=5000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=10.0)
    ap.add_argument("--keep", help="copy each failing scene here")
    ap.add_argument("--tmp", default=None)
    ap.add_argument("--fract", action="store_true", help="mutate Mandelbulber settings files")
    ap.add_argument("--fract-dir", help="with --fract: also the .fract files under this folder")
    args = ap.parse_args()
    if not os.path.isfile(args.raymarch):
        ap.error(f"no raymarch at {args.raymarch} (build it: bash scripts/test-sanitizers.sh)")
    args.tmp = args.tmp or tempfile.mkdtemp(prefix="raymarch-fuzz-")
    if args.fract:
        sources = sorted(glob.glob(os.path.join(REPO, "tests", "mandelbulber", "*.fract")))
        if args.fract_dir:
            sources += sorted(glob.glob(os.path.join(args.fract_dir, "**", "*.fract"), recursive=True))
    else:
        sources = sorted(glob.glob(os.path.join(REPO, "examples", "*.yaml")))
    texts = {s: open(s, errors="replace").read() for s in sources}
    rng = random.Random(args.seed)
    cases = []
    for i in range(args.count):
        src = sources[i % len(sources)]
        if args.fract:
            cases.append((i, os.path.basename(src), mutate_fract(texts[src], rng), []))
        else:
            cases.append((i, os.path.basename(src), mutate(texts[src], rng), random_sets(rng)))
    t0 = time.monotonic()
    results = []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(run_one, args, *c) for c in cases]
        for n, f in enumerate(concurrent.futures.as_completed(futures), 1):
            results.append(f.result())
            if n % 500 == 0:
                print(f"{n}/{len(cases)} ({time.monotonic() - t0:.0f} s)", file=sys.stderr)
    shutil.rmtree(args.tmp, ignore_errors=True)
    wall = time.monotonic() - t0
    statuses = collections.Counter(str(r["rc"]) for r in results)
    failures = [r for r in results if r["problems"]]
    errors = collections.Counter(category(r["first"]) for r in results if r["rc"] == 1)
    what = "Mandelbulber files" if args.fract else "scenes"
    print(f"fuzz run: {len(results)} mutated {what} from {len(sources)} examples, seed {args.seed}, "
          f"{args.raymarch}, {wall:.0f} s")
    print("exit statuses: " + ", ".join(f"{k}: {v}" for k, v in sorted(statuses.items())))
    slow = sorted(results, key=lambda r: -r["seconds"])[:3]
    print("slowest: " + ", ".join(f"{r['seconds']:.2f} s ({r['source']} #{r['index']})" for r in slow))
    print(f"failures: {len(failures)}")
    for r in failures[:50]:
        print(f"  #{r['index']} ({r['source']}, {' '.join(r['extra'])}): {'; '.join(r['problems'])}"
              f" -- {r['first'][:160]}" + (f" [kept {r['kept']}]" if r["kept"] else ""))
    print("most common scene errors:")
    for msg, n in errors.most_common(15):
        print(f"  {n:5d}  {msg}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
