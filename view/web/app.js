// The MotionWave viewer: plays, reverses and steps a motion (a take, clip or composition of the library) on a
// chosen body beside its Labanotation staff. Everything comes from this server's /api/ (docs/viewer.md).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { Staff } from '/staff.js';
import { LibraryPanel } from '/library.js';

const $ = (id) => document.getElementById(id);

// What tests and scripts read: ready is true once the body and motion are loaded and drawn.
const mw = { ready: false, frame: 0, frameCount: 0, playing: false, direction: 1, body: 'female', kind: null, id: null,
             fps: 0, speed: 1, loop: true, error: null };
window.motionwave = mw;
mw.drawnFps = 0;

async function api(path) {
  const response = await fetch(path);
  if (!response.ok) {
    let message = response.status + ' ' + path;
    try { message = (await response.json()).error || message; } catch (e) { /* not JSON */ }
    throw new Error(message);
  }
  return response;
}

function status(text) { $('status').textContent = text; }

class Player {
  constructor(canvas) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf2f2ee);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 200);
    this.camera.position.set(2.2, 1.6, 4.2);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(0, 0.9, 0);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x777788, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, 6, 4);
    this.scene.add(sun);
    this.scene.add(new THREE.GridHelper(20, 20, 0x888888, 0xcccccc));
    this.loader = new GLTFLoader();
    this.model = null;
    this.mixer = null;
    this.action = null;
    this.hips = null;
    this.lastHips = null;
    this.frameTimes = [];
  }

  resize() {
    const canvas = this.renderer.domElement;
    const width = canvas.parentElement.clientWidth, height = canvas.parentElement.clientHeight;
    if (canvas.width !== width || canvas.height !== height) {
      this.renderer.setSize(width, height, false);
      this.camera.aspect = width / Math.max(1, height);
      this.camera.updateProjectionMatrix();
    }
  }

  // Replaces the figure with the GLB's body and its animation.
  async show(arrayBuffer) {
    const gltf = await this.loader.parseAsync(arrayBuffer, '');
    if (this.model) {
      this.scene.remove(this.model);
      this.model.traverse((o) => { if (o.geometry) o.geometry.dispose(); });
    }
    this.model = gltf.scene;
    this.scene.add(this.model);
    this.mixer = new THREE.AnimationMixer(this.model);
    this.action = gltf.animations.length ? this.mixer.clipAction(gltf.animations[0]) : null;
    if (this.action) this.action.play();
    this.hips = this.model.getObjectByName('Hips');
    this.lastHips = null;
  }

  pose(timeSeconds) {
    if (!this.action) return;
    this.action.time = Math.min(Math.max(0, timeSeconds), this.action.getClip().duration);
    this.mixer.update(0);
  }

  // The camera keeps its angle and distance and moves with the dancer's hips. Called every drawn frame, so it
  // reuses its vectors (getWorldPosition updates the hips' own chain of matrices, not the whole figure's).
  follow() {
    if (!this.hips) return;
    const now = this.hipsNow || (this.hipsNow = new THREE.Vector3());
    const delta = this.hipsDelta || (this.hipsDelta = new THREE.Vector3());
    this.hips.getWorldPosition(now);
    if (this.lastHips) {
      delta.subVectors(now, this.lastHips);
      delta.y = 0;
      this.camera.position.add(delta);
      this.controls.target.add(delta);
      this.lastHips.copy(now);
    } else {
      delta.subVectors(this.camera.position, this.controls.target);
      this.controls.target.set(now.x, 0.9, now.z);
      this.camera.position.copy(this.controls.target).add(delta);
      this.lastHips = now.clone();
    }
  }

  render() {
    this.resize();
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
    const t = performance.now();
    this.frameTimes.push(t);
    while (this.frameTimes.length && this.frameTimes[0] < t - 2000) this.frameTimes.shift();
  }

  // The share of the canvas's pixels that the figure changes: drawn once without it and once with it. For tests
  // ("the canvas shows the figure") and the status line.
  figureCoverage() {
    if (!this.model) return 0;
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const read = () => {
      this.renderer.render(this.scene, this.camera);
      const pixels = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      return pixels;
    };
    this.model.visible = false;
    const without = read();
    this.model.visible = true;
    const withFigure = read();
    let changed = 0;
    for (let i = 0; i < without.length; i += 4) {
      if (Math.abs(without[i] - withFigure[i]) + Math.abs(without[i + 1] - withFigure[i + 1]) +
          Math.abs(without[i + 2] - withFigure[i + 2]) > 24) changed++;
    }
    return changed / (w * h);
  }

  // Frames drawn per second over the last two seconds.
  fps() {
    const n = this.frameTimes.length;
    return n > 1 ? ((n - 1) * 1000) / (this.frameTimes[n - 1] - this.frameTimes[0]) : 0;
  }
}

