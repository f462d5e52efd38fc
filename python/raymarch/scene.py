"""Scenes in Python: shapes, combinations, transforms, materials, camera, lights and settings.

Everything here builds the tree of the scene format (docs/scene-format.md) that the engine's
parser reads; the engine checks and compiles it, so a scene built in Python and the same scene
written as YAML are the same program (the tests compare the bytes).
"""

import copy
import math
import numbers
import os

from . import _core
from . import _mesh
from . import _rendering
from . import _yaml

COMBINATIONS = ("union", "intersection", "subtraction", "mix")
# A node's transforms and shaping operators apply in this order, innermost first, whatever order
# they are written in (offset and shell change the distance, the others the point).
_TRANSFORM_ORDER = ("extrude", "revolve", "offset", "shell", "elongate", "bend", "twist",
                    "circular_array", "repeat", "mirror", "scale", "rotate", "translate")
_MODIFIERS = _TRANSFORM_ORDER + ("material", "blend", "amount")



def _absolute_map_path(tree, directory):
    """An environment map named relative to its scene file, made absolute: the scene's text
    (to_yaml) then finds it from anywhere."""
    env = tree.get("environment") if isinstance(tree, dict) else None
    if not isinstance(env, dict) or "map" not in env:
        return
    m = env["map"]
    if isinstance(m, str) and not os.path.isabs(m):
        env["map"] = os.path.join(directory, m)
    elif isinstance(m, dict) and isinstance(m.get("file"), str) and not os.path.isabs(m["file"]):
        m["file"] = os.path.join(directory, m["file"])

class SceneError(ValueError):
    """A scene that cannot be read or compiled: the message names the file (or "<string>" for
    text, "<python>" for a scene built here), the line and the column, and what was expected."""

    def __init__(self, message, file="", line=0, column=0):
        super().__init__(message)
        self.file = file
        self.line = line
        self.column = column


_core._set_scene_error(SceneError)


def _number(name, v):
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        raise TypeError(f"{name}: expected a number, got {v!r}")
    v = float(v) if not isinstance(v, numbers.Integral) else int(v)
    if isinstance(v, float) and not math.isfinite(v):
        raise ValueError(f"{name}: expected a finite number, got {v!r}")
    return v


def _vector(name, v, n=3):
    if isinstance(v, numbers.Real) and not isinstance(v, bool):
        return [_number(name, v)] * n  # a scalar stands for all components
    try:
        items = list(v)
    except TypeError:
        raise TypeError(f"{name}: expected {n} numbers, got {v!r}") from None
    if len(items) != n:
        raise ValueError(f"{name}: expected {n} numbers, got {len(items)}")
    return [_number(f"{name}[{i}]", x) for i, x in enumerate(items)]


def _plain(v):
    """numpy arrays and scalars, tuples: into lists and Python numbers."""
    if hasattr(v, "tolist"):
        return v.tolist()
    if isinstance(v, tuple):
        return [_plain(x) for x in v]
    if isinstance(v, list):
        return [_plain(x) for x in v]
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    return v


class Material:
    """A material: color, specular, shininess, coloring (solid, orbit_trap, iterations, position),
    color2 or palette (colours, a list or an (N, 3) array, or {"at": t, "color": c} stops),
    color_scale, color_offset, and any key the scene format has (docs/scene-format.md). Given a
    name, scenes refer to it by name (Scene.materials); without one it is written inline."""

    def __init__(self, name=None, **keys):
        self.name = name
        self.keys = {k: _plain(v) for k, v in keys.items()}

    def to_tree(self):
        return dict(self.keys)

    def __repr__(self):
        args = ", ".join(f"{k}={v!r}" for k, v in self.keys.items())
        return f"Material({self.name!r}, {args})" if self.name else f"Material({args})"


