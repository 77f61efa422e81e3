#!/usr/bin/env bash
# The main job on the embedded sample: render its ground-truth views from its input cameras
# with each renderer, then evaluate against the ground truth.
set -euo pipefail
build=${1:-build}
data=data/classroom_front
out=$build/demo

for method in ray warp; do
  echo "== odibr render --method $method"
  "$build/odibr" render "$data" --views "$data/gt/cameras.json" --out "$out/$method" --method "$method"
  echo "== odibr eval ($method)"
  "$build/odibr" eval "$out/$method" "$data/gt" --json "$out/$method/eval.json"
done
echo "== outputs in $out/"
