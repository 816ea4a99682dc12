#!/usr/bin/env bash
# The fuzzing campaign: every libFuzzer target in fuzz/ (one per parser) built with clang under
# AddressSanitizer and UndefinedBehaviorSanitizer (every UB report fatal), run for SECONDS each
# from the seed corpus. Inputs that reach new code are merged into fuzz/corpus/<target>/ (which
# make test replays); crashes are kept under BUILD/findings/<target>/. Prints one line per target:
# executions, corpus growth and findings -- what docs/formats.md records.
#
#   scripts/fuzz-campaign.sh [SECONDS_PER_TARGET (600)] [TARGET...]
#   FUZZ_BUILD (build-fuzz) chooses the build folder; FUZZ_JOBS (all cores) the build's jobs and the
#   fuzzing processes per target (libFuzzer's -fork), so SECONDS is wall time on that many cores.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-600}"
shift || true
build="${FUZZ_BUILD:-$root/build-fuzz}"
jobs="${FUZZ_JOBS:-$(nproc)}"
command -v clang++ >/dev/null || { echo "fuzz-campaign: needs clang (apt-get install clang)" >&2; exit 1; }

targets=("$@")
if ((${#targets[@]} == 0)); then
  for source in "$root"/fuzz/fuzz_*.cpp; do targets+=("$(basename "$source" .cpp)"); done
fi

flags="-fsanitize=fuzzer-no-link -fno-sanitize-recover=undefined"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFATHOM_FUZZ=ON \
  -DFATHOM_SANITIZE=ON -DFATHOM_BUILD_TESTS=OFF -DFATHOM_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j "$jobs" --target "${targets[@]}"

printf '%-24s %8s %12s %10s %8s %s\n' target seconds executions "corpus +" findings "log"
for target in "${targets[@]}"; do
  binary="$build/fuzz/$target"
  corpus="$root/fuzz/corpus/$target"
  findings="$build/findings/$target"
  grown="$(mktemp -d)"
  mkdir -p "$corpus" "$findings"
  log="$build/$target.log"
  before=$(find "$corpus" -type f | wc -l)
  # Fork mode keeps going after a finding, so one campaign reports all of them.
  UBSAN_OPTIONS=print_stacktrace=1 "$binary" -fork="$jobs" -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
    -max_total_time="$seconds" -max_len=8192 -rss_limit_mb=4096 -malloc_limit_mb=2048 -timeout=10 \
    -artifact_prefix="$findings/" "$grown" "$corpus" > "$log" 2>&1 || true
  executions=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#')
  # Only inputs that add coverage join the kept corpus, so it stays small.
  "$binary" -merge=1 -max_len=8192 -timeout=10 "$corpus" "$grown" >> "$log" 2>&1 || true
  rm -rf "$grown"
  after=$(find "$corpus" -type f | wc -l)
  crashes=$(find "$findings" -type f | wc -l)
  printf '%-24s %8s %12s %10s %8s %s\n' "$target" "$seconds" "${executions:-?}" "$((after - before))" "$crashes" "$log"
done
