// The MotionWave viewer: plays, reverses and steps a motion (a take, clip or composition of the library) on a
// chosen body beside its Labanotation staff. Everything comes from this server's /api/ (docs/viewer.md).
// This file wires the page: the state (state.js), the figures (player.js), the staves (staff.js), the transport
// controls and keys, the animation loop, opening items, and the panels of index.html's [data-panel] blocks, each
// the module panels/NAME.js, mounted with mount(root, state, api).
import { State, readUrl } from '/state.js';
import { Player } from '/player.js';
import { Staves } from '/staff.js';
import { MarkerLayer } from '/markers.js';

const $ = (id) => document.getElementById(id);

const state = new State();
window.motionwave = state;

const player = new Player($('view3d'));
// A marker take's points, or a solved take's source markers over its body.
const markers = new MarkerLayer(player, $('view3d'), $('marker-label'));
player.layers.push(markers);
const staffs = new Staves($('staff'), (t) => state.seek(t * state.fps));
let bodies = [];
let loadToken = 0;
let figures = [];  // what is open, as figures: one, or one per dancer of a performance (figuresOf)
// Measures for tests and scripts (docs/viewer.md): functions, so they are read when asked.
state.figureCoverage = () => player.figureCoverage();
state.cameraReport = () => player.cameraReport();
state.staffCursorInView = () => staffs.cursorInView();
// The frame each figure shows now, each in its own motion's frames.
state.figureFrames = () => player.figureTimes().map((t, k) => Math.round(t * figures[k].rate));
// The body each figure is shown on.
state.figureBodies = () => figures.map((_, k) => bodyOf(k));
// The markers drawn now (markers.js report()) and where one of them is on the screen.
state.markerReport = () => markers.report();
state.markerScreenPoint = (name) => markers.screenPoint(name);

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
    // Frames are counted from 0 everywhere (the slider, the address, the command's take:ID:BEGIN-END); the label
    // says so once.
    $('frame-readout').textContent = 'frame ' + s.frame + ' of ' + s.frameCount;
  });
  state.subscribe(['position', 'playing'], (s) => {
    if (s.fps > 0) {
      player.pose(s.position / s.fps);
      staffs.setTime(s.position / s.fps, { often: s.playing, direction: s.direction, smooth: s.playing });
    }
  });
  state.subscribe(['view'], (s) => {
    for (const b of document.querySelectorAll('[data-view]')) b.setAttribute('aria-pressed', String(b.dataset.view === s.view));
    player.setView(s.view);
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
    $('title').textContent = title(s.kind, s.id, info);
    // A take that is a dancer of a performance offers the performance, every dancer in sync.
    const link = $('performance-link');
    link.hidden = !(s.kind === 'take' && info.performance);
    if (!link.hidden) {
      link.textContent = 'with the other dancers of ' + info.performance.name;
      link.onclick = (e) => {
        e.preventDefault();
        api.open('performance', info.performance.id, 0);
      };
    }
    drawTimeline(info.marks || [], info.joins || []);
    $('motion-credit').textContent = info.motion_credit || '';
    showRecord(info);
  });
}

// The take's catalogue record: its licence, performers, where it came from, and its archive and local fields.
function showRecord(info) {
  const list = $('record-fields');
  list.replaceChildren();
  const add = (name, value) => {
    if (value === undefined || value === null || value === '' || (Array.isArray(value) && value.length === 0)) return;
    const term = document.createElement('dt');
    term.textContent = name;
    const text = document.createElement('dd');
    text.textContent = Array.isArray(value) ? value.join('; ') : String(value);
    list.append(term, text);
  };
  add('performers', info.performers);
  add('date', info.date);
  add('place', info.place);
  add('licence', info.licence);
  add('source', info.source_path);
  for (const check of info.fixity || []) {
    add('fixity of ' + check.file, check.checked_at ? check.outcome + ', ' + check.checked_at : check.outcome);
  }
  const fieldName = (field) => (field.local ? field.name + ' (local)' : field.name.replace(/_/g, ' '));
  for (const field of info.fields || []) add(fieldName(field), field.value);
  const dance = info.dance_record;
  if (dance) {
    add('choreographer', dance.choreographer);
    for (const field of dance.fields || []) add('dance ' + fieldName(field), field.value);
  }
  $('record').hidden = list.childElementCount === 0;
}

// A rate as the command prints it (six significant digits): 29.999994000001198 is "30".
export function formatRate(rate) { return String(Number(Number(rate).toPrecision(6))); }

