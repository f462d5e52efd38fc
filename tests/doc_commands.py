#!/usr/bin/env python3
"""Runs the shell commands that README.md and docs/*.md show, so that a documented command that
fails on a 2-core machine fails the tests.

Every fenced ```sh block is run, command by command (a line, with its backslash continuations),
in a scratch copy of the repository whose build/raymarch is tests/doc_shim.py in front of the
binary under test (bare `raymarch` finds it on PATH too; /usr/bin comes next, so that `python3`
is Debian's, as on a fresh machine). A command passes when it exits with 0.
The line just above a block may say how to run it, in an HTML comment (invisible on the page):

    <!-- doc-test: small, built, venv, slurm, script, same as FILE, replace A B, skip: REASON -->

  small       renders and scaling studies are made small (doc_shim.py says how)
  built       the set-up steps of an `&&` chain (install-deps.sh, `cmake --preset release`, the
              release build, scripts/test.sh) are left out: the test command has done them, and
              this test checks that .ci/run and scripts/test.sh really do each one
  venv        `python3 -m venv .venv` and `.venv/bin/pip install .` are left out: .venv is the
              virtual environment scripts/test.sh installed the package into (checked likewise)
  slurm       the block is a batch script: run whole, with `srun` running its command and
              SLURM_CPUS_PER_TASK / SLURM_ARRAY_TASK_ID set
  script      run the block whole as one bash script (a block starting with #! always is)
  same as F   the block must be the file F of the repository, as it is
  replace A B every A in the block becomes B (a placeholder such as NAME)
  skip: WHY   not run; the reason is required

Two rules need no comment. A command that names a CUDA backend (`--backend cuda`, `hybrid`,
`--gpu-schedule`) must succeed where /dev/nvidia0 exists, and elsewhere must be refused with the
"cannot run here" message. A command that runs Mandelbulber 2 is left out where `mandelbulber2`
is not installed (bench/compare-mandelbulber.sh checks its own results).

Usage: doc_commands.py --source DIR --build DIR --raymarch BIN [--python-only | --no-python]
       [--list] [--keep]
"""
import argparse
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

FENCE = re.compile(r"^```sh\s*$")
NOTE = re.compile(r"^<!--\s*doc-test:\s*(.*?)\s*-->\s*$")
SETUP = [  # (pattern of an && step, the file that must do it, what it must contain)
    (r"bash scripts/install-deps\.sh", ".ci/run", "bash scripts/install-deps.sh"),
    (r"bash scripts/test\.sh", ".ci/run", "bash scripts/test.sh"),
    (r"cmake --preset release", "scripts/test.sh", "cmake --preset release"),
    (r"cmake --build --preset release( --target \S+)?", "scripts/test.sh",
     "cmake --build --preset release"),
]
VENV = [(r"python3 -m venv \.venv", "scripts/test.sh", "-m venv build/venv"),
        (r"\.venv/bin/pip install \.", "scripts/test.sh", "pip install")]
GPU = re.compile(r"--backend[ =](cuda|hybrid)|--gpu-schedule")


class Block:
    def __init__(self, path, line, text, note):
        self.path, self.line, self.text = path, line, text
        self.opts = parse_note(note, f"{path}:{line - 1}")

    def where(self):
        return f"{self.path}:{self.line}"


def parse_note(note, where):
    opts = {"replace": []}
    if not note:
        return opts
    if note.startswith("skip:"):
        reason = note[len("skip:"):].strip()
        if not reason:
            sys.exit(f"{where}: 'skip:' needs a reason")
        opts["skip"] = reason
        return opts
    for word in (w.strip() for w in note.split(",")):
        if word in ("small", "built", "venv", "slurm", "script"):
            opts[word] = True
        elif word.startswith("same as "):
            opts["same"] = word[len("same as "):].strip()
        elif word.startswith("replace "):
            parts = word.split()
            if len(parts) != 3:
                sys.exit(f"{where}: 'replace' takes two words: {word!r}")
            opts["replace"].append((parts[1], parts[2]))
        else:
            sys.exit(f"{where}: unknown doc-test word {word!r}")
    return opts


