#!/usr/bin/env bash
# Benchmarks fathom's operations against ITK and scipy.ndimage in the same run and prints ratios.
# Installs the peers' packages (python3-scipy, libinsighttoolkit5-dev: large, needed only here),
# builds bench_ops and the ITK peer (bench/peers/itk_ops.cpp), runs all three on a 256³ float32
# volume. Usage: scripts/bench-ops.sh [--slow]   (--slow adds ITK median radius 2 and scipy's
# median, which take tens of seconds). Environment: BUILD_DIR (default build-bench), EDGE (256),
# REPETITIONS (5): fathom's benchmarks, the memory passes among them, run that many times in a
# random interleaving and each reports its median, so that a busy minute on a shared machine
# slows an operation and the pass it is compared with alike instead of one of them.
# PAIRS (7): how many pairs of back-to-back runs on 1 and all threads the "paired" scaling
# column takes the median of (bench_ops --paired_scaling).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build-bench}"
edge="${EDGE:-256}"
repetitions="${REPETITIONS:-5}"
pairs="${PAIRS:-7}"
slow="${1:-}"
threads="$(nproc)"

need=()
for package in python3-scipy libinsighttoolkit5-dev libbenchmark-dev; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || need+=("$package")
done
if ((${#need[@]})); then
  echo "installing ${need[*]}" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${need[@]}" >&2
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFATHOM_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$threads" --target bench_ops >&2
cmake -S "$root/bench/peers" -B "$build/peers" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build/peers" -j"$threads" >&2

out="$build/bench-results"
mkdir -p "$out"
echo "fathom (1 and $threads threads)..." >&2
FATHOM_BENCH_EDGE="$edge" "$build/bench/bench_ops" --benchmark_format=json --benchmark_out="$out/fathom.json" \
  --benchmark_out_format=json --benchmark_repetitions="$repetitions" --benchmark_enable_random_interleaving=true \
  >/dev/null
echo "fathom's scaling, in pairs of runs on 1 and $threads threads..." >&2
FATHOM_BENCH_EDGE="$edge" "$build/bench/bench_ops" --paired_scaling="$pairs" >"$out/scaling.jsonl"
echo "ITK ($threads threads)..." >&2
"$build/peers/itk_ops" "$threads" "$edge" $slow >"$out/itk.json"
echo "scipy (1 thread)..." >&2
/usr/bin/python3 "$root/bench/peers/scipy_ops.py" "$edge" $slow >"$out/scipy.json"

"$build/bench/bench_ops" --benchmark_list_tests >"$out/order.txt"

/usr/bin/python3 - "$out" "$threads" "$pairs" <<'PY'
import json, sys, re, statistics
out, threads, pairs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
# Rows in the benchmark's own order (the interleaved runs come back shuffled).
order = []
for line in open(f"{out}/order.txt"):
    m = re.match(r"runOperation/([^/]+)/", line)
    if m and m.group(1) not in order:
        order.append(m.group(1))
runs = {}
for b in json.load(open(f"{out}/fathom.json"))["benchmarks"]:
    m = re.match(r"runOperation/([^/]+)/threads:(\d+)", b["name"])
    if m and b.get("run_type", "iteration") == "iteration":
        runs.setdefault(m.group(1), {}).setdefault(int(m.group(2)), []).append(b["real_time"] / 1000.0)  # ms -> s
ordered = sorted(runs, key=lambda name: order.index(name) if name in order else len(order))
fathom = {name: {t: statistics.median(times) for t, times in runs[name].items()} for name in ordered}
best = {name: {t: min(times) for t, times in runs[name].items()} for name in ordered}
repeats = min(len(times) for by in runs.values() for times in by.values())
paired = {}
for line in open(f"{out}/scaling.jsonl"):
    entry = json.loads(line)
    paired[entry["name"]] = entry
itk = json.load(open(f"{out}/itk.json"))
scipy = json.load(open(f"{out}/scipy.json"))
memory = fathom.get("memory_pass", {}).get(threads)
uncached = fathom.get("memory_pass_uncached", {}).get(threads)
passes = ("memory_pass", "memory_pass_uncached")
peer_names = {"laplacian_sharpen": "laplacian"}
print(f"{'operation':<22}{'1 thread':>10}{str(threads)+' threads':>11}{'scaling':>9}{'paired':>8}{'x pass':>8}{'x unc.':>8}{'ITK':>9}{'ITK/f':>8}{'scipy':>9}{'scipy/f':>8}")
for name, times in fathom.items():
    one, all_ = times.get(1), times.get(threads, times.get(1))
    peer = peer_names.get(name, name)
    row = f"{name:<22}{one*1e3:>9.1f}m{all_*1e3:>10.1f}m{one/all_:>8.2f}x"
    row += f"{paired[name]['scaling']:>7.2f}x" if name in paired else f"{'':>8}"
    row += f"{all_/memory:>7.1f}x" if memory and name not in passes else f"{'':>8}"
    row += f"{all_/uncached:>7.1f}x" if uncached and name not in passes else f"{'':>8}"
    row += f"{itk[peer]*1e3:>8.0f}m{itk[peer]/all_:>7.1f}x" if peer in itk else f"{'':>17}"
    row += f"{scipy[peer]*1e3:>8.0f}m{scipy[peer]/all_:>7.1f}x" if peer in scipy else ""
    print(row)
# The fastest of the runs as well: on a shared machine a neighbor's work only ever adds time, and
# a run on all threads is exposed to more of it than a run on one (any busy core slows it), so
# the medians understate the scaling the code has whenever the machine is busy.
best_uncached = best.get("memory_pass_uncached", {}).get(threads)
print()
print(f"fastest of the {repeats} runs:")
print(f"{'operation':<22}{'1 thread':>10}{str(threads)+' threads':>11}{'scaling':>9}{'x unc.':>8}")
for name, times in best.items():
    one, all_ = times.get(1), times.get(threads, times.get(1))
    row = f"{name:<22}{one*1e3:>9.1f}m{all_*1e3:>10.1f}m{one/all_:>8.2f}x"
    row += f"{all_/best_uncached:>7.1f}x" if best_uncached and name not in passes else ""
    print(row)
print()
if "discrete_gaussian_sigma1.5" in itk:
    print(f"(ITK DiscreteGaussian sigma 1.5: {itk['discrete_gaussian_sigma1.5']*1e3:.0f} ms)")
print(f"times in ms (m), fathom's each the median of {repeats} interleaved runs;")
print(f"paired: the median over {pairs} pairs of back-to-back runs on 1 and {threads} threads of the first's")
print("time over the second's (a busy spell slows both runs of a pair alike);")
print("ITK/f and scipy/f: how many times faster fathom is at all threads;")
print("x pass: fathom's time over one parallel read+write pass of the volume (memory_pass);")
print("x unc.: over the same pass through buffers 16x larger, per 256^3 (memory_pass_uncached): where")
print("the last-level cache holds a whole 256^3 volume, memory_pass measures that cache, this one memory")
PY