class Node:
    """A node of the distance field: a shape (primitive or fractal) or a combination, with
    transforms and a material. Combine with | (union), & (intersection) and - (subtraction);
    transform with .translate() .rotate() .scale() .repeat() .mirror(); .smooth(k) blends a
    combination's children. Each transform applies after the ones before it in the chain."""

    def __init__(self, kind, params=None, children=None, modifiers=None):
        self.kind = kind
        self.params = params  # shapes: {name: value}
        self.children = children  # combinations: [Node]
        self.modifiers = dict(modifiers or {})

    # -- combinations -------------------------------------------------------------------------
    def _combine(self, kind, other):
        if not isinstance(other, Node):
            return NotImplemented
        if self.kind == kind and not self.modifiers:  # a | b | c: one union of three
            return Node(kind, children=self.children + [other])
        return Node(kind, children=[self, other])

    def __or__(self, other):
        return self._combine("union", other)

    def __and__(self, other):
        return self._combine("intersection", other)

    def __sub__(self, other):
        return self._combine("subtraction", other)

    def smooth(self, k):
        """The combination with its children joined smoothly over about k (the scene format's
        blend)."""
        if self.kind not in COMBINATIONS:
            raise TypeError(f"smooth() is for combinations (union, intersection, subtraction), "
                            f"not a {self.kind}")
        k = _number("smooth", k)
        if k < 0:
            raise ValueError(f"smooth: expected a number at least 0, got {k}")
        n = self._copy()
        n.modifiers["blend"] = k
        return n

    # -- transforms ---------------------------------------------------------------------------
    def _copy(self):
        return Node(self.kind, copy.deepcopy(self.params), self.children and list(self.children),
                    self.modifiers)

    def _with(self, key, value):
        # The scene format applies a node's transforms in a fixed order; a transform that must
        # come after one already on the node goes on a new node around it.
        rank = _TRANSFORM_ORDER.index(key)
        later = [k for k in self.modifiers if k in _TRANSFORM_ORDER and _TRANSFORM_ORDER.index(k) >= rank]
        n = Node("union", children=[self]) if later else self._copy()
        n.modifiers[key] = value
        return n

    def translate(self, *v):
        """Moves the node: translate(x, y, z) or translate([x, y, z])."""
        return self._with("translate", _vector("translate", v[0] if len(v) == 1 else v))

    def rotate(self, *angles, axis=None, angle=None):
        """Rotates the node about its origin, in degrees: rotate(x, y, z) (about x, then y, then
        z) or rotate(axis=[x, y, z], angle=a)."""
        if axis is not None or angle is not None:
            if angles or axis is None or angle is None:
                raise TypeError("rotate: give either three angles or both axis= and angle=")
            return self._with("rotate", {"axis": _vector("rotate.axis", axis),
                                         "angle": _number("rotate.angle", angle)})
        return self._with("rotate", _vector("rotate", angles[0] if len(angles) == 1 else angles))

    def scale(self, s):
        """Scales the node about its origin: by s (> 0), or by [sx, sy, sz] along the axes (the
        distance is then divided by the largest stretch, so it stays a bound)."""
        if isinstance(s, (list, tuple)):
            v = _vector("scale", s)
            if any(x <= 0 for x in v):
                raise ValueError(f"scale: expected numbers greater than 0, got {s!r}")
            return self._with("scale", v)
        s = _number("scale", s)
        if s <= 0:
            raise ValueError(f"scale: expected a number greater than 0, got {s}")
        return self._with("scale", s)

    # -- shaping operators (fogleman/sdf's names; angles in degrees, as rotate's) ---------------
    def twist(self, k):
        """Twists the node about z by k degrees per unit of height."""
        return self._with("twist", _number("twist", k))

    def bend(self, k):
        """Bends the node in the xz plane: the part at x turned by k degrees per unit of x."""
        return self._with("bend", _number("bend", k))

    def elongate(self, *v):
        """Pulls the node apart from its middle by 2v along each axis, filling the gap:
        elongate(x, y, z) or elongate([x, y, z]), each at least 0."""
        e = _vector("elongate", v[0] if len(v) == 1 else v)
        if any(x < 0 for x in e):
            raise ValueError(f"elongate: expected numbers at least 0, got {v!r}")
        return self._with("elongate", e)

    def shell(self, thickness):
        """Hollows the node to a shell of this thickness around its surface."""
        t = _number("shell", thickness)
        if t <= 0:
            raise ValueError(f"shell: expected a thickness greater than 0, got {t}")
        return self._with("shell", t)

    def offset(self, r):
        """Grows the node by r (shrinks it for r < 0)."""
        return self._with("offset", _number("offset", r))

    def extrude(self, h):
        """A flat shape (circle, rectangle, polygon, text) made a solid of thickness h, centred
        on the xy plane."""
        h = _number("extrude", h)
        if h <= 0:
            raise ValueError(f"extrude: expected a thickness greater than 0, got {h}")
        return self._with("extrude", h)

    def revolve(self, offset=0):
        """A flat shape spun about the z axis, its origin offset from the axis (its x becomes the
        distance from the axis, its y the height)."""
        return self._with("revolve", _number("revolve", offset))

    def dilate(self, r):
        """Grows the node by r (fogleman/sdf's dilate)."""
        return self.offset(r)

    def erode(self, r):
        """Shrinks the node by r (fogleman/sdf's erode)."""
        return self.offset(-_number("erode", r))

    def circular_array(self, count, offset=0):
        """count copies of the node around z, the first moved offset along x first."""
        if isinstance(count, bool) or not isinstance(count, numbers.Integral) or count < 1:
            raise ValueError(f"circular_array: expected a whole number at least 1, got {count!r}")
        n = self.translate(_number("circular_array.offset", offset), 0, 0) if offset else self
        return n._with("circular_array", int(count))

    def blend(self, other, k=0.5):
        """Between this node and other: (1 - k) of this one's distance and k of the other's."""
        return blend(self, other, k)

    def mirror(self, *axes):
        """Makes the node symmetric across the planes x = 0, y = 0 and/or z = 0:
        mirror("x"), mirror("x", "z")."""
        if len(axes) == 1 and isinstance(axes[0], (list, tuple)):
            axes = tuple(axes[0])
        if not axes or any(a not in ("x", "y", "z") for a in axes):
            raise ValueError(f"mirror: expected axes among 'x', 'y', 'z', got {axes!r}")
        return self._with("mirror", axes[0] if len(axes) == 1 else list(axes))

    def repeat(self, period, limit=None):
        """Repeats the node on a grid of the given period (0 on an axis: no repetition), limit
        copies on each side along each axis (None: unlimited)."""
        r = {"period": _vector("repeat.period", period)}
        if limit is not None:
            lim = _vector("repeat.limit", limit)
            if any(not float(x).is_integer() for x in lim):
                raise ValueError(f"repeat.limit: expected whole numbers, got {limit!r}")
            r["limit"] = [int(x) for x in lim]
        return self._with("repeat", r)

    def material(self, m=None, **keys):
        """The node's material: a Material, the name of one in Scene.materials, or its keys
        (material(color=[1, 0, 0]))."""
        if m is None and not keys:
            raise TypeError("material: give a Material, a name, or material keys")
        if keys:
            m = Material(**keys) if m is None else m
        n = self._copy()
        n.modifiers["material"] = m
        return n

    # -- the scene format ---------------------------------------------------------------------
    def to_tree(self):
        t = {}
        if self.kind in COMBINATIONS:
            t[self.kind] = [c.to_tree() for c in self.children]
        else:
            t[self.kind] = dict(self.params)
        for k, v in self.modifiers.items():
            if isinstance(v, Material):
                v = v.name if v.name else v.to_tree()
            t[k] = _plain(v)
        return t

    @staticmethod
    def from_tree(t):
        if not isinstance(t, dict):
            raise TypeError(f"a node is a map, not {t!r}")
        kinds = [k for k in t if k not in _MODIFIERS]
        if len(kinds) != 1:
            raise ValueError(f"a node has exactly one kind key, not {kinds}")
        kind = kinds[0]
        mods = {k: v for k, v in t.items() if k != kind}
        if kind in COMBINATIONS:
            return Node(kind, children=[Node.from_tree(c) for c in t[kind] or []], modifiers=mods)
        return Node(kind, params=dict(t[kind] or {}), modifiers=mods)

    def __repr__(self):
        if self.kind in COMBINATIONS:
            inner = ", ".join(repr(c) for c in self.children)
        else:
            inner = ", ".join(f"{k}={v!r}" for k, v in self.params.items())
        mods = "".join(f".{k}({v!r})" for k, v in self.modifiers.items())
        return f"{self.kind}({inner}){mods}"

    # -- the field itself ---------------------------------------------------------------------
    def distance(self, points):
        """The distance estimate of this node alone at an (N, 3) array of points."""
        return Scene(self).distance(points)

    def mesh(self, bounds=None, **kwargs):
        """This node's surface as a Mesh (Scene.mesh)."""
        return Scene(self).mesh(bounds, **kwargs)

    def save(self, path, bounds=None, **kwargs):
        """Writes this node's surface as a mesh file, its format from the extension (.stl,
        .ply, .obj, .glb, .3mf): node.save("out.stl", step=0.01) as in fogleman/sdf
        (Scene.save_mesh has the options)."""
        return Scene(self).save_mesh(path, bounds, **kwargs)


