#!/usr/bin/env bash
# Hostile command lines against motionwave (issues 16 and 29): outputs that would destroy the archive, special files and
# links as inputs, files that lie about their size or rate, failures that must leave the library unchanged, and a
# read-only archive. Prints one row per case and a summary table.
#
#   scripts/hostile.sh [path/to/motionwave]      (default: build-asan/cli/motionwave, else build/cli/motionwave)
#
# A case passes when it exits as expected (0, or 1 with one line "motionwave: ..." and no "internal error"),
# takes under 10 s, does not crash (signal, sanitizer report) and, on failure, leaves the library's dump unchanged.
# Peak memory is the maximum resident set size from /usr/bin/time -v, when it is installed; the first case (the
# idle binary, --version) is the constant, and the ratio column is what a case took beyond it per input byte.
set -u
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-}"
if [[ -z "$bin" ]]; then
  for candidate in "$here/build-asan/cli/motionwave" "$here/build/cli/motionwave"; do
    [[ -x "$candidate" ]] && bin="$candidate" && break
  done
fi
[[ -x "$bin" ]] || { echo "hostile.sh: no motionwave binary (build it first, or give its path)" >&2; exit 2; }
command -v sqlite3 >/dev/null || { echo "hostile.sh: needs the sqlite3 command to compare library dumps" >&2; exit 2; }
have_time=0
[[ -x /usr/bin/time ]] && have_time=1
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0}"

work="$(mktemp -d "${TMPDIR:-/tmp}/mw-hostile.XXXXXX")"
trap 'chmod -R u+w "$work" 2>/dev/null; rm -rf "$work"' EXIT
cd "$work" || exit 2
lib="$work/lib.db"
data="$here/data"
walk="$data/bvh/wspr/walk.bvh"

mw() { "$bin" --library "$lib" "$@"; }  # for the set-up; cases say "mw" and run_case expands it
lib_dump() { sqlite3 "file:$lib?mode=ro" .dump 2>/dev/null | sha256sum | cut -c1-16; }

