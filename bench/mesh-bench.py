#!/usr/bin/env python3
"""Mesh export side by side: raymarch mesh against what a fogleman/sdf user does today
(scikit-image's marching cubes on a dense grid sampled through raymarch's own Scene.distance),
and, for the Mandelbulb, Mandelbulber 2's own exporter (mandelbulber2 --voxel ply, headless).
Time, peak memory (max RSS of the process), triangles, triangles per second, bytes per
triangle. Each measurement runs in its own process, one at a time; results go to a JSON file and
a Markdown table (docs/PERFORMANCE.md, "Meshes").

    build/venv/bin/python bench/mesh-bench.py [--sizes 256,512,1024] [--skimage-max 512]
        [--mandelbulber-max 256] [--out bench/out/mesh]

Needs the raymarch package and scikit-image in that Python (pip install scikit-image).
"""
import argparse
import json
import os
import pathlib
import re
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
# The same box for every program: the Mandelbulb's is Mandelbulber's limits too.
SCENES = {
    "mandelbulb": (ROOT / "bench" / "headline.yaml", "-1.2,-1.2,-1.2,1.2,1.2,1.2"),
    "menger": (ROOT / "examples" / "menger.yaml", "-1.1,-1.1,-1.1,1.1,1.1,1.1"),
    "csg": (ROOT / "examples" / "csg.yaml", None),
}

SKIMAGE = r'''
import sys, time, resource, numpy as np
import raymarch as rm
from skimage import measure
path, n, bounds = sys.argv[1], int(sys.argv[2]), sys.argv[3]
scene = rm.Scene.from_yaml(path)
b = [float(x) for x in bounds.split(",")] if bounds != "-" else None
# The grid raymarch meshes (the same bounds, voxel and margin), sampled whole, one z-plane at a
# time through Scene.distance.
t0 = time.perf_counter()
if b:
    voxel = max(b[i + 3] - b[i] for i in range(3)) / n
else:
    # The scene's own bounds, from a coarse mesh's grid (it spans them with a cell's margin).
    probe = scene.mesh(resolution=8, normals=False).stats
    cells8 = probe["cells"]
    voxel = probe["voxel"] * 8 / n
    center = [probe["origin"][i] + cells8[i] * probe["voxel"] / 2 for i in range(3)]
    side = [(cells8[i] - 2) * probe["voxel"] for i in range(3)]
    b = [center[i] - side[i] / 2 for i in range(3)] + [center[i] + side[i] / 2 for i in range(3)]
cells = [int(np.ceil((b[i + 3] - b[i]) / voxel - 1e-9)) + 2 for i in range(3)]
origin = [(b[i] + b[i + 3]) / 2 - cells[i] * voxel / 2 for i in range(3)]
xs = [origin[i] + voxel * np.arange(cells[i] + 1, dtype=np.float64) for i in range(3)]
vol = np.empty((cells[0] + 1, cells[1] + 1, cells[2] + 1), dtype=np.float32)
X, Y = np.meshgrid(xs[0], xs[1], indexing="ij")
pts = np.empty((X.size, 3), dtype=np.float32)
pts[:, 0], pts[:, 1] = X.ravel(), Y.ravel()
for k, z in enumerate(xs[2]):
    pts[:, 2] = z
    vol[:, :, k] = scene.distance(pts).reshape(X.shape)
t1 = time.perf_counter()
verts, faces, normals, values = measure.marching_cubes(vol, 0.0, spacing=(voxel,) * 3)
t2 = time.perf_counter()
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
nbytes = verts.nbytes + faces.nbytes + normals.nbytes
print(f"RESULT {t2 - t0:.3f} {t1 - t0:.3f} {t2 - t1:.3f} {len(faces)} {len(verts)} {rss} {nbytes}")
'''


def timed(cmd, **kw):
    """Runs cmd under /usr/bin/time: (wall seconds, max RSS bytes, stdout+stderr)."""
    t = subprocess.run(["/usr/bin/time", "-f", "TIME %e %M", *cmd], capture_output=True, text=True,
                       **kw)
    out = t.stdout + t.stderr
    if t.returncode != 0:
        raise RuntimeError(f"{cmd[0]} failed ({t.returncode}): {out[-800:]}")
    m = re.findall(r"TIME ([\d.]+) (\d+)", out)[-1]
    return float(m[0]), int(m[1]) * 1024, out