def _shape_factory(spec):
    name = spec["name"]
    params = spec["params"]

    def make(*args, **kwargs):
        if len(args) > len(params):
            raise TypeError(f"{name}() takes at most {len(params)} positional arguments "
                            f"({', '.join(p['name'] for p in params)}), got {len(args)}")
        given = {}
        for p, a in zip(params, args):
            given[p["name"]] = a
        for k, v in kwargs.items():
            if k in given:
                raise TypeError(f"{name}(): {k} given twice")
            given[k] = v
        known = {p["name"]: p for p in params}
        out = {}
        for k, v in given.items():
            p = known.get(k)
            if name == "fractal" and k in ("steps", "estimate", "formula"):  # a program's
                out[k] = [_plain(x) for x in v] if k == "steps" else v
                continue
            if (name, k) in (("polygon", "points"), ("polygon", "contours")):  # outlines
                out[k] = _plain(v)
                continue
            if (name, k) in (("text", "string"), ("text", "font")):
                if not isinstance(v, (str, os.PathLike)):
                    raise TypeError(f"text(): {k} is a string, not {v!r}")
                out[k] = os.fspath(v)
                continue
            if p is None:
                raise TypeError(f"{name}() has no parameter {k!r} (it has: "
                                f"{', '.join(known) or 'none'})")
            where = f"{name}.{k}"
            if p["type"] == "vec3":
                v = _vector(where, v, 3)
            elif p["type"] == "vec4":
                v = _vector(where, v, 4)
            else:
                v = _number(where, v)
                if p["type"] == "int":
                    if not float(v).is_integer():
                        raise ValueError(f"{where}: expected a whole number, got {v}")
                    v = int(v)
                lo, hi = p["min"], p["max"]
                if v < lo or v > hi or (p["exclusive_min"] and v == lo):
                    low = "greater than" if p["exclusive_min"] else "at least"
                    raise ValueError(f"{where}: expected a number {low} {lo:g} and at most "
                                     f"{hi:g}, got {v}")
            out[k] = v
        return Node(name, params=out)

    def default(p):
        d = [int(x) if p["type"] == "int" else x for x in p["default"]]
        return d if len(d) > 1 else d[0]

    doc = "\n".join(f"  {p['name']} ({p['type']}, default {default(p)}): {p['doc']}" for p in params)
    make.__name__ = name
    make.__doc__ = f"The {name} shape of the scene format.\n\nParameters, in order:\n{doc}"
    return make


