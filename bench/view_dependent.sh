#!/usr/bin/env bash
# The view-dependent layer's cost and gain in one run: the synthetic framed-mirror light field
# (odibr synth --scene mirror, its gt includes the six mirror-facing F* views), analysed in
# full, then rendered with --view-dependent off, auto (screening, analysis, no cache) and with
# the analysis reused (--layers); psnr_valid per view against the gt, time per view and the
# ratios. Also the screening and the first auto render on a light field without mirrors
# (../shared/data/classroom_ico42_256 when present). Writes view_dependent.md into OUT.
#
# Usage: bench/view_dependent.sh [OUT]   (default bench-results/view_dependent)
#   BUILD  environment: the build folder holding odibr (default build)
#   RES    environment: input resolution of the synthetic rig (default 256)
set -euo pipefail
out_default=bench-results/view_dependent
source "$(dirname "$0")/script_setup.sh"
res=${RES:-256}

lf=$work/mirror
"$odibr" synth --scene mirror --rig icosphere:2:0.4 --res "$res" --fov 110 --out "$lf" > /dev/null
cameras=$(grep -c '"Name"' "$lf/cameras.json")

# Wall and CPU seconds of a command, from bash's own timer.
seconds() { { time "$@" > /dev/null; } 2> "$work/time"; read -r real _ < "$work/time"; echo "$real"; }
cpu_seconds() {
  { time "$@" > /dev/null; } 2> "$work/time"
  read -r _ user sys < "$work/time"
  python3 -c "print($user + $sys)"
}

analysis_cpu=$(cpu_seconds "$odibr" analyze "$lf" --out "$work/layers")
off_s=$(seconds "$odibr" render "$lf" --views "$lf/gt/cameras.json" --out "$work/off" --view-dependent off)
auto_s=$(seconds "$odibr" render "$lf" --views "$lf/gt/cameras.json" --out "$work/auto")
layers_s=$(seconds "$odibr" render "$lf" --views "$lf/gt/cameras.json" --out "$work/layers_render" --layers "$work/layers")
"$odibr" eval "$work/off" "$lf/gt" --json "$work/off.json" > /dev/null
"$odibr" eval "$work/auto" "$lf/gt" --json "$work/auto.json" > /dev/null
"$odibr" eval "$work/layers_render" "$lf/gt" --json "$work/layers.json" > /dev/null

python3 - "$work" "$out/view_dependent.md" "$cameras" "$res" "$analysis_cpu" "$off_s" "$auto_s" "$layers_s" <<'PY'
import json, sys
work, md, cameras, res, analysis_cpu, off_s, auto_s, layers_s = sys.argv[1:]
cameras, analysis_cpu, off_s, auto_s, layers_s = int(cameras), float(analysis_cpu), float(off_s), float(auto_s), float(layers_s)
def views(name):
    data = json.load(open(f"{work}/{name}.json"))
    return {v["name"]: v for v in data["views"]}
off, auto, layers = views("off"), views("auto"), views("layers")
report = json.load(open(f"{work}/auto/report.json"))["view_dependent"]
lines = [f"# View-dependent layer: framed mirror, icosphere:2:0.4, {cameras} inputs of {res}²", "",
         f"- full analysis: {analysis_cpu:.2f} CPU-s, {analysis_cpu / cameras:.3f} CPU-s per input camera",
         f"- auto render: screening {report['screening_seconds']:.2f} s, analysis of {report['analysed_inputs']} inputs {report['analysis_seconds']:.2f} s",
         f"- wall time for all gt views: off {off_s:.2f} s, auto (analysis included) {auto_s:.2f} s "
         f"({auto_s / off_s:.2f}×), analysis reused {layers_s:.2f} s ({layers_s / off_s:.2f}×)", "",
         "| view | off | auto | Δ auto | layers reused | depth median off | depth median auto | depth p95 off | depth p95 auto |",
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
for name in off:
    o, a, l = off[name], auto[name], layers[name]
    lines.append(f"| {name} | {o['psnr_valid']:.3f} | {a['psnr_valid']:.3f} | {a['psnr_valid'] - o['psnr_valid']:+.3f} | "
                 f"{l['psnr_valid']:.3f} | {o['depth_rel_median']:.5f} | {a['depth_rel_median']:.5f} | {o['depth_rel_p95']:.5f} | {a['depth_rel_p95']:.5f} |")
open(md, "w").write("\n".join(lines) + "\n")
PY

classroom=$root/../shared/data/classroom_ico42_256
if [[ -f $classroom/cameras.json ]]; then
  rm -rf "$ODIBR_CACHE_DIR"
  c_off=$(seconds "$odibr" render "$classroom" --views "$classroom/gt/cameras.json" --out "$work/c_off" --view-dependent off)
  c_auto=$(seconds "$odibr" render "$classroom" --views "$classroom/gt/cameras.json" --out "$work/c_auto")
  c_cached=$(seconds "$odibr" render "$classroom" --views "$classroom/gt/cameras.json" --out "$work/c_cached")
  same=identical
  for f in "$work"/c_off/*.png "$work"/c_off/*.exr; do cmp -s "$f" "$work/c_auto/$(basename "$f")" || same=different; done
  python3 - "$work" "$out/view_dependent.md" "$c_off" "$c_auto" "$c_cached" "$same" <<'PY'
import json, sys
work, md, c_off, c_auto, c_cached, same = sys.argv[1:]
c_off, c_auto, c_cached = float(c_off), float(c_auto), float(c_cached)
r = json.load(open(f"{work}/c_auto/report.json"))["view_dependent"]
with open(md, "a") as f:
    f.write(f"\n# No mirror: classroom_ico42_256, 9 gt views\n\n"
            f"- off {c_off:.2f} s; auto, first run {c_auto:.2f} s ({c_auto / c_off:.2f}×: screening "
            f"{r['screening_seconds']:.2f} s = {r['screening_seconds'] / c_off:.1%} of the off render, "
            f"{r['analysed_inputs']} inputs analysed in {r['analysis_seconds']:.2f} s); auto, cached "
            f"{c_cached:.2f} s ({c_cached / c_off:.2f}×)\n"
            f"- largest flagged share of an input: {max(r['flagged_fraction']):.4f}; output {same} to off\n")
PY
fi
cat "$out/view_dependent.md"
