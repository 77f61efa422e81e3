#!/usr/bin/env bash
# Depth repair against input faults, one fault at a time and all together, in one run: the
# synthetic thin-structure scene (odibr synth --scene thin, 42 inputs of 256²) and, when
# present, ../shared/data/classroom_ico42_256, each converted with the faults `convert` puts in
# (the gt stays exact) and rendered at the gt views with --depth-repair off and auto. Per set and
# fault: mean and lowest psnr_valid, the output depth's median and 95th-percentile relative
# error, the inputs repaired, and the stage's cost as a ratio of the 9-or-more-view render
# (report.json's depth_repair seconds with auto over the render seconds of off; wall time on
# all cores, both). Writes depth_repair.md into OUT.
#
# Usage: bench/depth_repair.sh [OUT]   (default bench-results/depth_repair)
#   BUILD  environment: the build folder holding odibr (default build)
set -euo pipefail
out_default=bench-results/depth_repair
source "$(dirname "$0")/script_setup.sh"

faults=(
  "exact="
  "blur 1.0=--depth-blur 1.0"
  "blur 1.5=--depth-blur 1.5"
  "blur 2.0=--depth-blur 2.0"
  "noise 0.5 %=--depth-noise 0.005"
  "10 bits=--depth-levels 1024"
  "shift every 5th=--depth-shift-every 5"
  "colour noise 0.01=--color-noise 0.01"
  "all five=--depth-blur 1.5 --depth-noise 0.005 --depth-levels 1024 --depth-shift-every 5 --color-noise 0.01"
)

sets=()
"$odibr" synth --scene thin --rig icosphere:2:0.4 --res 256 --gt centre+rings --out "$work/thin" > /dev/null
sets+=("thin=$work/thin")
classroom=$root/../shared/data/classroom_ico42_256
[[ -f $classroom/cameras.json ]] && sets+=("classroom=$classroom")

for set in "${sets[@]}"; do
  name=${set%%=*} lf=${set#*=}
  for i in "${!faults[@]}"; do
    read -r -a args <<< "${faults[$i]#*=}"
    src=$lf
    if (( ${#args[@]} )); then
      src=$work/${name}_f$i
      "$odibr" convert "$lf" --to exr --out "$src" "${args[@]}" > /dev/null
    fi
    for mode in off auto; do
      run=$work/${name}_f${i}_$mode
      "$odibr" render "$src" --views "$lf/gt/cameras.json" --out "$run" --depth-repair $mode > /dev/null
      "$odibr" eval "$run" "$lf/gt" --json "$run.json" > /dev/null
    done
    [[ $src = "$lf" ]] || rm -rf "$src"
  done
done

python3 - "$work" "$out/depth_repair.md" "${#faults[@]}" "${faults[@]%%=*}" -- "${sets[@]%%=*}" <<'PY'
import json, sys
work, md, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
faults = sys.argv[4:4 + n]
sets = sys.argv[5 + n:]
titles = {"thin": "synth thin (icosphere:2:0.4, 42 inputs of 256², 16 gt views)",
          "classroom": "classroom_ico42_256 (42 inputs of 256², 9 gt views)"}
lines = ["# Depth repair against input faults (--depth-repair off → auto)", "",
         "psnr_valid in dB (mean over the gt views, lowest view in brackets); depth error relative "
         "to the exact gt depth, median / 95th percentile; cost: the stage's seconds over the "
         "render's (wall, all cores). The renders ran beside other work on this 2-core machine: the "
         "cost column is a ratio within one run, its seconds are not.", ""]
for name in sets:
    lines += [f"## {titles.get(name, name)}", "",
              "| inputs | psnr_valid off | psnr_valid auto | depth off | depth auto | repaired | cost |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for i, fault in enumerate(faults):
        ev = {m: json.load(open(f"{work}/{name}_f{i}_{m}.json")) for m in ("off", "auto")}
        rep = {m: json.load(open(f"{work}/{name}_f{i}_{m}/report.json")) for m in ("off", "auto")}
        def psnr(m):
            views = [v["psnr_valid"] for v in ev[m]["views"]]
            return f"{ev[m]['mean']['psnr_valid']:.2f} ({min(views):.2f})"
        def depth(m):
            mean = ev[m]["mean"]
            return f"{mean['depth_rel_median']:.4f} / {mean['depth_rel_p95']:.4f}"
        inputs = rep["auto"]["depth_repair"]["inputs"]
        repaired = sum(1 for r in inputs if r["repaired"])
        render = sum(v["seconds"] for v in rep["off"]["views"])
        cost = rep["auto"]["depth_repair"]["seconds"] / render
        lines.append(f"| {fault} | {psnr('off')} | {psnr('auto')} | {depth('off')} | "
                     f"{depth('auto')} | {repaired} of {len(inputs)} | {cost:.2f} |")
    lines.append("")
open(md, "w").write("\n".join(lines))
print("\n".join(lines))
PY
