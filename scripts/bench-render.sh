#!/usr/bin/env bash
# The ray caster against VTK's vtkFixedPointVolumeRayCastMapper on the same 256^3 volume, image
# size (512x512), sample distance (0.5 voxel), shading, transfer function and thread count, in the
# same run. Installs python3-vtk9 and xvfb (benchmark only: Debian's VTK 9.1 renders only with an
# X server). Usage: scripts/bench-render.sh [THREADS] (default: all cores)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build-bench}"
threads="${1:-$(nproc)}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

if ! python3 -c 'import vtk' 2>/dev/null || ! command -v xvfb-run >/dev/null; then
  apt-get install -y --no-install-recommends python3-vtk9 xvfb xauth >/dev/null
fi
PYTHON=/usr/bin/python3

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target bench_render >/dev/null

"$PYTHON" "$root/bench/peers/make_volume.py" "$work/volume.raw"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; threads used: $threads"

FATHOM_THREADS="$threads" FATHOM_BENCH_VOLUME="$work/volume.raw" "$build/bench/bench_render" \
  --benchmark_format=json --benchmark_out="$work/fathom.json" --benchmark_out_format=json >/dev/null
xvfb-run -a "$PYTHON" "$root/bench/peers/vtk_render.py" "$work/volume.raw" "$threads" 10 >"$work/vtk.jsonl"

"$PYTHON" - "$work/fathom.json" "$work/vtk.jsonl" <<'PY'
import json, sys
fathom = {b["name"].split("/")[1]: b for b in json.load(open(sys.argv[1]))["benchmarks"]}
vtk = {row["mode"]: row for row in map(json.loads, open(sys.argv[2]))}
print(f"{'mode':<16}{'fathom ms':>10}{'fps':>7}{'cpu ms':>8}{'VTK ms':>9}{'fps':>7}{'cpu ms':>8}{'wall ratio':>11}{'cpu ratio':>10}")
for mode, bench in fathom.items():
    ms, cpu = bench["real_time"], bench["cpu_ms_per_frame"]
    line = f"{mode:<16}{ms:10.1f}{1000 / ms:7.2f}{cpu:8.1f}"
    row = vtk.get(mode)
    if row:
        line += f"{row['ms']:9.1f}{row['fps']:7.2f}{row['cpu_ms']:8.1f}{row['ms'] / ms:10.2f}x{row['cpu_ms'] / cpu:9.2f}x"
    print(line)
print("ratio = VTK time / fathom time (above 1: fathom is faster); cpu = process CPU time per frame, all threads")
PY
