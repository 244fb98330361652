// Full-text search over the library: a take hit opens that take, a dance hit the dance's first take.
import { line, opener, say } from '/ui.js';

export function mount(root, state, api) {
  const $ = (id) => root.querySelector('#' + id);

  async function search(text) {
    const result = await api.json('/api/search?q=' + encodeURIComponent(text));
    const takes = result.hits.some((hit) => hit.kind !== 'take') ? (await api.json('/api/takes')).takes : [];
    const hitItem = (hit) => {
      if (hit.kind === 'take') return opener('take ' + hit.id + ' ' + hit.name + ' ' + hit.snippet, api,
                                             { kind: 'take', id: hit.id, frame: 0 });
      const first = takes.find((t) => t.dance_id === hit.id);
      if (!first) return line('dance: ' + hit.title + ' (no takes)');
      return opener('dance: ' + hit.title + ' (take ' + first.id + ')', api, { kind: 'take', id: first.id, frame: 0 });
    };
    $('search-results').replaceChildren(...(result.hits.length ? result.hits.map(hitItem) : [line('nothing found')]));
  }

  $('search-form').addEventListener('submit', (e) => {
    e.preventDefault();
    const text = $('search').value.trim();
    if (text) search(text).catch((error) => say($('search-results'), error));
  });
}
