#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ for a given time each and reports what they found.
#
#   scripts/fuzz.sh [--build DIR] [--time SECONDS] [--jobs N] [--report] [TARGET...]
#
# --report prints the table of the last runs without fuzzing.
# DIR is a build folder configured with clang and -DMW_BUILD_FUZZ=ON (default build-fuzz; see fuzz/README.md).
# Each target runs SECONDS (default 600) at low priority (nice 19), N targets at a time (default 2), from a working
# corpus DIR/fuzz-corpus/TARGET seeded with its seed folders. libFuzzer runs in fork mode and goes on after a
# crash, timeout (25 s) or out-of-memory (2 GB), so the counts are of everything found in the time; each finding is
# kept in DIR/fuzz-findings/TARGET/ and the log in DIR/fuzz-logs/TARGET.log. Exit 1 when any target found something.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=build-fuzz
seconds=600
jobs=2
report_only=0
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --time) seconds=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --report) report_only=1; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [[ ${#targets[@]} -eq 0 ]]; then  # every fuzz/NAME_fuzz.cpp, as fuzz/CMakeLists.txt finds them
  for source in "$root"/fuzz/*_fuzz.cpp; do
    name=$(basename "$source")
    targets+=("${name%_fuzz.cpp}")
  done
fi
[[ "$build" = /* ]] || build="$root/$build"

seeds() {
  case "$1" in
    bvh) echo "$root/fuzz/corpus/bvh $root/tests/corpus/bvh" ;;
    asf_amc) echo "$root/fuzz/corpus/asf_amc" ;;
    lbn) echo "$root/data/laban/lbn" ;;
    labanotationsuite_json) echo "$root/data/laban/labanotationsuite/library $root/data/laban/morte_style" ;;
    native_json) echo "$root/fuzz/corpus/native_json" ;;
    kinect_csv) echo "$root/fuzz/corpus/kinect_csv" ;;
    glb) echo "$root/data/bodies" ;;
    labels) echo "$root/fuzz/corpus/labels $root/data/segment" ;;
    *)
      [[ -f "$root/fuzz/$1_fuzz.cpp" ]] || { echo "fuzz.sh: unknown target $1" >&2; return 1; }
      echo "$root/fuzz/corpus/$1" ;;
  esac
}

run_one() {
  local target=$1 binary="$build/fuzz/fuzz_$1"
  [[ -x "$binary" ]] || { echo "fuzz.sh: $binary is missing: build it first (fuzz/README.md)" >&2; return 1; }
  local work="$build/fuzz-corpus/$target" findings="$build/fuzz-findings/$target" log="$build/fuzz-logs/$target.log"
  mkdir -p "$work" "$findings" "$(dirname "$log")"
  # libFuzzer takes folders only: the real ASF files (read alone, with a one-frame AMC) start the working corpus.
  [[ "$target" != asf_amc ]] || cp "$root"/data/amc/*/*.asf "$work/"
  local start end
  start=$(date +%s)
  # shellcheck disable=SC2046
  nice -n 19 "$binary" -max_total_time="$seconds" -max_len=65536 -timeout=25 -rss_limit_mb=2048 \
    -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -artifact_prefix="$findings/" "$work" $(seeds "$target") >"$log" 2>&1 || true
  end=$(date +%s)
  echo "$target $((end - start))" >"$build/fuzz-logs/$target.seconds"
}
export -f run_one seeds
export build seconds root

[[ $report_only -eq 1 ]] || printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one {}'

found=0
printf '%-24s %8s %12s %8s %8s %8s\n' target seconds executions crashes timeouts ooms
for target in "${targets[@]}"; do
  log="$build/fuzz-logs/$target.log"
  findings="$build/fuzz-findings/$target"
  ran=$(cut -d' ' -f2 "$build/fuzz-logs/$target.seconds" 2>/dev/null || true)
  # Fork mode's status lines: "#EXECUTIONS: cov: ... oom/timeout/crash: 0/0/0 time: 5s job: 2 ...".
  execs=$( (grep -o '^#[0-9]*: cov' "$log" 2>/dev/null || true) | tail -1 | tr -dc '0-9')
  crashes=$(find "$findings" -name 'crash-*' -o -name 'leak-*' -o -name 'deadly-*' | wc -l)
  timeouts=$(find "$findings" -name 'timeout-*' -o -name 'slow-unit-*' | wc -l)
  ooms=$(find "$findings" -name 'oom-*' | wc -l)
  printf '%-24s %8s %12s %8s %8s %8s\n' "$target" "${ran:-0}" "${execs:-0}" "$crashes" "$timeouts" "$ooms"
  [[ $((crashes + timeouts + ooms)) -eq 0 ]] || found=1
done
exit $found
