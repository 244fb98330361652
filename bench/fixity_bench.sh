#!/usr/bin/env bash
# The fixity audit's throughput (issue 24): `motionwave verify --all` against `sha256sum` of the same original files
# in the same run, each reading every byte once. Target: verify >= 0.5x sha256sum's bytes per second.
# Usage: bench/fixity_bench.sh MOTIONWAVE_BIN WORK_DIR [REPEATS]
# The library (WORK_DIR/library.db, made once and kept) holds every BVH of ../shared/data/bvh/cmu05-dance (about
# 28 MB; data/bvh when the shared folder is absent). Prints the medians in seconds and MB/s, and the ratio.
set -euo pipefail
mw=$(realpath "$1") work=$2 repeats=${3:-5}
here=$(cd "$(dirname "$0")/.." && pwd)
source_dir="$here/../shared/data/bvh/cmu05-dance"
[ -d "$source_dir" ] || source_dir="$here/data/bvh"
mkdir -p "$work"
library="$work/library.db"
if [ ! -f "$library" ]; then
  "$mw" --library "$library" init >/dev/null
  "$mw" --library "$library" import "$source_dir" >/dev/null
fi
mapfile -t files < <(find "$source_dir" -name '*.bvh' -type f | sort)
bytes=$(cat "${files[@]}" | wc -c)
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
calc() { awk "BEGIN { print $1 }"; }
seconds() { local start end; start=$(date +%s.%N); "$@" >/dev/null; end=$(date +%s.%N); calc "$end - $start"; }
verify_times=() audit_times=() sum_times=()
for ((k = 0; k < repeats; ++k)); do
  verify_times+=("$(seconds "$mw" --library "$library" verify --all)")
  # The audit's own time, as verify --json reports it: reading and hashing every original and recording the events,
  # without the process's start and the library's opening.
  audit_times+=("$("$mw" --library "$library" verify --all --json | sed -n 's/^ *"seconds": *\([0-9.e+-]*\).*/\1/p')")
  sum_times+=("$(seconds sha256sum "${files[@]}")")
done
verify=$(printf '%s\n' "${verify_times[@]}" | median)
audit=$(printf '%s\n' "${audit_times[@]}" | median)
sum=$(printf '%s\n' "${sum_times[@]}" | median)
printf 'originals: %d files, %.1f MB (%s)\n' "${#files[@]}" "$(calc "$bytes / 1000000")" "$source_dir"
printf 'motionwave verify --all: %.3f s (%.0f MB/s, the whole command: open, read, hash, record)\n' "$verify" \
  "$(calc "$bytes / 1000000 / $verify")"
printf '  of which the audit:     %.3f s (%.0f MB/s, verify --json "seconds")\n' "$audit" \
  "$(calc "$bytes / 1000000 / $audit")"
printf 'sha256sum:               %.3f s (%.0f MB/s)\n' "$sum" "$(calc "$bytes / 1000000 / $sum")"
printf 'ratio, the audit / sha256sum (throughput): %.2f (target >= 0.5)\n' "$(calc "$sum / $audit")"
printf 'ratio, the whole command / sha256sum:      %.2f\n' "$(calc "$sum / $verify")"