// "take 3: walk (Walk), 344 frames at 120 fps", each name once: a dance or label that repeats what is already said
// (ASCII case aside) is left out.
function title(kind, id, info) {
  const said = [];
  const fresh = (text) => text && !said.some((s) => s.includes(String(text).toLowerCase())) &&
      (said.push(String(text).toLowerCase()), true);
  const own = kind + ' ' + id;
  fresh(own);
  // A stored composition's name already says "composition N (NAME)".
  let text = info.name && String(info.name).toLowerCase().startsWith(own) ? info.name : own;
  if (text === own && fresh(info.name)) text += ': ' + info.name;
  if (fresh(info.dance)) text += ' (' + info.dance + ')';
  if (fresh(info.label)) text += ' ' + info.label;
  return text + ', ' + info.frames + ' frames at ' + formatRate(info.frame_rate) + ' fps';
}

// The parts and transitions of a composition along the time, each join's seam report on its transition (its title),
// those over the seam targets flagged.
function drawTimeline(marks, joins) {
  const box = $('timeline');
  box.replaceChildren();
  box.hidden = !marks.length;
  for (const mark of marks) {
    const part = document.createElement('button');
    part.type = 'button';
    part.className = 'timeline-part timeline-' + mark.kind;
    part.dataset.role = 'timeline-' + (mark.kind === 'transition' ? 'join' : 'part');
    part.textContent = mark.label;
    const seam = mark.kind === 'transition' && joins[mark.join] ? joins[mark.join].seam : null;
    if (seam) {
      const over = seam.over_targets || [];
      part.title = 'velocity jump ' + seam.velocity_jump_ratio.toFixed(2) + 'x the sources\' p95, foot sliding ' +
          seam.foot_sliding_m.toFixed(3) + ' m (sources ' + seam.source_foot_sliding_m.toFixed(3) + ' m), root spin ' +
          seam.root_spin_rad.toExponential(1) + ' rad' + (over.length ? '; over the seam targets: ' + over.join(', ') : '');
      if (over.length) {
        part.classList.add('timeline-over');
        part.dataset.over = 'true';
        part.textContent = '⚠ ' + mark.label;
      }
    }
    part.style.flexGrow = String(Math.max(0.01, mark.to_s - mark.from_s));
    part.addEventListener('click', () => state.seek(mark.from_s * state.fps));
    box.appendChild(part);
  }
}

// The camera's keys: 1 front, 2 side, 3 top, 4 follow.
const VIEW_KEYS = { 1: 'front', 2: 'side', 3: 'top', 4: 'follow' };

