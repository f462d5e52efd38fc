"""Rendering to numpy: the arrays are the command line's image for every example, the GIL is
released while the engine renders, Ctrl-C stops a render, and bad arguments raise."""
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import raymarch as rm
from conftest import EXAMPLES, ROOT


def display(linear, tone_map, gamma):
    """The display transform, written here independently of the engine: Stephen Hill's ACES fit
    (input scaled so that 18 % grey stays 18 %) or a clamp, then IEC 61966-2-1 sRGB or a power."""
    x = np.asarray(linear, dtype=np.float64)
    if tone_map == "aces":
        grey = 1.46193
        m_in = np.array([[0.59719, 0.35458, 0.04823], [0.07600, 0.90834, 0.01566],
                         [0.02840, 0.13383, 0.83777]])
        m_out = np.array([[1.60475, -0.53108, -0.07367], [-0.10208, 1.10813, -0.00605],
                          [-0.00327, -0.07276, 1.07602]])
        v = (x * grey) @ m_in.T
        v = (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.4329510) + 0.238081)
        x = v @ m_out.T
    x = np.clip(x, 0.0, 1.0)
    if gamma is not None:
        return x ** (1.0 / gamma)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1.0 / 2.4) - 0.055)

SMALL = 40  # pixels across: every example stays quick


def cli_png(cli, tmp_path, scene, *args):
    out = tmp_path / "cli.png"
    subprocess.run([cli, "render", str(scene), "--width", str(SMALL), "-q", "-o", str(out), *args],
                   check=True)
    return out


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_a_rendered_array_is_the_command_lines_png(path, cli, tmp_path):
    from PIL import Image as PILImage
    png = cli_png(cli, tmp_path, path)
    img = rm.render(str(path), width=SMALL)
    want = np.asarray(PILImage.open(png).convert("RGB"))
    assert img.shape == (want.shape[0], want.shape[1], 4) and img.dtype == np.float32
    np.testing.assert_array_equal(img.to_uint8(), want)
    # The linear array is that image before its display transform (docs/scene-format.md:
    # the ACES tone map unless tone_map: none, then the sRGB curve or 1 / gamma), within rounding.
    settings = rm.Scene.from_yaml(path).render
    encoded = display(img[..., :3], settings.get("tone_map", "aces"), settings.get("gamma")) * 255
    assert np.abs(encoded - want).max() <= 1.0
    # save() writes the command line's bytes
    mine = tmp_path / "mine.png"
    img.save(mine)
    assert mine.read_bytes() == png.read_bytes()


def test_auxiliary_arrays_and_stats():
    img = rm.render(rm.Scene(rm.sphere(1), camera=rm.Camera([0, -4, 0])), width=48, height=32)
    hit = img[..., 3] > 0
    assert 0 < hit.sum() < hit.size
    assert np.isinf(img.depth[~hit]).all() and np.isfinite(img.depth[hit]).all()
    assert np.allclose(img.depth[hit].min(), 3.0, atol=0.05)  # the sphere's front at 4 - 1
    n = np.linalg.norm(img.normal[hit], axis=1)
    assert np.allclose(n, 1.0, atol=1e-3)
    assert img.steps.shape == (32, 48) and (img.steps[hit] > 0).all()
    assert img.stats["width"] == 48 and img.stats["primary_rays"] == 48 * 32
    assert img.stats["backend"].startswith("cpu")
    assert img._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    # an EXR with every channel; a 16-bit PNG
    assert img.to_uint16().dtype == np.uint16


def test_passes_add_up_to_the_image():
    path = ROOT / "examples" / "glow_fog.yaml"
    scene = rm.Scene.from_yaml(path)
    scene.render["passes"] = True
    img = rm.render(scene, width=32, spp=2)
    assert img.passes is not None
    light = ["diffuse", "specular", "ambient", "reflection", "emission", "background", "fog"]
    total = sum(img.passes[k] for k in light)
    np.testing.assert_allclose(total, img[..., :3], rtol=1e-4, atol=1e-5)
    assert img.passes["emission"].max() > 0 and img.passes["fog"].max() > 0
    assert img.passes["material_id"].shape == img.shape[:2]
    assert rm.render(str(path), width=32, spp=1).passes is None


def test_the_aspect_ratio_is_kept_when_one_side_is_given():
    s = rm.Scene(rm.sphere(), render={"width": 64, "height": 32})
    assert rm.render(s, width=32).shape[:2] == (16, 32)
    assert rm.render(s, height=8).shape[:2] == (8, 16)


