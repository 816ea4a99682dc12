#!/usr/bin/python3
"""scipy.ndimage peers of fathom's operations on a 256³ float32 volume (uniform noise in
[0, 1000)), mode='nearest' like fathom. Prints one JSON object: {case: seconds} (best of a few
runs). scipy.ndimage is single-threaded. Usage: scipy_ops.py [edge] [--slow] (--slow adds the
median filters, which take seconds to minutes)."""
import json
import sys
import time

import numpy as np
from scipy import ndimage

edge = int(next((a for a in sys.argv[1:] if a.isdigit()), 256))
slow = "--slow" in sys.argv
volume = np.random.default_rng(42).uniform(0, 1000, size=(edge,) * 3).astype(np.float32)


def best(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


cases = {
    "gaussian_sigma1.5": (lambda: ndimage.gaussian_filter(volume, 1.5, mode="nearest", truncate=4.0), 3),
    "mean_3": (lambda: ndimage.uniform_filter(volume, 3, mode="nearest"), 3),
    "laplacian": (lambda: ndimage.laplace(volume, mode="nearest"), 3),
    "gradient_magnitude": (lambda: ndimage.generic_gradient_magnitude(volume, ndimage.sobel, mode="nearest"), 2),
    "dilate_3": (lambda: ndimage.grey_dilation(volume, size=(3, 3, 3), mode="nearest"), 2),
}
if slow:
    cases["median_3"] = (lambda: ndimage.median_filter(volume, size=3, mode="nearest"), 1)
print(json.dumps({name: best(function, repeats) for name, (function, repeats) in cases.items()}))
