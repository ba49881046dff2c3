#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""Writes the held-out rover maps that lmp's own terrain generators did not make (so that their
character differs from the training data's), as 16-bit grey PNGs: 10 m x 10 m at 2 cm.

  outdoor-10m.png  (--height-scale 1.4) smooth hills rising 0.8 m over the map, a 0.45 m wall,
                   a ramp up to a 0.3 m plateau, a 0.35 m deep pit and a curb
  yard-10m.png     (--height-scale 0.5) a yard of terraces at 0, 5, 10 and 15 cm, scattered rocks, a
                   kerbed path and a low wall

Run from the repository root: python3 maps/make_maps.py (numpy only; deterministic).
"""
import struct
import zlib

import numpy as np

CELLS, RES = 500, 0.02
x, y = np.meshgrid((np.arange(CELLS) + 0.5) * RES, (np.arange(CELLS) + 0.5) * RES)  # row = y


def write_png(path, heights, scale):
    """16-bit grey PNG, grey 65535 = `scale` metres (row 0 = y 0, as lmp reads PNGs)."""
    assert heights.min() >= 0 and heights.max() <= scale
    grey = np.round(heights / scale * 65535).astype(">u2")
    raw = b"".join(b"\x00" + grey[r].tobytes() for r in range(CELLS))
    chunk = lambda kind, data: struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", CELLS, CELLS, 16, 0, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(path, "wb").write(png)


def rectangle(cx, cy, angle, half_u, half_v):
    """(inside, u, v): the cells within a turned rectangle and their coordinates in its frame."""
    c, s = np.cos(angle), np.sin(angle)
    u, v = (x - cx) * c + (y - cy) * s, -(x - cx) * s + (y - cy) * c
    return (np.abs(u) <= half_u) & (np.abs(v) <= half_v), u, v


def outdoor():
    # Two broad hills and a hollow (Gaussians 1.2-2.2 m wide), 0.8 m from lowest to highest; the
    # features stand on them (sizes in metres above or below the ground where they are).
    h = 0.55 * np.exp(-((x - 3) ** 2 + (y - 7) ** 2) / (2 * 2.2**2))
    h += 0.45 * np.exp(-((x - 7.5) ** 2 + (y - 3) ** 2) / (2 * 1.8**2))
    h -= 0.2 * np.exp(-((x - 6.5) ** 2 + (y - 7.5) ** 2) / (2 * 1.2**2))
    h = (h - h.min()) / (h.max() - h.min()) * 0.8
    ground = h.copy()
    inside, _, _ = rectangle(5.2, 5.0, 1.2, 1.6, 0.1)  # a wall
    h[inside] = ground[inside] + 0.45
    inside, u, _ = rectangle(2.5, 2.5, 0.3, 1.6, 0.7)  # a ramp (u < 0) up to a plateau (u >= 0)
    rise = np.where(u >= 0, 0.3, np.clip(0.3 * (1 + u / 1.6), 0, 0.3))
    h = np.where(inside, ground + rise, h)
    r = np.hypot(x - 7.5, y - 7.0)  # a pit with a 0.2 m wall
    h -= 0.35 * np.clip((1.0 - r) / 0.2, 0, 1)
    inside, _, _ = rectangle(7.0, 1.2, -0.2, 2.0, 0.15)  # a curb, 6 cm
    h[inside] += 0.06
    return h - h.min()


def yard():
    rng = np.random.default_rng(4)
    # Terraces: levels 0, 5, 10 and 15 cm, separated by straight edges.
    h = np.where(x + 0.3 * y > 4.0, 0.05, 0.0) + np.where(y - 0.5 * x > 4.5, 0.10, 0.0)
    rocks = np.zeros_like(h)
    for _ in range(250):  # rocks: 5-20 cm across, 3-12 cm high
        cx, cy, size, height = rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0.05, 0.2), rng.uniform(0.03, 0.12)
        rocks = np.maximum(rocks, np.where(np.hypot(x - cx, y - cy) < size / 2, height, 0))
    built = np.zeros_like(h)
    for side in (-0.6, 0.6):  # a path 1.2 m wide between 8 cm kerbs
        inside, _, _ = rectangle(5.0 + side * np.sin(0.4), 5.0 - side * np.cos(0.4), 0.4, 4.0, 0.08)
        built[inside] = 0.08
    inside, _, _ = rectangle(2.0, 8.0, 1.9, 1.5, 0.12)  # a low wall, 25 cm
    built[inside] = 0.25
    h += np.where(built > 0, built, rocks)  # no rocks on the kerbs and the wall
    return h - h.min()


if __name__ == "__main__":
    write_png("maps/outdoor-10m.png", outdoor(), 1.4)
    write_png("maps/yard-10m.png", yard(), 0.5)
