#!/usr/bin/env bash
# The viewer's figures (issue 11), each beside its command-line equivalent in the same run, on a library of about
# a million frames:
#   - a pose query answered by the server (library and index opened once) against `motionwave query pose` (a
#     process that opens the library and loads the index each time);
#   - a 10,000-frame take streamed by the server as a GLB on the female body (GET /api/takes/ID/motion.glb) against
#     `motionwave export take ID --format glb --body female --out -`, and as raw joint positions (GET .../frames),
#     each at its first request (takes the server has not sent yet) and again (what the server kept);
#   - the frames per second at which the page draws the female body playing that take in headless chromium
#     (window.motionwave.drawnFps, over the last 2 s of 6 s of play).
# Usage: bench/view_bench.sh MOTIONWAVE_BIN WORK_DIR [REPEATS]
# The library (WORK_DIR/library.db, made once and kept; delete WORK_DIR to make it anew) holds 100 takes of 10,000
# frames made by bench/view_library.py from real takes of ../shared/data (CMU 131's three takes and wspr's
# louise.bvh and walk.bvh; data/ when the shared folder is absent): each take's own frames repeated, the root moved
# on the floor per file so that no two files have the same bytes (import skips a file it already holds).
# Prints medians in milliseconds and the ratios (server / command).
set -euo pipefail
mw=$(realpath "$1") work=$2 repeats=${3:-9}
here=$(cd "$(dirname "$0")/.." && pwd)
files=100 frames=10000
library="$work/library.db"
median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
now_ms() { echo $(($(date +%s%N) / 1000000)); }
ms_of() { local start end; start=$(now_ms); "$@" >/dev/null 2>&1; end=$(now_ms); echo $((end - start)); }
mwl() { "$mw" --library "$library" "$@"; }

if [ ! -f "$work/done" ]; then
  rm -f "$library" "$library"-* && mkdir -p "$work/takes"
  shared="$here/../shared/data/bvh"
  if [ -d "$shared/cmu131" ]; then
    bases=("$shared"/cmu131/131_0{1,2,3}.bvh "$shared/wspr/louise.bvh" "$shared/wspr/walk.bvh")
  else
    bases=("$here"/data/bvh/cmu131/131_03.bvh "$here/data/bvh/wspr/walk.bvh")
  fi
  start=$(now_ms)
  # Files written by an interrupted run are kept (the script writes them all again only when some are missing).
  if [ "$(find "$work/takes" -name '*.bvh' | wc -l)" -ne "$files" ]; then
    python3 "$here/bench/view_library.py" "$work/takes" "$files" "$frames" "${bases[@]}"
  fi
  written=$(now_ms)
  mwl init >/dev/null
  mwl import "$work/takes" --dance "viewer benchmark" >/dev/null
  imported=$(now_ms)
  mwl index build >/dev/null
  indexed=$(now_ms)
  rm -rf "$work/takes"
  printf 'built %s: files written in %.1f s, imported in %.1f s, pose index built in %.1f s (bases: %s)\n' \
    "$library" "$(echo "($written - $start) / 1000" | bc -l)" "$(echo "($imported - $written) / 1000" | bc -l)" \
    "$(echo "($indexed - $imported) / 1000" | bc -l)" "$(basename -a "${bases[@]}" | tr '\n' ' ')" |
    tee "$work/done"
else
  cat "$work/done"
fi

take=1
total=$(mwl list takes --json | python3 -c 'import json,sys; print(sum(t["frames"] for t in json.load(sys.stdin)))')
takes=$(mwl list takes --json | python3 -c 'import json,sys; print(len(json.load(sys.stdin)))')
take_frames=$(mwl show take "$take" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["frames"])')
echo "library: $takes takes, $total frames; take $take: $take_frames frames; $repeats repeats, medians; load average $(cut -d" " -f1-3 /proc/loadavg)"

coproc server { exec "$mw" --library "$library" view --port 0 2>/dev/null; }
read -r url <&"${server[0]}"
trap 'kill $server_PID 2>/dev/null || true' EXIT
curl -sf "${url}api/query/pose?take=$take&frame=10&k=10" >/dev/null # loads the index once
frame_of() { echo $((($1 * 7919) % take_frames)); }
curl_ms() { curl -sf -o /dev/null -w '%{time_total}\n' "$1" | awk '{print $1 * 1000}'; }

