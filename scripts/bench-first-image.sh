#!/usr/bin/env bash
# The first image after a parameter change (bench/bench_first_image), against fathom's own
# reconstruct-then-render and against today's workflow, scipy.ndimage then one VTK render
# (bench/peers/scipy_vtk_edit.py), on the same volume and thread count, in the same run. Installs
# python3-scipy, python3-vtk9 and xvfb (benchmark only). Usage: scripts/bench-first-image.sh [THREADS]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build-bench}"
threads="${1:-$(nproc)}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

if ! /usr/bin/python3 -c 'import vtk, scipy' 2>/dev/null || ! command -v xvfb-run >/dev/null; then
  apt-get install -y --no-install-recommends python3-scipy python3-vtk9 xvfb xauth >/dev/null
fi
PYTHON=/usr/bin/python3

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target bench_first_image >/dev/null

"$PYTHON" "$root/bench/peers/make_volume.py" "$work/volume.raw"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; threads used: $threads"
FATHOM_BENCH_VOLUME="$work/volume.raw" "$build/bench/bench_first_image" --threads "$threads" | tee "$work/fathom.txt"
xvfb-run -a "$PYTHON" "$root/bench/peers/scipy_vtk_edit.py" "$work/volume.raw" "$threads" >"$work/peer.jsonl"

"$PYTHON" - "$work" <<'PY'
import json, sys
work = sys.argv[1]
fathom = json.loads(open(f"{work}/fathom.txt").read().strip().splitlines()[-1])
print(f"\n{'table':<12}{'integrated s':>13}{'reconstruct s':>14}{'scipy+VTK s':>12}{'  (filter + render)':<22}{'vs reconstruct':>15}{'vs scipy+VTK':>13}")
for row in map(json.loads, open(f"{work}/peer.jsonl")):
    ours = fathom[row["table"]]
    integrated, reconstruct = ours["integrated"]["edit_s"], ours["reconstruct"]["edit_s"]
    print(f"{row['table']:<12}{integrated:13.3f}{reconstruct:14.3f}{row['edit_s']:12.2f}  ({row['filter_s']:.2f} + {row['render_s']:.2f}){'':<6}"
          f"{reconstruct / integrated:14.2f}x{row['edit_s'] / integrated:12.1f}x")
print("ratio = the other's time / integrated time to the first full-size image after the edit")
print(f"\n{'table':<12}{'preview s':>10}{'vs reconstruct':>15}{'vs scipy+VTK':>13}")
for row in map(json.loads, open(f"{work}/peer.jsonl")):
    ours = fathom[row["table"]]
    preview = ours["integrated"]["preview_s"]
    print(f"{row['table']:<12}{preview:10.3f}{ours['reconstruct']['edit_s'] / preview:14.2f}x{row['edit_s'] / preview:12.1f}x")
print("the first picture after the edit: the preview level (Session::previewField), rendered at half size")
PY
