"""Scenes built in Python are the programs of the same scenes written as YAML; every example
file reads back through Scene.from_yaml / to_yaml as the same program; bad input raises."""
import math

import pytest

import raymarch as rm
from conftest import EXAMPLES, ROOT


def same(scene, yaml_text):
    return scene.program() == rm.Scene.from_yaml(yaml_text).program()


def test_operators_build_the_program_of_the_equivalent_yaml():
    shape = (rm.sphere(1) | rm.box([0.5, 0.5, 0.5]).translate(1, 0, 0)).smooth(0.2).rotate(0, 0, 30)
    assert same(rm.Scene(shape), """
object:
  union:
    - sphere: {radius: 1}
    - box: {size: [0.5, 0.5, 0.5]}
      translate: [1, 0, 0]
  blend: 0.2
  rotate: [0, 0, 30]
""")
    carved = (rm.box(1, rounding=0.1) & rm.sphere(1.3)) - rm.cylinder(0.5, 2).rotate(axis=[1, 0, 0], angle=90)
    assert same(rm.Scene(carved.material(color=[0.8, 0.2, 0.1])), """
object:
  subtraction:
    - intersection:
        - box: {size: [1, 1, 1], rounding: 0.1}
        - sphere: {radius: 1.3}
    - cylinder: {radius: 0.5, half_height: 2}
      rotate: {axis: [1, 0, 0], angle: 90}
  material: {color: [0.8, 0.2, 0.1]}
""")
    grid = rm.sphere(0.3).repeat([1, 1, 0], limit=[3, 3, 0]).mirror("x", "z").scale(2)
    assert same(rm.Scene(grid), """
object:
  sphere: {radius: 0.3}
  repeat: {period: [1, 1, 0], limit: [3, 3, 0]}
  mirror: [x, z]
  scale: 2
""")
    # a | b | c is one union of three; fractals take their parameters by name or position
    three = rm.mandelbulb(9, iterations=12) | rm.menger(4).translate(3, 0, 0) | rm.julia(c=[0.1, 0.2, 0.3, 0.4])
    assert same(rm.Scene(three), """
object:
  union:
    - mandelbulb: {power: 9, iterations: 12}
    - menger: {iterations: 4}
      translate: [3, 0, 0]
    - julia: {c: [0.1, 0.2, 0.3, 0.4]}
""")
    assert not same(rm.Scene(three), "object: {mandelbulb: {power: 9, iterations: 13}}")


def test_transforms_apply_in_the_order_they_are_called():
    # translate, then rotate: rotating the moved node about the origin (a nested node in YAML)
    moved_then_turned = rm.Scene(rm.box(0.5).translate(2, 0, 0).rotate(0, 0, 90))
    assert same(moved_then_turned, """
object:
  union:
    - box: {size: [0.5, 0.5, 0.5]}
      translate: [2, 0, 0]
  rotate: [0, 0, 90]
""")
    # rotate, then translate: one node (the format's own order)
    assert same(rm.Scene(rm.box(0.5).rotate(0, 0, 90).translate(2, 0, 0)), """
object:
  box: {size: [0.5, 0.5, 0.5]}
  rotate: [0, 0, 90]
  translate: [2, 0, 0]
""")
    # and the field shows it: the box moved to x = 2 then turned lies on the y axis
    d = moved_then_turned.distance([[0, 2, 0], [2, 0, 0]])
    assert d[0] < -0.4 and d[1] > 1.0


def test_a_whole_scene_matches_its_yaml():
    scene = rm.Scene(
        objects=[rm.plane().material("ground"), rm.sphere(0.8).translate(0, 0, 0.8).material("clay")],
        camera=rm.Camera([3, -5, 2.5], [0, 0, 0.6], fov=40),
        lights=[rm.directional_light([0.6, -0.4, 1], intensity=1.1, shadows="soft"),
                rm.point_light([-2, -2, 3], color=[0.5, 0.6, 1.0], intensity=4, shadows="none")],
        environment={"ambient": [0.15, 0.17, 0.2], "ambient_occlusion": {"strength": 1, "distance": 0.3}},
        materials={"clay": rm.Material(color=[0.8, 0.45, 0.3], specular=0.2),
                   "ground": rm.Material(color=[0.35, 0.35, 0.33], specular=0)},
        render={"width": 64, "height": 36, "spp": 4})
    assert same(scene, """
render: {width: 64, height: 36, spp: 4}
camera: {position: [3, -5, 2.5], target: [0, 0, 0.6], fov: 40}
lights:
  - {type: directional, direction: [0.6, -0.4, 1], intensity: 1.1, shadows: soft}
  - {type: point, position: [-2, -2, 3], color: [0.5, 0.6, 1.0], intensity: 4, shadows: none}
environment:
  ambient: [0.15, 0.17, 0.2]
  ambient_occlusion: {strength: 1, distance: 0.3}
materials:
  clay: {color: [0.8, 0.45, 0.3], specular: 0.2}
  ground: {color: [0.35, 0.35, 0.33], specular: 0}
objects:
  - plane: {}
    material: ground
  - sphere: {radius: 0.8}
    translate: [0, 0, 0.8]
    material: clay
""")


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_every_example_round_trips_through_python(path, monkeypatch):
    s = rm.Scene.from_yaml(path)
    text = s.to_yaml()
    back = rm.Scene.from_yaml(text)
    assert back.program() == s.program()
    # A scene's text names files (environment maps) relative to the working directory.
    monkeypatch.chdir(path.parent)
    assert rm.Scene.from_yaml(path.read_text()).program() == s.program()
    assert back.to_yaml() == text
    if s.frames:
        for f in (0, s.frames // 2, s.frames - 1):
            assert back.program(frame=f) == s.program(frame=f)


def test_scene_errors_carry_the_file_line_and_column():
    bad = ROOT / "tests" / "scenes" / "bad" / "negative_radius.yaml"
    with pytest.raises(rm.SceneError) as e:
        rm.Scene.from_yaml(bad)
    assert e.value.file == str(bad)
    assert (e.value.line, e.value.column) == (3, 20)
    assert "object.sphere.radius: expected a number greater than 0" in str(e.value)
    with pytest.raises(rm.SceneError) as e:
        rm.Scene.from_yaml("camera:\n  fov: [1, 2\n")
    assert e.value.file == "<string>" and e.value.line == 3
    with pytest.raises(rm.SceneError, match=r"camera\.fov"):
        rm.Scene(rm.sphere(), camera=rm.Camera(fov=500)).check()
    with pytest.raises(FileNotFoundError):
        rm.Scene.from_yaml("no/such/scene.yaml")


def test_scene_text_is_held_to_the_limits_of_a_scene_file():
    # The same guard as the command line's: a cycle, a second document, an alias bomb.
    with pytest.raises(rm.SceneError, match="alias inside the list or map it names"):
        rm.Scene.from_yaml("object: &a {union: [{sphere: {}}, *a]}\n")
    with pytest.raises(rm.SceneError, match="one YAML document") as e:
        rm.Scene.from_yaml("object: {sphere: {}}\n---\nobject: {box: {}}\n")
    assert e.value.line == 2  # the "---" that starts it
    bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
    for i, name in enumerate("bcdefg"):
        prev = "abcdefg"[i]
        bomb += f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 10) + "]\n"
    with pytest.raises(rm.SceneError, match="more than 1,000,000 values"):
        rm.Scene.from_yaml(bomb)


