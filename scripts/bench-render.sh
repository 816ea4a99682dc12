#!/usr/bin/env bash
# The ray caster against VTK's vtkFixedPointVolumeRayCastMapper on the same 256^3 volume, image
# size (512x512), sample distance (0.5 voxel), shading, transfer function and thread count, in the
# same run. Installs python3-vtk9 and xvfb (benchmark only: Debian's VTK 9.1 renders only with an
# X server). Usage: [ROUNDS=3] scripts/bench-render.sh [THREADS] (default: all cores)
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

# Rounds alternate fathom and VTK, so that both see the same share of a shared machine's noise;
# the table shows the median of each figure over the rounds and of the per-round ratios.
rounds="${ROUNDS:-3}"
for round in $(seq 1 "$rounds"); do
  FATHOM_THREADS="$threads" FATHOM_BENCH_VOLUME="$work/volume.raw" "$build/bench/bench_render" \
    --benchmark_format=json --benchmark_out="$work/fathom.$round.json" --benchmark_out_format=json >/dev/null
  xvfb-run -a "$PYTHON" "$root/bench/peers/vtk_render.py" "$work/volume.raw" "$threads" 10 >"$work/vtk.$round.jsonl"
done

"$PYTHON" - "$work" "$rounds" <<'PY'
import json, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
fathom_rounds = [{b["name"].split("/")[1]: b for b in json.load(open(f"{work}/fathom.{r}.json"))["benchmarks"]} for r in range(1, rounds + 1)]
vtk_rounds = [{row["mode"]: row for row in map(json.loads, open(f"{work}/vtk.{r}.jsonl"))} for r in range(1, rounds + 1)]
median = statistics.median
print(f"{rounds} rounds, medians")
print(f"{'mode':<16}{'fathom ms':>10}{'fps':>7}{'cpu ms':>8}{'VTK ms':>9}{'fps':>7}{'cpu ms':>8}{'wall ratio':>11}{'cpu ratio':>10}")
for mode in fathom_rounds[0]:
    ms = median(f[mode]["real_time"] for f in fathom_rounds)
    cpu = median(f[mode]["cpu_ms_per_frame"] for f in fathom_rounds)
    line = f"{mode:<16}{ms:10.1f}{1000 / ms:7.2f}{cpu:8.1f}"
    if mode in vtk_rounds[0]:
        vms = median(v[mode]["ms"] for v in vtk_rounds)
        vcpu = median(v[mode]["cpu_ms"] for v in vtk_rounds)
        wall_ratio = median(v[mode]["ms"] / f[mode]["real_time"] for f, v in zip(fathom_rounds, vtk_rounds))
        cpu_ratio = median(v[mode]["cpu_ms"] / f[mode]["cpu_ms_per_frame"] for f, v in zip(fathom_rounds, vtk_rounds))
        line += f"{vms:9.1f}{1000 / vms:7.2f}{vcpu:8.1f}{wall_ratio:10.2f}x{cpu_ratio:9.2f}x"
    print(line)
print("ratio = VTK time / fathom time (above 1: fathom is faster); cpu = process CPU time per frame, all threads")
PY
