#!/usr/bin/env bash
# Whole commands, timed from start to exit, against the same work done another way in the same
# run: a copy of the same bytes (I/O), and ITK doing the same step as a process (read, filter,
# write uncompressed). Rounds alternate the two sides, so both see the same share of a shared
# machine's noise; the table shows medians and the median of the per-round ratios.
# Installs libinsighttoolkit5-dev (large; benchmark only) and builds bench/peers/itk_apply.
# Usage: [ROUNDS=3] [EDGE=256] scripts/bench-commands.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
rounds="${ROUNDS:-3}"
edge="${EDGE:-256}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
PYTHON=/usr/bin/python3

if ! dpkg-query -W -f='${Status}' libinsighttoolkit5-dev 2>/dev/null | grep -q "install ok installed"; then
  echo "installing libinsighttoolkit5-dev" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends libinsighttoolkit5-dev >&2
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target fathom_app >&2
cmake -S "$root/bench/peers" -B "$build/peers" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build/peers" -j"$(nproc)" --target itk_apply >&2

# A u16 volume as a microscope or scanner writes it: bright blobs on a noisy background.
"$PYTHON" - "$work" "$edge" <<'PY'
import sys, numpy as np
work, n = sys.argv[1], int(sys.argv[2])
rng = np.random.default_rng(1)
u = np.linspace(-1, 1, n, dtype=np.float32)
z, y, x = np.meshgrid(u, u, u, indexing="ij")
value = 300 + rng.normal(0, 40, (n, n, n)).astype(np.float32)
for cx, cy, cz in [(0.2, 0.1, 0), (-0.3, 0.2, 0.1), (0, -0.3, -0.2), (0.1, 0.1, 0.35)]:
    value += 2500 * np.exp(-((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2) / 0.02)
np.clip(value, 0, 65535).astype("<u2").tofile(f"{work}/vol.raw")
open(f"{work}/vol.nhdr", "w").write(
    f"NRRD0004\ntype: uint16\ndimension: 3\nsizes: {n} {n} {n}\nendian: little\nencoding: raw\ndata file: vol.raw\n")
PY

fathom="$build/fathom"
itk="$build/peers/itk_apply"
v="$work/vol.nhdr"
# name | fathom's command | the peer's command | target (the ratio peer/fathom must reach)
cases=(
  "read + write (convert to NRRD)|$fathom convert $v $work/f.nrrd --force|cat $work/vol.raw > /dev/null && cp $work/f.nrrd $work/copy.nrrd|0.5"
  "gaussian sigma 1.5|$fathom apply $v --step gaussian:sigma=1.5 -o $work/f.nrrd --force|$itk $v $work/i.nrrd gaussian 1.5|4"
  "median 3x3x3|$fathom apply $v --step median:size=3 -o $work/f.nrrd --force|$itk $v $work/i.nrrd median 1|20"
  "median 5x5x5|$fathom apply $v --step median:size=5 -o $work/f.nrrd --force|$itk $v $work/i.nrrd median 2|20"
  "diffusion 5 iterations|$fathom apply $v --step diffusion:iterations=5,conductance=200 -o $work/f.nrrd --force|$itk $v $work/i.nrrd diffusion 5 1|5"
  "gaussian, gzip fast|$fathom apply $v --step gaussian:sigma=1.5 -o $work/f.nrrd --force --compress fast|$fathom apply $v --step gaussian:sigma=1.5 -o $work/f.nrrd --force|"
  "gaussian, gzip best|$fathom apply $v --step gaussian:sigma=1.5 -o $work/f.nrrd --force --compress best|$fathom apply $v --step gaussian:sigma=1.5 -o $work/f.nrrd --force|"
  "info (statistics)|$fathom info $v|cat $work/vol.raw > /dev/null|"
)
printf '%s\n' "${cases[@]}" > "$work/cases.txt"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; ${edge}^3 u16; $rounds rounds"
"$PYTHON" - "$work/cases.txt" "$rounds" <<'PY'
import statistics, subprocess, sys, time
cases = [line.rstrip("\n").split("|") for line in open(sys.argv[1]) if line.strip()]
rounds = int(sys.argv[2])
def timed(command):
    start = time.perf_counter()
    subprocess.run(command, shell=True, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start
print(f"{'case':<32}{'fathom s':>10}{'other s':>10}{'other/fathom':>14}  target")
for name, ours, theirs, target in cases:
    timed(ours)  # warms the page cache and the binary
    pairs = []
    for _ in range(rounds):
        pairs.append((timed(ours), timed(theirs)))
    mine = statistics.median(p[0] for p in pairs)
    other = statistics.median(p[1] for p in pairs)
    ratio = statistics.median(p[1] / p[0] for p in pairs)
    goal = f">= {target}" if target else ""
    print(f"{name:<32}{mine:>10.3f}{other:>10.3f}{ratio:>14.2f}  {goal}")
PY