def ours(cli, scene, bounds, n, out):
    path = out / f"raymarch-{scene}-{n}.ply"
    cmd = [cli, "mesh", str(SCENES[scene][0]), "-o", str(path), "-r", str(n)]
    if bounds:
        cmd += ["--bounds", bounds]
    wall, rss, text = timed(cmd)
    m = re.search(r"(\d+) triangles, (\d+) vertices, .*?; grid .*?, ([\d.]+) s", text)
    tri = int(m.group(1))
    size = path.stat().st_size
    path.unlink()
    return {"program": "raymarch mesh (PLY)", "seconds": wall, "mesh_seconds": float(m.group(3)),
            "rss": rss, "triangles": tri, "vertices": int(m.group(2)),
            "bytes_per_triangle": size / tri}


def skimage(py, scene, bounds, n):
    wall, rss, text = timed([py, "-c", SKIMAGE, str(SCENES[scene][0]), str(n), bounds or "-"])
    r = re.search(r"RESULT (\S+) (\S+) (\S+) (\d+) (\d+) (\d+) (\d+)", text).groups()
    tri = int(r[3])
    return {"program": "skimage on Scene.distance (arrays)", "seconds": wall,
            "sample_seconds": float(r[1]), "mc_seconds": float(r[2]), "rss": rss,
            "triangles": tri, "vertices": int(r[4]), "bytes_per_triangle": int(r[6]) / tri}


def mandelbulber(n, out):
    path = out / f"mandelbulber-{n}.ply"
    over = ("voxel_custom_limit_enabled=1#voxel_limit_min=-1.2 -1.2 -1.2#voxel_limit_max=1.2 1.2 "
            f"1.2#voxel_samples_x={n}#voxel_samples_y={n}#voxel_samples_z={n}"
            f"#mesh_output_filename={path}")
    fract = out / "headline.fract"
    # Mandelbulber 2.20 reads the text after each semicolon as a comment; strip it anyway.
    fract.write_text("\n".join(l.split(";")[0] + ";" if ";" in l else l
                               for l in (ROOT / "bench" / "headline.fract").read_text().splitlines()))
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    wall, rss, _ = timed(["mandelbulber2", "-n", "--voxel", "ply", "-O", over, str(fract)], env=env)
    head = path.read_bytes()[:600].decode("latin-1")
    tri = int(re.search(r"element face (\d+)", head).group(1))
    verts = int(re.search(r"element vertex (\d+)", head).group(1))
    size = path.stat().st_size
    path.unlink()
    return {"program": "Mandelbulber 2.20 --voxel ply", "seconds": wall, "rss": rss,
            "triangles": tri, "vertices": verts, "bytes_per_triangle": size / tri}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="256,512,1024")
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--skimage-max", type=int, default=512)
    ap.add_argument("--mandelbulber-max", type=int, default=256)
    ap.add_argument("--cli", default=str(ROOT / "build" / "raymarch"))
    ap.add_argument("--out", default=str(ROOT / "bench" / "out" / "mesh"))
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for scene in a.scenes.split(","):
        bounds = SCENES[scene][1]
        for n in (int(s) for s in a.sizes.split(",")):
            runs = [ours(a.cli, scene, bounds, n, out)]
            if n <= a.skimage_max:
                runs.append(skimage(sys.executable, scene, bounds, n))
            if scene == "mandelbulb" and n <= a.mandelbulber_max:
                runs.append(mandelbulber(n, out))
            for r in runs:
                r.update(scene=scene, size=n)
                rows.append(r)
                print(f"{scene:11s} {n:5d}  {r['program']:36s} {r['seconds']:8.2f} s "
                      f"{r['rss'] / 2**20:8.0f} MiB {r['triangles']:11d} tri "
                      f"{r['triangles'] / r['seconds'] / 1e6:7.2f} Mtri/s "
                      f"{r['bytes_per_triangle']:6.1f} B/tri", flush=True)
    info = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "machine": subprocess.run(["sh", "-c", "lscpu | grep 'Model name'"], capture_output=True,
                                      text=True).stdout.strip(),
            "load": os.getloadavg(), "rows": rows}
    (out / "mesh-bench.json").write_text(json.dumps(info, indent=1))
    print(f"wrote {out / 'mesh-bench.json'}")


if __name__ == "__main__":
    main()
