# Sourced by the bench scripts, after `set -euo pipefail` and with out_default set: the
# repository root, the build folder ($BUILD, default build) with odibr built when missing, the
# output folder (the script's first argument, else out_default; created, made absolute) and a
# work folder removed on exit, which also holds the view-dependent cache of the run.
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
