#!/usr/bin/env bash
# The main job on the bundled samples, with defaults only: the CT head (describe it, find its
# boundary iso-values, build a transfer function from them and render it, plus the plain default
# rendering and a MIP), then a noisy confocal stack of spots (defaults, MIP, autotf).
set -euo pipefail
fathom=$1 sample=$2 out=$3
microscopy=${4:-$(dirname "$sample")/spots-confocal.tif}
mkdir -p "$out"
run() { echo; echo "\$ fathom $*"; "$fathom" "$@"; }

run info "$sample"
run isovalues "$sample" --sigma 1,2 --plot "$out/boundary-histogram.png" --force
run autotf "$sample" -o "$out/auto-tf.json" --force
run render "$sample" --tf "$out/auto-tf.json" -o "$out/auto-tf.png" --force --stats
run render "$sample" -o "$out/plain-dvr.png" --force
run render "$sample" --step median:size=3 --step gaussian:sigma=1 -o "$out/smoothed-dvr.png" --force
run render "$sample" --mode mip -o "$out/mip.png" --force
run slice "$sample" --axis z --index 29 --step median:size=3 -o "$out/slice-z29.png" --force
if [[ -f "$microscopy" ]]; then
  run info "$microscopy"
  run render "$microscopy" -o "$out/spots-dvr.png" --force
  run render "$microscopy" --mode mip -o "$out/spots-mip.png" --force
  run autotf "$microscopy" -o "$out/spots-auto-tf.json" --force
  run render "$microscopy" --tf "$out/spots-auto-tf.json" -o "$out/spots-auto-tf.png" --force
fi
echo
echo "Pictures and the transfer function are in $out/:"
ls -1 "$out"
