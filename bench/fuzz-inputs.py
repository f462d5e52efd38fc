#!/usr/bin/env python3
"""Hostile-input run for the inputs beside the scene file: `--set` values and key paths, animation
sections and `--frames` specs, environment-map files (EXR and Radiance HDR, mutated headers and
bodies) and the Python API's arguments. Each case runs a raymarch binary (best the sanitizer build,
build-debug/raymarch) or, for the Python cases, the package in a virtual environment, and is
checked for:

  * a crash (death by a signal) or a hang (more than --timeout seconds, default 10);
  * a sanitizer report;
  * an exit status outside the documented ones (0 to 5), or a Python exception other than the
    documented ones (SceneError, ValueError, TypeError, IndexError, FileNotFoundError, and
    RuntimeError for a backend that cannot run here);
  * a silent acceptance: a case built to be invalid (an alias cycle or bomb in a value, a second
    YAML document, a map file cut short, an empty or reversed frame range, a negative frame...)
    that exits 0;
  * an error that names neither the file, line and column nor the option it came from;
  * files left behind: temporaries, or an image although the run failed.

Usage: bench/fuzz-inputs.py [--raymarch build-debug/raymarch] [--python build/venv/bin/python]
                            [--count 2000] [--seed 1] [--jobs 2] [--kinds set,frames,map,python]
Prints counts by kind and outcome, and every failure. Python 3 standard library only.
"""

import argparse
import collections
import concurrent.futures
import importlib.util
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_spec = importlib.util.spec_from_file_location("fuzz_scenes",
                                               os.path.join(REPO, "bench", "fuzz-scenes.py"))
fuzz_scenes = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fuzz_scenes)

KEYS = ["camera.fov", "camera.position", "camera.up", "render.width", "render.spp", "render.seed",
        "lights[0].intensity", "lights[0].color", "lights[9].color", "object", "object.sphere",
        "object.mandelbulb.power", "object.union[0]", "object.union[99].sphere.radius",
        "environment.fog.density", "environment.map", "materials", "render", "animation",
        "animation.tracks", "camera", "a.b.c", "render.width.x"]
BAD_KEYS = ["", ".", "a..b", "[0]", "a[", "a[]", "a[-1]", "a[1e3]", "a[99999999999999999999]",
            "camera.", ".camera", "camera[0]", "x" * 300, "ünïcode.key", "a b", "a=b"]
VALUES = ["30", "-1", "1e39", "nan", "[0, 1, 2]", "{radius: 2}", "~", "[]", "{}", "yes", "0x10",
          "{sphere: {}}", "[1, 2", "{a: }", "'x'", "!!str 1", "*undefined", "&a 1", "\t", ""]
# Values that must be refused: each is invalid whatever the key.
BAD_VALUES = ["&x [1, *x]", "&a {union: [*a]}", "30\n---\nobject: {box: {}}", "[1, 2",
              "[" * 600 + "]" * 600,
              "[&a [x, x, x, x, x, x, x, x], &b [*a, *a, *a, *a, *a, *a, *a, *a], "
              "&c [*b, *b, *b, *b, *b, *b, *b, *b], &d [*c, *c, *c, *c, *c, *c, *c, *c], "
              "&e [*d, *d, *d, *d, *d, *d, *d, *d], &f [*e, *e, *e, *e, *e, *e, *e, *e], "
              "&g [*f, *f, *f, *f, *f, *f, *f, *f], [*g, *g, *g, *g, *g, *g, *g, *g]]"]
FRAMES = ["0", "0-3", "0-3:2", "1,5,9", "3-3", "0-10:3", "40-44", "chunk:4"]
BAD_FRAMES = ["", " ", "-1", "3-1", "0-3:0", "0-3:-1", "x", "1,,2", "0-", "-", "1e3", "0x3",
              "99999999999", "0-99999999999", "chunk:0", "chunk:-2", "chunk:", "all:2", "1-2-3",
              "+1", "5,x", "0-3,", ":", "chunk:x"]
