#!/usr/bin/env bash
# The sub-pixel depth-edge band's gain and cost in one run: the gt views of
# ../shared/data/classroom_ico42_256 (when present) and of the synthetic thin-structure scene
# (odibr synth --scene thin), each rendered REPS times with --edge-subdivision 1 (the band at
# pixel scale) and 2 (the default), alternating; psnr_valid, psnr_edge and psnr_smooth per view,
# render seconds per view (report.json, setup excluded) and CPU seconds of the whole command.
# Writes edge_band.md into OUT.
#
# Usage: bench/edge_band.sh [OUT]   (default bench-results/edge_band)
#   BUILD  environment: the build folder holding odibr (default build)
#   REPS   environment: renders per setting, alternating (default 3)
set -euo pipefail
out_default=bench-results/edge_band
source "$(dirname "$0")/script_setup.sh"

sets=()
classroom=$root/../shared/data/classroom_ico42_256
if [[ -f $classroom/cameras.json ]]; then
  alternating_renders "$classroom" classroom "1=--edge-subdivision 1" "2=--edge-subdivision 2"
  sets+=(classroom)
fi
"$odibr" synth --scene thin --rig icosphere:2:0.4 --res 256 --fov 100 --out "$work/thin_lf" > /dev/null
alternating_renders "$work/thin_lf" thin "1=--edge-subdivision 1" "2=--edge-subdivision 2"
sets+=(thin)

python3 - "$work" "$out/edge_band.md" "$reps" "${sets[@]}" <<'PY'
import glob, json, statistics, sys
work, md, reps, sets = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
titles = {"classroom": "classroom_ico42_256 (42 inputs of 256², 9 gt views)",
          "thin": "synth thin (icosphere:2:0.4, 42 inputs of 256², 100°)"}
lines = ["# Depth-edge band at sub-pixel scale (--edge-subdivision 1 → 2)", "",
         f"Each setting rendered {reps} times, alternating; times are medians.", ""]
for name in sets:
    figures = {s: json.load(open(f"{work}/{name}_{s}.json")) for s in (1, 2)}
    view_s = {s: statistics.median(sum(v["seconds"] for v in json.load(open(f))["views"])
                                   for f in glob.glob(f"{work}/{name}_{s}_report_*.json"))
              for s in (1, 2)}
    cpu = {}
    for s in (1, 2):
        runs = [line.split() for line in open(f"{work}/{name}_{s}.time") if line.strip()]
        cpu[s] = statistics.median(float(u) + float(k) for _, u, k in runs)
    lines += [f"## {titles[name]}", "",
              f"- render seconds, all views (setup excluded): {view_s[1]:.3f} → {view_s[2]:.3f} "
              f"({view_s[2] / view_s[1]:.2f}×)",
              f"- CPU seconds of the whole command: {cpu[1]:.2f} → {cpu[2]:.2f} ({cpu[2] / cpu[1]:.2f}×)", "",
              "| view | psnr_valid 1 | psnr_valid 2 | Δ | psnr_edge 1 | psnr_edge 2 | Δ | psnr_smooth 1 | psnr_smooth 2 |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    rows = [(v1["name"], v1, v2) for v1, v2 in zip(figures[1]["views"], figures[2]["views"])]
    rows.append(("mean", figures[1]["mean"], figures[2]["mean"]))
    for view, a, b in rows:
        lines.append(f"| {view} | {a['psnr_valid']:.3f} | {b['psnr_valid']:.3f} | {b['psnr_valid'] - a['psnr_valid']:+.3f} | "
                     f"{a['psnr_edge']:.3f} | {b['psnr_edge']:.3f} | {b['psnr_edge'] - a['psnr_edge']:+.3f} | "
                     f"{a['psnr_smooth']:.3f} | {b['psnr_smooth']:.3f} |")
    lines.append("")
open(md, "w").write("\n".join(lines))
PY
cat "$out/edge_band.md"
