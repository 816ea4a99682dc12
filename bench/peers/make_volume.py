"""Writes the benchmark volume (256^3 u8 raw, x fastest) that bench/bench_render.cpp generates."""
import sys
import numpy as np

n = 256
u = np.linspace(-1, 1, n)
z, y, x = np.meshgrid(u, u, u, indexing="ij")
r = np.sqrt(x * x + y * y + z * z)
value = 0.8 * np.exp(-(((r - 0.6) / 0.05) ** 2))
for c in [(0.2, 0.1, 0), (-0.3, 0.2, 0.1), (0, -0.3, -0.2), (0.1, 0.1, 0.35)]:
    value += 0.6 * np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / 0.02)
value += np.where(r < 0.6, 0.1 * (np.sin(8 * x) * np.sin(8 * y) * np.sin(8 * z)) ** 2, 0)
np.floor(255 * np.clip(value, 0, 1)).astype(np.uint8).tofile(sys.argv[1])
