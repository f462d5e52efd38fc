"""Meshes from Python: Scene.mesh's arrays against closed forms, every file format read back by
trimesh (an independent reader), fogleman/sdf's arguments, and nothing written on a failure."""
import math
import subprocess
import sys

import numpy as np
import pytest

import raymarch as rm
from conftest import EXAMPLES, ROOT

trimesh = pytest.importorskip("trimesh")


def as_trimesh(m):
    return trimesh.Trimesh(vertices=m.vertices, faces=m.faces, process=False)


def test_sphere_mesh_is_closed_with_the_sphere_volume_and_area():
    m = rm.sphere(1).mesh(resolution=128)
    v, f = m  # unpacks as vertices, faces
    assert v.dtype == np.float32 and v.shape[1] == 3 and f.shape[1] == 3
    t = as_trimesh(m)
    assert t.is_watertight and t.is_winding_consistent
    assert t.volume == pytest.approx(4 / 3 * math.pi, rel=2e-3)
    assert t.area == pytest.approx(4 * math.pi, rel=2e-3)
    # The normals are the field's gradient: outward unit vectors along the position.
    n = m.normals
    assert np.allclose(np.linalg.norm(n, axis=1), 1, atol=1e-5)
    assert np.min(np.sum(n * v / np.linalg.norm(v, axis=1)[:, None], axis=1)) > 0.999


def test_every_vertex_is_on_the_surface():
    scene = rm.Scene(rm.torus(1, 0.3) | rm.box(0.4).translate(0, 0, 0.5))
    m = scene.mesh(step=0.02)
    d = scene.distance(m.vertices)
    assert np.max(np.abs(d)) < 0.02 * 0.05


@pytest.mark.parametrize("ext", ["stl", "ply", "obj", "glb"])
def test_each_format_reads_back_the_same_closed_mesh(tmp_path, ext):
    node = (rm.sphere(1) & rm.box(0.75)) - rm.cylinder(0.5, 2)
    ref = as_trimesh(node.mesh(step=0.04))
    path = tmp_path / f"part.{ext}"
    stats = node.save(path, step=0.04)
    assert stats["triangles"] == len(ref.faces) and path.stat().st_size == stats["bytes"]
    t = trimesh.load(path, force="mesh", process=ext == "stl")  # STL stores no shared vertices
    assert len(t.faces) == len(ref.faces)
    assert t.is_watertight and t.is_winding_consistent
    assert t.volume == pytest.approx(ref.volume, rel=1e-5)
    if ext != "stl":
        assert len(t.vertices) == len(ref.vertices)  # welded as written
    if ext == "glb":  # glTF is y-up: the file turns the z-up mesh
        assert np.allclose(t.bounds[:, 1], ref.bounds[:, 2], atol=1e-5)


def test_ply_colours_are_the_materials():
    red = rm.sphere(1).material(color=[1, 0, 0])
    blue = rm.box(0.5).translate(2, 0, 0).material(color=[0, 0, 1])
    m = (red | blue).mesh(step=0.05, colors=True)
    left = m.vertices[:, 0] < 1.25  # the sphere ends at 1, the box begins at 1.5
    assert np.all(m.colors[left] == [255, 0, 0]) and np.all(m.colors[~left] == [0, 0, 255])


def test_a_scene_with_nothing_bounded_meshes_the_view():
    """A plane alone: the box the camera looks at (the default camera: 4 units from the origin)."""
    m = rm.plane().mesh(step=0.2)
    t = as_trimesh(m)
    assert t.is_watertight
    assert t.volume == pytest.approx(8 * 8 * 4, rel=0.01)  # the lower half (edges cut off)


def test_fractals_default_to_half_a_voxel():
    """The Mandelbox's estimate is not signed inside: at level 0 there is nothing to mesh."""
    box = rm.mandelbox()
    assert len(box.mesh(resolution=48, level=0).faces) == 0
    m = box.mesh(resolution=48)
    assert len(m.faces) > 1000 and as_trimesh(m).is_watertight


def test_fogleman_arguments_step_samples_bounds():
    node = rm.sphere(1)
    a = node.mesh(step=0.1)
    b = node.mesh(bounds=((-1.2, -1.2, -1.2), (1.2, 1.2, 1.2)), samples=24 ** 3)
    assert a.stats["cells"][0] == pytest.approx(2 / 0.1 + 2, abs=2)
    assert b.stats["cells"] == [26, 26, 26]  # 24 cells over the bounds, a margin cell each side
    half = node.mesh(bounds=((-2, -2, -2), (2, 2, 0)), step=0.05)
    assert as_trimesh(half).is_watertight  # cut by the bounds and closed there
    assert as_trimesh(half).volume == pytest.approx(2 / 3 * math.pi, rel=0.01)
    with pytest.raises(TypeError):
        node.mesh(step=0.1, samples=1000)
    for bad in [((0, 0, 0), (0, 1, 1)), ((0, 0), (1, 1)), "box", ((0, 0, 0), (1, 1, float("nan")))]:
        with pytest.raises(ValueError):
            node.mesh(bounds=bad)
    with pytest.raises(ValueError):
        node.mesh(step=-1)


def test_failures_write_nothing_and_keep_what_was_there(tmp_path):
    path = tmp_path / "keep.stl"
    path.write_bytes(b"mine")
    with pytest.raises(ValueError):  # no surface in the bounds
        rm.sphere(1).save(path, bounds=((5, 5, 5), (6, 6, 6)), step=0.1)
    with pytest.raises(ValueError):  # not a mesh format
        rm.sphere(1).save(tmp_path / "out.png", step=0.1)
    assert path.read_bytes() == b"mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.stl"]


