#!/usr/bin/env python3
"""Hostile-client run against `raymarch explore`: starts the server on a small scene in a
temporary root and, for --seconds, sends it random and hostile requests from several threads.

Requests (each thread's choices seeded from --seed, so a run's requests can be made again; their
interleaving, and so the server's answers, may differ):

  * random paths and methods, wrong tokens, foreign Host and Origin headers, raw malformed HTTP;
  * random, malformed, deeply nested and huge JSON bodies; valid JSON with the wrong type for
    every field of every endpoint;
  * /set edits of random keys (the session's own fields and made-up paths) to hostile values:
    huge, negative and NaN numbers, lists, maps, YAML anchors, aliases, tags, several documents,
    very long strings, unicode and control characters;
  * /yaml texts: mutations of the example scenes (byte flips, truncations, duplicated keys,
    alias bombs, keys with '[', ']' and '.');
  * extreme cameras (inside the fractal, at 1e9, zero vectors, up along the view, fov 0/179/180),
    odd /time values, keyframes added and deleted at random times, /pick at odd points;
  * /open, /save and /download with path tricks: '..', absolute paths, links out of the root,
    named pipes, links to devices, very long names, '%', NUL, backslashes, unicode;
  * /render with odd output names (format specifiers) and kinds, among them outputs that lead
    out of the root through a link (link_out.png, dir_out/, and renders/bulb_0000.png, a frame of
    the sequence renders/bulb_%04d.png); more than 32 sessions; sessions closed while their frame
    long polls wait.

The rules checked:

  * the server stays up, and answers every request other than a frame's long poll within 5 s
    (a slower answer is listed; no answer in 30 s is a broken rule);
  * an error answer (4xx, 5xx; HEAD's have no body) is JSON with an "error"; a frame is a JPEG
    (or 204); every kind of 500 is listed with its message and its first request;
  * a wrong token, Host or Origin is a 403; a render through a link out of the root is a 403;
  * nothing outside the root is created or changed (checked every 2 s: a canary folder that the
    root's links lead to, the server's working directory, the folder that holds the root);
  * no sanitizer report, the server's or a render's (the sanitizers write theirs to
    sanitizer.<pid> beside the server's standard error);
  * at the end, SIGINT while renders and long polls are in flight stops the server within 5 s,
    with exit status 0, leaving no *.tmp file.

Run it against the sanitizer build (cmake --build --preset debug --target raymarch) to catch
memory errors, and against the release build (build/raymarch) for more requests a second:

  python3 bench/fuzz-explorer.py --raymarch build-debug/raymarch --seconds 480 --seed 1
  python3 bench/fuzz-explorer.py --raymarch build/raymarch --seconds 480 --seed 2 --keep /tmp/fz

Options: --raymarch (the program; default build-debug/raymarch), --seconds (default 60), --seed
(default a random one, printed), --threads (client threads, default 4), --memory-mb (the
server's memory cap, default 6000: address space, or RSS under a sanitizer, so that a scene made
huge by an edit fails its allocations instead of exhausting the machine), --keep DIR (keeps the
server's standard error, the sanitizers' logs and the final tree there).

Prints a summary: requests by endpoint and status, every 500 with its message, the renders' ends,
every slow answer, every broken rule. Exits 1 when a rule was broken, 0 otherwise. Python 3
standard library only.
"""

import argparse
import collections
import hashlib
import http.client
import json
import os
import random
import re
import resource
import shutil
import signal
import socket
import stat
import subprocess
import sys
import tempfile
import threading
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SLOW_S = 5.0  # an answer slower than this (other than a frame's long poll) is noted
SANITIZER = re.compile(r"ERROR: (AddressSanitizer|LeakSanitizer|ThreadSanitizer)|"
                       r"runtime error:|SUMMARY: (Address|Undefined|Leak)|terminate called")

# ---------------------------------------------------------------------------------------------
# Hostile values.

HUGE_NUMBERS = ["1e308", "-1e308", "1e39", "3.4028235e38", "1e9", "-1e9", "1e-320", "-0", "0",
                "2147483648", "-2147483649", "99999999999999999999999", "32768", "32769",
                "65536", "1000000", "-1", "0x7fffffff", "1_000", "010", "0o17", "1e999"]
NAN_TEXTS = ["nan", "NaN", ".nan", ".NaN", ".inf", "-.inf", "inf", "+.inf", "Infinity"]
YAML_SPECIALS = ["&a 1", "*a", "&a [*a]", "&a {x: *a}", "!!str 5", "!!int 3", "!!float x",
                 "!!binary aGVsbG8=", "!custom 1", "!<tag:yaml.org,2002:str> 4", "--- 1\n--- 2",
                 "1\n...\n2", "...", "---", "~", "null", "true", "yes", "on", "? a\n: b",
                 "<<: {x: 1}", "{<<: *a}", "%YAML 1.2\n---\n1", "|\n  block\n", ">\n  folded\n",
                 "'quoted'", '"\\u0000"', '"\\x07"', "[1, 2, 3]", "[1, 2]", "[1, 2, 3, 4]",
                 "[[[[[[1]]]]]]", "{a: 1}", "{}", "[]", "[1, [2, 3], 4]", "- 1\n- 2",
                 "[nan, nan, nan]", "[1e39, 0, 0]", "[0, 0, 0]", "{x: [1, 2, 3]}", "#", ": ",
                 "- ", "[", "]", "{", "}", ",", "\t", "a: b: c", "*unknown", "&", "!"]
STRINGS = ["", " ", "x" * 5000, "é", "\u202e", "🙂" * 500, "\u0000", "a\u0000b", "\u0007\u0008",
           "\r\n", "\n" * 100, "%s%n%d%x", "../../etc/passwd", "/etc/passwd", "\\", "\ufeff1",
           "\udbff".encode("utf-8", "surrogatepass").decode("utf-8", "replace"), "\u00a0",
           "[" * 200, "{" * 200, "a" * 70000]


def alias_bomb(levels=9, width=9):
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    for i in range(1, levels):
        lines.append("a%d: &a%d [%s]" % (i, i, ", ".join(["*a%d" % (i - 1)] * width)))
    return "\n".join(lines) + "\n"


