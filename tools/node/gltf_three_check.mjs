// three.js check of exported GLBs: Debian's chromium (headless, through playwright-core) loads three and its
// GLTFLoader from tools/node/node_modules, parses each GLB of DIR, plays its animation with an AnimationMixer at
// the sampled times of the JSON beside it (written by tests/body/export_three_samples), and compares every joint's
// world position with what MotionWave computed, and the hips' heading with the source's.
// Exit 0 when every file agrees, 1 when one does not, 77 (skipped) when chromium or the packages are absent.
// Usage: node tools/node/gltf_three_check.mjs DIR [--tolerance METRES] [--heading-tolerance DEGREES]
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
const threeDir = path.join(here, 'node_modules', 'three');

function skip(message) {
  console.log(`${message}: three.js check skipped`);
  process.exit(77);
}

const args = process.argv.slice(2);
if (args.length < 1) {
  console.error('usage: node gltf_three_check.mjs DIR [--tolerance METRES] [--heading-tolerance DEGREES]');
  process.exit(2);
}
const dir = path.resolve(args[0]);
let tolerance = 0.002;
let headingTolerance = 1.0;
for (let i = 1; i + 1 < args.length; i += 2) {
  if (args[i] === '--tolerance') tolerance = Number(args[i + 1]);
  else if (args[i] === '--heading-tolerance') headingTolerance = Number(args[i + 1]);
  else { console.error(`unknown option ${args[i]}`); process.exit(2); }
}
if (!fs.existsSync(chromiumPath)) skip(`chromium not found at ${chromiumPath} (scripts/install-deps.sh installs it)`);
if (!fs.existsSync(path.join(threeDir, 'package.json'))) skip(`three is not installed in ${here} (run scripts/install-deps.sh)`);
let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  skip(`playwright-core is not installed in ${here} (run scripts/install-deps.sh)`);
}

const cases = fs.readdirSync(dir).filter((f) => f.endsWith('.json')).sort()
  .map((f) => JSON.parse(fs.readFileSync(path.join(dir, f), 'utf8')));
if (cases.length === 0) { console.error(`no JSON references in ${dir}`); process.exit(1); }

// A page with an import map for three, and the files: /three/... from the package, /files/... from DIR.
const page_html = `<!doctype html><html><head><script type="importmap">
{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}
</script><script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
window.THREE = THREE; window.GLTFLoader = GLTFLoader; window.ready = true;
</script></head><body></body></html>`;
const types = { '.js': 'text/javascript', '.glb': 'model/gltf-binary', '.json': 'application/json' };
function serve(root, relative, response) {
  const file = path.resolve(root, relative);
  if (!file.startsWith(root + path.sep) || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
    response.writeHead(404).end();
    return;
  }
  response.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' });
  fs.createReadStream(file).pipe(response);
}
const server = http.createServer((request, response) => {
  const url = decodeURIComponent(new URL(request.url, 'http://localhost').pathname);
  if (url === '/') response.writeHead(200, { 'Content-Type': 'text/html' }).end(page_html);
  else if (url.startsWith('/three/')) serve(threeDir, url.slice('/three/'.length), response);
  else if (url.startsWith('/files/')) serve(dir, url.slice('/files/'.length), response);
  else response.writeHead(404).end();
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const origin = `http://127.0.0.1:${server.address().port}`;

let browser;
let failed = 0;
try {
  browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = await browser.newPage();
  page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
  await page.goto(`${origin}/`);
  await page.waitForFunction(() => window.ready === true, null, { timeout: 30000 });
  for (const expected of cases) {
    const result = await page.evaluate(async (c) => {
      const { THREE, GLTFLoader } = window;
      const bytes = await (await fetch(`/files/${c.glb}`)).arrayBuffer();
      const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(bytes, '/files/', resolve, reject));
      const clip = gltf.animations[0];
      const mixer = new THREE.AnimationMixer(gltf.scene);
      // One play-through, held at its last pose: the last sampled time is the clip's end, which a looping action
      // would wrap to its start.
      const action = mixer.clipAction(clip);
      action.setLoop(THREE.LoopOnce, 1);
      action.clampWhenFinished = true;
      action.play();
      const joints = Object.keys(c.samples[0].joints);
      let worst = 0, worstJoint = '', worstTime = 0, headingWorst = 0, missing = [];
      const v = new THREE.Vector3(), left = new THREE.Vector3(), right = new THREE.Vector3();
      for (const sample of c.samples) {
        mixer.setTime(sample.time);
        gltf.scene.updateMatrixWorld(true);
        for (const name of joints) {
          const node = gltf.scene.getObjectByName(name);
          if (!node) { if (!missing.includes(name)) missing.push(name); continue; }
          node.getWorldPosition(v);
          const [x, y, z] = sample.joints[name];
          const d = Math.hypot(v.x - x, v.y - y, v.z - z);
          if (d > worst) { worst = d; worstJoint = name; worstTime = sample.time; }
        }
        gltf.scene.getObjectByName('LeftUpLeg').getWorldPosition(left);
        gltf.scene.getObjectByName('RightUpLeg').getWorldPosition(right);
        const side = left.sub(right);
        const forward = new THREE.Vector3(side.x, side.y, side.z).cross(new THREE.Vector3(0, 1, 0));
        forward.y = 0;
        forward.normalize();
        const [hx, hz] = sample.source_heading;
        const dot = Math.max(-1, Math.min(1, forward.x * hx + forward.z * hz));
        headingWorst = Math.max(headingWorst, Math.acos(dot) * 180 / Math.PI);
      }
      return { duration: clip.duration, tracks: clip.tracks.length, worst, worstJoint, worstTime, headingWorst, missing,
               skinned: gltf.scene.getObjectsByProperty('isSkinnedMesh', true).length };
    }, expected);
    const duration = (expected.frames - 1) / expected.fps;
    const problems = [];
    if (result.missing.length) problems.push(`joints missing: ${result.missing.join(', ')}`);
    if (Math.abs(result.duration - duration) > 1e-4) problems.push(`duration ${result.duration} s, expected ${duration} s`);
    if (result.worst > tolerance) problems.push(`joint ${result.worstJoint} off by ${result.worst.toFixed(5)} m at ${result.worstTime.toFixed(3)} s`);
    if (result.headingWorst > headingTolerance) problems.push(`heading off by ${result.headingWorst.toFixed(3)} deg`);
    if (result.skinned < 1) problems.push('no skinned mesh');
    console.log(`${expected.glb}: ${result.tracks} tracks, ${result.duration.toFixed(3)} s, ` +
                `${expected.samples.length} sampled times, max joint error ${result.worst.toExponential(2)} m ` +
                `(${result.worstJoint}), heading max ${result.headingWorst.toFixed(4)} deg, ` +
                `${result.skinned} skinned mesh(es)${problems.length ? ' -- FAIL: ' + problems.join('; ') : ''}`);
    if (problems.length) failed += 1;
  }
} catch (e) {
  console.error(`three.js check: ${e.message}`);
  failed += 1;
} finally {
  if (browser) await browser.close();
  server.close();
}
console.log(`${cases.length - failed} of ${cases.length} GLBs agree with three.js GLTFLoader`);
process.exit(failed ? 1 : 0);
