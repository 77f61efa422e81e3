#!/usr/bin/env bash
# The embedded video sample: render its ground-truth views frame by frame along its pose trace,
# as PNG frames and as YUV videos converted to PNG, and evaluate each frame against the ground
# truth, which follows the same trace.
set -euo pipefail
build=${1:-build}
data=data/moving_sphere
out=$build/demo-video
render=("$build/odibr" render "$data" --views "$data/gt/cameras.json" --frames 0:8
  --poses "$data/trace.csv")

echo "== odibr render --frames 0:8 --poses (PNG frames)"
"${render[@]}" --out "$out/png"
echo "== odibr eval (per view and frame, holes excluded from psnr_valid)"
"$build/odibr" eval "$out/png" "$data/gt" --json "$out/png/eval.json"
echo "== odibr render --frames 0:8 --poses --out-format yuv"
"${render[@]}" --out-format yuv --out "$out/yuv"
echo "== odibr convert --to png"
"$build/odibr" convert "$out/yuv" --to png --out "$out/yuv-png"
echo "== odibr eval (4:2:0 colour, holes filled)"
"$build/odibr" eval "$out/yuv-png" "$data/gt" --json "$out/yuv-png/eval.json"
echo "== outputs in $out/"
