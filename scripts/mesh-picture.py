#!/usr/bin/env python3
"""A picture of exported meshes, drawn from the files by an independent reader and renderer:
trimesh reads each mesh file, matplotlib draws its triangles (flat Lambert shading from the
face normals, painter's order). For docs/gallery.md: the meshes raymarch writes, seen as another
program sees them.

    build/venv/bin/python scripts/mesh-picture.py OUT.png MESH [MESH ...] [--titles "A|B|..."]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import trimesh  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("output")
ap.add_argument("meshes", nargs="+")
ap.add_argument("--titles", default="", help="the pictures' titles, separated by |")
ap.add_argument("--view", default="25,-60", help="elevation,azimuth in degrees")
a = ap.parse_args()
titles = a.titles.split("|") if a.titles else a.meshes
elev, azim = (float(x) for x in a.view.split(","))

fig = plt.figure(figsize=(6 * len(a.meshes), 6), dpi=110)
light = np.array([0.4, -0.5, 0.75])
light /= np.linalg.norm(light)
for k, path in enumerate(a.meshes):
    # STL has no shared vertices: trimesh welds them on reading (the other formats are read as
    # they are).
    m = trimesh.load(path, force="mesh", process=path.lower().endswith(".stl"))
    ax = fig.add_subplot(1, len(a.meshes), k + 1, projection="3d")
    tri = m.vertices[m.faces]
    shade = 0.25 + 0.75 * np.clip(m.face_normals @ light, 0, 1)
    base = np.array([0.85, 0.55, 0.3])
    colors = np.clip(shade[:, None] * base[None, :], 0, 1)
    ax.add_collection3d(Poly3DCollection(tri, facecolors=colors, edgecolors="none"))
    lo, hi = m.bounds
    c, r = (lo + hi) / 2, (hi - lo).max() / 2
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.view_init(elev, azim)
    ax.set_axis_off()
    ax.set_title(f"{titles[k]}\n{len(m.faces):,} triangles, watertight: {m.is_watertight}",
                 fontsize=11)
fig.tight_layout(rect=(0, 0, 1, 0.95))
fig.savefig(a.output)
print(f"wrote {a.output}")
