#!/usr/bin/env bash
# Builds MotionWave and runs it on the sample data in data/: creates a library, imports the takes with their
# catalogue data, lists and searches them, exports takes (BVH, original, GLB on a body), segments them, generates
# and renders their scores, builds the pose index, runs a pose query and a Laban query, composes a dance from two
# of the clips segment made (clip:ID) with each policy (BVH and GLB on the female body) and one of three, groups
# three takes as a performance (a GLB with a figure per dancer), then serves the library with `motionwave view`
# and prints its address. `./demo.sh --no-view` stops before serving (for scripts and CI).
# Installs the Debian packages it needs first.
# The library is demo/motionwave.db (made anew each run); your own ./motionwave.db is never touched.
set -euo pipefail
cd "$(dirname "$0")"
serve=1
for arg in "$@"; do
  case "$arg" in
    --no-view) serve=0 ;;
    *) echo "usage: ./demo.sh [--no-view]" >&2; exit 2 ;;
  esac
done
scripts/install-deps.sh
# ccache, when installed, makes a second run (or one after another Release build) quick.
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build-release -DCMAKE_BUILD_TYPE=Release -DMW_BUILD_TESTS=OFF -DMW_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
cmake --build build-release -j"$(nproc 2>/dev/null || echo 2)" --target motionwave
mw="$PWD/build-release/cli/motionwave"
mkdir -p demo
rm -f demo/motionwave.db demo/motionwave.db-wal demo/motionwave.db-shm
export MOTIONWAVE_LIBRARY="$PWD/demo/motionwave.db"
step() { printf '\n$ motionwave %s\n' "$*"; "$mw" "$@"; }

step init
step import data/bvh/cmu05 --dance "CMU modern dance and ballet" --genre "modern dance" \
  --performer "CMU subject 5" --tag pirouette --tag ballet --licence "CMU Graphics Lab: free for all uses"
step import data/bvh/cmu131 --dance "Start, hop, stop" --genre "Michael Jackson style" --performer "CMU subject 131" \
  --licence "CMU Graphics Lab: free for all uses"
step import data/amc/cmu86/86_01.amc --dance "Walk, jump, punch, kick" --performer "CMU subject 86" \
  --licence "CMU Graphics Lab: free for all uses" --notes "segment labels in data/amc/cmu86/86_01.segments.csv"
step import data/amc/hdm05/HDM_bd_03-03_01_120.amc --dance "HDM05 session 03-03" --performer "HDM05 actor bd" \
  --licence "CC BY-SA 3.0, HDM05 (Müller et al. 2007)"
step import data/bvh/wspr/walk.bvh --dance "Walk" --licence "Apache-2.0 (bvh-matlab)"
step import data/bvh/wspr/walk.bvh
step list takes
step list dances
step search pirouette
step search walk
step show take 1
step export take 1 --out demo/005_02.bvh --range 0:300 --force
step export take 5 --out demo/86_01.amc --format original --force
cmp demo/86_01.amc data/amc/cmu86/86_01.amc && echo "demo/86_01.amc is byte for byte the imported file"
step body list
step export take 5 --format glb --body female --out demo/86_01-female.glb --force
step export take 1 --format bvh --skeleton standard --out demo/005_02-standard.bvh --force
takes=$("$mw" list takes --json | python3 -c 'import json,sys; print(" ".join(str(t["id"]) for t in json.load(sys.stdin)))')
for take in $takes; do
  step laban generate take "$take" --save
  step segment take "$take"
done
step list clips
step laban render take 5 --out demo/86_01-staff.png --force
step index build
step query pose --take 5 --frame 120 -k 5
step query laban "support.left:place then support.right:forward"
# Two of the clips segment made: the longest of 86_01 (take 5: walk, jump, punch, kick) and of 131_03 (take 4:
# start, hop, stop). Their rigs differ, so compose retargets both onto the standard skeleton.
longest_clip() {
  "$mw" list clips --take "$1" --json |
    python3 -c 'import json,sys; print(max(json.load(sys.stdin), key=lambda c: c["end_frame"] - c["begin_frame"])["id"])'
}
clip_a=$(longest_clip 5)
clip_b=$(longest_clip 4)
step show clip "$clip_a"
step show clip "$clip_b"
for policy in front back add; do
  step compose "clip:$clip_a" "clip:$clip_b" --policy "$policy" --out "demo/walk-hop-$policy.bvh" --force --report
done
step compose "clip:$clip_a" "clip:$clip_b" --policy front --save "walk then hop"
step export composition 1 --format glb --body female --out demo/walk-hop-female.glb --force
step export composition 1 --out demo/walk-hop.bvh --force
# A dance of three parts (each join with the same settings), its seams reported.
clip_c=$(longest_clip 1)
step compose "clip:$clip_a" "clip:$clip_b" "clip:$clip_c" --policy front --report --save "walk, hop, pirouette"
# The three CMU subject 5 takes as one performance, for the viewer's several-dancer stage (they were captured one
# after another, not together: a stand-in until a real ensemble capture is in data/), the second half a second in.
step performance create "CMU 5 trio" take:1 take:2 take:3 --offset take:2=0.5s --notes "three solos side by side"
step performance show "CMU 5 trio"
step export performance "CMU 5 trio" --format glb --body stick --out demo/cmu5-trio-stick.glb --force
# The archive: fields dance archives record, a fixity audit, the catalogue in Dublin Core, a dance as a BagIt bag.
step edit dance 1 --set production="CMU motion capture database" --set relation="https://mocap.cs.cmu.edu/"
step verify --all
step export catalogue --format dc-xml --out demo/catalogue.xml --force
rm -rf demo/bag-dance-1
step export bag dance 1 --out demo/bag-dance-1
# A studio's marker capture (Qualisys, the CAST set, 200 Hz): a marker take whose original is kept, and the
# standard skeleton solved from its markers as a take of its own, which plays on every body.
step import data/c3d/Qualisys.c3d --dance "Gait trial" --licence "MIT (ezc3d test files)"
newest_take() { "$mw" list takes --json | python3 -c 'import json,sys; print(max(t["id"] for t in json.load(sys.stdin)))'; }
marker_take=$(newest_take)
step show take "$marker_take"
step solve take "$marker_take"
step export take "$(newest_take)" --format glb --body female --out demo/qualisys-solved-female.glb --force
step check
printf '\nThe demo library is %s\n' "$MOTIONWAVE_LIBRARY"
if [ "$serve" = 1 ]; then
  printf '\n$ motionwave view   (open the address below in a browser; Ctrl-C stops)\n'
  exec "$mw" view
fi
