#!/usr/bin/env bash
# What the offline extension costs at full size, projected from a sample of its views: the
# dissertation's 1 m³ volume at 5 cm (BCC lattice, 2048×1024 equirectangular views) around the
# centre of a 42 × 512² synthetic room rig (odibr synth --scene room, icosphere of radius 0.9 m,
# enclosing the cube). One shard of the job (about SAMPLE views, contiguous in the covering's
# order) is rendered; its seconds and CPU seconds per view, and the scene builds, give the
# whole job's hours on this machine and on a cluster node of NODE_CORES cores (scaled by cores,
# which assumes the tile-parallel render scales linearly, as the views are independent).
# Writes extension_throughput.md into OUT.
#
# Usage: bench/extension_throughput.sh [OUT]   (default bench-results/extension_throughput)
#   BUILD       environment: the build folder holding odibr (default build)
#   SAMPLE      environment: views to render (default 4)
#   NODE_CORES  environment: cores of the cluster node to project for (default 64)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-build}
[[ $build = /* ]] || build="$root/$build"
out=${1:-bench-results/extension_throughput}
sample=${SAMPLE:-4}
node_cores=${NODE_CORES:-64}
odibr=$build/odibr
[[ -x $odibr ]] || cmake --build "$build" --target odibr
mkdir -p "$out"
out=$(cd "$out" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ODIBR_CACHE_DIR=$work/cache
TIMEFORMAT='%R %U %S'

"$odibr" synth --scene room --rig icosphere:2:0.9 --res 512 --fov 110 --samples 1 --gt none \
  --out "$work/room" > /dev/null
job=(--volume box:1,1,1 --max-dist 0.05 --lattice bcc --res 2048x1024 --quiet)
# The plan alone (a shard too small to hold a view) gives the job's size.
"$odibr" extend "$work/room" "${job[@]}" --shard 1/1000000 --out "$work/plan" > "$work/plan.txt"
views=$(sed -n 's/.*: \([0-9]*\) extension cameras.*/\1/p' "$work/plan.txt")
shards=$(( (views + sample - 1) / sample ))
{ time "$odibr" extend "$work/room" "${job[@]}" --shard "1/$shards" --out "$work/ext" \
    > "$work/ext.txt"; } 2> "$work/ext.time"
cores=$(nproc)
python3 - "$work" "$out/extension_throughput.md" "$views" "$cores" "$node_cores" \
  "$(git -C "$root" rev-parse --short HEAD)" <<'PY'
import re, sys
work, md, views, cores, node_cores, source = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), sys.argv[6]
text = open(f"{work}/ext.txt").read()
wall, user, system = map(float, open(f"{work}/ext.time").read().split())
m = re.search(r"(\d+) rendered in ([0-9.]+) s", text)
rendered, render_wall = int(m.group(1)), float(m.group(2))
setup = wall - render_wall
per_view = render_wall / rendered
cpu_per_view = (user + system) * (render_wall / wall) / rendered
job_hours = (setup + views * per_view) / 3600
cpu_hours = views * cpu_per_view / 3600
node_hours = (setup + views * cpu_per_view / node_cores) / 3600
lines = [
    "# Offline extension throughput, projected",
    "",
    f"Source {source}; this machine: {cores} cores. Job: 1 m³ box, max distance 5 cm, BCC, "
    f"2048×1024 ERP views, from a 42 × 512² synthetic room rig (icosphere radius 0.9 m).",
    "",
    "| | |",
    "| --- | --- |",
    f"| views in the job | {views} |",
    f"| views rendered (one shard) | {rendered} |",
    f"| setup (load, radius, scene builds), s | {setup:.1f} |",
    f"| wall seconds per view | {per_view:.2f} |",
    f"| CPU seconds per view | {cpu_per_view:.2f} |",
    f"| projected job, this machine, hours | {job_hours:.2f} |",
    f"| projected job, CPU hours | {cpu_hours:.2f} |",
    f"| projected job, one {node_cores}-core node, hours | {node_hours:.2f} |",
    f"| views per hour, this machine | {3600 / per_view:.0f} |",
    "",
    "CPU seconds per view share the process's CPU time by the render's share of its wall "
    "time; a node's hours assume the render scales linearly with cores.",
]
open(md, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