const player = new Player($('view3d'));
mw.figureCoverage = () => player.figureCoverage();
const staff = new Staff($('staff'), (t) => seek(t * mw.fps));
let bodies = [];
let frame = 0;  // fractional while playing
let loadToken = 0;
let lastUrlUpdate = 0;

function lastFrame() { return Math.max(0, mw.frameCount - 1); }

function plural(kind) { return kind + 's'; }

function motionPath(kind, id) { return '/api/' + plural(kind) + '/' + id; }

function updateUrl(force) {
  const now = performance.now();
  if (!force && now - lastUrlUpdate < 250) return;
  lastUrlUpdate = now;
  const params = new URLSearchParams();
  if (mw.kind) params.set(mw.kind, mw.id);
  params.set('body', mw.body);
  params.set('frame', String(mw.frame));
  const url = '?' + params.toString();
  if (location.search !== url) history.replaceState(null, '', url);
}

function showFrame() {
  mw.frame = Math.round(frame);
  player.pose(frame / mw.fps);
  staff.setTime(frame / mw.fps, mw.playing);
  $('frame-slider').value = String(mw.frame);
  $('frame-readout').textContent = mw.frame + ' / ' + lastFrame();
  mw.drawnFps = player.fps();
}

function seek(target) {
  frame = Math.min(lastFrame(), Math.max(0, Math.round(target)));
  showFrame();
  updateUrl(true);
}

function play(direction) {
  mw.direction = direction;
  if (direction > 0 && frame >= lastFrame() && !mw.loop) frame = 0;
  if (direction < 0 && frame <= 0 && !mw.loop) frame = lastFrame();
  mw.playing = true;
}

function pause() {
  mw.playing = false;
  frame = Math.round(frame);
  showFrame();
  updateUrl(true);
}

function step(delta) {
  mw.playing = false;
  seek(Math.round(frame) + delta);
}

let last = performance.now();
function tick(now) {
  const dt = Math.max(0, (now - last) / 1000);
  last = now;
  if (mw.playing && mw.frameCount > 1) {
    frame += mw.direction * mw.speed * mw.fps * dt;
    const end = lastFrame();
    if (frame > end || frame < 0) {
      if (mw.loop) frame = ((frame % end) + end) % end;
      else {
        frame = Math.min(end, Math.max(0, frame));
        mw.playing = false;
      }
    }
    showFrame();
    updateUrl(false);
  }
  player.follow();
  player.render();
  requestAnimationFrame(tick);
}

// Loads the motion on the body; `ready` turns true after the first drawing of the new figure.
async function loadFigure() {
  const token = ++loadToken;
  mw.ready = false;
  status('loading ' + mw.kind + ' ' + mw.id + ' on ' + mw.body + '…');
  const response = await api(motionPath(mw.kind, mw.id) + '/motion.glb?body=' + encodeURIComponent(mw.body));
  const bytes = await response.arrayBuffer();
  if (token !== loadToken) return;
  await player.show(bytes);
  if (token !== loadToken) return;
  showFrame();
  player.follow();
  player.render();
  const body = bodies.find((b) => b.name === mw.body);
  $('credit').textContent = body && body.credit ? body.credit : '';
  status('');
  requestAnimationFrame(() => { if (token === loadToken) mw.ready = true; });
}

async function loadStaff(info) {
  if (!info.has_score) return staff.clear('no score for this ' + mw.kind + ' (motionwave laban generate ' +
                                          mw.kind + ' ' + mw.id + ' --save)');
  const svg = await (await api(motionPath(mw.kind, mw.id) + '/score.svg')).text();
  staff.show(svg, mw.frameCount / mw.fps, info.marks || []);
  staff.setTime(frame / mw.fps);
}

