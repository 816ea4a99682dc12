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
from vtk.util import numpy_support

path, threads = sys.argv[1], int(sys.argv[2])
n = 256
source = np.fromfile(path, dtype=np.uint8).reshape(n, n, n).astype(np.float32)
tables = {"translucent": [(0, 0), (40, 0), (255, 0.3)], "opaque": [(0, 0), (40, 0), (120, 1)]}


def render(values, points):
    image = vtk.vtkImageData()
    image.SetDimensions(n, n, n)
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(values.ravel(), deep=False, array_type=vtk.VTK_FLOAT))
    color = vtk.vtkColorTransferFunction()
    for t, rgb in [(0.0, (0.267004, 0.004874, 0.329415)), (0.25, (0.229739, 0.322361, 0.545706)),
                   (0.5, (0.127568, 0.566949, 0.550556)), (0.75, (0.369214, 0.788888, 0.382914)),
                   (1.0, (0.993248, 0.906157, 0.143936))]:
        color.AddRGBPoint(255 * t, *rgb)
    opacity = vtk.vtkPiecewiseFunction()
    for value, alpha in points:
        opacity.AddPoint(value, alpha)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    prop.SetAmbient(0.25)
    prop.SetDiffuse(0.7)
    prop.SetSpecular(0.3)
    prop.SetSpecularPower(24)
    mapper = vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputData(image)
    mapper.SetSampleDistance(0.5)
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetNumberOfThreads(threads)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(512, 512)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    camera = renderer.GetActiveCamera()
    camera.Azimuth(30)
    camera.Elevation(20)
    camera.OrthogonalizeViewUp()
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
