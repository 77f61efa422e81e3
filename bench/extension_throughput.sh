#!/usr/bin/env bash
# What the offline extension costs at full size, projected from a sample of its views: the
# dissertation's 1 m³ volume at 5 cm (BCC lattice, 2048×1024 equirectangular views) around the
# centre of a 42 × 512² synthetic room rig (odibr synth --scene room, icosphere of radius 0.9 m,
# enclosing the cube). The first SMALL and the first LARGE views of the job (one shard each, in
# the covering's order) are rendered, after a warm-up run that leaves the inputs'
# view-dependent screening in the cache; the difference of the two runs is the cost per view,
# the rest the fixed cost of a process (loading, planning, scene builds). Together they give
# the whole job's hours on this machine and on a cluster node of NODE_CORES cores (scaled by
# cores, which assumes the tile-parallel render scales linearly, as the views are independent).
# Writes extension_throughput.md into OUT.
#
# Usage: bench/extension_throughput.sh [OUT]   (default bench-results/extension_throughput)
#   BUILD         environment: the build folder holding odibr (default build)
#   SMALL, LARGE  environment: views of the two runs (default 2 and 6)
#   NODE_CORES    environment: cores of the cluster node to project for (default 64)
set -euo pipefail
out_default=bench-results/extension_throughput
source "$(dirname "$0")/script_setup.sh"
small=${SMALL:-2}
large=${LARGE:-6}
node_cores=${NODE_CORES:-64}

"$odibr" synth --scene room --rig icosphere:2:0.9 --res 512 --fov 110 --samples 1 --gt none \
  --out "$work/room" > /dev/null
job=(--volume box:1,1,1 --max-dist 0.05 --lattice bcc --res 2048x1024 --quiet)
# The plan alone (a shard too small to hold a view) gives the job's size.
"$odibr" extend "$work/room" "${job[@]}" --shard 1/1000000 --out "$work/plan" > "$work/plan.txt"
views=$(sed -n 's/.*: \([0-9]*\) extension cameras.*/\1/p' "$work/plan.txt")
# shard N: the first `views / N` views (rounded down) of the job.
first() { echo $(( views / $1 )); }
"$odibr" extend "$work/room" "${job[@]}" --shard "1/$(first 1)" --out "$work/warm" > /dev/null
for n in "$small" "$large"; do
  { time "$odibr" extend "$work/room" "${job[@]}" --shard "1/$(first "$n")" \
      --out "$work/ext$n" > "$work/ext$n.txt"; } 2> "$work/ext$n.time"
done
cores=$(nproc)
python3 - "$work" "$out/extension_throughput.md" "$views" "$cores" "$node_cores" "$small" \
  "$large" "$(git -C "$root" rev-parse --short HEAD)" <<'PY'
import re, sys
work, md = sys.argv[1], sys.argv[2]
views, cores, node_cores, small, large = map(int, sys.argv[3:8])
source = sys.argv[8]

def run(n):
    rendered = int(re.search(r"(\d+) rendered in", open(f"{work}/ext{n}.txt").read()).group(1))
    wall, user, system = map(float, open(f"{work}/ext{n}.time").read().split())
    return rendered, wall, user + system

(n_a, wall_a, cpu_a), (n_b, wall_b, cpu_b) = run(small), run(large)
per_view = (wall_b - wall_a) / (n_b - n_a)
cpu_per_view = (cpu_b - cpu_a) / (n_b - n_a)
fixed = wall_a - n_a * per_view
job_hours = (fixed + views * per_view) / 3600
cpu_hours = views * cpu_per_view / 3600
node_hours = (fixed + views * cpu_per_view / node_cores) / 3600
lines = [
    "# Offline extension throughput, projected",
    "",
    f"Source {source}; this machine: {cores} cores. Job: 1 m³ box, max distance 5 cm, BCC, "
    f"2048×1024 ERP views, from a 42 × 512² synthetic room rig (icosphere radius 0.9 m).",
    "",
    "| | |",
    "| --- | --- |",
    f"| views in the job | {views} |",
    f"| runs (views: wall s, CPU s) | {n_a}: {wall_a:.1f}, {cpu_a:.1f}; {n_b}: {wall_b:.1f}, {cpu_b:.1f} |",
    f"| fixed cost of a process (load, plan, scene builds), s | {fixed:.1f} |",
    f"| wall seconds per view | {per_view:.2f} |",
    f"| CPU seconds per view | {cpu_per_view:.2f} |",
    f"| projected job, this machine, hours | {job_hours:.2f} |",
    f"| projected job, CPU hours | {cpu_hours:.2f} |",
    f"| projected job, one {node_cores}-core node, hours | {node_hours:.2f} |",
    f"| views per hour, this machine | {3600 / per_view:.0f} |",
    "",
    "Per view: the difference of the two runs over the difference of their views. The "
    "inputs' view-dependent screening is cached before either run (a process without the "
    "cache pays it once, ≈ 12 s here). A node's hours assume the render scales linearly "
    "with cores.",
]
open(md, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