// Opens a take, clip or composition at `startFrame` on the current body.
export async function open(kind, id, startFrame = 0) {
  mw.ready = false;
  mw.playing = false;
  mw.kind = kind;
  mw.id = Number(id);
  const info = await (await api(motionPath(kind, id))).json();
  mw.frameCount = info.frames;
  mw.fps = info.frame_rate;
  frame = Math.min(Math.max(0, Number(startFrame) || 0), lastFrame());
  mw.frame = Math.round(frame);
  $('frame-slider').max = String(lastFrame());
  $('title').textContent = kind + ' ' + id + (info.name ? ': ' + info.name : '') + (info.dance ? ' (' + info.dance + ')' : '') +
      (info.label ? ' ' + info.label : '') + ', ' + info.frames + ' frames at ' + info.frame_rate + ' fps';
  showTimeline(info);
  updateUrl(true);
  // The staff first, so that `ready` (set once the figure is drawn) means everything is in place.
  mw.ready = false;
  await loadStaff(info);
  await loadFigure();
}

function showTimeline(info) {
  const box = $('timeline');
  box.replaceChildren();
  box.hidden = !info.marks || !info.marks.length;
  for (const mark of info.marks || []) {
    const part = document.createElement('button');
    part.type = 'button';
    part.className = 'timeline-part timeline-' + mark.kind;
    part.textContent = mark.label;
    part.style.flexGrow = String(Math.max(0.01, mark.to_s - mark.from_s));
    part.addEventListener('click', () => seek(mark.from_s * mw.fps));
    box.appendChild(part);
  }
}

export async function setBody(name) {
  mw.body = name;
  $('body').value = name;
  await loadFigure();
  updateUrl(true);
}

export function currentFrame() { return Math.round(frame); }

function wireControls() {
  $('play').addEventListener('click', () => play(1));
  $('pause').addEventListener('click', pause);
  $('reverse').addEventListener('click', () => play(-1));
  $('step-forward').addEventListener('click', () => step(1));
  $('step-back').addEventListener('click', () => step(-1));
  $('frame-slider').addEventListener('input', (e) => { mw.playing = false; seek(Number(e.target.value)); });
  $('speed').addEventListener('change', (e) => { mw.speed = Number(e.target.value); });
  $('loop').addEventListener('change', (e) => { mw.loop = e.target.checked; });
  $('body').addEventListener('change', (e) => setBody(e.target.value).catch(fail));
  document.addEventListener('keydown', (e) => {
    if (e.target.closest('input, select, textarea') && e.target.type !== 'range') return;
    if (e.key === ' ') { e.preventDefault(); mw.playing ? pause() : play(mw.direction); }
    else if (e.key === 'ArrowRight') { e.preventDefault(); step(1); }
    else if (e.key === 'ArrowLeft') { e.preventDefault(); step(-1); }
  });
}

function fail(error) {
  mw.error = String(error.message || error);
  status(mw.error);
}

async function start() {
  wireControls();
  requestAnimationFrame(tick);
  bodies = (await (await api('/api/bodies')).json()).bodies;
  for (const body of bodies) $('body').add(new Option(body.name, body.name));
  const params = new URLSearchParams(location.search);
  const wanted = params.get('body');
  mw.body = bodies.some((b) => b.name === wanted) ? wanted : (bodies.some((b) => b.name === 'female') ? 'female' : bodies[0].name);
  $('body').value = mw.body;
  const library = new LibraryPanel({ open: (kind, id, f) => open(kind, id, f).catch(fail), api, currentFrame: () => ({ kind: mw.kind, id: mw.id, frame: currentFrame() }) });
  await library.load();
  let kind = ['take', 'clip', 'composition', 'result'].find((k) => params.has(k));
  let id = kind ? params.get(kind) : null;
  if (!kind) {
    const first = library.firstTake();
    if (!first) return status('the library has no takes yet (motionwave import FILE)');
    kind = 'take';
    id = first;
  }
  await open(kind, id, Number(params.get('frame') || 0));
}

start().catch(fail);
