#!/usr/bin/env python3
"""Writes examples/maps/studio.hdr: a procedural photo-studio environment map (equirectangular,
512 x 256, Radiance RGBE with run-length encoding) for image-based lighting. A dark room with a
warm floor, a large warm key softbox, a cool fill, a strip light overhead and a thin rim light;
the brightest texels are about 12 (linear), so reflections of the boxes stay bright after tone
mapping. Pure Python (no dependencies); the layout is raymarch's (src/render/environment.h):
rows from the zenith to the nadir, the centre column looking along +y, +z up.

Usage: scripts/make-studio-map.py [OUTPUT]   (default: examples/maps/studio.hdr)
"""
import math
import os
import sys

W, H = 512, 256


def direction(u, v):
    theta = v * math.pi
    phi = (0.5 - u) * 2.0 * math.pi + math.pi / 2.0
    return (math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta))


def unit(x, y, z):
    n = math.sqrt(x * x + y * y + z * z)
    return (x / n, y / n, z / n)


def toward(azimuth_deg, elevation_deg):
    a, e = math.radians(azimuth_deg), math.radians(elevation_deg)
    return (math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e))


def smoothstep(e0, e1, x):
    t = min(max((x - e0) / (e1 - e0), 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


class Softbox:
    """A rectangle seen from the origin: half sizes in tangent units (tan of the half angle)."""

    def __init__(self, azimuth, elevation, half_w, half_h, color, soft=0.08):
        self.c = toward(azimuth, elevation)
        up = (0.0, 0.0, 1.0)
        t1 = unit(up[1] * self.c[2] - up[2] * self.c[1], up[2] * self.c[0] - up[0] * self.c[2],
                  up[0] * self.c[1] - up[1] * self.c[0])
        self.t1 = t1
        self.t2 = (self.c[1] * t1[2] - self.c[2] * t1[1], self.c[2] * t1[0] - self.c[0] * t1[2],
                   self.c[0] * t1[1] - self.c[1] * t1[0])
        self.hw, self.hh, self.color, self.soft = half_w, half_h, color, soft

    def light(self, d):
        dc = sum(a * b for a, b in zip(d, self.c))
        if dc <= 0.0:
            return 0.0
        a = sum(p * q for p, q in zip(d, self.t1)) / dc
        b = sum(p * q for p, q in zip(d, self.t2)) / dc
        return (1.0 - smoothstep(self.hw - self.soft, self.hw, abs(a))) * \
               (1.0 - smoothstep(self.hh - self.soft, self.hh, abs(b)))


BOXES = [
    Softbox(-50.0, 32.0, 0.55, 0.38, (12.0, 10.8, 9.0)),   # key: warm, front left, high
    Softbox(130.0, 18.0, 0.35, 0.35, (2.2, 2.8, 3.6)),     # fill: cool, behind right
    Softbox(90.0, 80.0, 0.9, 0.12, (5.0, 5.0, 5.0), 0.05),  # strip light overhead
    Softbox(215.0, 8.0, 0.06, 0.6, (6.0, 5.5, 5.0), 0.03),  # rim: a tall thin strip
]


def radiance(d):
    x, y, z = d
    # The room: a dark grey wall brightening toward the horizon, a warm floor below.
    if z >= 0.0:
        wall = 0.06 + 0.10 * (1.0 - z) ** 3
        c = [wall * 0.95, wall * 0.97, wall * 1.05]
    else:
        f = 0.10 + 0.06 * (1.0 + z) ** 4
        c = [f * 1.1, f * 0.95, f * 0.8]
    for box in BOXES:
        k = box.light(d)
        if k > 0.0:
            c = [ci + k * bi for ci, bi in zip(c, box.color)]
    return c


def rgbe(c):
    m = max(c)
    if m < 1e-32:
        return (0, 0, 0, 0)
    mant, exp = math.frexp(m)
    scale = mant * 256.0 / m
    return (int(c[0] * scale), int(c[1] * scale), int(c[2] * scale), exp + 128)


def rle(values):
    """Radiance's run-length encoding of one channel of a scanline."""
    out = bytearray()
    i, n = 0, len(values)
    while i < n:
        run = 1
        while i + run < n and run < 127 and values[i + run] == values[i]:
            run += 1
        if run >= 4:
            out += bytes((128 + run, values[i]))
            i += run
            continue
        start = i
        while i < n and i - start < 128:
            if i + 3 < n and values[i] == values[i + 1] == values[i + 2] == values[i + 3]:
                break
            i += 1
        out += bytes((i - start,)) + bytes(values[start:i])
    return out


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(__file__), "..", "examples", "maps", "studio.hdr")
    data = bytearray(b"#?RADIANCE\n# raymarch scripts/make-studio-map.py\n"
                     b"FORMAT=32-bit_rle_rgbe\n\n")
    data += f"-Y {H} +X {W}\n".encode()
    for j in range(H):
        row = [rgbe(radiance(direction((i + 0.5) / W, (j + 0.5) / H))) for i in range(W)]
        data += bytes((2, 2, W >> 8, W & 255))
        for ch in range(4):
            data += rle([p[ch] for p in row])
    with open(path, "wb") as f:
        f.write(data)
    print(f"wrote {path} ({len(data)} bytes)")


if __name__ == "__main__":
    main()