def test_bad_arguments_raise_clear_errors():
    with pytest.raises(ValueError, match=r"sphere\.radius: expected a number greater than 0"):
        rm.sphere(-1)
    with pytest.raises(TypeError, match=r"sphere\.radius: expected a number"):
        rm.sphere("big")
    with pytest.raises(TypeError, match=r"no parameter 'size'"):
        rm.sphere(size=1)
    with pytest.raises(ValueError, match=r"box\.size: expected 3 numbers, got 2"):
        rm.box([1, 2])
    with pytest.raises(ValueError, match=r"whole number"):
        rm.menger(2.5)
    with pytest.raises(TypeError, match="smooth"):
        rm.sphere().smooth(0.1)
    with pytest.raises(ValueError, match="scale"):
        rm.sphere().scale(0)
    with pytest.raises(ValueError, match="mirror"):
        rm.sphere().mirror("w")
    with pytest.raises(TypeError, match="exactly one of object and objects"):
        rm.Scene()
    with pytest.raises(ValueError, match="finite"):
        rm.sphere().translate(math.inf, 0, 0)
    with pytest.raises(TypeError):
        rm.sphere() | 3


def test_every_shape_of_the_format_is_a_function():
    names = {s["name"] for s in rm._core.shapes()}
    assert {"sphere", "plane", "box", "torus", "cylinder", "capsule", "mandelbulb", "menger",
            "mandelbox", "julia"} <= names
    for n in names:
        node = getattr(rm, n)()
        assert node.kind == n
        rm.Scene(node).check()


def test_an_iteration_program_is_its_yaml():
    box = rm.fractal(iterations=16, steps=[rm.step("box_fold", limit=1), rm.step("sphere_fold"),
                                           rm.step("scale", factor=2), rm.step("add_c"),
                                           rm.step("rotate", angles=[0, 0, 10], every=2)])
    assert same(rm.Scene(box), """
object:
  fractal:
    iterations: 16
    steps:
      - box_fold: {limit: 1}
      - sphere_fold: {}
      - scale: {factor: 2}
      - add_c: {}
      - rotate: {angles: [0, 0, 10]}
        every: 2
""")
    with pytest.raises(rm.SceneError, match=r"steps\[0\]: expected a step kind"):
        rm.Scene(rm.fractal(steps=[rm.step("spin")])).check()


def test_a_palette_passes_through_as_lists_arrays_or_stops():
    np = pytest.importorskip("numpy")
    colors = np.array([[0.02, 0.03, 0.12], [0.05, 0.45, 0.5], [0.95, 0.6, 0.15]])
    bulb = rm.mandelbulb().material(coloring="orbit_trap", palette=colors, palette_repeat=True,
                                    color_scale=2.5)
    assert same(rm.Scene(bulb), """
object:
  mandelbulb: {}
  material: {coloring: orbit_trap, palette: [[0.02, 0.03, 0.12], [0.05, 0.45, 0.5], [0.95, 0.6, 0.15]],
             palette_repeat: true, color_scale: 2.5}
""")
    stops = [{"at": 0, "color": [1, 0, 0]}, {"at": 0.7, "color": (0, 0, 1)}]
    ball = rm.sphere().material(coloring="position", color_axis=[0, 0, 1], palette=stops)
    assert same(rm.Scene(ball), """
object:
  sphere: {}
  material: {coloring: position, color_axis: [0, 0, 1],
             palette: [{at: 0, color: [1, 0, 0]}, {at: 0.7, color: [0, 0, 1]}]}
""")
    with pytest.raises(rm.SceneError, match=r"palette: expected a list of 2 to 16 colours"):
        rm.Scene(rm.sphere().material(coloring="orbit_trap", palette=[[1, 0, 0]])).check()
