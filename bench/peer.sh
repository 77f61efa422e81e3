#!/usr/bin/env bash
# odibr beside the MPEG Reference View Synthesizer (RVS) on the same machine, in one run: the gt
# views of ../shared/data/classroom_ico42_256 (when present) and a synthetic room of 42 inputs
# of 512² rendered into four 1024² views, each by RVS (k = 8 nearest similarly facing inputs per
# view, one process and core per view), odibr's ray renderer and odibr's forward warper
# (defaults), REPS times alternating. Per renderer: CPU seconds per view (RVS: its process;
# odibr: report.json's cpu_seconds, all threads, setup excluded), CPU seconds of the whole job
# (RVS: the sum of its processes; odibr: the whole command, user + system), psnr_valid and holes.
# Writes peer.md into OUT.
#
# RVS is not part of odibr and no build or test needs it: build it yourself from its public
# source (CPU build, without OpenGL) and name its binary.
#
# Usage: RVS=/path/to/RVS bench/peer.sh [OUT]   (default bench-results/peer)
#   RVS         environment: the RVS binary (required)
#   RVS_RUNNER  environment: the script that renders an odibr light field with RVS
#               (default ../shared/peers/run_rvs.py beside the checkout)
#   BUILD       environment: the build folder holding odibr (default build)
#   REPS        environment: renders per renderer, alternating (default 2)
set -euo pipefail
out_default=bench-results/peer
REPS=${REPS:-2}
source "$(dirname "$0")/script_setup.sh"
rvs=${RVS:?set RVS to the RVS binary (see the comment at the top of bench/peer.sh)}
runner=${RVS_RUNNER:-$root/../shared/peers/run_rvs.py}
[[ -f $runner ]] || { echo "peer.sh: no RVS runner at $runner (set RVS_RUNNER)" >&2; exit 2; }

# RVS reads 16-bit inverse-depth PNGs and a camera file with its own keys.
rvs_ready() {
  local lf=$1
  /usr/bin/python3 - "$lf/cameras.json" "$lf/gt/cameras.json" <<'PY'
import json, sys
for path in sys.argv[1:]:
    doc = json.load(open(path))
    for c in doc["cameras"]:
        c.setdefault("Depthmap", 1)
        c.setdefault("Background", 0)
        c.setdefault("ColorSpace", "YUV420")
        c.setdefault("DepthColorSpace", "YUV420")
    json.dump(doc, open(path, "w"), indent=1)
PY
}

sets=()
classroom=$root/../shared/data/classroom_ico42_256
if [[ -f $classroom/cameras.json ]]; then
  ln -s "$classroom" "$work/classroom"
  sets+=(classroom)
fi
# The room: inputs at 512², the four centre views at 1024² (twice the resolution and focal
# length, from a second synth run of the same rig at 1024²).
"$odibr" synth --scene room --rig icosphere:2:0.4 --res 512 --gt none --out "$work/room_src" \
  > /dev/null
"$odibr" synth --scene room --rig icosphere:2:0.4 --res 1024 --gt centre --out "$work/room_1024" \
  > /dev/null
"$odibr" convert "$work/room_src" --to png --out "$work/room" > /dev/null
rm -rf "$work/room_src"
mv "$work/room_1024/gt" "$work/room/gt"
rm -rf "$work/room_1024"
rvs_ready "$work/room"
sets+=(room)

for name in "${sets[@]}"; do
  lf=$work/$name
  for rep in $(seq "$reps"); do
    rm -rf "$work/${name}_rvs"
    /usr/bin/python3 "$runner" "$rvs" --inputs "$lf/cameras.json" --virtual "$lf/gt/cameras.json" \
      --out "$work/${name}_rvs" -k 8 > /dev/null
    cp "$work/${name}_rvs/results.json" "$work/${name}_rvs_results_$rep.json"
    for method in ray warp; do
      rm -rf "$work/${name}_$method"
      { time "$odibr" render "$lf" --views "$lf/gt/cameras.json" --method "$method" \
          --out "$work/${name}_$method" > /dev/null; } 2>> "$work/${name}_$method.time"
      cp "$work/${name}_$method/report.json" "$work/${name}_${method}_report_$rep.json"
    done
  done
  for method in rvs ray warp; do
    "$odibr" eval "$work/${name}_$method" "$lf/gt" --json "$work/${name}_$method.json" > /dev/null
  done
done

python3 - "$work" "$out/peer.md" "$reps" "${sets[@]}" <<'PY'
import glob, json, statistics, sys
work, md, reps, sets = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
titles = {"classroom": "classroom_ico42_256: 42 inputs of 256², 9 gt views of 256²",
          "room": "synth room (icosphere:2:0.4): 42 inputs of 512², 4 centre views of 1024²"}
lines = ["# odibr beside RVS", "",
         f"Each renderer ran {reps} times, alternating, on this machine; CPU seconds are medians "
         "over the repeats. Per view: RVS's process (one core); odibr's report.json "
         "`cpu_seconds` (all threads, scene builds and loading excluded). Whole job: the sum of "
         "RVS's processes (each loads its 8 inputs); odibr's whole command (user + system, "
         "loading, scene builds and screening included). RVS: k = 8 nearest inputs facing within "
         "60° of the view, Simple blending (factor 5), triangles; odibr: defaults.", ""]
for name in sets:
    rows = []
    figures = {m: json.load(open(f"{work}/{name}_{m}.json")) for m in ("rvs", "ray", "warp")}
    rvs_runs = [json.load(open(f)) for f in sorted(glob.glob(f"{work}/{name}_rvs_results_*.json"))]
    per_view = {"rvs": statistics.median(statistics.mean(v["cpu_seconds"] for v in r["views"])
                                         for r in rvs_runs)}
    whole = {"rvs": statistics.median(sum(v["cpu_seconds"] for v in r["views"]) for r in rvs_runs)}
    for m in ("ray", "warp"):
        reports = [json.load(open(f)) for f in sorted(glob.glob(f"{work}/{name}_{m}_report_*.json"))]
        per_view[m] = statistics.median(statistics.mean(v["cpu_seconds"] for v in r["views"])
                                        for r in reports)
        runs = [l.split() for l in open(f"{work}/{name}_{m}.time") if l.strip()]
        whole[m] = statistics.median(float(u) + float(k) for _, u, k in runs)
    lines += [f"## {titles[name]}", "",
              "| renderer | CPU s / view | × RVS | whole job CPU s | × RVS | psnr_valid mean | "
              "psnr_valid min | holes % |",
              "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for m, label in (("rvs", "RVS"), ("ray", "odibr ray"), ("warp", "odibr warp")):
        views = figures[m]["views"]
        mean = figures[m]["mean"]
        lines.append(
            f"| {label} | {per_view[m]:.3f} | {per_view[m] / per_view['rvs']:.2f} | "
            f"{whole[m]:.2f} | {whole[m] / whole['rvs']:.2f} | {mean['psnr_valid']:.2f} | "
            f"{min(v['psnr_valid'] for v in views):.2f} | {100 * mean['hole_fraction']:.3f} |")
    lines.append("")
open(md, "w").write("\n".join(lines))
print("\n".join(lines))
PY
