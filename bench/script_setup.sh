# Sourced by the bench scripts, after `set -euo pipefail` and with out_default set: the
# repository root, the build folder ($BUILD, default build) with odibr built when missing, the
# output folder (the script's first argument, else out_default; created, made absolute), a
# work folder removed on exit, which also holds the view-dependent cache of the run, the renders
# per setting of alternating_renders ($REPS, default 3) and `time`'s format (wall, user, system).
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-build}
[[ $build = /* ]] || build="$root/$build"
odibr=$build/odibr
[[ -x $odibr ]] || cmake --build "$build" --target odibr
out=${1:-$out_default}
mkdir -p "$out"
out=$(cd "$out" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ODIBR_CACHE_DIR=$work/cache
reps=${REPS:-3}
TIMEFORMAT='%R %U %S'

# alternating_renders LF NAME LABEL=ARGS...: renders LF's gt views once untimed (the screening
# lands in the cache), then once per LABEL with its ARGS (words), REPS times, alternating; each
# timed (TIMEFORMAT) into $work/NAME_LABEL.time with its report kept as
# $work/NAME_LABEL_report_REP.json; then evaluates each LABEL's last render into
# $work/NAME_LABEL.json.
alternating_renders() {
  local lf=$1 name=$2
  shift 2
  "$odibr" render "$lf" --views "$lf/gt/cameras.json" --out "$work/${name}_warm" > /dev/null
  local rep setting label args
  for rep in $(seq "$reps"); do
    for setting in "$@"; do
      label=${setting%%=*}
      read -r -a args <<< "${setting#*=}"
      rm -rf "$work/${name}_$label"
      { time "$odibr" render "$lf" --views "$lf/gt/cameras.json" --out "$work/${name}_$label" \
          "${args[@]}" > /dev/null; } 2>> "$work/${name}_$label.time"
      cp "$work/${name}_$label/report.json" "$work/${name}_${label}_report_$rep.json"
    done
  done
  for setting in "$@"; do
    label=${setting%%=*}
    "$odibr" eval "$work/${name}_$label" "$lf/gt" --json "$work/${name}_$label.json" > /dev/null
  done
}