def test_the_fogleman_style_example_writes_a_closed_stl(tmp_path):
    out = tmp_path / "out.stl"
    subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "mesh.py"), "--step", "0.03",
                    "-o", str(out)], check=True, cwd=tmp_path)
    t = trimesh.load(out)
    assert t.is_watertight and t.is_winding_consistent
    # The sphere-box intersection minus three cylinders of radius 0.5, by counting the solid's
    # cells on a fine grid (an independent estimate of the volume), slab by slab.
    n = 256
    g = ((np.arange(n) + 0.5) / (n / 2) - 1).astype(np.float32)
    x, y = np.meshgrid(g, g, indexing="ij")
    count = 0
    for z in g:
        inside = (x * x + y * y + z * z < 1) & (np.maximum(np.maximum(abs(x), abs(y)), abs(z)) < 0.75)
        inside &= (x * x + y * y >= 0.25) & (y * y + z * z >= 0.25) & (x * x + z * z >= 0.25)
        count += int(inside.sum())
    assert t.volume == pytest.approx(count / n ** 3 * 8, rel=0.01)


def test_shaping_operators_are_the_scene_formats():
    """Each fogleman/sdf-named method writes the scene format's key, and the field follows."""
    p = np.random.default_rng(4).uniform(-1.5, 1.5, (2000, 3)).astype(np.float32)
    r = np.linalg.norm(p.astype(np.float64), axis=1)
    assert np.allclose(rm.sphere(1).dilate(0.2).distance(p), r - 1.2, atol=1e-5)
    assert np.allclose(rm.sphere(1).erode(0.2).distance(p), r - 0.8, atol=1e-5)
    assert np.allclose(rm.sphere(1).shell(0.1).distance(p), np.abs(r - 1) - 0.05, atol=1e-5)
    box = rm.box(0.5)
    assert np.allclose(rm.sphere(1).blend(box, 0.25).distance(p),
                       0.75 * (r - 1) + 0.25 * box.distance(p), atol=1e-5)
    q = np.abs(p.astype(np.float64)) - [0.7, 0, 0]
    capsule = np.linalg.norm(np.maximum(q, 0) * [1, 1, 1] + np.minimum(q, 0) * [0, 1, 1], axis=1) - 0.5
    assert np.allclose(rm.sphere(0.5).elongate(0.7, 0, 0).distance(p), capsule, atol=1e-5)
    t = rm.box([0.6, 0.25, 0.9]).twist(60).to_tree()
    assert t["twist"] == 60
    assert rm.sphere(0.2).circular_array(6, offset=1).to_tree()["circular_array"] == 6
    assert rm.box(0.3).scale([2, 1, 0.5]).to_tree()["scale"] == [2, 1, 0.5]
    for bad in (lambda: rm.sphere(1).shell(0), lambda: rm.sphere(1).circular_array(0),
                lambda: rm.sphere(1).elongate(1, -1, 0), lambda: rm.sphere(1).scale([1, 0, 1]),
                lambda: rm.blend(rm.sphere(1), rm.box(1), 2)):
        with pytest.raises(ValueError):
            bad()


def test_a_twisted_part_meshes_closed_with_the_volume_kept():
    part = rm.box([0.6, 0.25, 0.9]).twist(60)
    t = as_trimesh(part.mesh(resolution=150))
    assert t.is_watertight and t.is_winding_consistent
    assert t.volume == pytest.approx(8 * 0.6 * 0.25 * 0.9, rel=0.01)


def test_sharp_keeps_a_cubes_area():
    m = rm.box(0.5).mesh(step=0.033, sharp=True)
    assert as_trimesh(m).area == pytest.approx(6.0, rel=1e-3)
    assert as_trimesh(rm.box(0.5).mesh(step=0.033)).area < 6 * 0.99


def test_flat_shapes_extruded_and_revolved():
    p = np.random.default_rng(6).uniform(-1.5, 1.5, (2000, 3)).astype(np.float32)
    assert np.allclose(rm.circle(0.6).extrude(1.4).distance(p),
                       rm.cylinder(0.6, 0.7).distance(p), atol=1e-5)
    assert np.allclose(rm.circle(0.25).revolve(1).distance(p), rm.torus(1, 0.25).distance(p),
                       atol=1e-5)
    square = rm.polygon(points=[[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])
    assert np.allclose(square.extrude(1).distance(p), rm.box(0.5).distance(p), atol=1e-5)


def test_text_meshes_closed():
    t = as_trimesh(rm.text(size=0.5, string="Hi").extrude(0.1).mesh(step=0.005))
    assert t.is_watertight and t.is_winding_consistent
    lo, hi = t.bounds
    assert hi[2] - lo[2] == pytest.approx(0.1, abs=0.006)
    assert 0.2 < hi[0] - lo[0] < 0.6  # two letters at half a unit
    with pytest.raises(rm.SceneError, match="font"):
        rm.Scene(rm.text(string="Hi", font="/no/such/font.ttf")).check()


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_every_example_scene_meshes_closed(path):
    m = rm.Scene.from_yaml(path).mesh(resolution=32)
    assert len(m.faces) > 20 and as_trimesh(m).is_watertight


def test_rounded_box_is_fogleman_sdfs():
    p = np.random.default_rng(8).uniform(-1, 1, (500, 3)).astype(np.float32)
    assert np.allclose(rm.rounded_box([0.5, 0.4, 0.3], 0.1).distance(p),
                       rm.box([0.5, 0.4, 0.3], rounding=0.1).distance(p))
