#!/usr/bin/env bash
# A Blender scene as a light field, in one run: the example scene (python/blender/
# example_scene.py) rendered by `odibr blender` with a 42-camera icosphere rig and 16 gt views
# (centre + rings) at RES² (default 128, fov 110°) and SAMPLES (default 48) samples; odibr's
# ray renderer and its warper render the gt views from the rig and are evaluated against
# Blender's gt; the gt views rendered again with another seed give Blender's own noise floor.
# Per method: mean and lowest psnr_valid, psnr_edge, the depth error median / p95; Blender's
# seconds per camera (wall, all cores). Writes blender_capture.md into OUT.
#
# Usage: bench/blender_capture.sh [OUT]   (default bench-results/blender_capture)
#   BUILD  environment: the build folder holding odibr (default build)
#   RES, SAMPLES  environment: the cameras' resolution and Cycles' samples
set -euo pipefail
out_default=bench-results/blender_capture
source "$(dirname "$0")/script_setup.sh"
res=${RES:-128}
samples=${SAMPLES:-48}

blender -b --factory-startup --python "$root/python/blender/example_scene.py" -- \
  "$work/room.blend" > /dev/null
{ time "$odibr" blender "$work/room.blend" --rig icosphere:2:0.4 --res "$res" --fov 110 \
    --samples "$samples" --gt centre+rings --out "$work/lf" > "$work/capture.txt"; } \
  2> "$work/capture.time"
"$odibr" blender "$work/room.blend" --cameras "$work/lf/gt/cameras.json" --samples "$samples" \
  --seed 1 --out "$work/gt_seed1" > /dev/null
"$odibr" eval "$work/gt_seed1" "$work/lf/gt" --json "$work/seed.json" > /dev/null
for method in ray warp; do
  { time "$odibr" render "$work/lf" --views "$work/lf/gt/cameras.json" --method $method \
      --out "$work/$method" > /dev/null; } 2> "$work/$method.time"
  "$odibr" eval "$work/$method" "$work/lf/gt" --json "$work/$method.json" > /dev/null
done

python3 - "$work" "$out/blender_capture.md" "$res" "$samples" <<'PY'
import json, re, sys
work, md, res, samples = sys.argv[1:5]
capture = open(f"{work}/capture.txt").read()
each = re.search(r"\(([\d.]+) s each\)", capture).group(1)
version = re.search(r"by Blender (\S+)", capture).group(1)
def row(label, name, seconds):
    ev = json.load(open(f"{work}/{name}.json"))
    mean, views = ev["mean"], [v["psnr_valid"] for v in ev["views"]]
    depth = (f"{100 * mean['depth_rel_median']:.4f} / {100 * mean['depth_rel_p95']:.4f}"
             if mean.get("depth_rel_median") is not None else "-")
    return (f"| {label} | {mean['psnr_valid']:.2f} | {min(views):.2f} | {mean['psnr_edge']:.2f} "
            f"| {depth} | {seconds} |")
wall = lambda name: open(f"{work}/{name}.time").read().split()[0] + " s"
lines = [f"# A Blender scene as a light field (odibr blender, Blender {version})", "",
         f"The example scene, a 42-camera icosphere:2:0.4 rig and 16 gt views (centre + rings) at "
         f"{res}², fov 110°, {samples} Cycles samples. psnr_valid in dB against Blender's gt "
         "(mean, lowest view), depth error relative to Blender's depth (median / p95 %), wall "
         "time on this 2-core machine (beside other work: compare within the table only).", "",
         "| | psnr_valid | lowest | psnr_edge | depth % | time |",
         "| --- | --- | --- | --- | --- | --- |",
         row("odibr render --method ray", "ray", wall("ray")),
         row("odibr render --method warp", "warp", wall("warp")),
         row("Blender again, --seed 1 (its noise floor)", "seed", "-"), "",
         f"Blender: {each} s per camera; the capture of 58 cameras took {wall('capture')}.", ""]
open(md, "w").write("\n".join(lines))
print("\n".join(lines))
PY