# ---- the library and the hostile inputs -----------------------------------------------------------------------
mw init >/dev/null 2>&1 || { echo "hostile.sh: cannot create $lib" >&2; exit 2; }  # only init creates a library
mw import "$walk" >/dev/null 2>&1 || { echo "hostile.sh: cannot import $walk" >&2; exit 2; }
mw import "$data/bvh/cmu05/005_02.bvh" >/dev/null 2>&1
mkfifo fifo.bvh fifo.csv fifo.json fifo.out
ln lib.db alias.bvh
echo keep >victim.txt
ln -s victim.txt link.bvh
ln -s victim.txt out.bvh.part
ln -s loop2.db loop1.db
ln -s loop1.db loop2.db
mkdir folder.bvh
echo mine >existing.bvh
sed 's/^Frames:.*/Frames: 10000000/' "$walk" >frames_1e7.bvh
sed 's/^Frames:.*/Frames: 100000000/' "$walk" >frames_1e8.bvh
sed 's/^Frame Time:.*/Frame Time: 1e-300/' "$walk" >rate_1e300.bvh
sed 's/^Frame Time:.*/Frame Time: 3600000/' "$walk" >rate_2.8e-7.bvh
python3 - <<'EOF'
# A BVH chain 300 joints deep; an ASF chain of 10,000 bones with a one-frame AMC.
depth = 300
t = ["HIERARCHY", "ROOT j0", "{", "OFFSET 0 0 0", "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"]
for d in range(1, depth + 1):
    t += ["JOINT j%d" % d, "{", "OFFSET 0 1 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
t += ["End Site", "{", "OFFSET 0 1 0", "}"] + ["}"] * (depth + 1)
t += ["MOTION", "Frames: 1", "Frame Time: 0.01", " ".join(["0"] * (6 + 3 * depth))]
open("deep.bvh", "w").write("\n".join(t) + "\n")
a = [":version 1.10", ":name chain", ":units", "  mass 1.0", "  length 1.0", "  angle deg", ":root",
     "  order TX TY TZ RX RY RZ", "  axis XYZ", "  position 0 0 0", "  orientation 0 0 0", ":bonedata"]
for b in range(1, 10001):
    a += ["  begin", "    id %d" % b, "    name b%d" % b, "    direction 0 1 0", "    length 0.01", "    axis 0 0 0 XYZ", "  end"]
a += [":hierarchy", "  begin", "    root b1"] + ["    b%d b%d" % (b, b + 1) for b in range(1, 10000)] + ["  end"]
import os
os.makedirs("chain", exist_ok=True)
open("chain/chain.asf", "w").write("\n".join(a) + "\n")
open("chain/chain.amc", "w").write("1\nroot 0 0 0 0 0 0\n")
os.makedirs("rate", exist_ok=True)
one = "\n".join(a[:12] + ["  begin", "    id 1", "    name b1", "    direction 0 1 0", "    length 0.01",
                          "    axis 0 0 0 XYZ", "  end", ":hierarchy", "  begin", "    root b1", "  end"]) + "\n"
open("rate/one.asf", "w").write(one)
open("rate/one.amc", "w").write("# Sampling rate: 1e300\n1\nroot 0 0 0 0 0 0\n")
os.makedirs("framenumber", exist_ok=True)
open("framenumber/one.asf", "w").write(one)
open("framenumber/one.amc", "w").write("2147483647\nroot 0 0 0 0 0 0\n1\nroot 0 0 0 0 0 0\n")
joints = ",0,0,0,2" * 25
open("slow.csv", "w").write("0" + joints + ",\n1000000000000000000" + joints + ",\n")
def score(tempo="120", start="0", duration="1"):
    return ('{"format": "motionwave-laban", "version": 1, "tempo_bpm": %s, "beats_per_bar": 4, "symbols": '
            '[{"part": "head", "direction": "forward", "level": "high", "start_s": %s, "duration_s": %s}]}'
            % (tempo, start, duration))
open("tempo.json", "w").write(score(tempo="2147483648"))
open("duration.json", "w").write(score(duration="1e20"))
open("late.json", "w").write(score(start="200000000"))
open("huge_number.json", "w").write(score(duration="1e309"))
open("recipe_1e309.json", "w").write('{"format": "motionwave-recipe", "version": 1e309, "clips": []}')
open("recipe_fifo_score.json", "w").write('{"format": "motionwave-recipe", "version": 1, "clips": ['
    '{"ref": "take:1:0-100", "score": "fifo.json"}, {"ref": "take:1:100-200", "join": {"join": "end"}}]}')
EOF
sed 's/^Dirn   1 186   97 /Dirn   1 186   200000000 /' "$data/laban/lbn/mw_arms_support.lbn" >far.lbn
# Issue 29's inputs: CR-only line endings, two joints of one name, values finite as doubles but not as floats, files
# of unknown kinds, a recipe frame past int, JSON 100,000 arrays deep, one LED line 100,000 times, a GLB whose node
# is its own child, a 100,000-bar score, a take at 10,000 fps, a file name that is not UTF-8.
tr '\n' '\r' <"$walk" >cr_only.bvh
sed '0,/JOINT /{s/^\([[:space:]]*JOINT \).*/\1Hips/}' "$walk" >two_names.bvh
awk 'f && NF > 3 {$4 = "1e300"} /^Frame Time/ {f = 1} {print}' "$walk" >rotation_1e300.bvh
awk 'f && NF > 3 {$1 = "1e39"} /^Frame Time/ {f = 1} {print}' "$walk" >position_1e39.bvh
printf 'trial\tend_frame\n1\t10\n' >table.tsv
mkdir -p unknown && cp table.tsv unknown/a.tsv && printf 'C3D?' >unknown/b.c3d
awk 'f && n < 10 {print; n++; next} f {next} /^Frames:/ {print "Frames: 10"; next} /^Frame Time:/ {print "Frame Time: 0.0001"; f = 1; next} {print}' "$walk" >fast_short.bvh
cp "$walk" "$(printf 'name\xff.bvh')"
python3 - "$data" <<'EOF2'
import json, struct, sys
data = sys.argv[1]
open("recipe_frames_2_32.json", "w").write('{"format": "motionwave-recipe", "version": 2, "clips": [{"ref": "take:1"}, '
    '{"ref": "take:2", "join": {"frames": 4294967297}}]}')
open("nested.json", "w").write('{"format": "motionwave-laban", "version": 1, "symbols": ' + "[" * 100000 + "]" * 100000 + "}")
lbn = open(data + "/laban/lbn/mw_arms_support.lbn").read().splitlines()
dirn = next(line for line in lbn if line.startswith("Dirn"))
open("dirn_100000.lbn", "w").write("\n".join(lbn + [dirn] * 100000) + "\n")
glb = open(data + "/bodies/stickfigure_cmu31_tpose.glb", "rb").read()
length, = struct.unpack("<I", glb[12:16])
model = json.loads(glb[20:20 + length])
model["nodes"][1]["children"] = model["nodes"][1].get("children", []) + [1]
chunk = json.dumps(model).encode()
chunk += b" " * (-len(chunk) % 4)
rest = glb[20 + length:]
out = struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(chunk) + len(rest)) + struct.pack("<I4s", len(chunk), b"JSON")
open("self_child.glb", "wb").write(out + chunk + rest)
score = {"format": "motionwave-laban", "version": 1, "tempo_bpm": 480, "beats_per_bar": 4, "symbols": [
    {"part": "head", "direction": "forward", "level": "high", "start_s": 0, "duration_s": 0.5},
    {"part": "head", "direction": "forward", "level": "high", "start_s": 99998 * 0.5, "duration_s": 0.5}]}
