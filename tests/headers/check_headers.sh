#!/usr/bin/env bash
# Compiles every public header of the library modules on its own (a translation unit that includes only it, twice),
# as ACL's include validation does: a header that leans on an include it does not make fails here.
# Usage: check_headers.sh CXX SOURCE_DIR INCLUDE_FLAGS... -- MODULE...
# The headers are compiled in parallel, one job per core.
set -uo pipefail
cxx=$1 source=$2
shift 2
flags=()
while [[ $# -gt 0 && $1 != -- ]]; do flags+=("$1"); shift; done
shift
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
export cxx source scratch
export MW_HEADER_FLAGS="${flags[*]}"
check_one() {
  local relative=${1#"$source"/} tu
  tu=$(mktemp "$scratch/tu.XXXXXX.cpp")
  printf '#include "%s"\n#include "%s"\n' "$relative" "$relative" > "$tu"
  # shellcheck disable=SC2086  # the include flags are words
  if "$cxx" -std=c++20 -fsyntax-only -Wall -Wextra -Werror -I"$source" $MW_HEADER_FLAGS "$tu" 2> "$tu.err"; then
    echo "ok $relative"
  else
    echo "FAILED: $relative"
    head -5 "$tu.err"
  fi
}
export -f check_one
for module in "$@"; do find "$source/$module" -maxdepth 1 -name '*.h'; done | sort |
  xargs -P "$(nproc)" -I{} bash -c 'check_one "$1"' _ {} > "$scratch/report.txt"
grep -v '^ok ' "$scratch/report.txt"
checked=$(grep -c '^ok ' "$scratch/report.txt")
failed=$(grep -c '^FAILED: ' "$scratch/report.txt")
echo "$checked passed, $failed failed"
[[ $failed -eq 0 ]]
