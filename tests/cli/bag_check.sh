#!/usr/bin/env bash
# bag_check.sh BAG: checks a BagIt bag as MotionWave writes it (RFC 8493 1.0), with coreutils, sed and awk only,
# independently of workflow/bagit.cpp: bagit.txt byte for byte; every line of manifest-sha256.txt (sha256sum -c)
# and manifest-sha512.txt (sha512sum -c); every file under data/ in each manifest exactly once and nothing more;
# Payload-Oxum equal to the bytes and files under data/; every line of tagmanifest-sha256.txt.
# Prints one line per failure and exits 1 if there is any, else prints "bag BAG: valid" and exits 0 (2: usage).
# Paths in manifests are percent-encoded (%25, %0D, %0A); they are compared encoded, and decoded for sha*sum.
set -u
export LC_ALL=C

if [ $# -ne 1 ] || [ ! -d "$1" ]; then
  echo "usage: bag_check.sh BAG_DIRECTORY" >&2
  exit 2
fi
bag=$1
failures=0
fail() {
  echo "bag $bag: $*"
  failures=$((failures + 1))
}

cd "$bag" || exit 2
scratch=$(mktemp -d) || exit 2
trap 'rm -rf "$scratch"' EXIT

# bagit.txt exactly as RFC 8493 2.1.1 gives it for version 1.0 (and as write_bag writes it).
printf 'BagIt-Version: 1.0\nTag-File-Character-Encoding: UTF-8\n' >"$scratch/bagit.txt"
if [ ! -f bagit.txt ] || [ -L bagit.txt ]; then
  fail "bagit.txt: missing"
elif ! cmp -s bagit.txt "$scratch/bagit.txt"; then
  fail "bagit.txt: not the two lines of RFC 8493 2.1.1 for version 1.0, byte for byte"
fi

if [ ! -d data ] || [ -L data ]; then
  fail "data/: missing"
  exit 1
fi
while IFS= read -r -d '' odd; do
  fail "$odd: not a regular file or folder (a symbolic link or a special file)"
done < <(find data ! -type f ! -type d -print0)

# The payload's paths, percent-encoded as in a manifest, one a line, sorted.
find data -type f -print0 | sed -z 's/%/%25/g; s/\r/%0D/g; s/\n/%0A/g' | tr '\0' '\n' | sort >"$scratch/payload"

# A manifest as sha*sum -c reads it: "<hex>  <path>", the path decoded; a name with a backslash, CR or LF is
# escaped the coreutils way (a leading '\', then \\, \r and \n).
for_sum() {
  awk '
    function decoded(p,   out, i, c, code) {
      out = ""; escaped = 0
      for (i = 1; i <= length(p); i++) {
        c = substr(p, i, 1); code = toupper(substr(p, i + 1, 2))
        if (c == "%" && code == "25") { out = out "%"; i += 2 }
        else if (c == "%" && code == "0A") { out = out "\\n"; escaped = 1; i += 2 }
        else if (c == "%" && code == "0D") { out = out "\\r"; escaped = 1; i += 2 }
        else if (c == "\\") { out = out "\\\\"; escaped = 1 }
        else out = out c
      }
      return out
    }
    {
      if (!match($0, /^[0-9a-fA-F]+[ \t]+/)) { print "malformed"; next }
      digest = substr($0, 1, RLENGTH); sub(/[ \t]+$/, "", digest)
      path = decoded(substr($0, RLENGTH + 1))
      print (escaped ? "\\" : "") digest "  " path
    }'
}

# check_manifest FILE SUM HEX_DIGITS [payload]: the file's lines well formed, its digests right, and (payload) its
# paths exactly the payload's.
check_manifest() {
  local file=$1 sum=$2 digits=$3 payload=${4:-}
  if [ ! -f "$file" ] || [ -L "$file" ]; then
    fail "$file: missing"
    return
  fi
  local clean="$scratch/$file.lf"
  sed 's/\r$//' "$file" >"$clean"
  awk -v digits="$digits" -v file="$file" -v bag="$bag" -v payload="$payload" '
    {
      if (length($0) == 0 || !match($0, "^[0-9a-f]+  ") || RLENGTH != digits + 2) {
        printf "bag %s: %s:%d: not \"<%d lowercase hex digits>  <path>\"\n", bag, file, NR, digits; bad = 1; next
      }
      path = substr($0, digits + 3)
      if (payload != "" && substr(path, 1, 5) != "data/") {
        printf "bag %s: %s:%d: %s: not inside data/\n", bag, file, NR, path; bad = 1
      }
      if (path ~ /(^|\/)\.\.?(\/|$)/ || path ~ /^\//) {
        printf "bag %s: %s:%d: %s: unsafe path\n", bag, file, NR, path; bad = 1
      }
    }
    END { exit bad }' "$clean" || failures=$((failures + 1))
  if [ -s "$clean" ]; then
    for_sum <"$clean" >"$scratch/$file.sum"
    local output
    output=$("$sum" -c --quiet --strict "$scratch/$file.sum" 2>/dev/null)
    local status=$?
    if [ -n "$output" ]; then
      while IFS= read -r line; do fail "$file: $line"; done <<<"$output"
    elif [ $status -ne 0 ]; then
      fail "$file: $sum -c failed"
    fi
  fi
  [ -n "$payload" ] || return
  sed -E 's/^[0-9a-fA-F]+[ \t]+//; s/%0a/%0A/g; s/%0d/%0D/g' "$clean" | sort >"$scratch/$file.paths"
  while IFS= read -r path; do fail "$file: $path: listed more than once"; done < <(uniq -d "$scratch/$file.paths")
  sort -u "$scratch/$file.paths" >"$scratch/$file.unique"
  while IFS= read -r path; do fail "$path: not listed in $file"; done < <(comm -23 "$scratch/payload" "$scratch/$file.unique")
  while IFS= read -r path; do fail "$file: $path: listed, but no such file in data/"; done \
    < <(comm -13 "$scratch/payload" "$scratch/$file.unique")
}

check_manifest manifest-sha256.txt sha256sum 64 payload
check_manifest manifest-sha512.txt sha512sum 128 payload
check_manifest tagmanifest-sha256.txt sha256sum 64

# Payload-Oxum: OCTETS.FILES of everything under data/.
actual=$(find data -type f -exec stat -c %s {} + | awk '{ octets += $1; files += 1 } END { printf "%d.%d", octets, files }')
if [ ! -f bag-info.txt ]; then
  fail "bag-info.txt: missing"
else
  oxum=$(sed -n 's/\r$//; s/^Payload-Oxum:[ \t]//p' bag-info.txt)
  if [ -z "$oxum" ]; then
    fail "bag-info.txt: no Payload-Oxum"
  elif [ "$oxum" != "$actual" ]; then
    fail "bag-info.txt: Payload-Oxum is $oxum, data/ holds $actual (octets.files)"
  fi
fi

if [ $failures -ne 0 ]; then
  exit 1
fi
echo "bag $bag: valid"
exit 0
