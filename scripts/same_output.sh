#!/usr/bin/env bash
# same_output.sh: write every output of a motionwave binary that a change of code shape must leave
# byte-identical, so that two binaries (before and after a refactoring) can be compared with diff -r:
#
#   scripts/same_output.sh OLD_BIN /tmp/same-old
#   scripts/same_output.sh NEW_BIN /tmp/same-new
#   diff -r /tmp/same-old /tmp/same-new
#
# It reads the sample data in ../data (relative to this script) and writes into OUTDIR:
#   library/   the import reports of data/bvh and data/amc into a fresh library (in a temp dir) and
#              the take list with every take's catalogue, unit and checksum
#   laban/     per take: the generated score and its report (native and LabanotationSuite JSON; key
#              poses every 30 frames and arms only for takes 3, 5, 8), the saved score exported from
#              the library (native and LabanotationSuite) and rendered (SVG and PNG, the only formats
#              the commands write); scores generated straight from files (the three Kinect CSVs, walk.bvh,
#              HDM_bk_walk.amc); the score files of data/laban converted (both LED .lbn, MoRTE, every
#              LabanotationSuite score, three of its gesture library) and a few rendered
#   export/    per take: BVH on its own skeleton and on the standard one, the original file(s) (an
#              AMC with its ASF), GLB on each of the four bodies (frames 0:600 of the takes longer
#              than that: 4, 6, 7)
#   segment/   takes 3, 4, 5, 6 and 8 cut with each method (energy, ppca, partition), a dry run with
#              other lengths, the evaluation of each method against 86_01's labels, the clip list,
#              the clips of takes 4 and 8 exported as BVH with their scores, one clip of 86_01 as GLB
#   compose/   pairs composed with each policy (add, front, back): walk.bvh + HDM_bk_walk (BVH with
#              AMC, across rigs), 131_03 + walk (one rig), two energy clips of 131_03, 005_11 (60 fps,
#              100 joints) + 86_01 frames 0-600 (120 fps), and the two files walk.bvh + HDM_bk_walk.amc
#              given by path; then blend, join and feet variants on one pair, a three-clip recipe,
#              compose next, and a saved composition shown and exported again. Each writes the
#              composed BVH, the spliced score and the --report --json seam figures
#   commands.txt  every command run, with its exit status (a command may fail in one binary only)
#
# Takes, in import order: 1-3 005_02, 005_06, 005_11 (60 fps), 4 131_03, 5 walk (120 fps),
# 6 86_01 (4,579 frames), 7 HDM_bd (3,134 frames), 8 HDM_bk_walk. About five minutes (218 runs,
# 3.5-4 min of CPU) with a sanitizer (Debug) build on one core.
#
# Normalised, because they legitimately differ from run to run or binary to binary (see normalise()):
#   - "created_at" time stamps of takes, clips and compositions: the clock at import;
#   - the temp dir of the library and the absolute path of data/ (printed in import reports);
#   - the wording of a take's unit note, changed on purpose (the height's digits, the doubt range);
# nothing else: scores, motion bytes and every numeric figure are compared as written.
# Human-readable messages on standard output are not kept (their wording may change); commands
# that have --json are run with it. Standard error (warnings) passes through to this script's.
set -euo pipefail

usage() {
  cat >&2 << 'EOF'
Usage: same_output.sh BIN OUTDIR

  BIN     a motionwave binary
  OUTDIR  an empty (or missing) folder for the outputs

Runs BIN on the sample data in ../data and writes every output that must stay byte-identical
across a change of code shape into OUTDIR. Compare two runs with: diff -r OUTDIR_A OUTDIR_B
EOF
  exit 2
}

