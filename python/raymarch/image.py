"""Rendering to numpy: render(), render_frames() and the Image they return."""

import numpy as np

from . import _rendering
from ._rendering import Image  # noqa: F401 (this module's Image; Scene.render returns it too)
from .scene import Node, Scene


def _as_scene(scene):
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, Node):
        return Scene(scene)
    if isinstance(scene, str):
        return Scene.from_yaml(scene)
    raise TypeError(f"render() takes a Scene, a Node or a scene file's path, not {type(scene).__name__}")


def render(scene, width=None, height=None, spp=None, backend="auto", threads=0, progress=False,
           frame=None, progressive=None):
    """Renders a scene (a Scene, a Node, or a scene file's path) and returns an Image: a
    float32 numpy array (H, W, 4) with depth, normal, steps and iterations as attributes.

    width, height, spp: override the scene's (one of width and height keeps the aspect ratio).
    backend: "auto" (the GPU if there is one, else the CPU), "cpu", "cpu-scalar", "cuda",
    "hybrid". threads: CPU threads, 0 for all. progress: True for a bar on stderr, or a
    function called with the fraction done. frame: a frame of the scene's animation.
    progressive: render the samples in rounds of 1, 1, 2, 4, ... per pixel, as the command line
    does (None: for path-traced scenes); the image is the same either way.

    Values go through the scene reader's checks: spp=100000 is refused as --spp 100000 is.

    The GIL is released while the engine renders; Ctrl-C stops the render and raises
    KeyboardInterrupt.
    """
    return _rendering.render(_as_scene(scene), width, height, spp, backend, threads, progress,
                             frame, progressive)


def render_frames(scene, frames=None, width=None, height=None, spp=None, backend="auto",
                  threads=0, progress=False):
    """Renders frames of the scene's animation section one after another, yielding an Image per
    frame (its .frame is the frame number). frames: an iterable of frame numbers, default all."""
    s = _as_scene(scene)
    count = s.frames
    if count == 0:
        raise ValueError("the scene has no animation section (see docs/scene-format.md, animation)")
    todo = range(count) if frames is None else list(frames)
    for f in todo:
        if not isinstance(f, (int, np.integer)) or not 0 <= f < count:
            raise IndexError(f"frame {f!r}: the animation has frames 0 to {count - 1}")
    for f in todo:
        yield render(s, width=width, height=height, spp=spp, backend=backend, threads=threads,
                     progress=progress, frame=int(f))