def test_animation_frames_are_the_command_lines(cli, tmp_path):
    from PIL import Image as PILImage
    scene = ROOT / "examples" / "mandelbulb_orbit.yaml"
    frames = list(rm.render_frames(str(scene), frames=[0, 7], width=SMALL, spp=1))
    assert [f.frame for f in frames] == [0, 7]
    out = tmp_path / "f7.png"
    subprocess.run([cli, "render", str(scene), "--frames", "7", "--width", str(SMALL), "--spp", "1",
                    "-q", "-o", str(out)], check=True)
    np.testing.assert_array_equal(frames[1].to_uint8(), np.asarray(PILImage.open(out).convert("RGB")))
    assert not np.array_equal(frames[0], frames[1])
    with pytest.raises(IndexError):
        list(rm.render_frames(str(scene), frames=[10 ** 6]))
    # A negative frame is an error, not the still (it once rendered the still without a word).
    for bad in (-5, -1):
        with pytest.raises(IndexError, match="numbered from 0"):
            rm.render(str(scene), frame=bad, width=SMALL, spp=1)
        with pytest.raises(IndexError, match="has frames 0 to 95"):
            list(rm.render_frames(str(scene), frames=[bad], width=SMALL, spp=1))
    for bad in (1.5, True, "3"):
        with pytest.raises(TypeError, match="frame number"):
            rm.render(str(scene), frame=bad, width=SMALL, spp=1)
    with pytest.raises(ValueError, match="no animation"):
        list(rm.render_frames(rm.Scene(rm.sphere())))


def test_the_gil_is_released_while_rendering():
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        start = count[0]
        t0 = time.perf_counter()
        rm.render(str(ROOT / "examples" / "mandelbulb.yaml"), width=480, threads=1)
        took = time.perf_counter() - t0
        during = count[0] - start
    finally:
        stop.set()
        t.join()
    assert took > 0.05
    assert during > 20000, f"the other thread ran {during} times in {took:.2f} s of rendering"


def test_ctrl_c_stops_a_render():
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        rm.render(str(ROOT / "examples" / "mandelbulb.yaml"), width=2000, spp=16, threads=1)
    assert time.perf_counter() - t0 < 10.0


def test_progress_is_reported():
    seen = []
    rm.render(rm.Scene(rm.mandelbulb()), width=120, height=90, threads=1, progress=seen.append)
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)
    with pytest.raises(ZeroDivisionError):
        rm.render(rm.Scene(rm.mandelbulb()), width=400, threads=1, progress=lambda f: 1 / 0)


def test_bad_render_arguments_raise():
    s = rm.Scene(rm.sphere())
    with pytest.raises(ValueError, match="width must be a whole number at least 1"):
        rm.render(s, width=0)
    with pytest.raises(ValueError, match="unknown backend 'quantum'"):
        rm.render(s, backend="quantum")
    with pytest.raises(ValueError, match="threads"):
        rm.render(s, threads=-1)
    with pytest.raises(TypeError, match="render"):
        rm.render(42)
    if any(name == "cuda" and why for name, _, why in rm.backends()):
        with pytest.raises(RuntimeError):
            rm.render(s, backend="cuda", width=8)
    with pytest.raises(OSError):
        rm.render(s, width=8).save("/no/such/dir/x.png")
    with pytest.raises(OSError, match="expected"):
        rm.render(s, width=8).save("image.jpeg")


def test_values_go_through_the_scene_readers_bounds(cli):
    # spp=100000 is refused as the command line's --spp 100000 is: the same rule, the same words.
    with pytest.raises(rm.SceneError) as e:
        rm.render(rm.Scene(rm.sphere(1)), spp=100000)
    mine = str(e.value)
    assert mine.startswith("spp=100000: error: render.spp:"), mine
    out = subprocess.run([cli, "render", "--spp", "100000", "-o", os.devnull], capture_output=True,
                         text=True)
    assert out.returncode != 0
    assert mine.split(": error: ", 1)[1] in out.stderr, (mine, out.stderr)
    with pytest.raises(rm.SceneError, match="width=2147483647: error: render.width"):
        rm.render(rm.Scene(rm.sphere(1)), width=0x7fffffff)


def test_progressive_rounds_give_the_image_of_one_pass():
    path = str(ROOT / "examples" / "path_traced.yaml")
    rounds = rm.render(path, width=24, height=16, spp=5, progressive=True)
    whole = rm.render(path, width=24, height=16, spp=5, progressive=False)
    assert np.array_equal(np.asarray(rounds), np.asarray(whole))
    assert rounds.stats["primary_rays"] == whole.stats["primary_rays"] == 24 * 16 * 5
    assert set(["de_evaluations", "features", "lane_utilization"]) <= set(rounds.stats)
    with pytest.raises(TypeError):
        rm.render(path, width=8, height=8, progressive="yes")
