#!/usr/bin/env bash
# Builds MotionWave and runs it on the sample data in data/: creates a library, imports the takes with their
# catalogue data, lists and searches them, exports takes (BVH, original, GLB on a body), renders a score, composes.
# Installs the Debian packages it needs first.
# The library is demo/motionwave.db (made anew each run); your own ./motionwave.db is never touched.
set -euo pipefail
cd "$(dirname "$0")"
scripts/install-deps.sh
cmake -S . -B build-release -DCMAKE_BUILD_TYPE=Release -DMW_BUILD_TESTS=OFF -DMW_BUILD_BENCH=OFF >/dev/null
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
step laban generate take 5 --save
step laban render take 5 --out demo/86_01-staff.png --force
step compose take:5:0-600 take:4:0-600 --policy front --out demo/walk-hop.bvh --force --report
step check
printf '\nThe demo library is %s\n' "$MOTIONWAVE_LIBRARY"
