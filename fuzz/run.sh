#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each: fuzz/run.sh BUILD_DIR [SECONDS] [TARGET...]
# The committed seeds in fuzz/corpus/<target>/ are read, never written: what the fuzzer finds
# goes to BUILD_DIR/fuzz-corpus/<target>/ (kept between runs), crashes to
# BUILD_DIR/fuzz-crashes/. Prints executions per second and total runs of every target, and
# fails when any target finds a crash, a leak or a hang.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: fuzz/run.sh BUILD_DIR [SECONDS] [TARGET...]}
seconds=${2:-60}
shift $(($# > 1 ? 2 : 1))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(camera_json pose_trace depth_png depth_exr yuv)

# Leaks in third-party libraries only; see the file.
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

summary="$build/fuzz-summary.txt"
printf '%-12s %8s %12s %10s\n' target seconds runs execs/s > "$summary"
failed=()
for t in "${targets[@]}"; do
  corpus="$build/fuzz-corpus/$t"
  mkdir -p "$corpus" "$build/fuzz-crashes"
  options=(-max_total_time="$seconds" -print_final_stats=1 -timeout=25 -rss_limit_mb=2048
           -artifact_prefix="$build/fuzz-crashes/$t-")
  [ -f "fuzz/$t.dict" ] && options+=(-dict="fuzz/$t.dict")
  log="$build/fuzz-$t.log"
  echo "fuzz: $t for $seconds s"
  status=0
  "$build/fuzz/fuzz_$t" "${options[@]}" "$corpus" "fuzz/corpus/$t" > "$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  printf '%-12s %8s %12s %10s\n' "$t" "$seconds" "${runs:-?}" "${rate:-?}" >> "$summary"
  if [ "$status" -ne 0 ]; then
    failed+=("$t")
    grep -E '^(==[0-9]+==|SUMMARY|.*runtime error)' "$log" | head -20 || true
    echo "fuzz: $t failed (status $status); log $log, input in $build/fuzz-crashes/"
  fi
done
cat "$summary"
[ ${#failed[@]} -eq 0 ] || { echo "fuzz: failures in ${failed[*]}"; exit 1; }
