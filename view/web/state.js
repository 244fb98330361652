// The page's one state: what is open and how it plays. Controls and panels draw from it (they subscribe) and change
// it only through its setters; nothing else keeps a copy. It is also `window.motionwave`, what tests and scripts
// read (docs/viewer.md): its own fields are exactly the state, the methods and the playhead live on the class.
const KINDS = ['take', 'clip', 'composition', 'result', 'performance'];
export const VIEWS = ['front', 'side', 'top', 'follow'];

export class State {
  #listeners = new Set();
  #position = 0;  // the playhead in frames, fractional while playing; `frame` is it rounded
  #lastUrlWrite = 0;

  constructor() {
    this.ready = false;      // true once the body and the motion are loaded and drawn
    this.frame = 0;
    this.frameCount = 0;
    this.playing = false;
    this.direction = 1;      // 1 forward, -1 reverse
    this.body = 'female';
    this.kind = null;        // take, clip, composition, result or performance
    this.id = null;
    this.fps = 0;
    this.speed = 1;
    this.loop = true;
    this.error = null;       // the last failure's message
    this.drawnFps = 0;       // frames drawn per second over the last two seconds
    this.info = null;        // the API's description of what is open (title, frames, marks, has_score)
    this.status = '';        // the status line: what is loading, or the last error
    this.libraryVersion = 0; // counts the page's own changes to the library (a composition saved)
    this.view = 'front';     // the camera: front, side, top or follow (VIEWS)
    this.sideBySide = false; // a performance's dancers side by side instead of where they were captured
    this.dancerBodies = [];  // a performance's dancers' bodies, chosen one by one (empty: all on `body`)
  }

  get position() { return this.#position; }

  lastFrame() { return Math.max(0, this.frameCount - 1); }

  // fn(state, changed) after every change of one of `keys` (any key when none are given); changed is a Set of
  // the keys that changed. Returns the function that unsubscribes.
  subscribe(keys, fn) {
    if (typeof keys === 'function') [keys, fn] = [null, keys];
    const listener = (state, changed) => { if (!keys || keys.some((k) => changed.has(k))) fn(state, changed); };
    this.#listeners.add(listener);
    return () => this.#listeners.delete(listener);
  }

  // Sets fields and tells the listeners what changed, once. `position` (or `frame`) moves the playhead.
  set(changes) {
    const changed = new Set();
    for (const [key, value] of Object.entries(changes)) {
      if (key === 'position' || key === 'frame') continue;
      if (this[key] !== value) {
        this[key] = value;
        changed.add(key);
      }
    }
    const position = 'position' in changes ? changes.position : changes.frame;
    if (position !== undefined) {
      if (position !== this.#position) {
        this.#position = position;
        changed.add('position');
      }
      const frame = Math.round(position);
      if (frame !== this.frame) {
        this.frame = frame;
        changed.add('frame');
      }
    }
    if (!changed.size) return;
    for (const listener of [...this.#listeners]) listener(this, changed);
  }

  // The transport. Seeking and stepping land on whole frames; pausing rounds the playhead.
  seek(target) {
    this.set({ position: Math.min(this.lastFrame(), Math.max(0, Math.round(Number(target) || 0))) });
  }

  step(delta) {
    this.set({ playing: false });
    this.seek(Math.round(this.#position) + delta);
  }

  play(direction = this.direction) {
    let position = this.#position;
    if (direction > 0 && position >= this.lastFrame() && !this.loop) position = 0;
    if (direction < 0 && position <= 0 && !this.loop) position = this.lastFrame();
    this.set({ direction, position, playing: true });
  }

  pause() { this.set({ playing: false, position: Math.round(this.#position) }); }

  // Moves the playhead by `seconds` of playing at the state's speed and direction; at either end it wraps round
  // (loop) or stops there.
  advance(seconds) {
    if (!this.playing || this.frameCount <= 1) return;
    let position = this.#position + this.direction * this.speed * this.fps * seconds;
    const end = this.lastFrame();
    let playing = true;
    if (position > end || position < 0) {
      if (this.loop) position = ((position % end) + end) % end;
      else {
        position = Math.min(end, Math.max(0, position));
        playing = false;
      }
    }
    this.set({ position, playing });
  }

  fail(error) {
    const message = String((error && error.message) || error);
    this.set({ error: message, status: message });
  }

  // The address keeps what is open, the body and the frame: written at once on every change but the frames of
  // playing, which are written at most four times a second (replaceState, so no history entry is added).
  writeUrl(force) {
    const now = performance.now();
    if (!force && now - this.#lastUrlWrite < 250) return;
    this.#lastUrlWrite = now;
    const params = new URLSearchParams();
    if (this.kind) params.set(this.kind, this.id);
    params.set('body', this.body);
    params.set('frame', String(this.frame));
    params.set('view', this.view);
    if (this.dancerBodies.length) params.set('bodies', this.dancerBodies.join(','));
    const url = '?' + params.toString();
    if (location.search !== url) history.replaceState(null, '', url);
  }

  // From now on the address follows the state, and going back or forward to an address calls reopen(target) with
  // what it names (readUrl's answer).
  syncUrl(reopen) {
    this.subscribe(['kind', 'id', 'body', 'frame', 'playing', 'view', 'dancerBodies'], (state, changed) => {
      const onlyPlaying = state.playing && changed.has('frame') &&
          !['kind', 'id', 'body', 'playing', 'view', 'dancerBodies'].some((k) => changed.has(k));
      this.writeUrl(!onlyPlaying);
    });
    window.addEventListener('popstate', () => reopen(readUrl()));
  }
}

// What the address names: {kind, id, body, frame, view, bodies} (kind and id null when it names nothing; view front
// unless it names one of VIEWS; bodies, a performance's dancers' bodies one by one, empty unless named).
export function readUrl() {
  const params = new URLSearchParams(location.search);
  const kind = KINDS.find((k) => params.has(k)) || null;
  return { kind, id: kind ? Number(params.get(kind)) : null, body: params.get('body'),
           frame: Number(params.get('frame') || 0) || 0,
           view: VIEWS.includes(params.get('view')) ? params.get('view') : 'front',
           bodies: (params.get('bodies') || '').split(',').filter((b) => b.length) };
}
