// The compose panel: composes A and B with the panel's settings and plays the result (Compose), or also stores
// it as a composition under a name and opens that (Save).
export function mount(root, state, api) {
  const $ = (id) => root.querySelector('#' + id);
  const say = (text) => { $('compose-status').textContent = text; };

  async function compose(saveName) {
    // The command's defaults where a field is left as it is (add, a quarter of a second, best).
    const request = { a: $('compose-a').value.trim(), b: $('compose-b').value.trim(),
                      policy: $('compose-policy').value, join: $('compose-join').value };
    if ($('compose-frames').value !== '') request.frames = Number($('compose-frames').value);
    if (saveName) request.save = saveName;
    say('composing…');
    // The server takes a change only with the token it wrote into this page (docs/viewer.md).
    const token = document.querySelector('meta[name="motionwave-token"]').content;
    const result = await api.json('/api/compose', {
      method: 'POST', headers: { 'Content-Type': 'application/json', 'X-MotionWave-Token': token },
      body: JSON.stringify(request) });
    say(result.frames + ' frames' +
        (result.saved_composition ? ', saved as composition ' + result.saved_composition : ', not saved'));
    if (result.saved_composition) {
      state.set({ libraryVersion: state.libraryVersion + 1 });
      await api.open('composition', result.saved_composition, 0);
    } else {
      await api.open('result', result.id, 0);
    }
  }

  const run = (name) => compose(name).catch((error) => say(String(error.message || error)));
  $('compose-form').addEventListener('submit', (e) => {
    e.preventDefault();
    run('');
  });
  $('compose-save').addEventListener('click', () => {
    const name = $('compose-name').value.trim();
    if (!name) say('name the composition to save it');
    else run(name);
  });
}