// A failure shown next to the control that caused it (and on the status line).
function failNear(id, error) {
  $(id).textContent = String((error && error.message) || error);
  state.fail(error);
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
  $('side-by-side').addEventListener('change', (e) => {
    state.set({ sideBySide: e.target.checked });
    loadFigure().catch((error) => state.fail(error));
  });
  $('body').addEventListener('change', (e) => setBody(e.target.value).catch((error) => failNear('body-status', error)));
  for (const b of document.querySelectorAll('[data-view]')) b.addEventListener('click', () => state.set({ view: b.dataset.view }));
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
    } else if (e.key === 'Home' || e.key === 'End') {
      e.preventDefault();
      state.set({ playing: false });
      state.seek(e.key === 'Home' ? 0 : state.lastFrame());
    } else if (VIEW_KEYS[e.key]) {
      state.set({ view: VIEW_KEYS[e.key] });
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

// The figures an item shows: itself, or each dancer of a performance (a take, starting offset_s into it).
function figuresOf(kind, id, info) {
  if (kind !== 'performance') {
    return [{ kind, id, offset: 0, rate: info.frame_rate, duration: info.frames / info.frame_rate,
              hasScore: info.has_score, marks: info.marks || [], title: kind + ' ' + id }];
  }
  return info.dancers.map((d) => ({ kind: 'take', id: d.take, offset: d.offset_s, rate: d.frame_rate,
                                    duration: d.frames / d.frame_rate, hasScore: d.has_score, marks: [],
                                    title: (d.performers && d.performers.length ? d.performers.join(', ') + ', ' : '') +
                                           'take ' + d.take }));
}

// The body figure k is shown on: its own when the dancers' bodies were chosen one by one, else the page's.
function bodyOf(k) {
  const own = state.dancerBodies[k];
  return own && bodies.some((b) => b.name === own) ? own : state.body;
}

// For a performance, one Body choice per dancer ("Body of dancer K"), each starting at the page's body.
function drawDancerBodies() {
  const box = $('dancer-bodies');
  box.hidden = figures.length < 2;
  box.replaceChildren(...(box.hidden ? [] : figures.map((f, k) => {
    const select = document.createElement('select');
    for (const body of bodies) select.add(new Option(body.name, body.name));
    select.value = bodyOf(k);
    select.setAttribute('aria-label', 'Body of dancer ' + (k + 1));
    select.title = f.title;
    select.addEventListener('change', () => {
      const chosen = figures.map((_, j) => bodyOf(j));
      chosen[k] = select.value;
      state.set({ dancerBodies: chosen });
      loadFigure().catch((error) => failNear('body-status', error));
    });
    return select;
  })));
}

// Where each figure stands: where it was captured, or side by side (a metre and a half apart, across the floor).
function shiftsOf() {
  if (!state.sideBySide) return figures.map(() => [0, 0]);
  return figures.map((f, k) => [(k - (figures.length - 1) / 2) * 1.5, 0]);
}

// Loads the motions on the body; `ready` turns true after the first drawing of the new figures. `placeCamera` (when
// an item opens) puts the camera in the state's view of the dancer at the opening frame; otherwise (another body,
// side by side) it stays where the user left it.
async function loadFigure(placeCamera = false) {
  const token = ++loadToken;
  state.set({ ready: false, status: 'loading ' + state.kind + ' ' + state.id + ' on ' + state.body + '…' });
  // A marker take has no body to show until it is solved: its points alone.
  const buffers = isMarkerTake() ? [] : await Promise.all(figures.map(async (f, k) => (await get(
      motionPath(f.kind, f.id) + '/motion.glb?body=' + encodeURIComponent(bodyOf(k)))).arrayBuffer()));
  if (token !== loadToken) return;
  await player.show(buffers, { offsets: figures.map((f) => f.offset), shifts: shiftsOf() });
  if (token !== loadToken) return;
  player.pose(state.position / state.fps);
  if (placeCamera) player.setView(state.view);
  player.render();
  $('body-status').textContent = '';
  state.set({ status: '' });
  requestAnimationFrame(() => { if (token === loadToken) state.set({ ready: true }); });
}

function isMarkerTake() { return state.kind === 'take' && state.info && state.info.kind === 'marker'; }

// The marker take whose points the open item shows: a marker take itself, or the one a take was solved from.
async function loadMarkers(kind, id, info) {
  const source = kind !== 'take' ? null : info.kind === 'marker' ? id : info.derived_from ? info.derived_from.take : null;
  markers.load(source === null ? null : await api.json('/api/takes/' + source + '/markers'));
}

async function loadStaff() {
  const parts = await Promise.all(figures.map(async (f) => ({
    svg: f.hasScore ? await (await get(motionPath(f.kind, f.id) + '/score.svg')).text() : null,
    duration: f.duration, marks: f.marks, offset: f.offset, title: f.title,
    missing: isMarkerTake() ? 'take ' + f.id + ' is a marker take: it has no score until it is solved (motionwave solve take ' + f.id + ')'
        : 'no score for ' + f.kind + ' ' + f.id + ' (motionwave laban generate ' + f.kind + ' ' + f.id + ' --save)',
  })));
  staffs.show(parts);
  staffs.setTime(state.position / state.fps, { smooth: false });
}

// Opens a take, clip, composition, result or performance at `startFrame` on the current body.
async function open(kind, id, startFrame = 0) {
  state.set({ ready: false, playing: false });
  const info = await (await get(motionPath(kind, id))).json();
  figures = figuresOf(kind, id, info);
  // A performance plays in the time of its first dancer's frames, to the end of the last to finish.
  const fps = figures[0].rate;
  const frameCount = kind === 'performance' ? Math.round(info.duration_s * fps) : info.frames;
  const frames = kind === 'performance' ? { ...info, frames: frameCount, frame_rate: fps } : info;
  const start = Math.min(Math.max(0, Number(startFrame) || 0), Math.max(0, frameCount - 1));
  state.set({ kind, id: Number(id), frameCount, fps, position: start, info: frames, ready: false });
  $('side-by-side-box').hidden = kind !== 'performance';
  if (kind !== 'performance') state.set({ dancerBodies: [] });
  drawDancerBodies();
  // The staff and the markers first, so that `ready` (set once the figure is drawn) means everything is in place.
  await loadStaff();
  await loadMarkers(kind, id, info);
  await loadFigure(true);
}

// The page's body, for every figure (a performance's dancers chosen one by one are all set to it).
async function setBody(name) {
  state.set({ body: name, dancerBodies: [] });
  drawDancerBodies();
  await loadFigure();
}

// Going back or forward to an address of this page opens what it names.
async function reopen(target) {
  const body = bodies.some((b) => b.name === target.body) ? target.body : state.body;
  state.set({ view: target.view });
  if (target.kind && (target.kind !== state.kind || target.id !== state.id)) {
    state.set({ body, dancerBodies: target.bodies });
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
  state.set({ body, view: wanted.view, dancerBodies: wanted.bodies });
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