open("bars_100000.json", "w").write(json.dumps(score))
EOF2
mw import fast_short.bvh >/dev/null 2>&1  # take 3: 10 frames at 10,000 fps
mw laban generate take 1 --save >/dev/null 2>&1

# ---- running a case -------------------------------------------------------------------------------------------
tried=0 clean=0 crashes=0 hangs=0 changed=0 wrong=0 peak_kb=0 baseline_kb=0
rows=()
# run_case NAME EXPECT INPUT_BYTES -- ARGS...   (EXPECT: ok or fail; INPUT_BYTES: size of the hostile input or 0)
run_case() {
  local name="$1" expect="$2" input_bytes="$3"
  shift 4
  # "mw ARGS" is motionwave on the current library.
  if [[ "$1" == mw ]]; then
    shift
    set -- "$bin" --library "$lib" "$@"
  fi
  local before after status seconds kb=0 verdict="ok" start end
  before="$(lib_dump)"
  start=$(date +%s.%N)
  if ((have_time)); then
    /usr/bin/time -v -o time.txt timeout -s KILL 10 "$@" >out.txt 2>err.txt </dev/null
    status=$?
    kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' time.txt 2>/dev/null)
    [[ -z "$kb" ]] && kb=0
    # /usr/bin/time reports a killed child as "Command terminated by signal 9".
    grep -q "terminated by signal 9" time.txt && status=137
  else
    timeout -s KILL 10 "$@" >out.txt 2>err.txt </dev/null
    status=$?
  fi
  end=$(date +%s.%N)
  seconds=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.2f", b - a}')
  after="$(lib_dump)"
  tried=$((tried + 1))
  ((kb > peak_kb)) && peak_kb=$kb
  local lines
  lines=$(wc -l <err.txt)
  if ((status == 137)); then
    verdict="HANG"; hangs=$((hangs + 1))
  elif ((status > 128)) || grep -q "AddressSanitizer\|UndefinedBehaviorSanitizer\|runtime error:" err.txt; then
    verdict="CRASH"; crashes=$((crashes + 1))
  elif [[ "$expect" == fail ]]; then
    if ((status == 1)) && ((lines == 1)) && grep -q "^motionwave: " err.txt && ! grep -q "internal error" err.txt; then
      clean=$((clean + 1)); verdict="clean error"
    else
      verdict="WRONG (exit $status, $lines lines)"; wrong=$((wrong + 1))
    fi
    if [[ "$before" != "$after" ]]; then verdict="LIBRARY CHANGED"; changed=$((changed + 1)); fi
  else
    if ((status == 0)); then verdict="ok"; else verdict="WRONG (exit $status)"; wrong=$((wrong + 1)); fi
  fi
  ((tried == 1)) && baseline_kb=$kb
  # What the case took beyond the idle binary (the constant), per byte of its hostile input.
  local ratio="-"
  if ((input_bytes > 0)); then
    ratio=$(awk -v k="$kb" -v z="$baseline_kb" -v b="$input_bytes" 'BEGIN {printf "%.1f", (k - z) * 1024 / b}')
  fi
  local message
  message="$(head -c 110 err.txt | head -n 1)"
  rows+=("$(printf '| %-34s | %-6s | %4s | %5s | %8s | %6s | %-16s | %s' "$name" "$expect" "$status" "$seconds" "$kb" \
    "$ratio" "$verdict" "${message//|/\\|}")")
}

size() { stat -c %s "$1"; }

# The constant: what the binary takes doing nothing (a sanitizer build's shadow memory is most of it).
run_case "baseline: --version" ok 0 -- "$bin" --version
# Outputs that would destroy or leak.
run_case "export --out the library" fail 0 -- mw export take 1 --out lib.db --force
run_case "export --out lib.db-wal" fail 0 -- mw export take 1 --out lib.db-wal --force
run_case "export --out a hard link to it" fail 0 -- mw export take 1 --out alias.bvh --force
run_case "laban export --out the pose index" fail 0 -- mw laban export take 1 --out lib.db.poseindex --force
run_case "laban render --out the library" fail 0 -- mw laban render take 1 --out ./lib.db --force
run_case "laban generate --out the library" fail 0 -- mw laban generate take 1 --out lib.db --force
run_case "compose --out the library" fail 0 -- mw compose take:1:0-100 take:1:100-200 --join end --out lib.db --force
run_case "compose --score-out lib.db-shm" fail 0 -- mw compose take:1:0-100 take:1:100-200 --join end \
  --score-out lib.db-shm --force
run_case "export over an existing file" fail 0 -- mw export take 1 --out existing.bvh
run_case "export --out /dev/null" fail 0 -- mw export take 1 --out /dev/null --force
run_case "export --out a FIFO" fail 0 -- mw export take 1 --out fifo.out --force
run_case "export --out a symlink" fail 0 -- mw export take 1 --out link.bvh --force
run_case "export --out a directory" fail 0 -- mw export take 1 --out folder.bvh --force
run_case "export, OUT.part planted as a link" ok 0 -- mw export take 1 --out out.bvh
run_case "export --out - (standard output)" ok 0 -- mw export take 1 --out -
run_case "compose --save N --out /no/dir" fail 0 -- mw compose take:1:0-100 take:1:100-200 --join end --save duet \
  --out /no/dir/x.bvh
run_case "laban generate --save --out /no/dir" fail 0 -- mw laban generate take 2 --save --out /no/dir/x.json
# Reads that never end.
run_case "import Frames: 10,000,000 (260 KB)" fail "$(size frames_1e7.bvh)" -- mw import frames_1e7.bvh
run_case "import Frames: 100,000,000" fail "$(size frames_1e8.bvh)" -- mw import frames_1e8.bvh
run_case "import Frame Time: 1e-300" fail "$(size rate_1e300.bvh)" -- mw import rate_1e300.bvh
run_case "import Frame Time: 3600000" fail "$(size rate_2.8e-7.bvh)" -- mw import rate_2.8e-7.bvh
run_case "import a BVH 300 joints deep" fail "$(size deep.bvh)" -- mw import deep.bvh
run_case "import a 10,000-bone ASF chain" fail "$(size chain/chain.asf)" -- mw import chain/chain.amc
run_case "import AMC sampling rate 1e300" fail 0 -- mw import rate/one.amc
run_case "import AMC frame 2147483647, next" fail 0 -- mw import framenumber/one.amc
run_case "laban import tempo_bpm 2^31" fail 0 -- mw laban import tempo.json --take 1
run_case "laban import duration_s 1e20" fail 0 -- mw laban import duration.json --take 1
run_case "laban import start 200,000,000 s" fail 0 -- mw laban import late.json --take 1
run_case "laban import LBN y = 200,000,000" fail 0 -- mw laban import far.lbn --take 1
run_case "laban render --file tempo 2^31" fail 0 -- mw laban render --file tempo.json --out t.svg
run_case "laban import 1e309" fail 0 -- mw laban import huge_number.json --take 1
run_case "compose --recipe with 1e309" fail 0 -- mw compose --recipe recipe_1e309.json
run_case "laban generate Kinect CSV 3,000 years" fail 0 -- mw laban generate --file slow.csv --out slow.json
run_case "import /dev/zero" fail 0 -- mw import /dev/zero
run_case "import /dev/urandom" fail 0 -- mw import /dev/urandom
run_case "import a FIFO" fail 0 -- mw import fifo.bvh
run_case "import --manifest /dev/zero" fail 0 -- mw import --manifest /dev/zero
run_case "import --manifest a FIFO" fail 0 -- mw import --manifest fifo.csv
run_case "compose --recipe /dev/zero" fail 0 -- mw compose --recipe /dev/zero
run_case "compose --recipe a FIFO" fail 0 -- mw compose --recipe fifo.json
run_case "compose, a recipe's score a FIFO" fail 0 -- mw compose --recipe recipe_fifo_score.json
run_case "laban import /dev/urandom" fail 0 -- mw laban import /dev/urandom --take 1
run_case "laban render --file a FIFO" fail 0 -- mw laban render --file fifo.json --out x.svg
run_case "--library a symlink loop: list" fail 0 -- "$bin" --library loop1.db list takes
run_case "--library a symlink loop: init" fail 0 -- "$bin" --library loop1.db init
# Issue 29 (hardening, round three).
run_case "import CR-only line endings" fail "$(size cr_only.bvh)" -- mw import cr_only.bvh
run_case "import two joints of one name" fail 0 -- mw import two_names.bvh
run_case "import a rotation of 1e300" fail 0 -- mw import rotation_1e300.bvh
run_case "import a position of 1e39" fail 0 -- mw import position_1e39.bvh
run_case "import a .tsv that is no Qualisys export" fail 0 -- mw import table.tsv
run_case "import a folder of malformed marker files" fail 0 -- mw import unknown
run_case "import --json, a name not UTF-8" ok 0 -- mw --json import "$(printf 'name\xff.bvh')"
run_case "compose, recipe frames 2^32 + 1" fail 0 -- mw compose --recipe recipe_frames_2_32.json --out r.bvh
run_case "compose A too short (names A)" fail 0 -- mw compose take:1:0-20 take:2 --policy front --frames 30 \
  --out short.bvh
run_case "compose A 10 frames at 10,000 fps" fail 0 -- mw compose take:3 take:2 --out fast.bvh
run_case "laban import 100,000 arrays deep" fail "$(size nested.json)" -- mw laban import nested.json --take 1
run_case "laban render LBN Dirn x 100,000" ok "$(size dirn_100000.lbn)" -- mw laban render --file dirn_100000.lbn \
  --out dirn.svg --to 10
run_case "laban render 99,999 bars to PNG" fail 0 -- mw laban render --file bars_100000.json --out bars.png
run_case "laban render --from past the end" fail 0 -- mw laban render take 1 --from 100000 --out late.svg
run_case "body import, a node its own child" fail "$(size self_child.glb)" -- mw body import self_child.glb \
  --name loop --licence CC0
run_case "index build" ok 0 -- mw index build
# On a copy no sqlite3 dump has touched (the dumps' read-only connections leave a -wal and -shm of their own).
mkdir idx && sqlite3 "$lib" "VACUUM INTO 'idx/lib.db'"
"$bin" --library idx/lib.db index build >/dev/null 2>&1
if [[ -e idx/lib.db-wal || -e idx/lib.db-shm ]]; then
  rows+=("| index build left $(cd idx && ls lib.db-wal lib.db-shm 2>/dev/null | tr '\n' ' ')behind |")
  wrong=$((wrong + 1))
fi
[[ "$(cat victim.txt)" == keep ]] || rows+=("| victim.txt was overwritten through a link |")

# A read-only archive: the file and its folder read-only; as root, the commands run as nobody.
mkdir ro && cp lib.db ro/lib.db && mkdir ro/out && chmod 777 ro/out && chmod 444 ro/lib.db && chmod 555 ro
as=()
if [[ $(id -u) == 0 ]] && command -v setpriv >/dev/null; then as=(setpriv --reuid=65534 --regid=65534 --clear-groups); fi
lib_saved="$lib"
lib="$work/ro/lib.db"
chmod o+rx "$work"
run_case "read-only: list takes" ok 0 -- "${as[@]}" "$bin" --library "$lib" list takes
run_case "read-only: show take 1" ok 0 -- "${as[@]}" "$bin" --library "$lib" show take 1
run_case "read-only: search walk" ok 0 -- "${as[@]}" "$bin" --library "$lib" search walk
run_case "read-only: export take 1" ok 0 -- "${as[@]}" "$bin" --library "$lib" export take 1 --out "$work/ro/out/t.bvh"
run_case "read-only: query laban" ok 0 -- "${as[@]}" "$bin" --library "$lib" query laban "arm.right:forward:high"
run_case "read-only: check" ok 0 -- "${as[@]}" "$bin" --library "$lib" check
run_case "read-only: laban generate --save" fail 0 -- "${as[@]}" "$bin" --library "$lib" laban generate take 1 --save
run_case "read-only: import" fail 0 -- "${as[@]}" "$bin" --library "$lib" import "$data/bvh/cmu05/005_06.bvh"
lib="$lib_saved"

# ---- the tables -----------------------------------------------------------------------------------------------
echo "| case | expect | exit | s | peak KB | (peak - baseline)/input | verdict | standard error |"
echo "|---|---|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
echo
echo "| inputs tried | clean errors | crashes | hangs > 10 s | library changes | wrong outcome | peak memory |"
echo "|---|---|---|---|---|---|---|"
peak="-"
((have_time)) && peak="$((peak_kb / 1024)) MB"
echo "| $tried | $clean | $crashes | $hangs | $changed | $wrong | $peak |"
((crashes + hangs + changed + wrong == 0))
