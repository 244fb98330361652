// Reads BVH files with three.js' BVHLoader and prints, for chosen frames, the root bone's world position and a
// named bone's world position: what a three.js page would show. The BVH tests compare these with MotionWave's
// own reading (tests/cli/threejs_bvh_test.cpp). Exit status 77 when three is not installed (CTest: skipped).
// Usage: node tools/node/bvh_threejs.mjs REQUEST.json
//   REQUEST: [{"file": "x.bvh", "bone": "Head", "frames": [0, 10, ...]}, ...]
//   prints:  [{"file": ..., "root": [[x, y, z], ...], "bone": [[x, y, z], ...]}, ...] (file units)
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const modules = path.join(path.dirname(fileURLToPath(import.meta.url)), 'node_modules');
let THREE, BVHLoader;
try {
  const threeDir = fs.realpathSync(path.join(modules, 'three'));
  THREE = await import(pathToFileURL(path.join(threeDir, 'build', 'three.module.js')).href);
  ({ BVHLoader } = await import(pathToFileURL(path.join(threeDir, 'examples/jsm/loaders/BVHLoader.js')).href));
} catch (e) {
  console.log(`three is not installed in tools/node (run scripts/install-deps.sh); skipped (${e.message})`);
  process.exit(77);
}

// Poses the skeleton at frame `index` straight from the clip's tracks (one key per frame), as the mixer would.
function pose(bones, clip, index) {
  for (const track of clip.tracks) {
    const dot = track.name.lastIndexOf('.');
    const bone = bones.get(track.name.slice(0, dot));
    const size = track.getValueSize();
    const v = track.values.slice(index * size, index * size + size);
    if (track.name.endsWith('.position')) bone.position.set(v[0], v[1], v[2]);
    else bone.quaternion.set(v[0], v[1], v[2], v[3]);
  }
}

const request = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
const answer = [];
for (const item of request) {
  const result = new BVHLoader().parse(fs.readFileSync(item.file, 'utf8'));
  const bones = new Map(result.skeleton.bones.map((b) => [b.name, b]));
  const root = result.skeleton.bones[0];
  const named = bones.get(item.bone);
  if (!named) throw new Error(`${item.file}: no bone named ${item.bone}`);
  const out = { file: item.file, root: [], bone: [] };
  const world = new THREE.Vector3();
  for (const frame of item.frames) {
    pose(bones, result.clip, frame);
    root.updateMatrixWorld(true);
    out.root.push(root.getWorldPosition(world).toArray());
    out.bone.push(named.getWorldPosition(world).toArray());
  }
  answer.push(out);
}
console.log(JSON.stringify(answer));