ANIMATED = ["mandelbulb_orbit.yaml", "menger_flyin.yaml", "dof_focus_pull.yaml"]
SANITIZER = re.compile(r"AddressSanitizer|LeakSanitizer|runtime error:|UndefinedBehaviorSanitizer")
LOCATED = re.compile(r"^(.+:\d+:\d+: error: |--[a-z-]+.*?: error: |raymarch: --[a-z-]+|"
                     r"raymarch: error: |raymarch: cannot |.+: error: )", re.M)


def hdr_file(rng, w=16, h=8, rle=None):
    """A valid Radiance HDR (flat or run-length), as bytes."""
    rle = rng.random() < 0.5 if rle is None else rle
    head = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n" + f"-Y {h} +X {w}\n".encode()
    body = bytearray()
    for _ in range(h):
        px = [(rng.randrange(256), rng.randrange(256), rng.randrange(256), rng.randrange(120, 136))
              for _ in range(w)]
        if not rle:
            for p in px:
                body += bytes(p)
            continue
        body += bytes([2, 2, w >> 8, w & 255])
        for c in range(4):  # one literal run per channel (w <= 128)
            body += bytes([w]) + bytes(p[c] for p in px)
    return head + bytes(body)


def mutate_bytes(data, rng):
    """(bytes, must_fail): a truncation or a header edit must fail; other edits may pass."""
    kind = rng.choice(["truncate", "truncate", "flip", "flip", "extend", "header", "zero"])
    data = bytearray(data)
    if kind == "truncate":
        return bytes(data[:rng.randrange(0, max(1, len(data) - 1))]), True
    if kind == "flip":
        for _ in range(rng.randint(1, 8)):
            i = rng.randrange(len(data))
            data[i] ^= 1 << rng.randrange(8)
        return bytes(data), False
    if kind == "extend":
        return bytes(data) + os.urandom(rng.choice([1, 100, 70000])), False
    if kind == "zero":
        return b"", True
    if not data.startswith(b"#?"):  # EXR: a flipped header byte may still be valid
        return bytes(data[:8]) + b"\x00" * 8 + bytes(data[16:]), True  # a broken magic/version
    lines = bytes(data).split(b"\n", 4)  # magic, FORMAT, "", resolution, scanlines
    at = rng.choice([0, 1, 3])
    lines[at] = rng.choice({0: [b"#?JPEG", b"garbage", b""],
                            1: [b"FORMAT=32-bit_rle_xyze", b"FORMAT="],
                            3: [b"-Y 4096 +X 8192", b"-Y 0 +X 0", b"+Y 8 +X 16", b"-Y 8 +X 17",
                                b"-Y 99999999999 +X 1", b"garbage", b"-Y 8"]}[at])
    return b"\n".join(lines), True


def run(cmd, args, work, env=None):
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, timeout=args.timeout, cwd=work, env=env)
        rc, out = p.returncode, p.stderr.decode(errors="replace") + p.stdout.decode(errors="replace")
    except subprocess.TimeoutExpired:
        rc, out = "timeout", ""
    return rc, out, time.monotonic() - t0


def check(rc, out, must_fail, left, ok_left, statuses=(0, 1, 2, 3, 4, 5)):
    problems = []
    if rc == "timeout":
        problems.append("hang")
    elif rc < 0:
        problems.append(f"killed by signal {-rc}")
    elif rc not in statuses:
        problems.append(f"exit status {rc}")
    if SANITIZER.search(out):
        problems.append("sanitizer report")
    if must_fail and rc == 0:
        problems.append("silent acceptance")
    if rc not in (0, "timeout") and isinstance(rc, int) and rc > 0 and not LOCATED.search(out):
        problems.append("an error without its file or option")
    if sorted(left) != sorted(ok_left if rc == 0 else []):
        problems.append(f"files left: {sorted(left)}")
    return problems


