"""Composing a scene with operators, in the style of fogleman/sdf: a sphere intersected with a
box, three cylinders carved out of it, on a ground plane. Writes compose.png.

    python examples/python/compose.py [--width 640] [-o compose.png]
"""
import argparse

import raymarch as rm

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--width", type=int, default=640)
parser.add_argument("-o", "--output", default="compose.png")
args = parser.parse_args()

f = rm.sphere(1) & rm.box(0.75)                 # intersection
c = rm.cylinder(0.42, 2)                        # along z
f = f - (c | c.rotate(90, 0, 0) | c.rotate(0, 90, 0))   # carve along z, y and x
part = (f.smooth(0.04)                          # rounded seams where the cylinders cut
        .rotate(0, 0, 35).translate(0, 0, 1)
        .material(color=[0.85, 0.42, 0.2], specular=0.35))
ground = rm.plane().material(color=[0.32, 0.32, 0.3], specular=0)

scene = rm.Scene(
    objects=[part, ground],
    camera=rm.Camera([2.6, -3.4, 2.2], [0, 0, 0.8], fov=40),
    lights=[rm.directional_light([0.5, -0.7, 1], intensity=1.1, shadows="soft"),
            rm.point_light([-2, -2, 3], color=[0.5, 0.6, 1.0], intensity=3, shadows="none")],
    environment={"ambient": [0.16, 0.18, 0.22], "ambient_occlusion": {"strength": 1, "distance": 0.3}},
    render={"width": 640, "height": 480, "spp": 4})

image = rm.render(scene, width=args.width, progress=True)
image.save(args.output)
print(f"{args.output}: {image.shape[1]}x{image.shape[0]}, {image.stats['render_seconds']:.2f} s "
      f"on {image.stats['backend']}")
