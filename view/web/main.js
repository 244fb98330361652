// The MotionWave viewer: plays, reverses and steps a motion (a take, clip or composition of the library) on a
// chosen body beside its Labanotation staff. Everything comes from this server's /api/ (docs/viewer.md).
// This file wires the page: the state (state.js), the figure (player.js), the staff (staff.js), the transport
// controls and keys, the animation loop, opening items, and the panels of index.html's [data-panel] blocks, each
// the module panels/NAME.js, mounted with mount(root, state, api).
import { State, readUrl } from '/state.js';
import { Player } from '/player.js';
import { Staff } from '/staff.js';

const $ = (id) => document.getElementById(id);

const state = new State();
window.motionwave = state;

const player = new Player($('view3d'));
state.figureCoverage = () => player.figureCoverage();
const staff = new Staff($('staff'), (t) => state.seek(t * state.fps));
let bodies = [];
let loadToken = 0;

// What the panels are given to reach the server and the player.
const api = {
  // The reply's JSON; a failure (a refused request, or an error reply) throws with the server's message.
  async json(path, init) {
    const response = await fetch(path, init);
    let document = null;
    try { document = await response.json(); } catch (e) { /* not JSON */ }
    if (!response.ok) throw new Error((document && document.error) || response.status + ' ' + path);
    return document;
  },
  // Opens a take, clip, composition or result at a frame; a failure is shown on the status line.
  open: (kind, id, frame) => open(kind, id, frame).catch((error) => state.fail(error)),
};

async function get(path) {
  const response = await fetch(path);
  if (!response.ok) {
    let message = response.status + ' ' + path;
    try { message = (await response.json()).error || message; } catch (e) { /* not JSON */ }
    throw new Error(message);
  }
  return response;
}

function motionPath(kind, id) { return '/api/' + kind + 's/' + id; }

// The controls draw from the state.
function drawControls() {
  state.subscribe(['frame', 'frameCount'], (s, changed) => {
    if (changed.has('frameCount')) $('frame-slider').max = String(s.lastFrame());
    $('frame-slider').value = String(s.frame);
    $('frame-readout').textContent = s.frame + ' / ' + s.lastFrame();
  });
  state.subscribe(['position', 'playing'], (s) => {
    if (s.fps > 0) {
      player.pose(s.position / s.fps);
      staff.setTime(s.position / s.fps, s.playing);
    }
  });
  state.subscribe(['speed'], (s) => { $('speed').value = String(s.speed); });
  state.subscribe(['loop'], (s) => { $('loop').checked = s.loop; });
  state.subscribe(['body'], (s) => { $('body').value = s.body; });
  state.subscribe(['status'], (s) => { $('status').textContent = s.status; });
  state.subscribe(['ready'], (s) => {
    if (!s.ready) return;
    const body = bodies.find((b) => b.name === s.body);
    $('credit').textContent = body && body.credit ? body.credit : '';
  });
  state.subscribe(['info'], (s) => {
    const info = s.info;
    $('title').textContent = s.kind + ' ' + s.id + (info.name ? ': ' + info.name : '') +
        (info.dance ? ' (' + info.dance + ')' : '') + (info.label ? ' ' + info.label : '') + ', ' + info.frames +
        ' frames at ' + info.frame_rate + ' fps';
    drawTimeline(info.marks || []);
  });
}

function drawTimeline(marks) {
  const box = $('timeline');
  box.replaceChildren();
  box.hidden = !marks.length;
  for (const mark of marks) {
    const part = document.createElement('button');
    part.type = 'button';
    part.className = 'timeline-part timeline-' + mark.kind;
    part.textContent = mark.label;
    part.style.flexGrow = String(Math.max(0.01, mark.to_s - mark.from_s));
    part.addEventListener('click', () => state.seek(mark.from_s * state.fps));
    box.appendChild(part);
  }
}

