#!/usr/bin/env bash
# Regenerates the reference results in bench/results/:
#   <dataset>/kernels.{txt,json}        odibr_bench (Google Benchmark kernels)
#   <dataset>/render_bench.{md,csv,json} odibr_render_bench table (ray and warp, one run)
#   <dataset>/speed_vs_error/           odibr_render_bench matrix (bench/speed_vs_error.sh)
#   synthetic/scale_bench.{md,csv,json}  odibr_render_bench scale (42 × 512², 162 × 1024²)
#   README.md                            machine, date, source revision, load, index
# for data/classroom_front and ../shared/data/classroom_ico42_256 (skipped when absent).
#
# Usage: bench/regenerate.sh [BUILD_DIR] [--no-scale]     (default build folder: build)
# Takes 15-30 minutes on a 2-core machine; run it on an otherwise idle machine if you can.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build=build
scale=1
for arg in "$@"; do
  case $arg in
    --no-scale) scale=0 ;;
    *) build=$arg ;;
  esac
done
[[ -f $build/build.ninja || -f $build/Makefile ]] ||
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" --target odibr_bench odibr_render_bench

results=bench/results
mkdir -p "$results"
started=$(date -u +%Y-%m-%dT%H:%M:%SZ)
load_start=$(cut -d' ' -f1-3 /proc/loadavg)

datasets=(data/classroom_front)
if [[ -f ../shared/data/classroom_ico42_256/cameras.json ]]; then
  datasets+=(../shared/data/classroom_ico42_256)
else
  echo "regenerate: ../shared/data/classroom_ico42_256 not found, skipped"
fi

for lf in "${datasets[@]}"; do
  name=$(basename "$lf")
  dir=$results/$name
  rm -rf "$dir"
  mkdir -p "$dir"
  echo "== $name: kernels"
  ODIBR_BENCH_LIGHTFIELD=$lf "$build/odibr_bench" --benchmark_counters_tabular=true \
    --benchmark_out="$dir/kernels.json" --benchmark_out_format=json 2>&1 | tee "$dir/kernels.txt"
  echo "== $name: render table"
  "$build/odibr_render_bench" table --lf "$lf" --out "$dir"
  echo "== $name: speed versus error"
  rings=()
  # The rings protocol runs on a synthetic scene whatever the light field: once is enough.
  [[ $name = classroom_front && ${#datasets[@]} -gt 1 ]] && rings=(--rings-scene none)
  BUILD=$build bench/speed_vs_error.sh "$lf" "$dir/speed_vs_error" -- "${rings[@]}"
done

if [[ $scale = 1 ]]; then
  echo "== synthetic rigs at scale"
  rm -rf "$results/synthetic"
  "$build/odibr_render_bench" scale --out "$results/synthetic"
fi

revision=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
changed=$(git status --porcelain 2>/dev/null | grep -vc '^?? bench/results' || true)
version() { dpkg-query -W -f='${Version}' "$1" 2>/dev/null || echo '?'; }
{
  echo "# Reference benchmark results"
  echo
  echo "Regenerate with \`make bench-results\` (or \`bench/regenerate.sh BUILD_DIR\`); see"
  echo "docs/benchmarks.md for what each figure means."
  echo
  echo "| | |"
  echo "| --- | --- |"
  echo "| date (UTC) | $started to $(date -u +%Y-%m-%dT%H:%M:%SZ) |"
  echo "| source | $revision$([[ $changed -gt 0 ]] && echo " with $changed uncommitted changes") |"
  echo "| CPU | $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) logical cores |"
  echo "| memory | $(free -g | awk '/^Mem:/ {print $2}') GiB |"
  echo "| system | $(uname -srm) |"
  echo "| compiler | $(c++ --version | head -1) |"
  echo "| Embree / oneTBB / Google Benchmark | $(version libembree3-3) / $(version libtbb12) / $(version libbenchmark1debian) |"
  echo "| load average (1, 5, 15 min) | start $load_start, end $(cut -d' ' -f1-3 /proc/loadavg) |"
  echo
  echo "## Files"
  echo
  for lf in "${datasets[@]}"; do
    name=$(basename "$lf")
    echo "- \`$name/kernels.txt\`, \`.json\`: Google Benchmark kernels (\`odibr_bench\`)"
    echo "- \`$name/render_bench.md\`, \`.csv\`, \`.json\`: per method and setting, one run"
    echo "- \`$name/speed_vs_error/\`: the speed-versus-error matrix, tables and plots"
  done
  [[ $scale = 1 ]] && echo "- \`synthetic/scale_bench.md\`, \`.csv\`, \`.json\`: 42 × 512² and 162 × 1024² rigs"
} > "$results/README.md"
echo "written: $results/"
