#!/usr/bin/env bash
# Precision, recall and F1 of each segmentation method over the spliced set (24 sessions made from the shared
# Bandai Namco, CMU and wspr clips) and over CMU 86_01, two ways: the segment_sessions tool (in memory, with the
# sensitivity table of docs/segmentation.md, and four more sets drawn with other seeds) and the command itself
# (`motionwave segment evaluate trials` on the sessions imported into a scratch library).
#
#   bench/segment_accuracy.sh [BUILD_DIR]   (default build-asan; any build with motionwave and segment_sessions)
#
# Needs ../shared/data beside the checkout. The speed figure is bench/segment_bench's (a Release build).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build-asan}"
tool="$build/tools/segment_sessions/segment_sessions"
mw="$build/cli/motionwave"
for binary in "$tool" "$mw"; do
  [[ -x "$binary" ]] || { echo "segment_accuracy: build $binary first (cmake --build $build --target motionwave segment_sessions)" >&2; exit 1; }
done
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

echo "== segment_sessions accuracy --sensitivity (in memory; the stored set, seed 13)"
"$tool" accuracy --sensitivity

echo
echo "== the behaviour-level methods on sets drawn with other seeds (sessions no parameter was chosen on)"
for seed in 11000 12000 13000 14000; do
  "$tool" accuracy --seed "$seed" --method partition --method ppca | grep spliced | sed "s/^/seed $seed: /"
done

echo
echo "== motionwave segment evaluate trials (the sessions written as BVH and imported)"
"$tool" write --out "$scratch/sessions" >/dev/null
"$mw" --library "$scratch/lib.db" init >/dev/null
"$mw" --library "$scratch/lib.db" import "$scratch"/sessions/*.bvh "$here/data/amc/cmu86/86_01.amc" >/dev/null
for method in energy ppca partition; do
  echo "-- $method, spliced set"
  "$mw" --library "$scratch/lib.db" segment evaluate trials --labels "$scratch/sessions/spliced_sessions.segments.csv" \
    --method "$method" | tail -n 1
  echo "-- $method, 86_01"
  "$mw" --library "$scratch/lib.db" segment evaluate trials --labels "$here/data/amc/cmu86/86_01.segments.csv" \
    --method "$method" | tail -n 1
done