def blocks(source):
    files = [os.path.join(source, "README.md")] + sorted(glob.glob(os.path.join(source, "docs", "*.md")))
    for path in files:
        lines = open(path, encoding="utf-8").read().split("\n")
        rel = os.path.relpath(path, source)
        i = 0
        while i < len(lines):
            if FENCE.match(lines[i]):
                j = i + 1
                while j < len(lines) and not lines[j].startswith("```"):
                    j += 1
                m = NOTE.match(lines[i - 1]) if i > 0 else None
                yield Block(rel, i + 2, "\n".join(lines[i + 1:j]), m.group(1) if m else "")
                i = j
            i += 1


def commands(text):
    """(offset of the first line, command) for each command of a block."""
    out, cur, start = [], "", 0
    for k, line in enumerate(text.split("\n")):
        if not cur:
            start = k
        if line.endswith("\\"):
            cur += line[:-1] + " "
            continue
        cur += line
        if cur.strip() and not cur.strip().startswith("#"):
            out.append((start, cur.strip()))
        cur = ""
    return out


def strip_steps(cmd, steps, source, where):
    """Leaves out the && steps matching `steps`, after checking that the named file does them."""
    kept = []
    for part in (p.strip() for p in cmd.split("&&")):
        for pattern, fname, needle in steps:
            if re.fullmatch(pattern, part):
                if needle not in open(os.path.join(source, fname), encoding="utf-8").read():
                    raise Failure(f"{where}: '{part}' is left out as done by {fname}, which does "
                                  f"not do it ('{needle}' not found)")
                break
        else:
            kept.append(part)
    return " && ".join(kept)


class Failure(Exception):
    pass


def scratch_copy(source, build, shim, work):
    """A copy of the repository's files in `work`, with build/ holding the shim."""
    listed = subprocess.run(["git", "-C", source, "ls-files", "-co", "--exclude-standard", "-z"],
                            capture_output=True)
    if listed.returncode == 0:
        names = [n for n in listed.stdout.decode().split("\0") if n]
    else:  # not a git checkout: everything but build folders
        names = [os.path.relpath(os.path.join(d, f), source) for d, ds, fs in os.walk(source)
                 for f in fs if not os.path.relpath(d, source).startswith("build")]
    for name in names:
        src = os.path.join(source, name)
        if not os.path.isfile(src):
            continue
        dst = os.path.join(work, name)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(src, dst, follow_symlinks=False)
    bdir = os.path.join(work, "build")
    os.makedirs(bdir)
    for entry in os.listdir(build):
        if entry != "raymarch":
            os.symlink(os.path.join(build, entry), os.path.join(bdir, entry))
    shutil.copy(shim, os.path.join(bdir, "raymarch"))
    os.chmod(os.path.join(bdir, "raymarch"), 0o755)


def environment(args, work, block):
    env = dict(os.environ)
    # As on a fresh Debian 12 machine, Debian's python3 (with the python3-matplotlib that
    # install-deps.sh installs) comes first, before any other interpreter on this PATH.
    env["PATH"] = os.pathsep.join([os.path.join(work, "build"), "/usr/bin", env.get("PATH", "")])
    env["RM_DOC_REAL"] = os.path.abspath(args.raymarch)
    env["RM_DOC_SMALL"] = "1" if block.opts.get("small") else "0"
    env["OLD"] = os.path.join(work, "build")  # "a build of an older commit": this one
    # OpenMPI as root (a container, CI) wants these; docs/cluster.md says so.
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
    if block.opts.get("slurm"):
        env.update(SLURM_CPUS_PER_TASK="2", SLURM_ARRAY_TASK_ID="1", RAYMARCH="raymarch")
    return env


