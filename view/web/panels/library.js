// The library lists: dances, takes, clips and compositions; each take, clip or composition opens in the player.
// The compositions are listed again whenever the page stores one (state.libraryVersion).
import { item, line } from '/ui.js';

export async function mount(root, state, api) {
  const $ = (id) => root.querySelector('#' + id);
  const open = (kind, id) => () => api.open(kind, id, 0);

  const showCompositions = (compositions) => $('compositions').replaceChildren(...compositions.map((c) => item(
      c.id + '. ' + c.name, open('composition', c.id))));

  const [dances, takes, clips, compositions] = await Promise.all(
      ['/api/dances', '/api/takes', '/api/clips', '/api/compositions'].map((p) => api.json(p)));
  $('dances').replaceChildren(...dances.dances.map((d) =>
      line(d.title + (d.genre ? ' (' + d.genre + ')' : '') + ': ' + d.takes + ' take(s)')));
  $('takes').replaceChildren(...takes.takes.map((t) => item(
      t.id + '. ' + t.name + (t.dance ? ' (' + t.dance + ')' : '') + ', ' + t.frames + ' frames', open('take', t.id))));
  $('clips').replaceChildren(...clips.clips.map((c) => item(
      c.id + '. take ' + c.take + ' ' + c.begin_frame + '-' + c.end_frame + (c.label ? ' ' + c.label : ''),
      open('clip', c.id))));
  showCompositions(compositions.compositions);

  state.subscribe(['libraryVersion'], () => {
    api.json('/api/compositions').then((c) => showCompositions(c.compositions), (error) => state.fail(error));
  });
}
