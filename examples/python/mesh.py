"""A mesh for a 3D printer, the fogleman/sdf way: fogleman/sdf's own first example (a sphere cut
by a box, three cylinders carved out of it), composed with raymarch's operators and saved as an
STL file (or .ply, .obj, .glb, .3mf: the extension picks the format).

    python examples/python/mesh.py [--step 0.01] [-o out.stl]
"""
import argparse

import raymarch as rm

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--step", type=float, default=0.01, help="the grid's spacing")
parser.add_argument("-o", "--output", default="out.stl")
args = parser.parse_args()

f = rm.sphere(1) & rm.box(0.75)        # fogleman/sdf: sphere(1) & box(1.5), a box by its full size
c = rm.cylinder(0.5, 2)                # along z
f -= c | c.rotate(90, 0, 0) | c.rotate(0, 90, 0)   # fogleman/sdf: c.orient(X) | c.orient(Y) | ...

stats = f.save(args.output, step=args.step)
print(f"{args.output}: {stats['triangles']} triangles, {stats['vertices']} vertices, "
      f"{stats['bytes'] / 2**20:.1f} MiB in {stats['seconds']:.2f} s")
