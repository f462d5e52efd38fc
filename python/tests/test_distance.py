"""Scene.distance: closed forms, the packet path against the per-point reference, and an
independent double-precision Mandelbulb estimator."""
import numpy as np
import pytest

import raymarch as rm


def points(n, scale=3.0, seed=1):
    return (np.random.default_rng(seed).random((n, 3)) * 2 - 1) * scale


def test_sphere_and_box_are_their_closed_forms():
    p = points(1000)
    d = rm.Scene(rm.sphere(1.5)).distance(p)
    assert d.dtype == np.float32 and d.shape == (1000,)
    np.testing.assert_allclose(d, np.linalg.norm(p, axis=1) - 1.5, atol=2e-6)
    half = np.array([0.5, 1.0, 1.5])
    q = np.abs(p) - half
    box = np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)
    np.testing.assert_allclose(rm.Scene(rm.box(half)).distance(p), box, atol=2e-6)
    # a moved sphere: the transform is applied too; one point gives a scalar
    assert rm.sphere(1).translate(2, 0, 0).distance([2, 0, 0]) == pytest.approx(-1.0, abs=1e-6)


@pytest.mark.parametrize("node", [rm.mandelbulb(), rm.menger(5), rm.mandelbox(), rm.julia(),
                                  (rm.sphere(1) | rm.box(0.7).translate(1, 0, 0)).smooth(0.3)],
                         ids=["mandelbulb", "menger", "mandelbox", "julia", "smooth-union"])
def test_the_packet_path_gives_the_reference_paths_numbers(node):
    p = points(4099, 2.5)  # not a multiple of any packet width
    s = rm.Scene(node)
    packet = s.distance(p)
    scalar = s.distance(p, packets=False)
    np.testing.assert_array_equal(packet, scalar)
    np.testing.assert_array_equal(s.distance(p, threads=1), packet)


def bulb_de(p, power=8, iterations=22, bailout=2.5):
    """The Mandelbulb's estimator in double precision, written from the formula."""
    out = np.empty(len(p))
    for k, c in enumerate(p):
        z = c.copy()
        dr, r = 1.0, 0.0
        for _ in range(iterations):
            r = np.linalg.norm(z)
            if r > bailout:
                break
            theta = np.arccos(z[2] / r) if r > 0 else 0.0
            phi = np.arctan2(z[1], z[0])
            dr = power * r ** (power - 1) * dr + 1.0
            zr = r ** power
            theta *= power
            phi *= power
            z = zr * np.array([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi),
                               np.cos(theta)]) + c
        out[k] = 0.5 * np.log(r) * r / dr
    return out


def test_the_mandelbulb_matches_a_double_precision_estimator():
    # Inside the bounding sphere (radius 2^(1/7) at power 8), where the estimator itself runs;
    # outside it the kernel returns a cheaper bound (src/sdf/fractals/mandelbulb.h).
    p = points(600, 1.1, seed=7)
    p = p[np.linalg.norm(p, axis=1) < 1.09][:300]
    want = bulb_de(p)
    got = rm.Scene(rm.mandelbulb()).distance(p).astype(np.float64)
    far = np.abs(want) > 1e-3  # near the surface float rounding decides more
    assert far.sum() > 200
    np.testing.assert_allclose(got[far], want[far], rtol=2e-3, atol=1e-5)


def test_bad_points_raise():
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        rm.Scene(rm.sphere()).distance(np.zeros((4, 2)))
