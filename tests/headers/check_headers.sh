#!/usr/bin/env bash
# Compiles every public header of the library modules on its own (a translation unit that includes only it), as
# ACL's include validation does: a header that leans on an include it does not make fails here.
# Usage: check_headers.sh CXX SOURCE_DIR INCLUDE_FLAGS... -- MODULE...
set -uo pipefail
cxx=$1 source=$2
shift 2
flags=()
while [[ $# -gt 0 && $1 != -- ]]; do flags+=("$1"); shift; done
shift
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
checked=0 failed=0
for module in "$@"; do
  while IFS= read -r header; do
    relative=${header#"$source"/}
    printf '#include "%s"\n#include "%s"\n' "$relative" "$relative" > "$scratch/tu.cpp"
    if "$cxx" -std=c++20 -fsyntax-only -Wall -Wextra -Werror -I"$source" "${flags[@]}" "$scratch/tu.cpp" \
         2> "$scratch/err.txt"; then
      checked=$((checked + 1))
    else
      failed=$((failed + 1))
      echo "FAILED: $relative"
      head -5 "$scratch/err.txt"
    fi
  done < <(find "$source/$module" -maxdepth 1 -name '*.h' | sort)
done
echo "$checked passed, $failed failed"
[[ $failed -eq 0 ]]