[[ $# -eq 2 ]] || usage
[[ -x $1 && -f $1 ]] || {
  echo "same_output.sh: $1 is not an executable file" >&2
  usage
}
command -v jq > /dev/null || {
  echo "same_output.sh: needs jq" >&2
  exit 2
}
BIN=$(realpath "$1")
OUT=$2
DATA=$(cd "$(dirname "$0")/../data" && pwd)

mkdir -p "$OUT"
if [[ -n $(ls -A "$OUT") ]]; then
  echo "same_output.sh: $OUT is not empty" >&2
  exit 2
fi
OUT=$(realpath "$OUT")

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
LIB=$WORK/library.db

# Everything is written with paths relative to OUTDIR, so that the paths a command echoes into
# its JSON (compose's "out") are the same whichever OUTDIR is used.
cd "$OUT"
mkdir -p library laban/take laban/file laban/convert export segment compose

note() { echo "same_output: $*" >&2; }

# The one filter of text outputs, applied to the --json documents motionwave prints (one key per
# line) and to commands.txt; never to score, BVH or binary files, which are compared as written:
#   1. "created_at": the clock at import or save;
#   2. the temp dir of the library and the absolute path of data/;
#   3. a take's unit note ("unit" in import reports, "unit_source" in take records): its wording
#      changed on purpose (the standing height printed to the millimetre, a wrong unit suspected
#      outside 0.9-2.8 m instead of 1.4-2.1 m, a new sentence). The height in it is cut to <h> and
#      the doubt clause to its start: the unit chosen, "height_m" and "unit_scale" stay compared.
normalise() {
  sed -E \
    -e 's/("created_at": )"[^"]*"/\1"<time>"/' \
    -e "s|$WORK|<work>|g" \
    -e "s|$DATA|<data>|g" \
    -e '/"unit(_source)?": /{
      s/ \(standing height [0-9.]+ m[^"]*check the unit\)/ (standing height <h> m)/
      s/ \(standing height [0-9.]+ m\)/ (standing height <h> m)/
      s/; rest height [0-9.]+ m is outside [^"]*"/; rest height <h> m is outside"/
    }'
}

# run CMD...: run motionwave with the library; record the command and its exit status.
run() {
  local status=0
  "$BIN" --library "$LIB" "$@" > /dev/null || status=$?
  echo "$status $*" | normalise >> commands.txt
}

# json FILE CMD...: run motionwave --json, its document normalised into FILE; record the status.
json() {
  local file=$1 status=0
  shift
  "$BIN" --library "$LIB" --json "$@" > "$WORK/stdout" || status=$?
  normalise < "$WORK/stdout" > "$file"
  echo "$status $*" | normalise >> commands.txt
}

# ---- (a) the library ----------------------------------------------------------------------------
note "import"
run init
json library/import-bvh.json import "$DATA/bvh" --dance "Sample BVH" --performer "CMU"
json library/import-amc.json import "$DATA/amc"
json library/takes.json list takes
mapfile -t takes < <("$BIN" --library "$LIB" --json list takes | jq -r '.[].id')

# ---- (b) Labanotation scores --------------------------------------------------------------------
note "laban: takes ${takes[*]}"
few_takes=(3 5 8)
for t in "${takes[@]}"; do
  json "laban/take/$t.generate.json" laban generate take "$t" --save --out "laban/take/$t.generated.json"
  run laban generate take "$t" --format labanotationsuite --out "laban/take/$t.generated.ls.json"
  run laban export take "$t" --out "laban/take/$t.exported.json"
  run laban export take "$t" --format labanotationsuite --out "laban/take/$t.exported.ls.json"
  run laban render take "$t" --out "laban/take/$t.svg"
  run laban render take "$t" --out "laban/take/$t.png"
done
for t in "${few_takes[@]}"; do
  run laban generate take "$t" --every 30 --out "laban/take/$t.every30.json"
  run laban generate take "$t" --arms-only --out "laban/take/$t.arms.json"
done

note "laban: files"
for csv in "$DATA"/laban/labanotationsuite/kinect/*.csv; do
  name=$(basename "$csv" .csv)
  run laban generate --file "$csv" --out "laban/file/$name.json"
  run laban generate --file "$csv" --format labanotationsuite --out "laban/file/$name.ls.json"
done
run laban generate --file "$DATA/bvh/wspr/walk.bvh" --out laban/file/walk.json
run laban generate --file "$DATA/amc/hdm05/HDM_bk_walk.amc" --out laban/file/HDM_bk_walk.json

# Score files: the LED and MoRTE ones in both formats, every LabanotationSuite score to native,
# and three of the gesture library (all 90 would take minutes and read the same way).
scores=("$DATA"/laban/lbn/*.lbn "$DATA"/laban/morte_style/*.json)
for score in "${scores[@]}"; do
  name=$(basename "$score")
  run laban convert "$score" --out "laban/convert/$name.json"
  run laban convert "$score" --format labanotationsuite --out "laban/convert/$name.ls.json"
  run laban render --file "$score" --out "laban/convert/$name.svg"
done
gestures=(go.json "wave happily.json" "deictic you rotate.json")
for score in "$DATA"/laban/labanotationsuite/scores/*.json "${gestures[@]/#/$DATA/laban/labanotationsuite/library/}"; do
  name=$(basename "$score")
  run laban convert "$score" --out "laban/convert/${name// /_}"
done
for score in "$DATA/laban/labanotationsuite/scores/Ges01_wavehand.total.json" \
  "$DATA/laban/labanotationsuite/library/wave happily.json"; do
  name=$(basename "$score" .json)
  run laban render --file "$score" --out "laban/convert/${name// /_}.svg"
done

# ---- (c) exports --------------------------------------------------------------------------------
note "export"
bodies=(female mascot skeleton stick)
for t in "${takes[@]}"; do
  run export take "$t" --out "export/take$t.bvh"
  run export take "$t" --skeleton standard --out "export/take$t.standard.bvh"
  # The folder is made first: the old binary refused a missing one (the new one makes it).
  mkdir "export/take$t.original"
  run export take "$t" --format original --out "export/take$t.original/"
  # GLB is the slowest export: the takes longer than 600 frames (4, 6, 7) are posed for frames 0:600.
  range=()
  if [[ $t == 4 || $t == 6 || $t == 7 ]]; then range=(--range 0:600); fi
  for body in "${bodies[@]}"; do
    run export take "$t" --format glb --body "$body" "${range[@]}" --out "export/take$t.$body.glb"
  done
done

note "segment"
for t in 3 4 5 6 8; do
  for method in energy ppca partition; do
    json "segment/take$t.$method.json" segment take "$t" --method "$method"
  done
done
json segment/take4.energy.dry-run.json segment take 4 --min-length 0.8 --max-length 3 --dry-run
for method in energy ppca partition; do
  json "segment/evaluate.take6.$method.json" segment evaluate take 6 \
    --labels "$DATA/amc/cmu86/86_01.segments.csv" --method "$method"
done
json segment/clips.json list clips
for t in 4 8; do
  for c in $("$BIN" --library "$LIB" --json list clips --take "$t" | jq -r '.[].id'); do
    run export clip "$c" --out "segment/clip$c.bvh"
    run laban export clip "$c" --out "segment/clip$c.score.json"
  done
done
clip=$("$BIN" --library "$LIB" --json list clips --take 6 --method energy | jq -r '.[2].id')
run export clip "$clip" --format glb --body stick --out "segment/clip$clip.stick.glb"

# ---- (d) compositions ---------------------------------------------------------------------------
note "compose"
mapfile -t clips4 < <("$BIN" --library "$LIB" --json list clips --take 4 --method energy | jq -r '.[].id')
pairs=(
  "walk-bk take:5 take:8"
  "131-walk take:4 take:5"
  "clips131 clip:${clips4[1]} clip:${clips4[3]}"
  "00511-86 take:3 take:6:0-600"
  "files $DATA/bvh/wspr/walk.bvh $DATA/amc/hdm05/HDM_bk_walk.amc"
)
for pair in "${pairs[@]}"; do
  read -r name a b <<< "$pair"
  for policy in add front back; do
    base=compose/$name.$policy
    json "$base.json" compose "$a" "$b" --policy "$policy" --report \
      --out "$base.bvh" --score-out "$base.score.json"
  done
done
json compose/walk-bk.linear-end.json compose take:5 take:8 --blend linear --join end --report \
  --out compose/walk-bk.linear-end.bvh
json compose/walk-bk.inertial-free.json compose take:5 take:8 --blend inertial --feet free \
  --root-motion hold --frames 12 --search-window 0.5 --report --out compose/walk-bk.inertial-free.bvh
cat > "$WORK/recipe.json" << EOF
{
  "format": "motionwave-recipe",
  "version": 1,
  "title": "Phrase",
  "clips": [
    {"ref": "clip:${clips4[0]}"},
    {"ref": "take:8", "join": {"policy": "back", "frames": 12, "join": "best", "search_window_s": 0.5}},
    {"ref": "take:5:0-200", "join": {"policy": "front", "root_motion": "carry"}}
  ]
}
EOF
json compose/recipe.json compose --recipe "$WORK/recipe.json" --report \
  --out compose/recipe.bvh --score-out compose/recipe.score.json
json compose/next.json compose next "clip:${clips4[1]}" -k 5
json compose/save.json compose "clip:${clips4[1]}" take:8 --policy front --save duet
json compose/composition.json show composition 1
run export composition 1 --out compose/composition1.bvh --score-out compose/composition1.score.json

note "done: $(find . -type f | wc -l) files in $OUT"
