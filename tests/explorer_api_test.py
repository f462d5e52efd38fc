#!/usr/bin/env python3
"""The explorer's server through its HTTP API, as a hostile or careless client would use it: the
token, Host and Origin checks, files only inside the root (traversal, absolute paths, symlinks out,
device files), body and JSON limits, scene errors with their line and column, several sessions
apart, a final render identical to the command line's, and a clean stop on SIGINT.

usage: explorer_api_test.py RAYMARCH SOURCE_DIR"""
import http.client, json, os, re, shutil, signal, subprocess, sys, tempfile, time

RAYMARCH, SOURCE = sys.argv[1], sys.argv[2]
SLOW = 5 if os.environ.get("RM_SLOW_BUILD") else 1  # the sanitizer build runs at -O0
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


root = tempfile.mkdtemp(prefix="rm-explore-")
outside = tempfile.mkdtemp(prefix="rm-outside-")
scene = os.path.join(root, "bulb.yaml")
text = open(os.path.join(SOURCE, "examples", "mandelbulb.yaml")).read()
text = text.replace("width: 800", "width: 96").replace("height: 800", "height: 64")
open(scene, "w").write(text)
orbit = open(os.path.join(SOURCE, "examples", "mandelbulb_orbit.yaml")).read()
open(os.path.join(root, "orbit.yaml"), "w").write(
    orbit.replace("width: 480", "width: 48").replace("height: 480", "height: 48"))
open(os.path.join(outside, "secret.yaml"), "w").write("object: {sphere: {radius: 1}}\n")
os.symlink(os.path.join(outside, "secret.yaml"), os.path.join(root, "link.yaml"))
os.symlink("/dev/zero", os.path.join(root, "zero.yaml"))

