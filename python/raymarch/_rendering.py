"""The engine's render call and the Image it returns: what both image.py (render(),
render_frames()) and scene.py (Scene.render) use, so that neither imports the other."""

import json
import numbers
import sys

import numpy as np

from . import _core


class Image(np.ndarray):
    """A rendered image: a float32 array of shape (H, W, 4), linear RGBA (the colour times the
    scene's exposure, alpha the fraction of samples that hit), as an EXR holds it. Also:

    - depth (H, W; +inf for the sky), normal (H, W, 3), steps (H, W), iterations (H, W): the
      auxiliary channels;
    - passes: with render.passes, a dict of the passes for compositing: the light passes by
      their EXR layer names (diffuse, specular, ambient, reflection, emission, background, fog,
      shadow: (H, W, 3), adding up to the RGB but shadow), and ao, material_id, trap (H, W) and
      position (H, W, 3) (the EXR's AO, materialID, trap and P); None without;
    - stats: timings and counters of the render;
    - to_uint8() / to_uint16(): the pixels of the PNG that save() writes (gamma-encoded);
    - save(path): PNG (8 or 16 bit, RGB or RGBA) or EXR with the engine's writers;
    - shows itself in Jupyter (_repr_png_).
    """

    def __array_finalize__(self, obj):
        if obj is None:
            return
        self._result = getattr(obj, "_result", None)
        self.depth = getattr(obj, "depth", None)
        self.normal = getattr(obj, "normal", None)
        self.steps = getattr(obj, "steps", None)
        self.iterations = getattr(obj, "iterations", None)
        self.passes = getattr(obj, "passes", None)
        self.stats = getattr(obj, "stats", None)
        self.frame = getattr(obj, "frame", None)

    @staticmethod
    def _from_result(result):
        a = result.arrays()
        img = a["rgba"].view(Image)  # a view of the engine's array: no copy
        img._result = result
        img.depth, img.normal = a["depth"], a["normal"]
        img.steps, img.iterations = a["steps"], a["iterations"]
        known = {"rgba", "depth", "normal", "steps", "iterations"}
        img.passes = {k: v for k, v in a.items() if k not in known} or None
        img.stats = json.loads(result.stats_json())
        img.frame = result.frame if result.frame >= 0 else None
        return img

    def _film(self):
        r = getattr(self, "_result", None)
        if r is None:
            raise ValueError("this array is not a rendered image (it was derived from one); "
                             "save the Image that render() returned")
        return r

    def to_uint8(self, alpha=False):
        """The 8-bit pixels of the PNG save() writes: (H, W, 3), or (H, W, 4) with alpha."""
        return self._film().png_samples(8, alpha)

    def to_uint16(self, alpha=False):
        """The 16-bit pixels of the PNG save(bit_depth=16) writes."""
        return self._film().png_samples(16, alpha)

    def save(self, path, bit_depth=8, alpha=False):
        """Writes a PNG (bit_depth 8 or 16; alpha: RGBA) or an EXR (every channel) by the file
        name's extension, atomically, with the engine's writers (the bytes the command line
        writes)."""
        self._film().save(str(path), bit_depth, alpha)

    def _repr_png_(self):
        import os
        import tempfile
        fd, path = tempfile.mkstemp(suffix=".png")
        os.close(fd)
        try:
            self.save(path)
            with open(path, "rb") as f:
                return f.read()
        finally:
            os.unlink(path)


def _request(width, height, spp, backend, threads):
    r = _core.RenderRequest()
    for name, v in (("width", width), ("height", height), ("spp", spp)):
        if v is not None:
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise ValueError(f"{name} must be a whole number at least 1, got {v!r}")
            setattr(r, name, int(v))
    if not isinstance(backend, str):
        raise TypeError(f"backend is a name such as 'auto', 'cpu' or 'cuda', not {backend!r}")
    r.backend = backend
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 0:
        raise ValueError(f"threads must be a whole number at least 0 (0: all cores), got {threads!r}")
    r.threads = int(threads)
    return r


def _progress_callback(progress, label):
    if progress is None or progress is False:
        return None
    if callable(progress):
        return progress
    if progress is True:
        def bar(f, _state={"last": -1}):
            n = int(f * 40)
            if n != _state["last"]:
                _state["last"] = n
                sys.stderr.write(f"\r{label} [{'#' * n}{'.' * (40 - n)}] {f * 100:5.1f}%")
                if f >= 1.0:
                    sys.stderr.write("\n")
                sys.stderr.flush()
        return bar
    raise TypeError("progress is True, False or a function taking the fraction done")


def _frame_number(frame):
    """The frame argument as the engine takes it: -1 for the still, else a frame from 0."""
    if frame is None:
        return -1
    if isinstance(frame, bool) or not isinstance(frame, numbers.Integral):
        raise TypeError(f"frame is a frame number (an integer from 0) or None, not {frame!r}")
    if frame < 0:
        raise IndexError(f"frame {frame}: frames are numbered from 0")
    return int(frame)


def render(scene, width=None, height=None, spp=None, backend="auto", threads=0, progress=False,
           frame=None, progressive=None):
    """Renders a Scene (raymarch.render() and Scene.render() both come here; raymarch.render
    documents the arguments) and returns its Image."""
    req = _request(width, height, spp, backend, threads)
    if progressive is not None:
        if not isinstance(progressive, bool):
            raise TypeError(f"progressive is True, False or None, not {progressive!r}")
        req.progressive = progressive
    number = _frame_number(frame)
    cb = _progress_callback(progress, "render" if frame is None else f"frame {frame}")
    result = scene._compiled().render(req, number, cb)
    return Image._from_result(result)
