// A marker take's markers in the scene (GET /api/takes/ID/markers, docs/viewer.md): one point per marker at the
// playhead's frame, measured samples in one colour and filled ones (gap filling at import) in another, missing
// ones not drawn; the marker's label shows under the pointer. For a solved take the page draws its source marker
// take's points over the body. It knows nothing of the page's state: the player poses it with the figures.
import * as THREE from 'three';

const COLOURS = { measured: 0x1f5fbf, filled: 0xe07b00 };
const SAMPLE_CODES = { measured: '1', filled: '2' };

export class MarkerLayer {
  constructor(player, canvas, label) {
    this.player = player;
    this.canvas = canvas;
    this.label = label;
    this.tracks = null;
    this.frame = -1;
    this.hovered = null;
    this.groups = {};
    for (const kind of Object.keys(COLOURS)) {
      const material = new THREE.PointsMaterial({ color: COLOURS[kind], size: 0.04, sizeAttenuation: true });
      const points = new THREE.Points(new THREE.BufferGeometry(), material);
      points.visible = false;
      points.frustumCulled = false;
      points.renderOrder = 1;
      material.depthTest = false;  // over the body, which would hide the markers on its skin
      player.scene.add(points);
      this.groups[kind] = { points, shown: [] };  // shown[k]: the marker drawn as the group's k-th point
    }
    this.raycaster = new THREE.Raycaster();
    this.raycaster.params.Points.threshold = 0.03;
    this.pointer = new THREE.Vector2();
    canvas.addEventListener('pointermove', (e) => this.hover(e.clientX, e.clientY));
    canvas.addEventListener('pointerleave', () => this.hover(null, null));
  }

  // The tracks of /api/takes/ID/markers; null clears them.
  load(tracks) {
    this.tracks = tracks;
    this.frame = -1;
    const count = tracks ? tracks.markers.length : 0;
    for (const group of Object.values(this.groups)) {
      group.points.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * count), 3));
      group.points.geometry.setDrawRange(0, 0);
      group.points.visible = count > 0;
      group.shown = [];
    }
    this.hover(null, null);
  }

  // The points at `timeSeconds`: the marker frame nearest to it (clamped to the take).
  pose(timeSeconds) {
    const t = this.tracks;
    if (!t || !t.markers.length) return;
    const frame = Math.min(Math.max(0, Math.round(timeSeconds * t.frame_rate)), t.frames - 1);
    if (frame === this.frame) return;
    this.frame = frame;
    const markers = t.markers.length;
    for (const [kind, group] of Object.entries(this.groups)) {
      const array = group.points.geometry.attributes.position.array;
      group.shown = [];
      for (let m = 0; m < markers; m++) {
        if (t.samples[frame * markers + m] !== SAMPLE_CODES[kind]) continue;
        const at = 3 * (frame * markers + m), k = group.shown.length;
        array[3 * k] = t.positions[at];
        array[3 * k + 1] = t.positions[at + 1];
        array[3 * k + 2] = t.positions[at + 2];
        group.shown.push(m);
      }
      group.points.geometry.setDrawRange(0, group.shown.length);
      group.points.geometry.attributes.position.needsUpdate = true;
      group.points.geometry.computeBoundingSphere();
    }
  }

  // The mean of the drawn points, into `out` (the camera follows it when no body is shown).
  centre(out) {
    out.set(0, 0, 0);
    let n = 0;
    for (const group of Object.values(this.groups)) {
      const array = group.points.geometry.attributes.position ? group.points.geometry.attributes.position.array : [];
      for (let k = 0; k < group.shown.length; k++) {
        out.x += array[3 * k];
        out.y += array[3 * k + 1];
        out.z += array[3 * k + 2];
        n++;
      }
    }
    if (n) out.divideScalar(n);
    return n > 0;
  }

  // The marker under the pointer at client (x, y), its label shown beside it; null hides the label.
  hover(x, y) {
    this.hovered = null;
    if (this.tracks && x !== null) {
      const box = this.canvas.getBoundingClientRect();
      this.pointer.set(((x - box.left) / box.width) * 2 - 1, -((y - box.top) / box.height) * 2 + 1);
      this.raycaster.setFromCamera(this.pointer, this.player.camera);
      let best = null;
      for (const [kind, group] of Object.entries(this.groups)) {
        if (!group.shown.length) continue;
        for (const hit of this.raycaster.intersectObject(group.points)) {
          if (!best || hit.distanceToRay < best.distanceToRay) best = { ...hit, kind, marker: group.shown[hit.index] };
        }
      }
      if (best) this.hovered = { marker: best.marker, kind: best.kind, x: x - box.left, y: y - box.top };
    }
    if (!this.label) return;
    this.label.hidden = !this.hovered;
    if (!this.hovered) return;
    const marker = this.tracks.markers[this.hovered.marker];
    this.label.textContent = marker.name + (this.hovered.kind === 'filled' ? ' (filled)' : '') +
        (marker.description && marker.description !== marker.name ? ': ' + marker.description : '');
    this.label.style.left = this.hovered.x + 12 + 'px';
    this.label.style.top = this.hovered.y + 12 + 'px';
  }

  // Where the marker `name` is drawn now, in client coordinates, or null when it is missing at this frame.
  screenPoint(name) {
    const t = this.tracks;
    const m = t ? t.markers.findIndex((marker) => marker.name === name) : -1;
    if (m < 0 || this.frame < 0 || t.samples[this.frame * t.markers.length + m] === '0') return null;
    const at = 3 * (this.frame * t.markers.length + m);
    const point = new THREE.Vector3(t.positions[at], t.positions[at + 1], t.positions[at + 2]).project(this.player.camera);
    const box = this.canvas.getBoundingClientRect();
    return { x: box.left + ((point.x + 1) / 2) * box.width, y: box.top + ((1 - point.y) / 2) * box.height };
  }

  // What is drawn, for tests and scripts: the take's markers, how many are drawn measured and filled at the frame,
  // how many are missing there, and the hovered marker's name.
  report() {
    const t = this.tracks;
    const measured = this.groups.measured.shown.length, filled = this.groups.filled.shown.length;
    return {
      take: t ? t.take : null,
      markers: t ? t.markers.length : 0,
      frame: this.frame,
      measured,
      filled,
      missing: t ? t.markers.length - measured - filled : 0,
      hovered: this.hovered ? t.markers[this.hovered.marker].name : null,
    };
  }
}
