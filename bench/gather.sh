#!/usr/bin/env bash
# The ray renderer's gathered hits against its exact traces in one run: the gt views of
# ../shared/data/classroom_ico42_256 (when present) and of a synthetic mirror-free room
# (odibr synth --scene room), each rendered REPS times with --exact and without (the default),
# alternating; per view psnr_valid, psnr_edge, holes and CPU seconds (report.json, all threads),
# BVH queries, gathered hits and active cameras per ray, and CPU seconds of the whole command.
# Then the 42 × 512² synthetic scale run (odibr_render_bench scale) in both settings.
# Writes gather.md into OUT.
#
# Usage: bench/gather.sh [OUT]   (default bench-results/gather)
#   BUILD  environment: the build folder holding odibr and odibr_render_bench (default build)
#   REPS   environment: renders per setting, alternating (default 3)
#   SCALE  environment: 0 leaves the scale run out (default 1)
set -euo pipefail
out_default=bench-results/gather
source "$(dirname "$0")/script_setup.sh"

sets=()
classroom=$root/../shared/data/classroom_ico42_256
if [[ -f $classroom/cameras.json ]]; then
  alternating_renders "$classroom" classroom exact=--exact fast=
  sets+=(classroom)
fi
"$odibr" synth --scene room --rig icosphere:2:0.4 --res 256 --fov 110 --out "$work/room_lf" > /dev/null
alternating_renders "$work/room_lf" room exact=--exact fast=
sets+=(room)

scale_md=""
if [[ ${SCALE:-1} != 0 ]]; then
  [[ -x $build/odibr_render_bench ]] || cmake --build "$build" --target odibr_render_bench
  "$build/odibr_render_bench" scale --skip-large --repeats 2 \
    --settings ray:gaussian:auto:exact,ray:gaussian:auto --out "$work/scale" > /dev/null
  scale_md=$work/scale/scale_bench.md
fi

python3 - "$work" "$out/gather.md" "$reps" "$scale_md" "${sets[@]}" <<'PY'
import glob, json, statistics, sys
work, md, reps, scale_md, sets = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5:]
titles = {"classroom": "classroom_ico42_256 (42 inputs of 256², 9 gt views)",
          "room": "synth room (icosphere:2:0.4, 42 inputs of 256², 110°, 16 gt views)"}
modes = ("exact", "fast")
lines = ["# Gathered hits against exact traces (default against --exact)", "",
         f"Each setting rendered {reps} times, alternating; CPU seconds are medians over the "
         "repeats (per view: report.json's cpu_seconds, all threads; whole command: user + "
         "system time).", ""]
for name in sets:
    figures = {m: json.load(open(f"{work}/{name}_{m}.json")) for m in modes}
    reports = {m: [json.load(open(f)) for f in sorted(glob.glob(f"{work}/{name}_{m}_report_*.json"))]
               for m in modes}
    ray = {m: reports[m][0]["ray"] for m in modes}
    view_cpu = {m: {v["name"]: statistics.median(r["views"][i]["cpu_seconds"] for r in reports[m])
                    for i, v in enumerate(reports[m][0]["views"])} for m in modes}
    total_cpu = {m: sum(view_cpu[m].values()) for m in modes}
    process_cpu = {}
    for m in modes:
        runs = [line.split() for line in open(f"{work}/{name}_{m}.time") if line.strip()]
        process_cpu[m] = statistics.median(float(u) + float(k) for _, u, k in runs)
    lines += [f"## {titles[name]}", "",
              "| | exact | default | ratio |", "| --- | ---: | ---: | ---: |",
              f"| active cameras per ray | {ray['exact']['active_cameras_per_ray']:.2f} | "
              f"{ray['fast']['active_cameras_per_ray']:.2f} | |",
              f"| BVH queries per ray | {ray['exact']['bvh_queries_per_ray']:.2f} | "
              f"{ray['fast']['bvh_queries_per_ray']:.2f} | "
              f"{ray['fast']['bvh_queries_per_ray'] / ray['exact']['bvh_queries_per_ray']:.2f} |",
              f"| gathered per ray | {ray['exact']['gathered_per_ray']:.2f} | "
              f"{ray['fast']['gathered_per_ray']:.2f} | |",
              f"| render CPU s, all views | {total_cpu['exact']:.2f} | {total_cpu['fast']:.2f} | "
              f"{total_cpu['fast'] / total_cpu['exact']:.2f} |",
              f"| whole command CPU s (setup included) | {process_cpu['exact']:.2f} | "
              f"{process_cpu['fast']:.2f} | {process_cpu['fast'] / process_cpu['exact']:.2f} |",
              f"| mean psnr_valid | {figures['exact']['mean']['psnr_valid']:.3f} | "
              f"{figures['fast']['mean']['psnr_valid']:.3f} | |", "",
              "| view | psnr_valid exact | default | Δ | psnr_edge exact | default | Δ | holes exact | default | CPU s exact | default | ratio |",
              "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    worst = 0.0
    for a, b in zip(figures["exact"]["views"], figures["fast"]["views"]):
        n = a["name"]
        base = n.split("_f")[0] if n not in view_cpu["exact"] else n
        ce, cf = view_cpu["exact"].get(base, float("nan")), view_cpu["fast"].get(base, float("nan"))
        worst = min(worst, b["psnr_valid"] - a["psnr_valid"])
        lines.append(f"| {n} | {a['psnr_valid']:.3f} | {b['psnr_valid']:.3f} | {b['psnr_valid'] - a['psnr_valid']:+.3f} | "
                     f"{a['psnr_edge']:.3f} | {b['psnr_edge']:.3f} | {b['psnr_edge'] - a['psnr_edge']:+.3f} | "
                     f"{100 * a['hole_fraction']:.3f} % | {100 * b['hole_fraction']:.3f} % | "
                     f"{ce:.3f} | {cf:.3f} | {cf / ce:.2f} |")
    lines += ["", f"Largest psnr_valid loss of a view: {-worst:.3f} dB.", ""]
if scale_md:
    text = open(scale_md).read()
    start = text.index("| source |")
    lines += ["## Synthetic 42 × 512² room rig → 1024² view (odibr_render_bench scale)", "",
              text[start:text.index("\n\n", start)], ""]
open(md, "w").write("\n".join(lines))
PY
cat "$out/gather.md"