def case_set(args, rng, work):
    scene = os.path.join(REPO, "examples", rng.choice(["mandelbulb.yaml", "csg.yaml",
                                                       "materials.yaml", "menger.yaml"]))
    sets, must_fail = [], False
    for _ in range(rng.randint(1, 3)):
        r = rng.random()
        if r < 0.25:
            key, value, bad = rng.choice(KEYS), rng.choice(BAD_VALUES), True
        elif r < 0.4:
            key, value, bad = rng.choice(BAD_KEYS), rng.choice(VALUES), True
        else:
            key, value, bad = rng.choice(KEYS), rng.choice(VALUES), False
            if rng.random() < 0.3:
                value = fuzz_scenes.mutate(value, rng)
        must_fail |= bad
        sets += ["--set", f"{key}={value}".replace("\0", "")]  # a command line has no NUL
    os.mkdir(os.path.join(work, "out"))
    cmd = [args.raymarch, "render", scene, "--width", "16", "--height", "12", "--spp", "1",
           "--threads", "1", "-q", "-o", "out/x.png"] + sets
    rc, out, s = run(cmd, args, work)
    left = os.listdir(os.path.join(work, "out"))
    return rc, out, s, check(rc, out, must_fail, left, ["x.png"]), " ".join(sets)[:120]


def case_frames(args, rng, work):
    src = os.path.join(REPO, "examples", rng.choice(ANIMATED))
    text = open(src).read()
    must_fail = False
    if rng.random() < 0.5:  # mutate the animation section only
        at = text.find("\nanimation:")
        text = text[:at] + fuzz_scenes.mutate(text[at:], rng)
    scene = os.path.join(work, "scene.yaml")
    with open(scene, "w", errors="replace") as f:
        f.write(text)
    if rng.random() < 0.4:
        spec, must_fail = rng.choice(BAD_FRAMES), True
    else:
        spec = rng.choice(FRAMES)
    os.mkdir(os.path.join(work, "out"))
    cmd = [args.raymarch, "render", scene, "--frames", spec, "--width", "12", "--height", "8",
           "--spp", "1", "--threads", "1", "-q", "-o", "out/f%03d.png"]
    if rng.random() < 0.2:
        cmd += ["--chunk", rng.choice(["0", "1", "-1", "x", "999999"])]
    rc, out, s = run(cmd, args, work)
    left = os.listdir(os.path.join(work, "out"))
    problems = check(rc, out, must_fail, left, left)  # a finished run leaves its frames
    if rc != 0 and left:
        problems.append(f"files left after a failure: {sorted(left)[:3]}")
    return rc, out, s, problems, f"--frames {spec!r}"


def case_map(args, rng, work):
    if rng.random() < 0.5 or not args.exr_map:
        data, name = hdr_file(rng), "sky.hdr"
    else:
        data, name = open(args.exr_map, "rb").read(), "sky.exr"
    must_fail = False
    if rng.random() < 0.85:
        data, must_fail = mutate_bytes(data, rng)
    with open(os.path.join(work, name), "wb") as f:
        f.write(data)
    with open(os.path.join(work, "scene.yaml"), "w") as f:
        f.write(f"environment: {{map: {name}}}\nobject: {{sphere: {{}}}}\n")
    rc, out, s = run([args.raymarch, "validate", "scene.yaml"], args, work)
    problems = check(rc, out, must_fail, [], [])
    return rc, out, s, problems, f"{name} ({len(data)} bytes)"


PY_CASE = r"""
import math, random, sys
import raymarch as rm
rng = random.Random(int(sys.argv[1]))
vals = [None, 0, 1, -1, 7, 2**31, -2**63, 2**64, 1.5, float("nan"), float("inf"), True, "8",
        "", "x" * 1000, [], {}, b"1", object()]
kw = {}
for k in rng.sample(["width", "height", "spp", "backend", "threads", "frame", "progressive",
                     "progress"], rng.randint(1, 4)):
    kw[k] = rng.choice(vals + (["cpu", "cuda", "cpu-scalar", "nope"] if k == "backend" else []))
kw.setdefault("width", 8)
kw.setdefault("spp", 1)
if kw["width"] is None and kw.get("height") is None:
    kw["height"] = 8  # width=None (the scene's) stays tested, on a small image

texts = ["object: {sphere: {}}", "object: &a {union: [*a]}", "a: 1\n---\nb: 2", "[1, 2",
         "object: {sphere: {radius: -1}}", "", "42", "x" * 100000]
try:
    if rng.random() < 0.3:
        rm.Scene.from_yaml(rng.choice(texts) + "\n")
    else:
        rm.render(rng.choice(["examples/mandelbulb.yaml", "examples/mandelbulb_orbit.yaml"]), **kw)
except (rm.SceneError, ValueError, TypeError, IndexError, FileNotFoundError, OverflowError):
    pass
except RuntimeError as e:  # a backend this build or machine cannot run: documented
    if "cuda" not in str(e).lower() and "gpu" not in str(e).lower():
        raise
"""


