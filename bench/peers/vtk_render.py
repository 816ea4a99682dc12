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

from vtk_scene import image_of, scene

path, threads = sys.argv[1], int(sys.argv[2])
frames = int(sys.argv[3]) if len(sys.argv) > 3 else 10
png_prefix = sys.argv[4] if len(sys.argv) > 4 else None
n = 256
image = image_of(np.fromfile(path, dtype=np.uint8), n, vtk.VTK_UNSIGNED_CHAR)
window, mapper = scene(image, [(0, 0), (40, 0), (255, 0.3)], threads)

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