def run_one(cmd, env, work, where, timeout):
    gpu = GPU.search(cmd) is not None
    has_gpu = os.path.exists("/dev/nvidia0")
    t0 = time.monotonic()
    try:
        p = subprocess.run(["bash", "-o", "pipefail", "-c", cmd], cwd=work, env=env,
                           capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise Failure(f"{where}: still running after {timeout} s: {cmd}")
    took = time.monotonic() - t0
    if gpu and not has_gpu:
        if p.returncode == 0 or "cannot run here" not in p.stderr:
            raise Failure(f"{where}: without a GPU this should be refused with 'cannot run here' "
                          f"(exit {p.returncode}): {cmd}\n{p.stderr[-2000:]}")
        return took, "refused without a GPU"
    if p.returncode != 0:
        raise Failure(f"{where}: exit status {p.returncode}: {cmd}\n"
                      f"--- stderr ---\n{p.stderr[-3000:]}\n--- stdout ---\n{p.stdout[-1500:]}")
    return took, "ok"


def run_block(block, args, work):
    opts = block.opts
    text = block.text
    for a, b in opts["replace"]:
        if a not in text:
            raise Failure(f"{block.where()}: 'replace {a} {b}', but the block has no {a}")
        text = text.replace(a, b)
    if "same" in opts:
        want = open(os.path.join(args.source, opts["same"]), encoding="utf-8").read()
        if text.strip() != want.strip():
            raise Failure(f"{block.where()}: the block is no longer {opts['same']} as it is")
    env = environment(args, work, block)
    results = []
    if opts.get("slurm") or opts.get("script") or text.startswith("#!"):
        if opts.get("slurm"):
            text = "srun() { \"$@\"; }\n" + text
        script = os.path.join(work, ".doc-block.sh")
        with open(script, "w") as f:
            f.write(text + "\n")
        results.append((block.where(), "(the whole block)") + run_one(
            f"bash {shlex.quote(script)}", env, work, block.where(), args.timeout))
        return results
    for offset, cmd in commands(text):
        where = f"{block.path}:{block.line + offset}"
        if opts.get("built"):
            cmd = strip_steps(cmd, SETUP, args.source, where)
        if opts.get("venv"):
            cmd = strip_steps(cmd, SETUP + VENV, args.source, where)
        if not cmd:
            results.append((where, "(set-up, done by the test command)", 0.0, "checked"))
            continue
        if "mandelbulber" in cmd and not shutil.which("mandelbulber2"):
            results.append((where, cmd, 0.0, "left out: Mandelbulber 2 is not installed"))
            continue
        results.append((where, cmd) + run_one(cmd, env, work, where, args.timeout))
    return results


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--source", required=True)
    p.add_argument("--build", required=True)
    p.add_argument("--raymarch", required=True)
    p.add_argument("--venv", help="the virtual environment with the package (default BUILD/venv)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--python-only", action="store_true", help="only blocks marked venv")
    which.add_argument("--no-python", action="store_true", help="leave out blocks marked venv")
    p.add_argument("--list", action="store_true", help="list the blocks and how they run")
    p.add_argument("--keep", action="store_true", help="keep the scratch folder")
    p.add_argument("--only", help="only blocks whose FILE:LINE contains this")
    p.add_argument("--timeout", type=int, default=300, help="seconds a command may take")
    args = p.parse_args()
    shim = os.path.join(os.path.dirname(os.path.abspath(__file__)), "doc_shim.py")
    chosen = []
    for b in blocks(args.source):
        if args.python_only and not b.opts.get("venv"):
            continue
        if args.no_python and b.opts.get("venv"):
            continue
        if args.only and args.only not in b.where():
            continue
        chosen.append(b)
    if args.list:
        for b in chosen:
            print(b.where(), b.opts)
        return 0
    venv = args.venv or os.path.join(args.build, "venv")
    if args.python_only and not os.path.exists(os.path.join(venv, "bin", "python")):
        print(f"no virtual environment at {venv} (scripts/test.sh makes it): skipped")
        return 77
    work = tempfile.mkdtemp(prefix="rm-doc-")
    failures, ran = [], 0
    try:
        scratch_copy(os.path.abspath(args.source), os.path.abspath(args.build), shim, work)
        if os.path.exists(os.path.join(venv, "bin", "python")):
            os.symlink(os.path.abspath(venv), os.path.join(work, ".venv"))
        for b in chosen:
            if "skip" in b.opts:
                print(f"{b.where()}: left out: {b.opts['skip']}")
                continue
            try:
                for where, cmd, took, what in run_block(b, args, work):
                    ran += 1
                    print(f"{where}: {what} ({took:.1f} s): {cmd[:110]}", flush=True)
            except Failure as e:
                failures.append(str(e))
                print(f"FAILED {e}", flush=True)
    finally:
        if args.keep:
            print(f"scratch folder kept: {work}")
        else:
            shutil.rmtree(work, ignore_errors=True)
    print(f"{ran} documented commands, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
