#!/usr/bin/env bash
# The main job on the bundled sample: describe it, then (as the pieces land) process and render it.
set -euo pipefail
fathom=$1 sample=$2 out=$3
mkdir -p "$out"
echo "== fathom info $sample"
"$fathom" info "$sample"
