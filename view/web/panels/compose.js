// The compose panel: a dance of two or more parts in order, each a clip or take of the library (trimmed to frames
// if wished), each joined to the one before with its own join's settings, which start at the command's and the
// recipes' defaults (GET /api/compose/defaults). Compose plays the result; Save also stores it as a composition
// under a name and opens that. After composing, each join shows its seam report, flagged when it misses the seam
// targets. Parts come from the Part box, from what is open, or from the "+" of a library or result list item
// (api.addPart).
export async function mount(root, state, api) {
  const $ = (id) => root.querySelector('#' + id);
  const say = (text, error = false) => {
    $('compose-status').textContent = text;
    $('compose-status').className = error ? 'error' : '';
  };
  const defaults = await api.json('/api/compose/defaults');
  const parts = [];  // {ref, take, first, last (the part's whole frames), begin, end, join: {...}}

  // A part from a reference: its take and frames, from the library.
  async function describe(ref) {
    const match = /^(clip|take):(\d+)(?::(\d+)-(\d+))?$/.exec(ref);
    if (!match) throw new Error("'" + ref + "' is not clip:ID, take:ID or take:ID:BEGIN-END");
    if (match[1] === 'clip') {
      const clip = await api.json('/api/clips/' + match[2]);
      return { ref, take: clip.take, first: clip.begin_frame, last: clip.end_frame };
    }
    const take = await api.json('/api/takes/' + match[2]);
    const first = match[3] !== undefined ? Number(match[3]) : 0;
    const last = match[4] !== undefined ? Number(match[4]) : take.frames;
    return { ref, take: Number(match[2]), first, last };
  }

  function joinDefaults() {
    return { policy: defaults.policy, frames: null, blend: defaults.blend, feet: defaults.feet, join: defaults.join };
  }

  async function add(ref) {
    const part = await describe(ref.trim());
    parts.push({ ...part, begin: part.first, end: part.last, join: joinDefaults() });
    draw();
    say(parts.length + ' part' + (parts.length === 1 ? '' : 's') + (parts.length < 2 ? ': add another to compose' : ''));
  }
  api.addPart = (ref) => add(ref).catch((error) => say(String(error.message || error), true));

  // The reference a part composes: as added, or its take's frames when trimmed.
  function refOf(part) {
    if (part.begin === part.first && part.end === part.last) return part.ref;
    return 'take:' + part.take + ':' + part.begin + '-' + part.end;
  }

  function control(labelText, element) {
    const label = document.createElement('label');
    label.textContent = labelText + ' ';
    label.appendChild(element);
    return label;
  }

  function select(names, value, ariaLabel, onChange) {
    const element = document.createElement('select');
    for (const name of names) element.add(new Option(name, name));
    element.value = value;
    element.setAttribute('aria-label', ariaLabel);
    element.addEventListener('change', () => onChange(element.value));
    return element;
  }

  function number(value, placeholder, ariaLabel, onChange) {
    const element = document.createElement('input');
    element.type = 'number';
    element.min = '0';
    if (value !== null && value !== undefined) element.value = String(value);
    element.placeholder = placeholder;
    element.setAttribute('aria-label', ariaLabel);
    element.addEventListener('change', () => onChange(element.value === '' ? null : Number(element.value)));
    return element;
  }

  function button(text, ariaLabel, onClick, disabled = false) {
    const element = document.createElement('button');
    element.type = 'button';
    element.textContent = text;
    element.setAttribute('aria-label', ariaLabel);
    element.disabled = disabled;
    element.addEventListener('click', onClick);
    return element;
  }

  // The join of part k (k >= 1) to the one before: its settings, and its seam report once composed.
  function joinControls(part, k) {
    const box = document.createElement('fieldset');
    box.className = 'compose-join';
    box.dataset.role = 'compose-join';
    const legend = document.createElement('legend');
    legend.textContent = 'Join ' + k;
    box.appendChild(legend);
    const set = (field) => (value) => { part.join[field] = value; };
    const name = (what) => what + ' of join ' + k;
    box.append(control('Policy', select(defaults.choices.policy, part.join.policy, name('Policy'), set('policy'))),
               control('Frames', number(part.join.frames, '¼ s', name('Frames'), set('frames'))),
               control('Blend', select(defaults.choices.blend, part.join.blend, name('Blend'), set('blend'))),
               control('Feet', select(defaults.choices.feet, part.join.feet, name('Feet'), set('feet'))),
               control('Join', select(defaults.choices.join, part.join.join, name('Join'), set('join'))));
    const seam = document.createElement('p');
    seam.className = 'compose-seam';
    seam.dataset.role = 'compose-seam';
    box.appendChild(seam);
    return box;
  }

  function draw() {
    $('compose-parts').replaceChildren(...parts.map((part, k) => {
      const li = document.createElement('li');
      li.dataset.role = 'compose-part';
      if (k > 0) li.appendChild(joinControls(part, k));
      const letter = k < 26 ? String.fromCharCode(65 + k) : String(k + 1);
      const head = document.createElement('span');
      head.className = 'compose-part-ref';
      head.textContent = letter + ' ' + part.ref;
      li.append(head, ' ',
                control('from', number(part.begin, String(part.first), 'First frame of part ' + (k + 1), (v) => {
                  part.begin = v === null ? part.first : v;
                })),
                control('to', number(part.end, String(part.last), 'End frame of part ' + (k + 1), (v) => {
                  part.end = v === null ? part.last : v;
                })),
                button('↑', 'Move part ' + (k + 1) + ' up', () => move(k, -1), k === 0),
                button('↓', 'Move part ' + (k + 1) + ' down', () => move(k, 1), k === parts.length - 1),
                button('✕', 'Remove part ' + (k + 1), () => { parts.splice(k, 1); draw(); }));
      return li;
    }));
  }

  function move(k, by) {
    const [part] = parts.splice(k, 1);
    parts.splice(k + by, 0, part);
    draw();
  }

  // Each join's seam report under its settings: the figures, and what misses the seam targets.
  function showSeams(joins) {
    const boxes = root.querySelectorAll('[data-role="compose-seam"]');
    joins.forEach((join, k) => {
      const box = boxes[k];
      if (!box || !join.seam) return;
      const over = join.seam.over_targets || [];
      box.textContent = (over.length ? '⚠ over the seam targets: ' + over.join(', ') : '✓ within the seam targets') +
          ' (velocity jump ' + join.seam.velocity_jump_ratio.toFixed(2) + 'x, foot sliding ' +
          join.seam.foot_sliding_m.toFixed(3) + ' m)';
      box.classList.toggle('error', over.length > 0);
      box.dataset.over = String(over.length > 0);
    });
  }

  function request(saveName) {
    const clips = parts.map((part, k) => {
      const clip = { ref: refOf(part) };
      if (k > 0) {
        const join = { policy: part.join.policy, blend: part.join.blend, feet: part.join.feet, join: part.join.join };
        if (part.join.frames !== null) join.frames = part.join.frames;
        clip.join = join;
      }
      return clip;
    });
    const body = { clips };
    if (saveName) body.save = saveName;
    return body;
  }

  async function compose(saveName) {
    if (parts.length < 2) return say('add two or more parts to compose', true);
    say('composing ' + parts.length + ' parts…');
    // The server takes a change only with the token it wrote into this page (docs/viewer.md).
    const token = document.querySelector('meta[name="motionwave-token"]').content;
    const result = await api.json('/api/compose', {
      method: 'POST', headers: { 'Content-Type': 'application/json', 'X-MotionWave-Token': token },
      body: JSON.stringify(request(saveName)) });
    const flagged = result.joins.filter((j) => j.seam && j.seam.over_targets.length).length;
    say(result.frames + ' frames' + (result.saved_composition ? ', saved as composition ' + result.saved_composition
                                                               : ', not saved') +
        (flagged ? '; ' + flagged + ' join' + (flagged === 1 ? '' : 's') + ' over the seam targets' : ''));
    showSeams(result.joins);
    if (result.saved_composition) {
      state.set({ libraryVersion: state.libraryVersion + 1 });
      await api.open('composition', result.saved_composition, 0);
    } else {
      await api.open('result', result.id, 0);
    }
  }

  const run = (name) => compose(name).catch((error) => say(String(error.message || error), true));
  $('compose-add-form').addEventListener('submit', (e) => {
    e.preventDefault();
    const ref = $('compose-ref').value;
    api.addPart(ref);
    $('compose-ref').value = '';
  });
  $('compose-add-open').addEventListener('click', () => {
    if (state.kind !== 'take' && state.kind !== 'clip') {
      return say('a part is a take or a clip; open one first (a ' + state.kind + ' cannot be a part)', true);
    }
    api.addPart(state.kind + ':' + state.id);
  });
  $('compose-form').addEventListener('submit', (e) => {
    e.preventDefault();
    run('');
  });
  $('compose-save').addEventListener('click', () => {
    const name = $('compose-name').value.trim();
    if (!name) say('name the composition to save it', true);
    else run(name);
  });
}
