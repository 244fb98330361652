// The library lists: dances, takes, clips, compositions and performances; each take, clip, composition or
// performance opens in the player, and a take or clip can be added to the composition being built ("+").
// The compositions are listed again whenever the page stores one (state.libraryVersion).
import { adder, item, line, say } from '/ui.js';

export async function mount(root, state, api) {
  const $ = (id) => root.querySelector('#' + id);
  const open = (kind, id) => () => api.open(kind, id, 0);

  const showCompositions = (compositions) => $('compositions').replaceChildren(...compositions.map((c) => item(
      c.id + '. ' + c.name, open('composition', c.id))));

  const [dances, takes, clips, compositions] = await Promise.all(
      ['/api/dances', '/api/takes', '/api/clips', '/api/compositions'].map((p) => api.json(p)));
  const addable = (li, ref) => { li.appendChild(adder(api, ref)); return li; };
  $('dances').replaceChildren(...dances.dances.map((d) =>
      line(d.title + (d.genre ? ' (' + d.genre + ')' : '') + ': ' + d.takes + ' take(s)')));
  // A marker take says so and cannot be added to a composition: it has no motion until it is solved.
  $('takes').replaceChildren(...takes.takes.map((t) => {
    const li = item(t.id + '. ' + t.name + (t.dance ? ' (' + t.dance + ')' : '') + ', ' + t.frames + ' frames' +
        (t.kind === 'marker' ? ', marker take (' + t.markers + ' markers)' : ''), open('take', t.id),
        { kind: 'take', id: t.id, frame: 0 });
    return t.kind === 'marker' ? li : addable(li, 'take:' + t.id);
  }));
  $('clips').replaceChildren(...clips.clips.map((c) => addable(item(
      c.id + '. take ' + c.take + ' ' + c.begin_frame + '-' + c.end_frame + (c.label ? ' ' + c.label : ''),
      open('clip', c.id), { kind: 'clip', id: c.id, frame: 0 }), 'clip:' + c.id)));
  // A list that cannot be read says so in its place; the others still show.
  api.json('/api/performances').then((performances) => {
    const list = Array.isArray(performances) ? performances : performances.performances;
    $('performances').replaceChildren(...list.map((p) => item(
        p.id + '. ' + p.name + ', ' + p.dancers + ' dancer' + (p.dancers === 1 ? '' : 's'), open('performance', p.id),
        { kind: 'performance', id: p.id, frame: 0 })));
  }, (error) => say($('performances'), error));
  showCompositions(compositions.compositions);

  state.subscribe(['libraryVersion'], () => {
    api.json('/api/compositions').then((c) => showCompositions(c.compositions), (error) => state.fail(error));
  });
}
