#!/usr/bin/python3
"""Reference outputs of fathom's operations computed by independent code (scipy.ndimage with
mode='nearest', and short numpy programs for diffusion and equalize), on a 16³ crop of
../shared/data/vtk-headmr/HeadMRVolume.raw (48x62x42 u8). Run from anywhere:

    /usr/bin/python3 tests/ops/reference/make_references.py /work/shared/data

Each output is a little-endian float32 raw file, z slowest, x fastest, named after the case;
ReferenceTest.cpp lists the same cases. Two inputs: the u8 values as floats ("u8"), and
sqrt(v) * 1.7 in float32 ("f32", non-integer values; numpy and C++ both round sqrt and the
product correctly, so the C++ test rebuilds exactly the same floats).
"""
import math
import os
import sys

import numpy as np
from scipy import ndimage

CROP = (slice(13, 29), slice(20, 36), slice(16, 32))  # z, y, x
here = os.path.dirname(os.path.abspath(__file__))
data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "../../../../shared/data")

volume = np.fromfile(os.path.join(data, "vtk-headmr/HeadMRVolume.raw"), dtype=np.uint8).reshape(42, 62, 48)
crop_u8 = volume[CROP].astype(np.float32)
inputs = {"u8": crop_u8, "f32": (np.sqrt(crop_u8) * np.float32(1.7)).astype(np.float32)}


def gaussian(a, sigmas_xyz):
    sigmas = sigmas_xyz[::-1]
    radius = [int(math.ceil(4 * s)) for s in sigmas]
    return ndimage.gaussian_filter(a.astype(np.float64), sigma=sigmas, mode="nearest", truncate=4.0, radius=radius)


def gradient_magnitude(a):
    a = a.astype(np.float64)
    return np.sqrt(sum((ndimage.sobel(a, axis=axis, mode="nearest") / 32.0) ** 2 for axis in range(3)))


def laplacian_sharpen(a, c):
    a = a.astype(np.float64)
    return a - c * ndimage.laplace(a, mode="nearest")


def unsharp(a, k, size):
    return k * a.astype(np.float64) + (1 - k) * ndimage.uniform_filter(a.astype(np.float64), size, mode="nearest")


def diffusion(a, iterations, dt, conductance, function):
    """Perona-Malik explicit scheme, zero flux (edge padding), in float64."""
    image = a.astype(np.float64)
    for _ in range(iterations):
        padded = np.pad(image, 1, mode="edge")
        total = np.zeros_like(image)
        for axis in range(3):
            for shift in (-1, 1):
                neighbor = np.roll(padded, shift, axis=axis)[1:-1, 1:-1, 1:-1]
                difference = neighbor - image
                ratio = (difference / conductance) ** 2
                g = np.exp(-ratio) if function == "exp" else 1.0 / (1.0 + ratio)
                total += g * difference
        image = image + dt * total
    return image


def equalize(a, bins):
    low, high = float(a.min()), float(a.max())
    counts, edges = np.histogram(a, bins=bins, range=(low, high))
    cdf = np.cumsum(counts) / a.size
    centers = (edges[:-1] + edges[1:]) / 2
    return low + (high - low) * np.interp(a.astype(np.float64), centers, cdf)


CASES = {
    "median3": ("u8", lambda a: ndimage.median_filter(a, size=3, mode="nearest")),
    "median5_f32": ("f32", lambda a: ndimage.median_filter(a, size=5, mode="nearest")),
    "median7": ("u8", lambda a: ndimage.median_filter(a, size=7, mode="nearest")),
    "dilate3_f32": ("f32", lambda a: ndimage.grey_dilation(a, size=(3, 3, 3), mode="nearest")),
    "erode5": ("u8", lambda a: ndimage.grey_erosion(a, size=(5, 5, 5), mode="nearest")),
    "mean3_f32": ("f32", lambda a: ndimage.uniform_filter(a, 3, mode="nearest")),
    "mean5": ("u8", lambda a: ndimage.uniform_filter(a, 5, mode="nearest")),
    "gaussian1.5": ("u8", lambda a: gaussian(a, (1.5, 1.5, 1.5))),
    "gaussian_aniso_f32": ("f32", lambda a: gaussian(a, (0.8, 1.2, 2.0))),
    "laplacian_sharpen0.5": ("u8", lambda a: laplacian_sharpen(a, 0.5)),
    "unsharp2_size3": ("u8", lambda a: unsharp(a, 2.0, 3)),
    "gradient_magnitude": ("u8", gradient_magnitude),
    "diffusion_exp": ("u8", lambda a: diffusion(a, 5, 1.0 / 7.0, 10.0, "exp")),
    "diffusion_quadratic_f32": ("f32", lambda a: diffusion(a, 4, 0.1, 0.5, "quadratic")),
    "equalize256": ("u8", lambda a: equalize(a, 256)),
}

if __name__ == "__main__":
    for name, (source, function) in CASES.items():
        result = np.asarray(function(inputs[source]), dtype=np.float32)
        result.astype("<f4").tofile(os.path.join(here, name + ".f32"))
        print(f"{name}: from {source}, range [{result.min():.4f}, {result.max():.4f}]")
