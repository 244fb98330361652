// The Laban query box: moments of the stored scores that match the query; each opens at the match's first frame.
import { line, opener, say } from '/ui.js';

export function mount(root, state, api) {
  const $ = (id) => root.querySelector('#' + id);

  async function query() {
    const text = $('laban-query').value.trim();
    const result = await api.json('/api/query/laban?q=' + encodeURIComponent(text));
    $('laban-results').replaceChildren(...(result.matches.length ? result.matches.map((m) => opener(
        m.owner + ' ' + m.id + ' at ' + m.begin_s.toFixed(2) + '-' + m.end_s.toFixed(2) + ' s', api,
        { kind: m.owner, id: m.id, frame: m.begin_frame })) : [line('no match in ' + result.scores + ' score(s)')]));
  }

  $('laban-form').addEventListener('submit', (e) => {
    e.preventDefault();
    query().catch((error) => say($('laban-results'), error));
  });
}