SHAPES = {s["name"]: _shape_factory(s) for s in _core.shapes()}
if "fractal" in SHAPES:
    SHAPES["fractal"].__doc__ += """
  steps (list): the iteration program, one step() a step (docs/scene-format.md, fractal)
  estimate (str): linear, log, box, sphere, kleinian or plane
  formula (str): a named formula to start from (raymarch info --formulas), e.g. "apollonian"

    rm.fractal(steps=[rm.step("box_fold", limit=1), rm.step("sphere_fold"),
                      rm.step("scale", factor=2), rm.step("add_c")], iterations=16)
"""


def step(kind, *, iterations=None, every=None, repeat=None, **params):
    """One step of an iteration program (fractal(steps=[...])): its kind (box_fold, sphere_fold,
    abs_fold, plane_fold, rotate, scale, translate, menger_fold, sierpinski_fold,
    octahedral_fold, mandelbulb, quaternion_square, add_c, julia_c) and its parameters;
    iterations=[first, last] (from 1), every=n, repeat=k."""
    if not isinstance(kind, str):
        raise TypeError(f"step: the kind is a name such as 'box_fold', not {kind!r}")
    t = {kind: {k: _plain(v) for k, v in params.items()}}
    if iterations is not None:
        t["iterations"] = _plain(list(iterations))
    if every is not None:
        t["every"] = every
    if repeat is not None:
        t["repeat"] = repeat
    return t


