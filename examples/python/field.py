"""Sampling the distance field itself: a slice z = 0 through a smooth union of a torus and a
Menger sponge, as a contour map (matplotlib), and a count of how many points lie inside.
Writes field.png.

    python examples/python/field.py [--n 400] [-o field.png]
"""
import argparse

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import raymarch as rm  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--n", type=int, default=400, help="samples along each side of the slice")
parser.add_argument("-o", "--output", default="field.png")
args = parser.parse_args()

shape = (rm.torus(1.3, 0.25) | rm.menger(3).scale(0.8)).smooth(0.15)
xs = np.linspace(-2, 2, args.n, dtype=np.float32)
x, y = np.meshgrid(xs, xs)
points = np.stack([x.ravel(), y.ravel(), np.zeros(x.size, np.float32)], axis=1)
d = shape.distance(points).reshape(x.shape)     # the kernel the renderer marches with

inside = (d < 0).mean()
fig, ax = plt.subplots(figsize=(6, 6))
im = ax.contourf(x, y, d, levels=np.linspace(-0.4, 0.4, 33), cmap="RdBu_r", extend="both")
ax.contour(x, y, d, levels=[0], colors="k", linewidths=1.2)   # the surface
fig.colorbar(im, ax=ax, shrink=0.8, label="distance estimate")
ax.set_title(f"slice z = 0: {inside:.1%} of the points inside")
ax.set_aspect("equal")
fig.savefig(args.output, dpi=100, bbox_inches="tight")
print(f"{args.output}: {inside:.1%} inside")
