"""Meshes of a scene's surface (Scene.mesh, Scene.save_mesh, Node.save): the engine's mesher,
marching cubes over the distance field in streamed bricks (docs/mesh.md). The arguments a
fogleman/sdf user knows work the same way: bounds=((x0, y0, z0), (x1, y1, z1)), step= (the voxel)
or samples= (grid points in the bounds)."""

import math
import numbers
import os


class Mesh:
    """A triangle mesh: vertices (N, 3) float32, faces (M, 3) uint32 (counter-clockwise seen
    from outside), normals (N, 3) float32 or None, colors (N, 3) uint8 (sRGB) or None, and
    stats (grid, counts, time). Unpacks as vertices, faces."""

    def __init__(self, d):
        self.vertices = d["vertices"]
        self.faces = d["faces"]
        self.normals = d.get("normals")
        self.colors = d.get("colors")
        self.stats = d["stats"]

    def __iter__(self):
        return iter((self.vertices, self.faces))

    def __len__(self):
        return 2

    def __repr__(self):
        return f"Mesh({len(self.vertices)} vertices, {len(self.faces)} triangles)"


def _bounds(bounds):
    if bounds is None:
        return None
    try:
        lo, hi = bounds
        b = [float(x) for x in lo] + [float(x) for x in hi]
    except (TypeError, ValueError):
        raise ValueError(f"bounds: expected ((x0, y0, z0), (x1, y1, z1)), got {bounds!r}") from None
    if len(b) != 6 or not all(math.isfinite(x) for x in b) or any(b[i + 3] <= b[i] for i in range(3)):
        raise ValueError(f"bounds: expected ((x0, y0, z0), (x1, y1, z1)) with each maximum above "
                         f"its minimum, got {bounds!r}")
    return b


def _positive(name, v):
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v) or v <= 0:
        raise ValueError(f"{name}: expected a number above 0, got {v!r}")
    return float(v)


def _voxel(bounds, step, samples, resolution):
    """The voxel: step (one number, or three: the finest is taken), or from samples (grid points
    in the bounds, fogleman/sdf's meaning), else 0 (the engine takes resolution)."""
    given = [k for k, v in (("step", step), ("samples", samples)) if v is not None]
    if len(given) > 1:
        raise TypeError("give step= or samples=, not both")
    if step is not None:
        if isinstance(step, (list, tuple)):
            if len(step) != 3:
                raise ValueError(f"step: expected a number or three, got {step!r}")
            return min(_positive("step", s) for s in step)
        return _positive("step", step)
    if samples is not None:
        n = _positive("samples", samples)
        if bounds is None:
            raise TypeError("samples= needs bounds= (or give step= or resolution=)")
        volume = (bounds[3] - bounds[0]) * (bounds[4] - bounds[1]) * (bounds[5] - bounds[2])
        return (volume / n) ** (1.0 / 3.0)
    if isinstance(resolution, bool) or not isinstance(resolution, numbers.Integral) or resolution < 2:
        raise ValueError(f"resolution: expected a whole number at least 2, got {resolution!r}")
    return 0.0


def _level(level):
    """None: the engine's default (0, or half a voxel for a scene with a fractal), as NaN."""
    if level is None:
        return float("nan")
    if isinstance(level, bool) or not isinstance(level, numbers.Real) or not math.isfinite(level):
        raise ValueError(f"level: expected a number, got {level!r}")
    return float(level)


def _sharp(sharp):
    if sharp is True:
        return 30.0
    if sharp is False or sharp is None:
        return 0.0
    if not isinstance(sharp, numbers.Real) or not 0 <= sharp <= 180:
        raise ValueError(f"sharp: expected True, False or degrees from 0 to 180, got {sharp!r}")
    return float(sharp)


def mesh(handle, bounds=None, *, step=None, samples=None, resolution=256, level=None, sharp=False,
         normals=True, colors=False, prune=True, threads=0, progress=None):
    b = _bounds(bounds)
    voxel = _voxel(b, step, samples, resolution)
    d = handle.mesh(b, voxel, int(resolution), _level(level), _sharp(sharp), bool(normals),
                    bool(colors), bool(prune), int(threads), progress)
    return Mesh(d)


def save(handle, path, bounds=None, *, step=None, samples=None, resolution=256, level=None,
         sharp=False, normals=True, colors=False, prune=True, threads=0, progress=None):
    path = os.fspath(path)
    b = _bounds(bounds)
    voxel = _voxel(b, step, samples, resolution)
    return handle.save_mesh(path, b, voxel, int(resolution), _level(level), _sharp(sharp),
                            bool(normals), bool(colors), bool(prune), int(threads), progress)