def blend(a, b, k=0.5):
    """The shape between a and b: their distances mixed, (1 - k) a + k b (fogleman/sdf's
    blend; the scene format's mix)."""
    if not isinstance(a, Node) or not isinstance(b, Node):
        raise TypeError("blend: expected two nodes")
    k = _number("blend", k)
    if not 0 <= k <= 1:
        raise ValueError(f"blend: expected k from 0 to 1, got {k}")
    return Node("mix", children=[a, b], modifiers={"amount": k})


def _combination(kind):
    def make(*nodes, blend=0):
        if len(nodes) == 1 and isinstance(nodes[0], (list, tuple)):
            nodes = tuple(nodes[0])
        if not nodes or not all(isinstance(n, Node) for n in nodes):
            raise TypeError(f"{kind}() takes one or more nodes")
        n = Node(kind, children=list(nodes))
        return n.smooth(blend) if blend else n

    make.__name__ = kind
    make.__doc__ = {"union": "Everything in any of the nodes (the minimum of their distances).",
                    "intersection": "Only what is in every node (the maximum).",
                    "subtraction": "The first node minus all the others."}[kind]
    return make


union = _combination("union")
intersection = _combination("intersection")
subtraction = _combination("subtraction")


class Camera:
    """Where the image is seen from: position, target (or direction), up, fov (vertical, in
    degrees), aperture and focus_distance for depth of field."""

    def __init__(self, position=None, target=None, *, direction=None, up=None, fov=None,
                 aperture=None, focus_distance=None, **more):
        self.keys = {}
        for k, v in (("position", position), ("target", target), ("direction", direction),
                     ("up", up), ("fov", fov), ("aperture", aperture),
                     ("focus_distance", focus_distance)):
            if v is not None:
                self.keys[k] = _vector(f"camera.{k}", v) if k in ("position", "target", "direction", "up") else _number(f"camera.{k}", v)
        self.keys.update({k: _plain(v) for k, v in more.items()})

    def to_tree(self):
        return dict(self.keys)


class Light:
    """A light: Light("directional", direction=..., shadows="soft") or Light("point",
    position=..., intensity=4); color, intensity, shadows (hard, soft, none), softness."""

    def __init__(self, type="directional", **keys):
        if type not in ("directional", "point"):
            raise ValueError(f"light type: expected 'directional' or 'point', got {type!r}")
        self.keys = {"type": type, **{k: _plain(v) for k, v in keys.items()}}

    def to_tree(self):
        return dict(self.keys)


def directional_light(direction=(0.5, -0.8, 1), **keys):
    """A light infinitely far away, in the given direction (towards the light)."""
    return Light("directional", direction=_vector("light.direction", direction), **keys)


