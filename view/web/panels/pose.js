// "Find moments like this pose": the pose index's nearest moments to the frame on show; each opens there.
import { opener, say } from '/ui.js';

export function mount(root, state, api) {
  const $ = (id) => root.querySelector('#' + id);

  async function findPose() {
    const result = await api.json('/api/query/pose?' + state.kind + '=' + state.id + '&frame=' + state.frame + '&k=10');
    $('pose-results').replaceChildren(...result.matches.map((m) => opener(
        'take ' + m.take + ' frame ' + m.frame + ' (distance ' + m.distance.toFixed(3) + ')', api,
        { kind: 'take', id: m.take, frame: m.frame })));
  }

  $('find-pose').addEventListener('click', () => findPose().catch((error) => say($('pose-results'), error)));
}