// The transport controls and keys change the state, and only that.
function wireControls() {
  $('play').addEventListener('click', () => state.play(1));
  $('pause').addEventListener('click', () => state.pause());
  $('reverse').addEventListener('click', () => state.play(-1));
  $('step-forward').addEventListener('click', () => state.step(1));
  $('step-back').addEventListener('click', () => state.step(-1));
  $('frame-slider').addEventListener('input', (e) => {
    state.set({ playing: false });
    state.seek(Number(e.target.value));
  });
  $('speed').addEventListener('change', (e) => state.set({ speed: Number(e.target.value) }));
  $('loop').addEventListener('change', (e) => state.set({ loop: e.target.checked }));
  $('body').addEventListener('change', (e) => setBody(e.target.value).catch((error) => state.fail(error)));
  document.addEventListener('keydown', (e) => {
    if (e.target.closest('input, select, textarea') && e.target.type !== 'range') return;
    if (e.key === ' ') {
      e.preventDefault();
      if (state.playing) state.pause();
      else state.play(state.direction);
    } else if (e.key === 'ArrowRight') {
      e.preventDefault();
      state.step(1);
    } else if (e.key === 'ArrowLeft') {
      e.preventDefault();
      state.step(-1);
    }
  });
}

// The animation loop: the playhead moves by the time since the last frame, and the figure is drawn.
let last = performance.now();
function tick(now) {
  const seconds = Math.max(0, (now - last) / 1000);
  last = now;
  state.advance(seconds);
  state.set({ drawnFps: player.fps() });
  player.follow();
  player.render();
  requestAnimationFrame(tick);
}

// Loads the motion on the body; `ready` turns true after the first drawing of the new figure.
async function loadFigure() {
  const token = ++loadToken;
  state.set({ ready: false, status: 'loading ' + state.kind + ' ' + state.id + ' on ' + state.body + '…' });
  const response = await get(motionPath(state.kind, state.id) + '/motion.glb?body=' + encodeURIComponent(state.body));
  const bytes = await response.arrayBuffer();
  if (token !== loadToken) return;
  await player.show(bytes);
  if (token !== loadToken) return;
  player.pose(state.position / state.fps);
  player.follow();
  player.render();
  state.set({ status: '' });
  requestAnimationFrame(() => { if (token === loadToken) state.set({ ready: true }); });
}

async function loadStaff(info) {
  if (!info.has_score) return staff.clear('no score for this ' + state.kind + ' (motionwave laban generate ' +
                                          state.kind + ' ' + state.id + ' --save)');
  const svg = await (await get(motionPath(state.kind, state.id) + '/score.svg')).text();
  staff.show(svg, state.frameCount / state.fps, info.marks || []);
  staff.setTime(state.position / state.fps);
}

// Opens a take, clip, composition or result at `startFrame` on the current body.
async function open(kind, id, startFrame = 0) {
  state.set({ ready: false, playing: false });
  const info = await (await get(motionPath(kind, id))).json();
  const frameCount = info.frames;
  const start = Math.min(Math.max(0, Number(startFrame) || 0), Math.max(0, frameCount - 1));
  state.set({ kind, id: Number(id), frameCount, fps: info.frame_rate, position: start, info, ready: false });
  // The staff first, so that `ready` (set once the figure is drawn) means everything is in place.
  await loadStaff(info);
  await loadFigure();
}

async function setBody(name) {
  state.set({ body: name });
  await loadFigure();
}

// Going back or forward to an address of this page opens what it names.
async function reopen(target) {
  const body = bodies.some((b) => b.name === target.body) ? target.body : state.body;
  if (target.kind && (target.kind !== state.kind || target.id !== state.id)) {
    state.set({ body });
    await open(target.kind, target.id, target.frame);
  } else {
    if (body !== state.body) await setBody(body);
    state.seek(target.frame);
  }
}

// Each [data-panel="NAME"] block of the page is run by panels/NAME.js.
function mountPanels() {
  return Promise.all([...document.querySelectorAll('[data-panel]')].map(async (root) => {
    const panel = await import('/panels/' + root.dataset.panel + '.js');
    await panel.mount(root, state, api);
  }));
}

async function start() {
  drawControls();
  wireControls();
  requestAnimationFrame(tick);
  const wanted = readUrl();
  bodies = (await (await get('/api/bodies')).json()).bodies;
  for (const body of bodies) $('body').add(new Option(body.name, body.name));
  const body = bodies.some((b) => b.name === wanted.body) ? wanted.body
      : (bodies.some((b) => b.name === 'female') ? 'female' : bodies[0].name);
  state.set({ body });
  $('body').value = body;
  await mountPanels();
  let { kind, id } = wanted;
  if (!kind) {
    const takes = (await api.json('/api/takes')).takes;
    if (!takes.length) return state.set({ status: 'the library has no takes yet (motionwave import FILE)' });
    kind = 'take';
    id = takes[0].id;
  }
  state.syncUrl((target) => reopen(target).catch((error) => state.fail(error)));
  await open(kind, id, wanted.frame);
}

start().catch((error) => state.fail(error));