api_pose=$(for i in $(seq "$repeats"); do curl_ms "${url}api/query/pose?take=$take&frame=$(frame_of "$i")&k=10"; done | median)
cli_pose=$(for i in $(seq "$repeats"); do
  ms_of "$mw" --library "$library" query pose --take "$take" --frame "$(frame_of "$i")" -k 10 --no-rebuild
done | median)
# First requests (nothing kept yet: the take is loaded, retargeted and written), each on another take of the same
# length: takes 2 .. repeats+1 for the GLB, the next ones for the joint positions. Then take 1 again and again (the
# server keeps what it made: the retargeted motion and the replies, see docs/viewer.md).
first_glb=$(for i in $(seq "$repeats"); do curl_ms "${url}api/takes/$((1 + i))/motion.glb?body=female"; done | median)
first_frames=$(for i in $(seq "$repeats"); do curl_ms "${url}api/takes/$((1 + repeats + i))/frames"; done | median)
api_glb=$(for i in $(seq "$repeats"); do curl_ms "${url}api/takes/$take/motion.glb?body=female"; done | median)
cli_glb=$(for i in $(seq "$repeats"); do ms_of "$mw" --library "$library" export take "$take" --format glb --body female --out -; done | median)
api_frames=$(for i in $(seq "$repeats"); do curl_ms "${url}api/takes/$take/frames"; done | median)
glb_bytes=$(curl -sf "${url}api/takes/$take/motion.glb?body=female" | wc -c)
frames_bytes=$(curl -sf "${url}api/takes/$take/frames" | wc -c)
printf 'pose query (k=10): server %s ms, command %s ms, ratio %.4f (target: server <= 20 ms)\n' \
  "$api_pose" "$cli_pose" "$(echo "$api_pose / $cli_pose" | bc -l)"
printf '%s-frame take as GLB on female (%s bytes), first request: server %s ms, command %s ms, ratio %.3f (target: <= 200 ms)\n' \
  "$take_frames" "$glb_bytes" "$first_glb" "$cli_glb" "$(echo "$first_glb / $cli_glb" | bc -l)"
printf '%s-frame take as GLB on female, again (kept): server %s ms, ratio to the command %.4f\n' \
  "$take_frames" "$api_glb" "$(echo "$api_glb / $cli_glb" | bc -l)"
printf '%s-frame take as float32 joint positions (%s bytes): first request %s ms, again (kept) %s ms; ratios to the command'"'"'s GLB %.3f, %.4f\n' \
  "$take_frames" "$frames_bytes" "$first_frames" "$api_frames" "$(echo "$first_frames / $cli_glb" | bc -l)" \
  "$(echo "$api_frames / $cli_glb" | bc -l)"
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"

if command -v node >/dev/null && [ -x /usr/bin/chromium ] && [ -d "$here/tools/node/node_modules/playwright-core" ]; then
  MW_NODE_MODULES="$here/tools/node/node_modules" node - "$url" "$take" <<'JS'
const { createRequire } = require('node:module');
const { chromium } = createRequire(process.env.MW_NODE_MODULES + '/')('playwright-core');
(async () => {
  const [url, take] = process.argv.slice(2);
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader'] });
  for (const [width, height] of [[1280, 800]]) {
    const page = await browser.newPage({ viewport: { width, height } });
    await page.goto(url + '?take=' + take + '&body=female&frame=0', { timeout: 300000 });
    await page.waitForFunction(() => window.motionwave && window.motionwave.ready, null, { timeout: 300000 });
    await page.getByRole('button', { name: 'Play', exact: true }).click();
    await new Promise((r) => setTimeout(r, 6000));
    const fps = await page.evaluate(() => window.motionwave.drawnFps);
    console.log('page: the female body drawn at ' + fps.toFixed(1) + ' frames per second (headless chromium, ' +
                'SwiftShader software WebGL, ' + width + 'x' + height + ' window)');
    await page.close();
  }
  await browser.close();
})();
JS
else
  echo "page: not measured (needs node, /usr/bin/chromium and tools/node/node_modules/playwright-core)"
fi