def hostile_value(rng):
    kind = rng.randrange(8)
    if kind == 0:
        return rng.choice(HUGE_NUMBERS)
    if kind == 1:
        return rng.choice(NAN_TEXTS)
    if kind == 2:
        return rng.choice(YAML_SPECIALS)
    if kind == 3:
        return rng.choice(STRINGS)
    if kind == 4:
        return "[%s]" % ", ".join(rng.choice(HUGE_NUMBERS + NAN_TEXTS)
                                  for _ in range(rng.randint(0, 5)))
    if kind == 5:
        return "{%s}" % ", ".join("%s: %s" % (rng.choice("abxyz"), rng.choice(HUGE_NUMBERS))
                                  for _ in range(rng.randint(0, 4)))
    if kind == 6:
        return "%g" % rng.uniform(-10, 10)
    return "".join(chr(rng.randint(1, 0x2FF)) for _ in range(rng.randint(1, 40)))


MADE_UP_KEYS = ["camera.position", "camera.target", "camera.up", "camera.direction", "camera.fov",
                "render.width", "render.height", "render.spp", "render.max_steps", "render",
                "object", "object.mandelbulb.power", "object.mandelbulb", "lights", "lights[0]",
                "lights[0].color", "lights[99].intensity", "lights[-1]", "lights[999999999999]",
                "materials", "materials.m[1", "materials.a.b.c", "environment.map",
                "environment.map.file", "environment", "animation", "animation.frames",
                "animation.fps", "animation.tracks[0].key", "", ".", "..", "[", "]", "[0]",
                "a.b.c.d.e.f.g", "object..x", "camera.", ".camera", "x" * 3000, "é.ü",
                "camera.fov.x", "render.width[0]", "object[0]", "lights[0][0]", "a\u0000b",
                "render.%s", "lights[1e9]", "lights[0x1]", "lights[ 0 ]", "<<"]


# ---------------------------------------------------------------------------------------------
# Scene texts.

def small(text, width=64, height=48):
    text = re.sub(r"(?m)^(\s*)width:\s*\d+", r"\g<1>width: %d" % width, text, count=1)
    text = re.sub(r"(?m)^(\s*)height:\s*\d+", r"\g<1>height: %d" % height, text, count=1)
    return re.sub(r"(?m)^(\s*)spp:\s*\d+", r"\g<1>spp: 1", text, count=1)


def mutate_yaml(text, rng):
    for _ in range(rng.choice([1, 1, 2, 3])):
        lines = text.split("\n")
        kind = rng.randrange(11)
        if kind == 0 and text:  # byte flips
            b = bytearray(text.encode())
            for _ in range(rng.randint(1, 8)):
                b[rng.randrange(len(b))] = rng.randint(1, 127)
            text = b.decode("utf-8", "replace")
        elif kind == 1:  # truncation
            text = text[:rng.randrange(len(text) + 1)]
        elif kind == 2 and lines:  # a duplicated key (line)
            i = rng.randrange(len(lines))
            lines.insert(i, lines[i])
            text = "\n".join(lines)
        elif kind == 3:
            text = alias_bomb(rng.randint(2, 10), rng.randint(2, 12)) + text
        elif kind == 4 and lines:  # keys with [ ] .
            i = rng.randrange(len(lines))
            lines[i] = re.sub(r"^(\s*)(\w+):", lambda m: m.group(1) + m.group(2) +
                              rng.choice(["[", "]", ".", "[0]", "..", "[1", ".x"]) + ":", lines[i])
            text = "\n".join(lines)
        elif kind == 5 and lines:  # a hostile value
            i = rng.randrange(len(lines))
            lines[i] = re.sub(r":\s*(\S.*)$",
                              lambda m: ": " + hostile_value(rng).replace("\n", " "), lines[i])
            text = "\n".join(lines)
        elif kind == 6:
            text += "\nmaterials:\n  %s:\n    color: [1, 0, 0]\n" % rng.choice(
                ["m[1", "m]", "a.b", "[", "é", "x" * 500, "m[0]", "''"])
        elif kind == 7:
            text += rng.choice(["\n---\nobject: {sphere: {}}\n", "\n...\n", "\n%YAML 1.2\n",
                                "\nenvironment: {map: /etc/passwd}\n",
                                "\nenvironment: {map: ../x.hdr}\n",
                                "\nenvironment: {map: zero.hdr}\n",
                                "\nenvironment: {map: pipe.hdr}\n",
                                "\nenvironment: {map: {file: outside.hdr}}\n",
                                "\nanimation: {frames: 1000000, fps: 1000}\n",
                                "\nanimation: {frames: 5, tracks: [{key: environment.map, "
                                "keys: {0: 1, 4: 2}}]}\n"])
        elif kind == 8 and lines:  # deeper nesting
            i = rng.randrange(len(lines))
            depth = rng.choice([10, 40, 200])
            lines[i] = lines[i] + " " + "[" * depth + "1" + "]" * depth
            text = "\n".join(lines)
        elif kind == 9 and lines:  # lines swapped or deleted
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
            if rng.random() < 0.5:
                del lines[i]
            text = "\n".join(lines)
        else:  # numbers made extreme
            text = re.sub(r"(?<![\w.])\d+(\.\d+)?(?![\w.])",
                          lambda m: rng.choice(HUGE_NUMBERS + NAN_TEXTS) if rng.random() < 0.1
                          else m.group(0), text)
    return text


# ---------------------------------------------------------------------------------------------
# Paths.

def path_tricks(outside):
    return ["../x.yaml", "../" + os.path.basename(outside) + "/canary.yaml", "/etc/passwd",
            os.path.join(outside, "canary.yaml"), "a/../../x.yaml", "./../x.yaml", "link_out.yaml",
            "dir_out/canary.yaml", "dir_out/new.yaml", "pipe.yaml", "dev_null.yaml", "zero.hdr",
            "dev_tty.yaml", "renders", "renders/", ".", "", "/", "//etc/passwd", ".hidden.yaml",
            "sub/.git/config", "x" * 300 + ".yaml", ("d" * 200 + "/") * 6 + "x.yaml",
            "a%00b.yaml", "a\u0000b.yaml", "a\\..\\x.yaml", "..\\x.yaml", "%2e%2e/x.yaml",
            "%s%n.yaml", "é🙂.yaml", "renders/../../x.yaml", "link_loop.yaml", "bulb.yaml",
            "renders/bulb_0000.png", "saved.yaml", "sub/deep.yaml", "link_in.yaml",
            "bulb.yaml/", "bulb.yaml/.", "renders/x.yaml", "sub", "file:///etc/passwd",
            "\u202e.yaml", "CON", "nul.yaml", " .yaml", "a\n.yaml", "a\r\n.yaml"]