proc = subprocess.Popen([RAYMARCH, "explore", scene, "--port", "0", "--threads", "2"],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
line = proc.stdout.readline()
m = re.search(r"http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]+)", line)
assert m, "no address printed: " + line
port, token = int(m.group(1)), m.group(2)


def call(method, path, body=None, token_=None, headers=None, raw=None):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    h = {"X-Raymarch-Token": token if token_ is None else token_}
    if token_ == "":
        del h["X-Raymarch-Token"]
    h.update(headers or {})
    data = raw if raw is not None else (None if body is None else json.dumps(body))
    if method == "POST" and data is None:
        data = "{}"
    c.request(method, path, body=data, headers=h)
    r = c.getresponse()
    b = r.read()
    c.close()
    try:
        j = json.loads(b)
    except Exception:
        j = None
    return r.status, dict(r.getheaders()), b, j


try:
    # The token, on the page and on the API.
    check(call("GET", "/", token_="")[0] == 403, "the page without the token is refused")
    check(call("GET", "/?token=" + "0" * 32, token_="")[0] == 403, "a wrong token is refused")
    st, _, _, j = call("GET", "/api/nothing-here")
    check(st == 404 and j and "error" in j, "an unknown request is a JSON 404")
    st, _, page, _ = call("GET", "/?token=" + token, token_="")
    check(st == 200 and token.encode() in page, "the page with the token loads, with it inside")
    check(call("POST", "/api/sessions", {}, token_="")[0] == 403, "the API without the token")
    # Host and Origin: no DNS rebinding, no other site.
    check(call("GET", "/api/formulas", headers={"Host": "evil.example:%d" % port})[0] == 403,
          "a foreign Host is refused")
    check(call("GET", "/api/formulas", headers={"Origin": "http://evil.example"})[0] == 403,
          "a foreign Origin is refused")
    check(call("GET", "/api/formulas",
               headers={"Origin": "http://127.0.0.1:%d" % port})[0] == 200,
          "the page's own Origin is accepted")

    st, _, _, j = call("POST", "/api/sessions", {})
    check(st == 200 and j["state"]["width"] == 96, "a session starts with the scene")
    S = j["session"]
    fields = {f["key"]: f for f in j["state"]["fields"]}
    check(fields["object.mandelbulb.power"]["min"] == 2, "fields carry the registry's range")
    st2, _, _, j2 = call("POST", "/api/sessions", {})
    S2 = j2["session"]

    # Hostile bodies.
    st, _, _, j = call("POST", "/api/sessions/%s/set" % S, raw="{not json")
    check(st == 400 and "not JSON" in j["error"], "malformed JSON is a 400 naming it")
    st, _, _, j = call("POST", "/api/sessions/%s/set" % S, raw="[" * 100000 + "]" * 100000)
    check(st in (400, 413), "deep nesting is refused")
    st, _, _, _ = call("POST", "/api/sessions/%s/yaml" % S, raw=json.dumps({"yaml": "x" * (2 << 20)}))
    check(st == 413, "a body over the limit is 413")
    st, _, _, j = call("POST", "/api/sessions/%s/camera" % S, {"position": "up"})
    check(st == 400 and "position" in j["error"], "a wrong field type names the field")
    bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        "%s: &%s [*%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s, *%s]\n" % ((chr(98 + i), chr(98 + i)) + (chr(97 + i),) * 9)
        for i in range(8))
    st, _, _, j = call("POST", "/api/sessions/%s/yaml" % S, {"yaml": bomb})
    check(st == 400, "a YAML alias bomb is refused")

    # A material whose name an edit's path cannot name (it once sent the panel into a loop).
    st, _, _, j = call("POST", "/api/sessions/%s/yaml" % S2,
                       {"yaml": "object: {sphere: {radius: 1}}\nmaterials:\n  m[1:\n    color: [1, 0, 0]\n"})
    check(st == 200 and not [f for f in j["fields"] if f["group"] == "materials"],
          "a material named m[1 opens, without a control")
    call("POST", "/api/sessions/%s/yaml" % S2, {"yaml": text})

    # Messages cut inside a character, bodies that are not UTF-8: still JSON answers.
    st, _, _, j = call("POST", "/api/sessions/%s/camera" % S2, raw="\u00e9".encode())
    check(st == 400 and j and "error" in j, "a body that is not JSON text is a JSON 400 (%d)" % st)
    st, _, _, j = call("POST", "/api/sessions/%s/set" % S2,
                       {"edits": [{"key": "camera.fov", "value": "a" + "\u00e9" * 30}]})
    check(st == 400 and j and "fov" in j["error"], "a cut message is still a JSON 400 (%d)" % st)
    # An alias bomb below the limits is refused quickly (the scene is read before it is written).
    levels = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"] + [
        "a%d: &a%d [%s]" % (i, i, ", ".join(["*a%d" % (i - 1)] * 4)) for i in range(1, 9)]
    started = time.time()
    st, _, _, j = call("POST", "/api/sessions/%s/yaml" % S2, {"yaml": "\n".join(levels) + "\n" + text})
    check(st == 400 and time.time() - started < 3 * SLOW, "a wide alias tree is refused within seconds "
          "(%d, %.1f s)" % (st, time.time() - started))

    # Scene errors with line and column; the scene stays as it was.
    st, _, _, j = call("POST", "/api/sessions/%s/yaml" % S,
                       {"yaml": "render: {width: 64}\ncamera:\n  fov: 500\n"})
    check(st == 400 and j.get("line") == 3 and j.get("column") == 8,
          "a bad value is reported at its line and column (got %r)" % (j,))
    st, _, _, j = call("POST", "/api/sessions/%s/set" % S,
                       {"edits": [{"key": "object.mandelbulb.power", "value": "6"}]})
    check(st == 200 and "power: 6" in j["yaml"], "an edit changes the scene's text")
    st, _, _, j = call("POST", "/api/sessions/%s/set" % S,
                       {"edits": [{"key": "object.mandelbulb.power", "value": "1000"}]})
    check(st == 400 and "power" in j["error"], "an out-of-range edit is refused, naming it")
    st, _, _, j = call("GET", "/api/sessions/%s/frame?after=0" % S2)
    check(st == 200, "the other session still renders")

    # Files only inside the root.
    for bad in ["../" + os.path.basename(outside) + "/secret.yaml", "/etc/passwd", "link.yaml",
                "zero.yaml", "a/../../x.yaml"]:
        st, _, _, j = call("POST", "/api/sessions/%s/open" % S, {"path": bad})
        check(st == 403, "opening %r is refused (got %d)" % (bad, st))
    for bad in ["../x.yaml", "/tmp/x.yaml", "link.yaml"]:
        st, _, _, _ = call("POST", "/api/sessions/%s/save" % S, {"path": bad})
        check(st == 403, "saving to %r is refused (got %d)" % (bad, st))
    check(open(os.path.join(outside, "secret.yaml")).read().startswith("object"),
          "the file behind the link is untouched")
    st, _, _, _ = call("GET", "/api/download?path=../" + os.path.basename(outside) + "/secret.yaml")
    check(st == 403, "downloading outside the root is refused")
    st, _, _, j = call("POST", "/api/sessions/%s/yaml" % S,
                       {"yaml": text.replace("environment:\n", "environment:\n  map: /etc/passwd\n")})
    check(st == 400 and "inside" in j["error"],
          "an environment map outside the root is refused (%r)" % (j,))

    # Save, render final, and the command line's render of the saved file: the same bytes.
    st, _, _, j = call("POST", "/api/sessions/%s/save" % S, {"path": "saved.yaml"})
    check(st == 200 and os.path.exists(os.path.join(root, "saved.yaml")), "save writes the file")
    st, _, _, j = call("POST", "/api/sessions/%s/render" % S, {"kind": "still"})
    job = j["job"]
    for _ in range(600):
        st, _, _, info = call("GET", "/api/jobs/" + job)
        if info["state"] != "running":
            break
        time.sleep(0.1)
    check(info["state"] == "done", "the final render finishes (%r)" % (info,))
    out = os.path.join(root, info["outputs"][0])
    cli = os.path.join(root, "cli.png")
    subprocess.run([RAYMARCH, "render", os.path.join(root, "saved.yaml"), "-o", cli, "-q"],
                   check=True)
    check(open(out, "rb").read() == open(cli, "rb").read(),
          "the explorer's final still has the command line's bytes")
    st, h, b, _ = call("GET", "/api/download?path=" + info["outputs"][0])
    check(st == 200 and b == open(out, "rb").read(), "the result downloads")

    # Keyframes write an animation section the command line reads.
    call("POST", "/api/sessions/%s/keyframes" % S, {"time": 0})
    call("POST", "/api/sessions/%s/camera" % S, {"position": [2.5, -1, 1]})
    st, _, _, j = call("POST", "/api/sessions/%s/keyframes" % S, {"time": 2})
    check(st == 200 and j["animation"]["frames"] == 49, "two keys make 49 frames at 24 fps")
    call("POST", "/api/sessions/%s/save" % S, {"path": "anim.yaml"})
    r = subprocess.run([RAYMARCH, "validate", os.path.join(root, "anim.yaml")], capture_output=True)
    check(r.returncode == 0, "the keyframed scene is valid for the command line")
    # Keys on a scene with an animation of its own: its other tracks stay, its camera move gives
    # way to the keys' camera tracks.
    st, _, _, j = call("POST", "/api/sessions/%s/open" % S2, {"path": "orbit.yaml"})
    check(st == 200 and j["animation"]["frames"] == 96, "a scene with an animation opens")
    call("POST", "/api/sessions/%s/keyframes" % S2, {"time": 1})
    call("POST", "/api/sessions/%s/camera" % S2, {"position": [2, -2, 1]})
    st, _, _, j = call("POST", "/api/sessions/%s/keyframes" % S2, {"time": 3})

    check(st == 200 and "object.mandelbulb.power" in j["yaml"] and "turns" not in j["yaml"] and
          j["animation"]["frames"] == 96, "its power track stays, the orbit goes, 96 frames stay")
    call("POST", "/api/sessions/%s/save" % S2, {"path": "orbit2.yaml"})
    r = subprocess.run([RAYMARCH, "render", os.path.join(root, "orbit2.yaml"), "--frames", "0,50",
                        "-o", os.path.join(root, "o_%04d.png"), "-q"], capture_output=True, text=True)
    check(r.returncode == 0, "its frames render on the command line (%s)" % r.stderr.strip())
    st, _, _, j = call("POST", "/api/sessions/%s/time" % S2, {"time": 2})
    check(st == 200 and j.get("frame") == 48, "the animation previews at a time (%r)" % (j,))

    for bad in ["renders/%s%n.png", "renders/x.sh", "renders/%04d_%04d.png"]:
        st, _, _, j = call("POST", "/api/sessions/%s/render" % S, {"kind": "sequence", "output": bad})
        check(st == 400 and "output" in j["error"], "a render to %r is refused (%r)" % (bad, j))

    # A frame's name that is a link leading out: the sequence is refused before it starts.
    os.makedirs(os.path.join(root, "renders"), exist_ok=True)
    victim = os.path.join(outside, "victim.png")
    open(victim, "w").write("precious\n")
    os.symlink(victim, os.path.join(root, "renders", "anim_0003.png"))
    st, _, _, j = call("POST", "/api/sessions/%s/render" % S, {"kind": "sequence"})
    check(st == 403 and "anim_0003" in j["error"], "a sequence onto a link is refused (%r)" % (j,))
    time.sleep(0.5)
    check(open(victim).read() == "precious\n", "the file behind the frame's link is untouched")
    os.remove(os.path.join(root, "renders", "anim_0003.png"))

    # A sequence in the background: cancelled, then whole.
    st, _, _, j = call("POST", "/api/sessions/%s/render" % S, {"kind": "sequence"})
    st, _, _, info = call("POST", "/api/jobs/%s/cancel" % j["job"])
    for _ in range(300):
        st, _, _, info = call("GET", "/api/jobs/" + j["job"])
        if info["state"] != "running":
            break
        time.sleep(0.1)
    check(info["state"] in ("cancelled", "done"), "a cancelled sequence stops (%r)" % (info,))
    st, _, _, j = call("POST", "/api/sessions/%s/render" % S, {"kind": "sequence"})
    for _ in range(1200):
        st, _, _, info = call("GET", "/api/jobs/" + j["job"])
        if info["state"] != "running":
            break
        time.sleep(0.1)
    print("sequence:", info["state"], len(info["outputs"]), info["message"])
    check(info["state"] == "done" and len(info["outputs"]) == 49 and
          all(os.path.exists(os.path.join(root, o)) for o in info["outputs"]),
          "a sequence renders every frame (%r)" % ({k: info[k] for k in ("state", "message")},))

    check(call("GET", "/api/jobs/999")[0] == 404, "an unknown job is a 404")

    # Closing one session leaves the other.
    check(call("POST", "/api/sessions/%s/close" % S)[0] == 200, "a session closes")
    check(call("GET", "/api/sessions/%s/distance" % S)[0] == 404, "a closed session is gone")
    check(call("GET", "/api/sessions/%s/distance" % S2)[0] == 200, "the other lives on")
finally:
    proc.send_signal(signal.SIGINT)
    try:
        rc = proc.wait(timeout=20)
    except subprocess.TimeoutExpired:
        proc.kill()
        rc = None
    check(rc == 0, "SIGINT stops the server cleanly (exit %r)" % rc)
    leftovers = [f for f in os.listdir(root) if ".tmp" in f or f.startswith(".")]
    check(not leftovers, "nothing half-written is left: %r" % leftovers)
    shutil.rmtree(root, ignore_errors=True)
    shutil.rmtree(outside, ignore_errors=True)

print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
