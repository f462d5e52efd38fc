"""Sweeping a parameter into an image grid: the Mandelbulb at powers 2 to 9, rendered from the
scene file examples/mandelbulb.yaml with only the power changed, laid out with matplotlib.
Writes sweep.png.

    python examples/python/sweep.py [--width 200] [-o sweep.png]
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import raymarch as rm  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--width", type=int, default=200)
parser.add_argument("-o", "--output", default="sweep.png")
parser.add_argument("--dpi", type=int, default=100)
args = parser.parse_args()

base = rm.Scene.from_yaml(pathlib.Path(__file__).parents[1] / "mandelbulb.yaml")
powers = range(2, 10)
fig, axes = plt.subplots(2, 4, figsize=(12, 6.4))
for ax, power in zip(axes.flat, powers):
    base.object = rm.mandelbulb(power=power, iterations=12)  # the rest of the scene is the file's
    image = rm.render(base, width=args.width, height=args.width, spp=2)
    ax.imshow(image.to_uint8())                  # the PNG's pixels (gamma-encoded)
    ax.set_title(f"power {power}: {image.stats['render_seconds']:.2f} s")
    ax.axis("off")
fig.suptitle("The Mandelbulb by power (raymarch)")
fig.tight_layout()
fig.savefig(args.output, dpi=args.dpi)
print(args.output)