def point_light(position, **keys):
    """A light at a point; its light falls off with 1 / distance^2."""
    return Light("point", position=_vector("light.position", position), **keys)


class Scene:
    """A whole scene: the distance field (a Node, or a list of them: their union), camera,
    lights, environment (sky, ambient, ambient_occlusion, fog), named materials, render
    settings (width, height, spp, max_steps, epsilon, step_factor, exposure, gamma, seed, ...)
    and an animation section (a dict as in scene files).

        scene = Scene(sphere(1) | box(0.8).translate(1.5, 0, 0),
                      camera=Camera([0, -5, 2], [0, 0, 0], fov=40),
                      render={"width": 320, "height": 240, "spp": 4})
    """

    def __init__(self, object=None, *, objects=None, camera=None, lights=None, environment=None,
                 materials=None, render=None, animation=None):
        if (object is None) == (objects is None):
            raise TypeError("Scene: give exactly one of object and objects")
        if isinstance(object, (list, tuple)):
            object, objects = None, list(object)
        for n in ([object] if object is not None else objects):
            if not isinstance(n, Node):
                raise TypeError(f"Scene: the objects are nodes (sphere(), union(...), ...), not {n!r}")
        self.object = object
        self.objects = objects
        self.camera = camera
        self.lights = lights
        self.environment = dict(environment) if environment else None
        self.materials = dict(materials) if materials else {}
        self.render = dict(render) if render else {}
        self.animation = animation
        self._source = "<python>"
        self._handle = None
        self._handle_text = None

    # -- the scene format ---------------------------------------------------------------------
    def to_tree(self):
        t = {}
        if self.render:
            t["render"] = _plain(self.render)
        if self.camera is not None:
            t["camera"] = self.camera.to_tree() if isinstance(self.camera, Camera) else _plain(self.camera)
        if self.lights is not None:
            t["lights"] = [l.to_tree() if isinstance(l, Light) else _plain(l) for l in self.lights]
        if self.environment:
            t["environment"] = _plain(self.environment)
        if self.materials:
            t["materials"] = {name: (m.to_tree() if isinstance(m, Material) else _plain(m))
                              for name, m in self.materials.items()}
        if self.object is not None:
            t["object"] = self.object.to_tree()
        else:
            t["objects"] = [n.to_tree() for n in self.objects]
        if self.animation is not None:
            t["animation"] = _plain(self.animation)
        return t

    def to_yaml(self):
        """The scene as scene-file text (the engine reads it back as the same program)."""
        return _yaml.dump(self.to_tree())

    @classmethod
    def from_yaml(cls, path_or_text):
        """A scene from a scene file's path, or from its text. Raises SceneError (file, line,
        column) when it is not a valid scene."""
        if isinstance(path_or_text, os.PathLike) or (
                isinstance(path_or_text, str) and "\n" not in path_or_text
                and os.path.isfile(path_or_text)):
            path = os.fspath(path_or_text)
            with open(path, encoding="utf-8") as f:
                text, source = f.read(), path
        elif isinstance(path_or_text, str):
            if "\n" not in path_or_text and path_or_text.strip().lower().endswith((".yaml", ".yml")):
                raise FileNotFoundError(f"no scene file '{path_or_text}'")
            text, source = path_or_text, "<string>"
        else:
            raise TypeError("from_yaml takes a path or the scene's text")
        handle = _core.SceneHandle(text, source)  # checks it: SceneError with its location
        tree = _core.yaml_tree(text, source)
        if source != "<string>":
            _absolute_map_path(tree, os.path.dirname(os.path.abspath(source)))
        s = cls._from_tree(tree)
        s._source = source
        s._handle, s._handle_text = handle, s.to_yaml()
        return s

    @classmethod
    def _from_tree(cls, t):
        if not isinstance(t, dict):
            raise SceneError("a scene is a map at the top", "<string>")
        obj = Node.from_tree(t["object"]) if "object" in t else None
        objs = [Node.from_tree(n) for n in t["objects"]] if "objects" in t else None
        cam = Camera(**t["camera"]) if isinstance(t.get("camera"), dict) else t.get("camera")
        lights = ([Light(**l) if isinstance(l, dict) and "type" in l else l for l in t["lights"]]
                  if "lights" in t else None)
        mats = {k: Material(k, **v) if isinstance(v, dict) else v
                for k, v in (t.get("materials") or {}).items()}
        return cls(obj, objects=objs, camera=cam, lights=lights,
                   environment=t.get("environment"), materials=mats,
                   render=t.get("render"), animation=t.get("animation"))

    def _compiled(self):
        text = self.to_yaml()
        if self._handle is None or self._handle_text != text:
            self._handle = _core.SceneHandle(text, self._source if self._source != "<string>" else "<python>")
            self._handle_text = text
        return self._handle

    def check(self):
        """Reads and compiles the scene; raises SceneError when it is invalid."""
        self._compiled()
        return self

    def program(self, frame=None):
        """The compiled program's bytes (two scenes with equal bytes render alike)."""
        h = self._compiled()
        if frame is None:
            return h.program_bytes()
        return h.program_bytes_at(frame, _core.RenderRequest())

    @property
    def frames(self):
        """The animation's frame count (0: no animation section)."""
        return self._compiled().frames

    @property
    def fps(self):
        return self._compiled().fps

    def distance(self, points, *, packets=True, threads=0):
        """The distance estimate at an (N, 3) array of points (float32), evaluated by the kernel
        the renderer marches with, a SIMD packet at a time (packets=False: one point at a time,
        the reference)."""
        import numpy as np
        p = np.ascontiguousarray(np.asarray(points, dtype=np.float32))
        if p.ndim == 1 and p.shape[0] == 3:
            return self.distance(p[None, :], packets=packets, threads=threads)[0]
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"distance: expected points of shape (N, 3), got {p.shape}")
        return self._compiled().distance(p, packets, threads)

    def mesh(self, bounds=None, *, step=None, samples=None, resolution=256, level=None,
             sharp=False, normals=True, colors=False, prune=True, threads=0, progress=None):
        """The surface as a closed triangle mesh (a Mesh: vertices, faces, normals, colors),
        by marching cubes over the distance field (docs/mesh.md).

        bounds: ((x0, y0, z0), (x1, y1, z1)), the box meshed (the solid is cut and closed by
        it); None: the box around the scene's bounded objects (with none, the box the camera
        looks at). The grid: step= (its spacing),
        samples= (grid points in the bounds) or resolution= (cells along the longest side).
        level: mesh where the distance is this (> 0: a thicker solid; None: 0, or half a voxel
        for a scene with a fractal, whose estimate is often not signed inside). sharp: True (30
        degrees) or an angle: vertices on edges and corners sharper than it (CSG parts).
        colors: vertex colours from the materials. prune=False samples every point (the same
        mesh, slower).
        progress: called with the fraction done."""
        return _mesh.mesh(self._compiled(), bounds, step=step, samples=samples,
                          resolution=resolution, level=level, sharp=sharp, normals=normals,
                          colors=colors, prune=prune, threads=threads, progress=progress)

    def save_mesh(self, path, bounds=None, *, step=None, samples=None, resolution=256,
                  level=None, sharp=False, normals=True, colors=False, prune=True, threads=0,
                  progress=None):
        """Writes the surface as a mesh file, its format from the extension: .stl (binary),
        .ply (binary, with normals and colours), .obj, .glb (glTF) or .3mf. The options are
        mesh()'s; the file appears whole or not at all. Returns the statistics."""
        return _mesh.save(self._compiled(), path, bounds, step=step, samples=samples,
                          resolution=resolution, level=level, sharp=sharp, normals=normals,
                          colors=colors, prune=prune, threads=threads, progress=progress)

    def render(self, **kwargs):
        """raymarch.render(self, **kwargs)."""
        return _rendering.render(self, **kwargs)

    def _repr_png_(self):
        return _rendering.render(self, width=min(320, self._compiled().width))._repr_png_()
