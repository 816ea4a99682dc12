"""VTK's vtkFixedPointVolumeRayCastMapper on the benchmark volume, with the settings
bench/bench_render.cpp uses: 512x512, sample distance 0.5 voxel, linear interpolation, shading
(ambient 0.25, diffuse 0.7, specular 0.3, power 24), viridis colors, opacity 0 up to 40 rising to
0.3 at 255 (per unit distance), camera at azimuth 30, elevation 20. Prints one JSON line per mode.
Usage: vtk_render.py VOLUME.raw THREADS [FRAMES] [PNG_PREFIX]"""
import json
import sys
import time

import numpy as np
import vtk
from vtk.util import numpy_support

path, threads = sys.argv[1], int(sys.argv[2])
frames = int(sys.argv[3]) if len(sys.argv) > 3 else 10
png_prefix = sys.argv[4] if len(sys.argv) > 4 else None
n = 256
data = np.fromfile(path, dtype=np.uint8)
image = vtk.vtkImageData()
image.SetDimensions(n, n, n)
image.SetSpacing(1, 1, 1)
image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(data, deep=True, array_type=vtk.VTK_UNSIGNED_CHAR))

color = vtk.vtkColorTransferFunction()
for t, rgb in [(0.0, (0.267004, 0.004874, 0.329415)), (0.25, (0.229739, 0.322361, 0.545706)),
               (0.5, (0.127568, 0.566949, 0.550556)), (0.75, (0.369214, 0.788888, 0.382914)),
               (1.0, (0.993248, 0.906157, 0.143936))]:
    color.AddRGBPoint(255 * t, *rgb)
opacity = vtk.vtkPiecewiseFunction()
opacity.AddPoint(0, 0)
opacity.AddPoint(40, 0)
opacity.AddPoint(255, 0.3)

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
mapper.SetImageSampleDistance(1.0)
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

for mode in ["dvr", "mip", "minip"]:
    if mode == "dvr":
        mapper.SetBlendModeToComposite()
    elif mode == "mip":
        mapper.SetBlendModeToMaximumIntensity()
    else:
        mapper.SetBlendModeToMinimumIntensity()
    window.Render()  # first frame: gradients, tables
    start, cpu_start = time.perf_counter(), time.process_time()
    for _ in range(frames):
        window.Render()
    seconds = (time.perf_counter() - start) / frames
    cpu = (time.process_time() - cpu_start) / frames  # all threads of the process
    print(json.dumps({"peer": "vtkFixedPointVolumeRayCastMapper", "mode": mode, "ms": seconds * 1e3, "cpu_ms": cpu * 1e3,
                      "fps": 1 / seconds, "threads": threads}))
    sys.stdout.flush()
    if png_prefix:
        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(window)
        grab.Update()
        writer = vtk.vtkPNGWriter()
        writer.SetFileName(f"{png_prefix}{mode}.png")
        writer.SetInputConnection(grab.GetOutputPort())
        writer.Write()
