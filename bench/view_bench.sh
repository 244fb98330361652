#!/usr/bin/env bash
# The viewer's figures (issue 11), each beside its command-line equivalent in the same run:
#   - a pose query answered by the server (index loaded once) against `motionwave query pose` (a process that opens
#     the library and loads the index each time);
#   - a motion streamed by the server (GET /api/takes/ID/motion.glb?body=female and /frames) against
#     `motionwave export take ID --format glb --body female --out -`;
#   - frames per second the page draws the female body at in headless chromium (window.motionwave.drawnFps).
# Usage: bench/view_bench.sh MOTIONWAVE_BIN LIBRARY TAKE_ID [REPEATS]
# The library must have a pose index (motionwave index build). Prints medians in milliseconds and the ratios.
set -euo pipefail
mw=$1 library=$2 take=$3 repeats=${4:-9}
here=$(cd "$(dirname "$0")/.." && pwd)
median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
ms_of() { local start end; start=$(date +%s%N); "$@" >/dev/null 2>&1; end=$(date +%s%N); echo $(( (end - start) / 1000000 )); }

frames=$("$mw" --library "$library" show take "$take" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["frames"])')
total=$("$mw" --library "$library" list takes --json | python3 -c 'import json,sys; print(sum(t["frames"] for t in json.load(sys.stdin)))')
echo "library: $library, $total frames in all; take $take: $frames frames"

coproc server { exec "$mw" --library "$library" view --port 0 2>/dev/null; }
read -r url <&"${server[0]}"
trap 'kill $server_PID 2>/dev/null || true' EXIT
curl -s "${url}api/query/pose?take=$take&frame=10&k=10" >/dev/null  # loads the index once
frame_of() { echo $(( ($1 * 7919) % frames )); }

api_pose=$(for i in $(seq "$repeats"); do
  curl -s -o /dev/null -w '%{time_total}\n' "${url}api/query/pose?take=$take&frame=$(frame_of "$i")&k=10"; done |
  awk '{print $1 * 1000}' | median)
cli_pose=$(for i in $(seq "$repeats"); do
  ms_of "$mw" --library "$library" query pose --take "$take" --frame "$(frame_of "$i")" -k 10 --no-rebuild; done | median)
api_glb=$(for i in $(seq "$repeats"); do
  curl -s -o /dev/null -w '%{time_total}\n' "${url}api/takes/$take/motion.glb?body=female"; done | awk '{print $1 * 1000}' | median)
api_frames=$(for i in $(seq "$repeats"); do
  curl -s -o /dev/null -w '%{time_total}\n' "${url}api/takes/$take/frames"; done | awk '{print $1 * 1000}' | median)
cli_glb=$(for i in $(seq "$repeats"); do
  ms_of "$mw" --library "$library" export take "$take" --format glb --body female --out -; done | median)
printf 'pose query:  server %s ms, command %s ms, ratio %.3f\n' "$api_pose" "$cli_pose" "$(echo "$api_pose / $cli_pose" | bc -l)"
printf 'GLB (%s frames, female): server %s ms, command %s ms, ratio %.3f\n' "$frames" "$api_glb" "$cli_glb" \
  "$(echo "$api_glb / $cli_glb" | bc -l)"
printf 'joint positions (%s frames, float32): server %s ms\n' "$frames" "$api_frames"

if command -v node >/dev/null && [ -x /usr/bin/chromium ]; then
  MW_NODE_MODULES="$here/tools/node/node_modules" node - "$url" "$take" <<'JS'
const { createRequire } = require('node:module');
const { chromium } = createRequire(process.env.MW_NODE_MODULES + '/')('playwright-core');
(async () => {
  const [url, take] = process.argv.slice(2);
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader'] });
  const page = await browser.newPage({ viewport: { width: 1400, height: 860 } });
  await page.goto(url + '?take=' + take + '&body=female&frame=0');
  await page.waitForFunction(() => window.motionwave && window.motionwave.ready, null, { timeout: 180000 });
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  await new Promise((r) => setTimeout(r, 4000));
  const fps = await page.evaluate(() => window.motionwave.drawnFps);
  console.log('page: the female body drawn at ' + fps.toFixed(1) + ' frames per second (headless chromium, SwiftShader, 1400x860 window)');
  await browser.close();
})();
JS
fi
