"""Today's workflow after a parameter change, for bench/bench_first_image's chain: scipy.ndimage
recomputes median 3^3 -> gaussian (sigma 1.8, truncated at 4 sigma) -> laplacian sharpening
(V - 0.5 * laplace(V)) on the whole 256^3 volume (mode 'nearest', float32, single-threaded as scipy
is), then VTK's vtkFixedPointVolumeRayCastMapper renders it once, 512x512, with the settings of
vtk_render.py and the opacity table named. Prints one JSON line per table: seconds to filter, to
render (including VTK's first-frame preparation), and in all.
Usage: scipy_vtk_edit.py VOLUME.raw THREADS"""
import json
import sys
import time

import numpy as np
import scipy.ndimage as ndimage
import vtk

from vtk_scene import image_of, scene

path, threads = sys.argv[1], int(sys.argv[2])
n = 256
source = np.fromfile(path, dtype=np.uint8).reshape(n, n, n).astype(np.float32)
tables = {"translucent": [(0, 0), (40, 0), (255, 0.3)], "opaque": [(0, 0), (40, 0), (120, 1)]}


def render(values, points):
    window, _ = scene(image_of(values.ravel(), n, vtk.VTK_FLOAT, deep=False), points, threads)
    window.Render()


for table, points in tables.items():
    start = time.perf_counter()
    values = ndimage.median_filter(source, size=3, mode="nearest")
    values = ndimage.gaussian_filter(values, sigma=1.8, truncate=4.0, mode="nearest")
    values = values - np.float32(0.5) * ndimage.laplace(values, mode="nearest")
    filtered = time.perf_counter()
    render(np.ascontiguousarray(values, dtype=np.float32), points)
    done = time.perf_counter()
    print(json.dumps({"table": table, "filter_s": filtered - start, "render_s": done - filtered, "edit_s": done - start}))
    sys.stdout.flush()