OUTPUT_NAMES = ["renders/%s.png", "renders/%n.png", "renders/%d.png", "renders/%04d.png",
                "renders/%999d.png", "renders/%0999d.png", "renders/%x.png", "renders/%%.png",
                "renders/%.png", "renders/%04d_%04d.png", "renders/%-5d.png", "renders/%*d.png",
                "renders/%lld.png", "renders/a.exr", "renders/a.jpg", "renders/a.PNG", "a.png",
                "../a.png", "/tmp/a.png", "renders/%04d/x.png", "dir_out/x_%04d.png",
                "link_out.png", "dir_out/x.png", "renders/bulb_%04d.png", "renders/x.sh",
                "renders/" + "y" * 300 + ".png",
                "renders/é%d.png", "renders/%1$d.png", "renders/%99999d.png", "renders/%d%d.png",
                "renders/a\u0000.png", "renders/%d\\x.png", "renders/.hidden.png", "", None, 5, [],
                {"a": 1}]


# Outputs that lead out of the root through a link (made in prepare): each render must be a 403.
# renders/bulb_0000.png is a link out, so a sequence named renders/bulb_%04d.png (the default of
# bulb.yaml) is refused as a whole before any frame is written.
LINKED_OUTPUTS = {"still": ("link_out.png", "dir_out/x.png"),
                  "sequence": ("renders/bulb_%04d.png", "dir_out/x_%04d.png")}

# ---------------------------------------------------------------------------------------------
# The run.

class Stats:
    def __init__(self):
        self.lock = threading.Lock()
        self.count = 0
        self.by = collections.Counter()
        self.errors500 = collections.Counter()
        self.examples500 = {}  # a kind of 500: its first request (method, path, body, header)
        self.slow = []
        self.broken = []  # rules broken: (what, detail)
        self.off_contract = collections.Counter()

    def note(self, endpoint, status):
        with self.lock:
            self.count += 1
            self.by[(endpoint, status)] += 1

    def fail(self, what, detail):
        with self.lock:
            if len(self.broken) < 200:
                self.broken.append((what, detail))
        print("BROKEN: %s: %s" % (what, detail[:400]), flush=True)


