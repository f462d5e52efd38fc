"""raymarch: a fast ray-marching renderer for signed distance fields and 3D fractals.

Compose scenes with operators, render them to numpy arrays with the same engine as the command
line, and evaluate the distance field itself:

    import raymarch as rm
    shape = (rm.sphere(1) & rm.box(0.8)) - rm.cylinder(0.4, 2)
    image = rm.render(rm.Scene(shape.rotate(20, 0, 30), camera=rm.Camera([0, -4, 2])),
                      width=320, height=240, spp=4)
    image.save("shape.png")          # or image[..., :3] for the linear colour

docs/python.md has the tutorial; every shape, transform and key is the scene format's
(docs/scene-format.md).
"""

from . import _core
from ._mesh import Mesh
from .image import Image, render, render_frames
from .scene import (SHAPES, Camera, Light, Material, Node, Scene, SceneError, blend, directional_light,
                    intersection, point_light, step, subtraction, union)

__version__ = _core.version

# Every shape of the scene format as a function: sphere(radius), box(size, rounding), ...,
# mandelbulb(power, iterations, bailout), menger(iterations), mandelbox(...), julia(...).
globals().update(SHAPES)


def rounded_box(size, radius):
    """fogleman/sdf's rounded_box: a box with edges rounded by radius (size: its half extents,
    as box's)."""
    return box(size, rounding=radius)  # noqa: F821 (box comes from SHAPES)


def backends():
    """The renderers: (name, description, why it is unavailable here or "")."""
    return _core.backends()


__all__ = ["Camera", "Image", "Light", "Material", "Mesh", "Node", "Scene", "SceneError", "backends",
           "blend", "directional_light", "intersection", "point_light", "render", "render_frames",
           "rounded_box", "step", "subtraction", "union"] + sorted(SHAPES)
