// The library browser beside the player: dances, takes, clips, compositions, search, "find moments like this
// pose", a Laban query box and the compose panel. Each list item opens its motion in the player.
const $ = (id) => document.getElementById(id);

// A list item whose link runs onClick; `target` ({kind, id, frame}) is kept on the link as data-kind, data-id
// and data-frame, saying where it jumps.
function item(text, onClick, target) {
  const li = document.createElement('li');
  const link = document.createElement('a');
  link.href = '#';
  link.textContent = text;
  if (target) {
    link.dataset.kind = target.kind;
    link.dataset.id = String(target.id);
    link.dataset.frame = String(target.frame);
  }
  link.addEventListener('click', (e) => { e.preventDefault(); onClick(); });
  li.appendChild(link);
  return li;
}

export class LibraryPanel {
  constructor({ open, api, currentFrame, playComposed }) {
    this.open = open;
    this.api = api;
    this.currentFrame = currentFrame;
    this.playComposed = playComposed;
    this.takes = [];
  }

  async json(path, init) {
    const response = init ? await fetch(path, init) : await this.api(path);
    const document = await response.json();
    if (!response.ok) throw new Error(document.error || response.status + ' ' + path);
    return document;
  }

  firstTake() { return this.takes.length ? this.takes[0].id : null; }

  async load() {
    const [dances, takes, clips, compositions] = await Promise.all(
        ['/api/dances', '/api/takes', '/api/clips', '/api/compositions'].map((p) => this.json(p)));
    this.takes = takes.takes;
    $('dances').replaceChildren(...dances.dances.map((d) => {
      const li = document.createElement('li');
      li.textContent = d.title + (d.genre ? ' (' + d.genre + ')' : '') + ': ' + d.takes + ' take(s)';
      return li;
    }));
    $('takes').replaceChildren(...this.takes.map((t) => item(
        t.id + '. ' + t.name + (t.dance ? ' (' + t.dance + ')' : '') + ', ' + t.frames + ' frames',
        () => this.open('take', t.id, 0))));
    $('clips').replaceChildren(...clips.clips.map((c) => item(
        c.id + '. take ' + c.take + ' ' + c.begin_frame + '-' + c.end_frame + (c.label ? ' ' + c.label : ''),
        () => this.open('clip', c.id, 0))));
    $('compositions').replaceChildren(...compositions.compositions.map((c) => item(
        c.id + '. ' + c.name, () => this.open('composition', c.id, 0))));
    this.wire();
  }

  wire() {
    $('search-form').addEventListener('submit', async (e) => {
      e.preventDefault();
      const text = $('search').value.trim();
      if (!text) return;
      const result = await this.json('/api/search?q=' + encodeURIComponent(text));
      $('search-results').replaceChildren(...(result.hits.length ? result.hits.map((hit) => this.searchHit(hit))
          : [Object.assign(document.createElement('li'), { textContent: 'nothing found' })]));
    });
    $('find-pose').addEventListener('click', () => this.findPose().catch((e) => this.say('pose-results', e)));
    $('compose-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.compose('').catch((error) => { $('compose-status').textContent = String(error.message || error); });
    });
    $('compose-save').addEventListener('click', () => {
      const name = $('compose-name').value.trim();
      if (!name) { $('compose-status').textContent = 'name the composition to save it'; return; }
      this.compose(name).catch((error) => { $('compose-status').textContent = String(error.message || error); });
    });
    $('laban-form').addEventListener('submit', (e) => {
      e.preventDefault();
      this.labanQuery().catch((error) => this.say('laban-results', error));
    });
  }

  // A take opens; a dance opens its first take.
  searchHit(hit) {
    if (hit.kind === 'take') {
      return item('take ' + hit.id + ' ' + hit.name + ' ' + hit.snippet, () => this.open('take', hit.id, 0),
                  { kind: 'take', id: hit.id, frame: 0 });
    }
    const first = this.takes.find((t) => t.dance_id === hit.id);
    if (!first) return Object.assign(document.createElement('li'), { textContent: 'dance: ' + hit.title + ' (no takes)' });
    return item('dance: ' + hit.title + ' (take ' + first.id + ')', () => this.open('take', first.id, 0),
                { kind: 'take', id: first.id, frame: 0 });
  }

  say(listId, error) {
    const li = document.createElement('li');
    li.className = 'error';
    li.textContent = String(error.message || error);
    $(listId).replaceChildren(li);
  }

  async findPose() {
    const at = this.currentFrame();
    const result = await this.json('/api/query/pose?' + at.kind + '=' + at.id + '&frame=' + at.frame + '&k=10');
    $('pose-results').replaceChildren(...result.matches.map((m) => item(
        'take ' + m.take + ' frame ' + m.frame + ' (distance ' + m.distance.toFixed(3) + ')',
        () => this.open('take', m.take, m.frame), { kind: 'take', id: m.take, frame: m.frame })));
  }

  // Composes A and B with the panel's settings and plays the result; with a name, also saves it.
  async compose(saveName) {
    // The command's defaults where a field is left as it is (add, a quarter of a second, best).
    const request = { a: $('compose-a').value.trim(), b: $('compose-b').value.trim(),
                      policy: $('compose-policy').value, join: $('compose-join').value };
    if ($('compose-frames').value !== '') request.frames = Number($('compose-frames').value);
    if (saveName) request.save = saveName;
    $('compose-status').textContent = 'composing…';
    // The server takes a change only with the token it wrote into this page (docs/viewer.md).
    const token = document.querySelector('meta[name="motionwave-token"]').content;
    const result = await this.json('/api/compose', {
      method: 'POST', headers: { 'Content-Type': 'application/json', 'X-MotionWave-Token': token },
      body: JSON.stringify(request) });
    $('compose-status').textContent = result.frames + ' frames' +
        (result.saved_composition ? ', saved as composition ' + result.saved_composition : ', not saved');
    if (result.saved_composition) {
      const compositions = await this.json('/api/compositions');
      $('compositions').replaceChildren(...compositions.compositions.map((c) => item(
          c.id + '. ' + c.name, () => this.open('composition', c.id, 0))));
      await this.open('composition', result.saved_composition, 0);
    } else {
      await this.open('result', result.id, 0);
    }
    return result;
  }

  async labanQuery() {
    const text = $('laban-query').value.trim();
    const result = await this.json('/api/query/laban?q=' + encodeURIComponent(text));
    $('laban-results').replaceChildren(...result.matches.map((m) => item(
        m.owner + ' ' + m.id + ' at ' + m.begin_s.toFixed(2) + '-' + m.end_s.toFixed(2) + ' s',
        () => this.open(m.owner, m.id, m.begin_frame), { kind: m.owner, id: m.id, frame: m.begin_frame })));
    if (!result.matches.length) $('laban-results').replaceChildren(Object.assign(document.createElement('li'),
        { textContent: 'no match in ' + result.scores + ' score(s)' }));
  }
}