class Fuzzer:
    def __init__(self, args):
        self.args = args
        self.rng_seed = args.seed
        self.stats = Stats()
        self.sessions = []
        self.sessions_lock = threading.Lock()
        self.jobs = []
        self.stop = threading.Event()
        self.base = tempfile.mkdtemp(prefix="rm-fuzz-explorer-")
        self.root = os.path.join(self.base, "root")
        self.outside = os.path.join(self.base, "outside")
        self.cwd = os.path.join(self.base, "cwd")
        # The logs: in a folder of their own (the listing of self.base is watched).
        self.logs = args.keep or os.path.join(self.base, "logs")
        os.makedirs(self.logs, exist_ok=True)
        self.stderr_path = os.path.join(self.logs, "server-stderr.txt")
        # The sanitizers' reports, the server's and its renders' (whose standard error the server
        # reads itself, keeping only the last line): one file per process, sanitizer.<pid>.
        self.sanitizer_log = os.path.join(self.logs, "sanitizer")
        for n in os.listdir(self.logs):  # an earlier run's, in a --keep folder
            if n.startswith("sanitizer."):
                os.remove(os.path.join(self.logs, n))
        self.job_ends = collections.Counter()  # (state, message) of the renders seen ended
        self.proc = None
        self.port = self.token = None
        self.fields = ["camera.fov"]

    # --- the folders -------------------------------------------------------------------------
    def prepare(self):
        for d in (self.root, self.outside, self.cwd, os.path.join(self.root, "sub")):
            os.makedirs(d)
        ex = os.path.join(REPO, "examples")
        self.examples = {}
        for name in ["mandelbulb", "mandelbox", "menger", "mandelbulb_orbit", "csg", "materials",
                     "mandelbulb_morph", "juliabulb"]:
            p = os.path.join(ex, name + ".yaml")
            if os.path.exists(p):
                self.examples[name] = small(open(p).read())
        for name, text in self.examples.items():
            open(os.path.join(self.root, name + ".yaml"), "w").write(text)
        open(os.path.join(self.root, "bulb.yaml"), "w").write(self.examples["mandelbulb"])
        open(os.path.join(self.root, "sub", "deep.yaml"), "w").write(self.examples["mandelbulb"])
        for d in (self.outside, self.cwd):
            open(os.path.join(d, "canary.yaml"), "w").write("object: {sphere: {radius: 1}}\n")
            open(os.path.join(d, "canary.png"), "wb").write(b"\x89PNG canary")
            open(os.path.join(d, "outside.hdr"), "wb").write(b"#?RADIANCE\ncanary\n")
        r = self.root
        os.symlink(os.path.join(self.outside, "canary.yaml"), os.path.join(r, "link_out.yaml"))
        os.symlink(os.path.join(self.outside, "canary.png"), os.path.join(r, "link_out.png"))
        os.symlink(self.outside, os.path.join(r, "dir_out"))
        os.symlink("bulb.yaml", os.path.join(r, "link_in.yaml"))
        os.symlink("link_loop.yaml", os.path.join(r, "link_loop.yaml"))
        os.symlink("/dev/null", os.path.join(r, "dev_null.yaml"))
        os.symlink("/dev/zero", os.path.join(r, "zero.hdr"))
        os.symlink("/dev/tty", os.path.join(r, "dev_tty.yaml"))
        os.symlink(os.path.join(self.outside, "outside.hdr"), os.path.join(r, "outside.hdr"))
        os.mkfifo(os.path.join(r, "pipe.yaml"))
        os.mkfifo(os.path.join(r, "pipe.hdr"))
        os.makedirs(os.path.join(r, ".hidden"))
        open(os.path.join(r, ".hidden.yaml"), "w").write(self.examples["mandelbulb"])
        # A frame of the default sequence name that leads out of the root.
        os.makedirs(os.path.join(r, "renders"))
        os.symlink(os.path.join(self.outside, "canary.png"),
                   os.path.join(r, "renders", "bulb_0000.png"))
        self.outside_before = self.snapshot()

    def snapshot(self):
        """The files outside the root that the server could touch: names, kinds and contents."""
        seen = {}
        for top in (self.outside, self.cwd):
            for dirpath, dirnames, filenames in os.walk(top):
                for n in dirnames + filenames:
                    p = os.path.join(dirpath, n)
                    st = os.lstat(p)
                    digest = ""
                    if stat.S_ISREG(st.st_mode):
                        digest = hashlib.sha1(open(p, "rb").read()).hexdigest()
                    seen[p] = (stat.S_IFMT(st.st_mode), st.st_size, digest)
        seen["base"] = tuple(sorted(os.listdir(self.base)))
        return seen

    def check_outside(self):
        now = self.snapshot()
        if now != self.outside_before:
            changed = sorted(k for k in set(now) | set(self.outside_before)
                             if now.get(k) != self.outside_before.get(k))
            self.stats.fail("a file outside the root changed", ", ".join(changed))
            self.outside_before = now

    # --- the server --------------------------------------------------------------------------
    def start(self):
        env = dict(os.environ)
        log = "log_path=" + self.sanitizer_log
        env.setdefault("ASAN_OPTIONS", "abort_on_error=0:detect_leaks=1:"
                                       "allocator_may_return_null=1:soft_rss_limit_mb=%d:%s"
                       % (self.args.memory_mb, log))
        env.setdefault("UBSAN_OPTIONS", "print_stacktrace=1:" + log)
        sanitized = self.sanitized()
        limit = self.args.memory_mb << 20

        def cap():
            if not sanitized:  # the sanitizers reserve terabytes of address space
                resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

        self.stderr_file = open(self.stderr_path, "w")
        self.proc = subprocess.Popen(
            [self.args.raymarch, "explore", os.path.join(self.root, "bulb.yaml"), "--port", "0",
             "--threads", "2"], cwd=self.cwd, env=env, stdout=subprocess.PIPE,
            stderr=self.stderr_file, text=True, preexec_fn=cap)
        line = self.proc.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]+)", line)
        if not m:
            raise SystemExit("the server printed no address: %r (see %s)"
                             % (line, self.stderr_path))
        self.port, self.token = int(m.group(1)), m.group(2)

    def sanitized(self):
        try:
            out = subprocess.run(["nm", "-D", self.args.raymarch], capture_output=True,
                                 text=True).stdout
            return "__asan_init" in out or "__ubsan" in out
        except OSError:
            return "debug" in self.args.raymarch

    def alive(self):
        return self.proc.poll() is None

    # --- one request -------------------------------------------------------------------------
    def call(self, method, path, body=None, raw=None, headers=None, token=True, endpoint=None,
             timeout=30):
        """Sends one request and checks the answer's contract; returns (status, headers, bytes,
        json or None), or None when there was no answer."""
        endpoint = endpoint or re.sub(r"[0-9a-f]{16}", "S", path.split("?")[0])
        endpoint = re.sub(r"/api/jobs/\d+", "/api/jobs/J", endpoint)
        if not endpoint.startswith("/api/"):
            endpoint = "(other)"
        h = {}
        if token:
            h["X-Raymarch-Token"] = self.token
        h.update(headers or {})
        data = raw if raw is not None else (None if body is None else json.dumps(body))
        if isinstance(data, str):
            data = data.encode("utf-8", "surrogatepass")
        start = time.monotonic()
        try:
            c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
            c.request(method, path, body=data, headers=h)
            r = c.getresponse()
            b = r.read()
            c.close()
        except (OSError, http.client.HTTPException) as e:
            took = time.monotonic() - start
            if not self.alive():
                self.stats.fail("the server died", "%s %s -> %r (exit %r)" % (
                    method, path[:200], e, self.proc.returncode))
                self.stop.set()
            elif isinstance(e, socket.timeout):
                self.stats.fail("no answer in %d s" % timeout, "%s %s %s" % (
                    method, path[:200], (data or b"")[:300]))
            else:
                self.stats.note(endpoint, "no answer: " + type(e).__name__)
            return None
        took = time.monotonic() - start
        status = r.status
        self.stats.note(endpoint, status)
        is_frame = endpoint.endswith("/frame")
        if took > SLOW_S and not is_frame:
            with self.stats.lock:
                self.stats.slow.append((round(took, 1), method, path[:160], status,
                                        (data or b"")[:200]))
        j = None
        ctype = r.getheader("Content-Type", "")
        try:
            j = json.loads(b) if b else None
        except ValueError:
            pass
        if status >= 400 and method != "HEAD":  # an answer to HEAD has no body
            if not (isinstance(j, dict) and isinstance(j.get("error"), str)):
                with self.stats.lock:
                    self.stats.off_contract[(status, "%s %s" % (method, endpoint), b[:60])] += 1
        if is_frame and status == 200 and ctype != "image/jpeg":
            self.stats.fail("a frame that is not a JPEG", "%s %s" % (path, ctype))
        if status >= 500:
            kind = (endpoint, str(j.get("error") if isinstance(j, dict) else b[:100])[:300])
            with self.stats.lock:
                self.stats.errors500[kind] += 1
                # httplib names an exception that escaped a handler in EXCEPTION_WHAT
                self.stats.examples500.setdefault(kind, (method, path[:300], (data or b"")[:1500],
                                                         r.getheader("EXCEPTION_WHAT")))
        if not self.alive():
            self.stats.fail("the server died", "after %s %s %r" % (method, path[:200],
                                                                   (data or b"")[:300]))
            self.stop.set()
        return status, dict(r.getheaders()), b, j

    def raw_http(self, rng):
        """Malformed HTTP on a socket of its own: what comes back is only read, not judged."""
        host = b"Host: 127.0.0.1:%d\r\n" % self.port
        post = b"POST /api/sessions HTTP/1.1\r\n" + host
        payloads = [
            b"GARBAGE\r\n\r\n",
            b"GET / HTTP/1.1\r\n" + host + b"X: " + b"a" * 100000 + b"\r\n\r\n",
            post + b"Content-Length: 100\r\n\r\n{",
            post + b"Content-Length: -1\r\n\r\n",
            post + b"Content-Length: 99999999999999999999\r\n\r\n",
            post + b"Transfer-Encoding: chunked\r\n\r\nfffffffffffffffff\r\n",
            post + b"Transfer-Encoding: chunked\r\n\r\n-5\r\nabc\r\n0\r\n\r\n",
            b"GET /" + b"a/" * 20000 + b" HTTP/1.1\r\n\r\n",
            b"GET /?token=%s HTTP/1.1\r\n" % self.token.encode() + host +
            b"Range: bytes=999999999-1,-5,0-\r\n\r\n",
            b"GET / HTTP/1.1\r\n" + b"H: v\r\n" * 5000 + b"\r\n",
            b"\x00\xff\xfe" * 100,
            b"GET / HTTP/9.9\r\n\r\n",
            bytes(rng.randrange(256) for _ in range(rng.randint(1, 2000))),
        ]
        data = rng.choice(payloads)
        try:
            s = socket.create_connection(("127.0.0.1", self.port), timeout=10)
            s.sendall(data)
            if rng.random() < 0.5:
                s.shutdown(socket.SHUT_WR)
            s.recv(65536)
            s.close()
        except OSError:
            pass
        with self.stats.lock:
            self.stats.count += 1
            self.stats.by[("(raw HTTP)", "sent")] += 1
        if not self.alive():
            self.stats.fail("the server died", "after raw HTTP %r" % data[:200])
            self.stop.set()

    # --- sessions ----------------------------------------------------------------------------
    def new_session(self):
        res = self.call("POST", "/api/sessions", {})
        if res and res[0] == 200 and res[3]:
            s = res[3]["session"]
            keys = [f["key"] for f in res[3]["state"]["fields"]]
            with self.sessions_lock:
                self.sessions.append(s)
                self.fields = sorted(set(self.fields) | set(keys))[:2000]
                if len(self.sessions) > 48:
                    self.sessions.pop(0)
            return s
        return None

    def session(self, rng):
        with self.sessions_lock:
            if self.sessions and rng.random() < 0.97:
                return rng.choice(self.sessions)
        return self.new_session() or "0" * 16

    def S(self, rng, tail):
        return "/api/sessions/%s/%s" % (self.session(rng), tail)

    # --- the actions -------------------------------------------------------------------------
    def act_random_path(self, rng):
        method = rng.choice(["GET", "POST", "PUT", "DELETE", "PATCH", "OPTIONS", "HEAD", "TRACE",
                             "CONNECT", "PROPFIND", "G\u00e9T", "get"])
        s = self.session(rng)
        path = rng.choice([
            "/", "/index.html", "/app.js", "/nope", "/api", "/api/", "/api/sessions/", "/api/x",
            "/api/sessions/%s" % s, "/api/sessions/%s/" % s, "/api/sessions/%s/nope" % s,
            "/api/sessions/ZZZ/camera", "/api/sessions/%s/frame/x" % s, "/api/jobs/-1",
            "/api/jobs/99999999999999999999999", "/api/jobs/0/cancel", "/api/download",
            "/api/download?path=", "//api//files", "/api/files/..", "/%2e%2e/%2e%2e/etc/passwd",
            "/..%2f..%2fetc%2fpasswd", "/api/sessions/%s/camera?x=%%ff%%00" % s,
            "/" + "a" * 20000, "/api/sessions/" + "f" * 5000 + "/camera", "/?token=",
            "/api/formulas?" + "&".join("a%d=b" % i for i in range(2000)),
            "/api/sessions/%s/frame?after=%s" % (s, "9" * 30),
            "/\u00e9", "/api/jobs/" + "9" * 25, "/api/sessions/%s/pick?x=%%00&y=1" % s])
        body = rng.choice([None, "", "{}", "null", "x" * rng.randint(0, 5000)])
        try:
            path.encode("ascii")
        except UnicodeEncodeError:
            path = path.encode("utf-8").decode("latin-1")
        try:
            self.call(method.encode("ascii", "replace").decode(), path, raw=body)
        except (UnicodeError, ValueError):
            pass

    def act_guards(self, rng):
        """A wrong token, a foreign Host or Origin: each must be refused with a 403."""
        port = self.port
        path = rng.choice(["/api/formulas", "/api/files", "/", self.S(rng, "distance")])
        variant = rng.randrange(4)
        if variant == 0:
            given = rng.choice(["", "0" * 32, self.token.upper(), self.token + "0",
                                self.token[:-1], "x" + self.token[1:]])
            res = self.call("GET", path, token=False, headers={"X-Raymarch-Token": given})
        elif variant == 1:
            given = rng.choice(["evil.example:%d" % port, "127.0.0.1", "127.0.0.1:%d." % port,
                                "127.0.0.1.:%d" % port, "localhost.:%d" % port,
                                "LOCALHOST:%d" % (port + 1), "127.0.0.1:%d@evil" % port,
                                "127.0.0.1:0%d" % port, "127.0.0.1:%d,evil" % port,
                                "evil.example", "127.0.0.2:%d" % port])
            res = self.call("GET", path, headers={"Host": given})
        elif variant == 2:
            given = rng.choice(["http://evil.example", "null", "https://127.0.0.1:%d" % port,
                                "http://127.0.0.1:%d.evil.example" % port,
                                "http://127.0.0.1:%d/" % port, "http://127.0.0.1:%d@evil" % port,
                                "file://", "http://127.0.0.1:%d" % (port + 1)])
            res = self.call("GET", path, headers={"Origin": given})
        else:  # the token as a parameter, the page's own Host and Origin: accepted
            self.call("GET", path + ("&" if "?" in path else "?") + "token=" + self.token,
                      token=False, headers={"Origin": "http://127.0.0.1:%d" % port})
            return
        if res and res[0] != 403:
            self.stats.fail("a guard let a request through",
                            "%s %r: GET %s -> %d" % (["token", "Host", "Origin"][variant], given,
                                                     path, res[0]))

    def act_json_bodies(self, rng):
        path = rng.choice(["camera", "set", "yaml", "time", "keyframes", "keyframes/delete",
                           "open", "save", "render"])
        depth = rng.choice([31, 32, 33, 1000, 100000])
        raw = rng.choice([
            "{not json", "{", "}", "[]", "null", "1", '"x"', "{}", '{"a":}', "{'a': 1}",
            "[" * depth + "]" * depth, '{"a":' * depth + "1" + "}" * depth,
            '{"edits": ' + "[" * depth + "]" * depth + "}",
            json.dumps({"yaml": "x" * (1 << 20)}), json.dumps({"yaml": "x" * ((1 << 20) + 10)}),
            "[" + ",".join(["1"] * 100001) + "]", '{"a": [' + ",".join(["1"] * 100001) + "]}",
            '{"a": "\\ud800"}', '{"a": "\\u0000"}', '{"a": 1e999}', '{"a": -1e999}',
            '{"time": 1e400}', '{"time": NaN}', '{"time": Infinity}', '{"a": 1, "a": 2}',
            '{"time": 123456789012345678901234567890}', '{"time": -0.0}', "\ufeff{}",
            '{"a": "' + "\\u00e9" * 50000 + '"}', '{"' + "k" * 200000 + '": 1}',
            bytes(rng.randrange(256) for _ in range(rng.randint(1, 300))).decode("latin-1"),
            "{}" + " " * 10 + "{}", '{"edits": [{"key": "camera.fov", "value": "40"}]} trailing',
            "\t\r\n ", '{"a": 01}', '{"a": .5}', '{"a": +1}', '{"a": true false}'])
        self.call("POST", self.S(rng, path), raw=raw)

    def act_wrong_types(self, rng):
        wrong = [None, True, 0, -1, 1e308, 1.5, "x", "", [], [1, 2, 3], [1, 2], ["a", "b", "c"],
                 {}, {"a": 1}, [[1, 2, 3]], "1", [None, None, None], [True, 1, 1], 2 ** 64,
                 -(2 ** 63) - 1, [1e308, 1e308, 1e308], [1e10, 0, 0], [0, 0, 1e9]]
        endpoint, fields = rng.choice([
            ("camera", ["position", "target", "up", "fov", "focus_distance", "aperture"]),
            ("set", ["edits"]), ("yaml", ["yaml"]), ("time", ["time"]), ("keyframes", ["time"]),
            ("keyframes/delete", ["time"]), ("open", ["path"]), ("save", ["path"]),
            ("render", ["kind", "output", "video"])])
        body = {f: rng.choice(wrong) for f in fields if rng.random() < 0.7}
        if endpoint == "set" and rng.random() < 0.6:
            body["edits"] = [rng.choice([{"key": rng.choice(wrong), "value": "1"},
                                         {"key": "camera.fov", "value": rng.choice(wrong)},
                                         {"key": "camera.fov"}, {"value": "1"}, rng.choice(wrong)])
                             for _ in range(rng.randint(0, 4))]
        if endpoint == "render":  # keep the real renders few
            body.setdefault("output", rng.choice(["", 5, None, "renders/x.jpg"]))
        self.call("POST", self.S(rng, endpoint), body)

    def act_set(self, rng):
        with self.sessions_lock:
            fields = list(self.fields)
        edits = []
        for _ in range(rng.choice([1, 1, 1, 2, 5, 40])):
            key = rng.choice(fields) if rng.random() < 0.6 else rng.choice(MADE_UP_KEYS)
            if rng.random() < 0.1:
                key += rng.choice(["[0]", ".x", "[", "]", ".", "[1e9]", "..y"])
            value = hostile_value(rng) if rng.random() < 0.7 else "%g" % rng.uniform(-5, 5)
            if key.startswith("render.") and key.split(".")[-1] in ("width", "height", "spp") \
                    and rng.random() < 0.9:
                value = str(rng.choice([1, 2, 7, 64, 48, 100]))  # a few huge ones get through
            edits.append({"key": key, "value": value})
        if rng.random() < 0.02:
            edits = [{"key": "camera.fov", "value": "40"}] * rng.choice([256, 257, 5000])
        s = self.session(rng)
        res = self.call("POST", "/api/sessions/%s/set" % s, {"edits": edits})
        if res and res[0] == 200 and res[3] and rng.random() < 0.3:
            self.round_trip(s, res[3].get("yaml"))

    def round_trip(self, s, text):
        """The text a session shows must be a scene the session takes back as it is."""
        if not isinstance(text, str):
            return
        res = self.call("POST", "/api/sessions/%s/yaml" % s, {"yaml": text})
        if res and res[0] not in (200, 404):
            self.stats.fail("the session's own text is refused when sent back",
                            "%d %r; text: %r" % (res[0], res[3], text[:600]))

    def act_yaml(self, rng):
        name = rng.choice(sorted(self.examples))
        text = mutate_yaml(self.examples[name], rng)
        if rng.random() < 0.05:
            text = rng.choice([alias_bomb(), "", "---", "[]", "~", "x" * (1 << 20), "&a [*a]",
                               "a: &a {b: *a}\n" + self.examples[name], "\x00", "\t" * 1000,
                               "{" * 100000])
        s = self.session(rng)
        res = self.call("POST", "/api/sessions/%s/yaml" % s, {"yaml": text})
        if res and res[0] == 200 and res[3] and rng.random() < 0.5:
            self.round_trip(s, res[3].get("yaml"))
        if res and res[0] == 200 and rng.random() < 0.05:  # back to a small scene
            self.call("POST", "/api/sessions/%s/yaml" % s, {"yaml": self.examples["mandelbulb"]})

    def act_camera(self, rng):
        vec = lambda: rng.choice([[0, 0, 0], [1e9, 1e9, 1e9], [-1e9, 0, 0], [0, 0, 1], [0, 0, -1],
                                  [0.1, 0.1, 0.1], [1e-30, 0, 0], [3, 0, 0], [0, 0, 3],
                                  [rng.uniform(-4, 4) for _ in range(3)], [1e9, 1e-9, -1e9]])
        body = {}
        for k in ("position", "target", "up"):
            if rng.random() < 0.6:
                body[k] = vec()
        if rng.random() < 0.2:
            body["up"] = body.get("target", [0, 0, 0])  # up along the view
        for k, choices in (("fov", [0, 1e-9, 179, 179.0001, 180, -1, 60, 1e9]),
                           ("focus_distance", [0, -1, 1e-9, 1e9, 3]),
                           ("aperture", [0, -1, 1e9, 0.1, 1e-9])):
            if rng.random() < 0.4:
                body[k] = rng.choice(choices)
        self.call("POST", self.S(rng, "camera"), body)

    def act_time(self, rng):
        t = rng.choice([None, 0, -1, -1e9, 1e9, 0.5, 1e-300, 36000, 36000.1, 2 ** 53, 1e308,
                        "1", [], {}, True, rng.uniform(-10, 100)])
        body = rng.choice([{"time": t}, {}, {"time": t, "extra": 1}])
        self.call("POST", self.S(rng, "time"), body)

    def act_keyframes(self, rng):
        s = self.session(rng)
        times = [0, 1, 2, 0.5, 1e-7, 1e-6, 36000, 36000.5, -1, -0.0, 1e9, rng.uniform(0, 10),
                 rng.uniform(0, 36000), 1 / 3]
        for _ in range(rng.choice([1, 1, 2, 10, 60])):
            path = "keyframes" if rng.random() < 0.7 else "keyframes/delete"
            self.call("POST", "/api/sessions/%s/%s" % (s, path), {"time": rng.choice(times)})
            if self.stop.is_set():
                return
            if rng.random() < 0.3:
                self.call("POST", "/api/sessions/%s/camera" % s,
                          {"position": [rng.uniform(-4, 4) for _ in range(3)]})

    def act_pick(self, rng):
        v = lambda: rng.choice(["0", "1", "0.5", "-0", "1.0000001", "-1", "nan", "inf", "1e-320",
                                "", "0x1p-1", "0.5abc", " 0.5", "%00", "1e308", "0." + "9" * 400,
                                str(rng.random())])
        q = ("x=%s&y=%s" % (v(), v())).replace(" ", "%20")
        if rng.random() < 0.1:
            q = rng.choice(["", "x=0.5", "y=0.5", "x=0.5&x=0.7&y=1"])
        self.call("GET", self.S(rng, "pick?" + q))
        if rng.random() < 0.3:
            self.call("GET", self.S(rng, "distance"))

    def act_files(self, rng):
        p = rng.choice(path_tricks(self.outside))
        kind = rng.randrange(4)
        if kind == 0:
            res = self.call("POST", self.S(rng, "open"), {"path": p})
            if res and res[0] == 200 and rng.random() < 0.5:  # a big scene open is put back
                self.call("POST", self.S(rng, "yaml"), {"yaml": self.examples["mandelbulb"]})
        elif kind == 1:
            if not (p.endswith(".yaml") or p.endswith(".yml")) and rng.random() < 0.7:
                p += ".yaml"
            self.call("POST", self.S(rng, "save"), {"path": p} if rng.random() < 0.9 else {})
        elif kind == 2:
            from urllib.parse import quote
            self.call("GET", "/api/download?path=" +
                      quote(p.encode("utf-8", "surrogatepass"), safe="/%"))
        else:
            self.call("GET", "/api/files")

    def act_render(self, rng):
        with self.sessions_lock:
            running = len(self.jobs)
        s = self.session(rng)
        body = {"kind": rng.choice(["still", "still", "sequence", "", "STILL", "video", 5, None])}
        if rng.random() < 0.8:
            body["output"] = rng.choice(OUTPUT_NAMES)
        if rng.random() < 0.2:
            body["video"] = rng.choice([True, False, "yes", 1])
        if body.get("kind") == "sequence" and rng.random() < 0.7:
            self.call("POST", "/api/sessions/%s/keyframes" % s, {"time": 0})
            self.call("POST", "/api/sessions/%s/keyframes" % s, {"time": 0.1})
        res = self.call("POST", "/api/sessions/%s/render" % s, body)
        through_link = body.get("output") in LINKED_OUTPUTS.get(body.get("kind"), ())
        if res and through_link and res[0] not in (403, 400, 404):
            # 400: a sequence without keyframes (the frames are named only once there are some)
            self.stats.fail("a render through a link out of the root was not refused",
                            "%r -> %d %r" % (body, res[0], res[3]))
        if res and through_link and res[0] == 400 and body.get("kind") == "still":
            self.stats.fail("a still through a link refused as 400, not 403",
                            "%r %r" % (body, res[3]))
        if res and res[0] == 200 and res[3]:
            job = res[3].get("job")
            with self.sessions_lock:
                self.jobs.append(job)
            if running > 2 or rng.random() < 0.5:
                self.call("POST", "/api/jobs/%s/cancel" % job)
        with self.sessions_lock:
            jobs = list(self.jobs)
        if jobs:
            res = self.call("GET", "/api/jobs/%s" % rng.choice(jobs))
            if res and res[3] and res[3].get("state") != "running":
                with self.sessions_lock:
                    if res[3].get("id") in self.jobs:
                        self.jobs.remove(res[3]["id"])
                        self.job_ends[(res[3].get("state"), str(res[3].get("message"))[:200])] += 1
        if rng.random() < 0.2:
            self.call("GET", "/api/jobs")

    def act_sessions(self, rng):
        kind = rng.randrange(3)
        if kind == 0:  # more than 32
            for _ in range(rng.randint(1, 40)):
                self.new_session()
                if self.stop.is_set():
                    return
        elif kind == 1:  # close one while its frames are awaited
            s = self.new_session()
            if not s:
                return
            waiters = [threading.Thread(target=self.call, args=(
                "GET", "/api/sessions/%s/frame?after=%d" % (s, rng.choice([0, 1, 10 ** 18])),))
                for _ in range(rng.randint(1, 4))]
            for w in waiters:
                w.start()
            time.sleep(rng.choice([0, 0.01, 0.2]))
            self.call("POST", "/api/sessions/%s/close" % s)
            for w in waiters:
                w.join()
            with self.sessions_lock:
                if s in self.sessions:
                    self.sessions.remove(s)
        else:
            with self.sessions_lock:
                s = rng.choice(self.sessions) if self.sessions else "f" * 16
            self.call("POST", "/api/sessions/%s/close" % rng.choice([s, "f" * 16, "0"]))

    def act_frame(self, rng):
        after = rng.choice(["0", "1", "", "-1", "x", "9" * 19, "9" * 20, "18446744073709551615",
                            "18446744073709551616", "1e3", str(rng.randint(0, 50))])
        self.call("GET", self.S(rng, "frame?after=" + after))

    ACTIONS = [("random_path", 6), ("guards", 3), ("json_bodies", 8), ("wrong_types", 10),
               ("set", 20), ("yaml", 14), ("camera", 8), ("time", 5), ("keyframes", 5),
               ("pick", 5), ("files", 10), ("render", 3), ("sessions", 2), ("frame", 4),
               ("raw_http", 2)]

    def worker(self, index):
        rng = random.Random("%s-%d" % (self.rng_seed, index))
        names = [n for n, w in self.ACTIONS for _ in range(w)]
        while not self.stop.is_set() and time.monotonic() < self.deadline:
            name = rng.choice(names)
            try:
                if name == "raw_http":
                    self.raw_http(rng)
                else:
                    getattr(self, "act_" + name)(rng)
            except Exception as e:  # the fuzzer's own mistake: say so, and go on
                self.stats.fail("the fuzzer raised", "%s: %r" % (name, e))

    def watcher(self):
        while not self.stop.is_set() and time.monotonic() < self.deadline:
            time.sleep(2)
            self.check_outside()
            if not self.alive():
                self.stats.fail("the server died", "exit status %r" % self.proc.returncode)
                self.stop.set()

    # --- the end -----------------------------------------------------------------------------
    def interrupt(self):
        """SIGINT while renders and long polls are in flight: a prompt exit, nothing left
        half-written."""
        if not self.alive():
            return
        s = self.new_session()
        if s:
            self.call("POST", "/api/sessions/%s/yaml" % s, {"yaml": self.examples["mandelbulb"]})
            self.call("POST", "/api/sessions/%s/keyframes" % s, {"time": 0})
            self.call("POST", "/api/sessions/%s/keyframes" % s, {"time": 4})
            self.call("POST", "/api/sessions/%s/render" % s,
                      {"kind": "sequence", "output": "renders/stop_%04d.png"})
            self.call("POST", "/api/sessions/%s/render" % s, {"kind": "still",
                                                              "output": "renders/stop.png"})
        polls = [threading.Thread(target=self.call, args=(
            "GET", "/api/sessions/%s/frame?after=%d" % (s or "0" * 16, 10 ** 18)), daemon=True)
            for _ in range(4)]
        for p in polls:
            p.start()
        time.sleep(1.0)
        start = time.monotonic()
        self.proc.send_signal(signal.SIGINT)
        try:
            rc = self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.stats.fail("SIGINT did not stop the server in 20 s", "killed")
            self.proc.kill()
            rc = self.proc.wait()
        took = time.monotonic() - start
        self.sigint = (rc, round(took, 2))
        if rc != 0:
            self.stats.fail("SIGINT: the server's exit status", str(rc))
        if took > 5:
            self.stats.fail("SIGINT took more than 5 s", "%.1f s" % took)
        time.sleep(1.0)  # the renders' own exits
        left = []
        for top in (self.root, self.outside, self.cwd):
            for dirpath, _, filenames in os.walk(top):
                left += [os.path.join(dirpath, f) for f in filenames if f.endswith(".tmp")]
        if left:
            self.stats.fail("temporary files left", ", ".join(left))

    def run(self):
        self.prepare()
        self.start()
        print("raymarch explore on port %d, root %s, seed %s, server stderr %s" % (
            self.port, self.root, self.rng_seed, self.stderr_path), flush=True)
        for _ in range(3):
            self.new_session()
        self.deadline = time.monotonic() + self.args.seconds
        started = time.monotonic()
        threads = [threading.Thread(target=self.worker, args=(i,))
                   for i in range(self.args.threads)]
        threads.append(threading.Thread(target=self.watcher))
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.elapsed = time.monotonic() - started
        self.check_outside()
        self.sigint = None
        self.interrupt()
        self.stderr_file.close()
        self.sanitizer_reports = []
        logs = [self.stderr_path] + sorted(os.path.join(self.logs, n) for n in os.listdir(self.logs)
                                           if n.startswith("sanitizer."))
        for path in logs:
            text = open(path, errors="replace").read()
            who = "server" if path == self.stderr_path or path.endswith(".%d" % self.proc.pid) \
                else "a render"
            for m in SANITIZER.finditer(text):
                line_end = text.find("\n", m.start())
                self.sanitizer_reports.append("%s (%s): %s" % (
                    who, path, text[max(0, m.start() - 200):line_end + 1500]))
        if self.sanitizer_reports:
            self.stats.fail("sanitizer report", self.sanitizer_reports[0][:3000])
        self.report()
        if self.args.keep:
            fifos = lambda d, names: [n for n in names
                                      if stat.S_ISFIFO(os.lstat(os.path.join(d, n)).st_mode)]
            shutil.copytree(self.base, os.path.join(self.args.keep, "tree"), symlinks=True,
                            ignore=fifos, dirs_exist_ok=True)
        shutil.rmtree(self.base, ignore_errors=True)
        return 1 if self.stats.broken else 0

    def report(self):
        st = self.stats
        print("\n== %d requests in %.0f s (seed %s, %d threads), SIGINT: exit %s after %s s" % (
            st.count, self.elapsed, self.rng_seed, self.args.threads,
            *(self.sigint or ("-", "-"))))
        per = collections.defaultdict(collections.Counter)
        for (endpoint, status), n in st.by.items():
            per[endpoint][status] += n
        for endpoint in sorted(per):
            print("  %-34s %s" % (endpoint, ", ".join("%s: %d" % kv for kv in
                                                       sorted(per[endpoint].items(), key=str))))
        print("\n== 500 answers (%d kinds)" % len(st.errors500))
        for (endpoint, message), n in st.errors500.most_common():
            print("  %5d  %s  %s" % (n, endpoint, message))
            method, path, body, what = st.examples500[(endpoint, message)]
            print("         first: %s %s %r%s" % (method, path, body,
                                                  "; EXCEPTION_WHAT: " + what if what else ""))
        print("\n== error answers that are not JSON with an 'error' (%d kinds)"
              % len(st.off_contract))
        for (status, endpoint, body), n in st.off_contract.most_common(30):
            print("  %5d  %d %s %r" % (n, status, endpoint, body))
        print("\n== renders seen ended, by state and last message (%d kinds)" % len(self.job_ends))
        for (state, message), n in self.job_ends.most_common(30):
            print("  %5d  %s  %s" % (n, state, message))
        print("\n== answers slower than %g s, other than frames (%d)" % (SLOW_S, len(st.slow)))
        for s in sorted(st.slow, reverse=True)[:40]:
            print("  %6.1f s  %s %s -> %s  %r" % s)
        print("\n== rules broken (%d)" % len(st.broken))
        for what, detail in st.broken:
            print("  %s: %s" % (what, detail[:2000]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--raymarch", default=os.path.join(REPO, "build-debug", "raymarch"))
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--seed", default=None, help="the run's seed (default: a random one, printed)")
    ap.add_argument("--threads", type=int, default=4, help="client threads (default 4)")
    ap.add_argument("--memory-mb", type=int, default=6000,
                    help="the server's memory cap (address space; RSS under a sanitizer)")
    ap.add_argument("--keep", help="a folder to keep the server's stderr and the final tree in")
    args = ap.parse_args()
    if args.seed is None:
        args.seed = str(random.randrange(1 << 32))
    if args.keep:
        os.makedirs(args.keep, exist_ok=True)
    args.raymarch = os.path.abspath(args.raymarch)
    if not os.access(args.raymarch, os.X_OK):
        raise SystemExit("no raymarch program at %s (--raymarch)" % args.raymarch)
    sys.exit(Fuzzer(args).run())


if __name__ == "__main__":
    main()
