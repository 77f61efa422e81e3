#!/usr/bin/env bash
# Speed versus error on a light field with ground truth (DIR/gt): method (ray, warp) ×
# fall-off (gaussian, linear) × disk radius (auto and multiples of the camera spacing) ×
# warp rounding (nearest, four, hybrid) at the rig centre, the four directions at the centre,
# the number of input cameras per view, and views on rings inside the rig on a synthetic scene.
# Writes speed_vs_error.{csv,md,json,svg} and speed_vs_error_inputs.svg into OUT (and PNG
# copies of the plots when rsvg-convert is installed).
#
# Usage: bench/speed_vs_error.sh [LIGHTFIELD] [OUT] [-- more odibr_render_bench matrix options]
#   LIGHTFIELD  default ../shared/data/classroom_ico42_256 if present, else data/classroom_front
#   OUT         default bench-results/speed_vs_error/<name of LIGHTFIELD>
#   BUILD       environment: the build folder holding odibr_render_bench (default build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-build}
[[ $build = /* ]] || build="$root/$build"

lf=${1:-}
if [[ -z $lf ]]; then
  if [[ -f $root/../shared/data/classroom_ico42_256/cameras.json ]]; then
    lf=$root/../shared/data/classroom_ico42_256
  else
    lf=$root/data/classroom_front
  fi
fi
out=${2:-bench-results/speed_vs_error/$(basename "$lf")}
shift $(( $# > 2 ? 2 : $# ))
[[ ${1:-} = -- ]] && shift

if [[ ! -x $build/odibr_render_bench ]]; then
  [[ -f $build/build.ninja || -f $build/Makefile ]] ||
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" --target odibr_render_bench
fi

"$build/odibr_render_bench" matrix --lf "$lf" --out "$out" "$@"

if command -v rsvg-convert > /dev/null; then
  for svg in "$out"/*.svg; do rsvg-convert "$svg" -o "${svg%.svg}.png"; done
fi