def case_python(args, rng, work):
    seed = rng.randrange(1 << 30)
    rc, out, s = run([args.python, "-c", PY_CASE, str(seed)], args, REPO)
    problems = check(rc, out, False, [], [], statuses=(0,))
    return rc, out, s, problems, f"python case {seed}"


KINDS = {"set": case_set, "frames": case_frames, "map": case_map, "python": case_python}


def one(args, kind, index):
    rng = random.Random(args.seed * 1000003 + index)
    work = tempfile.mkdtemp(prefix=f"fuzz{index}-", dir=args.tmp)
    try:
        try:
            rc, out, seconds, problems, what = KINDS[kind](args, rng, work)
        except Exception as e:  # the fuzzer's own fault: reported, the run goes on
            rc, out, seconds, problems, what = "fuzzer", repr(e), 0.0, [f"fuzzer error: {e!r}"], ""
        leftovers = [f for f in os.listdir(work) if f.startswith(".raymarch-") or
                     f.endswith(".tmp")]
        if leftovers:
            problems.append(f"temporaries left: {leftovers}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    first = out.strip().split("\n")[0][:160] if out.strip() else ""
    return {"kind": kind, "index": index, "rc": rc, "seconds": seconds, "problems": problems,
            "what": what, "first": first}


def exr_map(args):
    """A 32 x 16 EXR rendered by the binary under test, to mutate."""
    path = os.path.join(args.tmp, "map.exr")
    subprocess.run([args.raymarch, "render", os.path.join(REPO, "examples", "menger.yaml"),
                    "--width", "32", "--height", "16", "--spp", "1", "-q", "-o", path],
                   check=False, capture_output=True)
    return path if os.path.isfile(path) else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--raymarch", default=os.path.join(REPO, "build-debug", "raymarch"))
    ap.add_argument("--python", default=os.path.join(REPO, "build", "venv", "bin", "python"))
    ap.add_argument("--count", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=10.0)
    ap.add_argument("--kinds", default="set,frames,map,python")
    args = ap.parse_args()
    if not os.path.isfile(args.raymarch):
        ap.error(f"no raymarch at {args.raymarch} (build it: bash scripts/test-sanitizers.sh)")
    args.raymarch, args.python = os.path.abspath(args.raymarch), os.path.abspath(args.python)
    kinds = [k for k in args.kinds.split(",") if k]
    if "python" in kinds and not os.path.isfile(args.python):
        print(f"no Python package at {args.python}: the python cases are left out", file=sys.stderr)
        kinds.remove("python")
    args.tmp = tempfile.mkdtemp(prefix="raymarch-fuzz-inputs-")
    args.exr_map = exr_map(args)
    t0 = time.monotonic()
    results = []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(one, args, kinds[i % len(kinds)], i) for i in range(args.count)]
        for n, f in enumerate(concurrent.futures.as_completed(futures), 1):
            results.append(f.result())
            if n % 1000 == 0:
                print(f"{n}/{args.count} ({time.monotonic() - t0:.0f} s)", file=sys.stderr)
    shutil.rmtree(args.tmp, ignore_errors=True)
    failures = [r for r in results if r["problems"]]
    print(f"input fuzz run: {len(results)} cases ({', '.join(kinds)}), seed {args.seed}, "
          f"{args.raymarch}, {time.monotonic() - t0:.0f} s")
    for kind in kinds:
        mine = [r for r in results if r["kind"] == kind]
        statuses = collections.Counter(str(r["rc"]) for r in mine)
        slowest = max((r["seconds"] for r in mine), default=0.0)
        print(f"  {kind:7s} {len(mine):6d} cases; exit statuses "
              + ", ".join(f"{k}: {v}" for k, v in sorted(statuses.items()))
              + f"; slowest {slowest:.2f} s")
    print(f"failures: {len(failures)}")
    for r in failures[:60]:
        print(f"  {r['kind']} #{r['index']} ({r['what']}): {'; '.join(r['problems'])} -- {r['first']}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
