// The figures: a three.js scene with one GLB body and its animation per dancer on a floor grid, an orbit camera
// that faces the dancer (front, side, top or follow views) and moves with the dancers' hips, and the measures tests
// read (figureCoverage, cameraReport, fps), and its layers (markers.js), posed with the figures. It knows nothing of the page's state:
// main.js poses it at the playhead's time and draws it once per animation frame.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

export class Player {
  constructor(canvas) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf2f2ee);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 200);
    this.camera.position.set(2.2, 1.6, 4.2);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(0, 0.9, 0);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x777788, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, 6, 4);
    this.scene.add(sun);
    this.scene.add(new THREE.GridHelper(20, 20, 0x888888, 0xcccccc));
    this.loader = new GLTFLoader();
    this.figures = [];
    this.model = null;
    this.view = 'front';
    this.lastHips = null;
    this.frameTimes = [];
    this.layers = [];  // posed with the figures, each with pose(t) and centre(out): a marker take's points
  }

  resize() {
    const canvas = this.renderer.domElement;
    const width = canvas.parentElement.clientWidth, height = canvas.parentElement.clientHeight;
    if (canvas.width !== width || canvas.height !== height) {
      this.renderer.setSize(width, height, false);
      this.camera.aspect = width / Math.max(1, height);
      this.camera.updateProjectionMatrix();
    }
  }

  // Replaces the figures with those of the GLBs (one per dancer), each with its animation; figure k's animation
  // starts at offsets[k] seconds of the common time and is moved by shifts[k] on the floor ([x, z] metres; side by
  // side, for instance).
  async show(arrayBuffers, { offsets = [], shifts = [] } = {}) {
    const parsed = await Promise.all(arrayBuffers.map((bytes) => this.loader.parseAsync(bytes, '')));
    for (const figure of this.figures || []) {
      this.scene.remove(figure.model);
      figure.model.traverse((o) => { if (o.geometry) o.geometry.dispose(); });
    }
    this.figures = parsed.map((gltf, k) => {
      const model = gltf.scene;
      const shift = shifts[k] || [0, 0];
      model.position.set(shift[0], 0, shift[1]);
      this.scene.add(model);
      const mixer = new THREE.AnimationMixer(model);
      const action = gltf.animations.length ? mixer.clipAction(gltf.animations[0]) : null;
      if (action) action.play();
      return { model, mixer, action, offset: offsets[k] || 0, hips: model.getObjectByName('Hips') };
    });
    this.model = this.figures.length ? this.figures[0].model : null;  // the first figure (figureCoverage)
    this.lastHips = null;
  }

  // Poses every figure at `timeSeconds` of the common time (each clamped to its own animation).
  pose(timeSeconds) {
    for (const layer of this.layers) layer.pose(timeSeconds);
    for (const figure of this.figures || []) {
      if (!figure.action) continue;
      figure.action.time = Math.min(Math.max(0, timeSeconds - figure.offset), figure.action.getClip().duration);
      figure.mixer.update(0);
    }
  }

  // The time each figure shows now, in its own animation's seconds.
  figureTimes() { return (this.figures || []).map((f) => (f.action ? f.action.time : 0)); }

  // Where the figures are: the mean of their hips (world), into `out`.
  hipsCentre(out) {
    out.set(0, 0, 0);
    const point = this.hipsPoint || (this.hipsPoint = new THREE.Vector3());
    let n = 0;
    for (const figure of this.figures || []) {
      if (!figure.hips) continue;
      figure.hips.getWorldPosition(point);
      out.add(point);
      n++;
    }
    if (n) out.divideScalar(n);
    if (n > 0) return true;
    // No body (a marker take): the camera follows its layers' points.
    return this.layers.some((layer) => layer.centre(out));
  }

  // The first figure's facing now: the horizontal unit vector lateral x up, lateral running from the right hip and
  // shoulder to the left ones (as the pose features define it, index/pose_features.h), or null without those joints.
  facing() {
    const figure = (this.figures || [])[0];
    if (!figure) return null;
    const world = (name) => {
      const joint = figure.model.getObjectByName(name);
      return joint ? joint.getWorldPosition(new THREE.Vector3()) : null;
    };
    const [lh, rh, ls, rs] = ['LeftUpLeg', 'RightUpLeg', 'LeftArm', 'RightArm'].map(world);
    if (!lh || !rh) return null;
    const lateral = lh.sub(rh);
    if (ls && rs) lateral.add(ls.sub(rs));
    lateral.y = 0;
    const forward = new THREE.Vector3().crossVectors(lateral, new THREE.Vector3(0, 1, 0));
    return forward.lengthSq() > 1e-8 ? forward.normalize() : null;
  }

  // The horizontal direction from the first figure's left foot to its toes (a check of facing() for tests).
  toes() {
    const figure = (this.figures || [])[0];
    const foot = figure && figure.model.getObjectByName('LeftFoot');
    const toe = figure && figure.model.getObjectByName('LeftToeBase');
    if (!foot || !toe) return null;
    const d = toe.getWorldPosition(new THREE.Vector3()).sub(foot.getWorldPosition(new THREE.Vector3()));
    d.y = 0;
    return d.lengthSq() > 1e-10 ? d.normalize() : null;
  }

  // Places the camera for `view`: front (facing the dancer), side (from the dancer's left), top (from above, the
  // dancer's front at the bottom of the picture) or follow (front, turning with the dancer). The distance fits the
  // figures. Called when a motion opens and when the view changes; follow() keeps it after.
  setView(view) {
    this.view = view;
    const centre = new THREE.Vector3();
    if (!this.hipsCentre(centre)) return;
    const forward = this.facing() || new THREE.Vector3(0, 0, 1);
    const distance = 4.2 + this.spread();
    const target = new THREE.Vector3(centre.x, 0.9, centre.z);
    const eye = target.clone();
    if (view === 'side') {
      eye.add(new THREE.Vector3().crossVectors(new THREE.Vector3(0, 1, 0), forward).multiplyScalar(distance));
      eye.y = 1.3;
    } else if (view === 'top') {
      eye.add(forward.clone().multiplyScalar(0.01));
      eye.y = distance + 1;
    } else {
      eye.add(forward.clone().multiplyScalar(distance));
      eye.y = 1.3;
    }
    this.controls.target.copy(target);
    this.camera.position.copy(eye);
    this.camera.up.set(0, 1, 0);
    this.controls.update();
    this.lastHips = centre.clone();
  }

  // How far apart the figures stand (0 for one): the camera backs off by it.
  spread() {
    const point = new THREE.Vector3(), centre = new THREE.Vector3();
    if (!this.hipsCentre(centre)) return 0;
    let far = 0;
    for (const figure of this.figures) {
      if (figure.hips) far = Math.max(far, figure.hips.getWorldPosition(point).sub(centre).setY(0).length());
    }
    return 2 * far;
  }

  // The camera keeps its angle and distance and moves with the dancers' hips; in the follow view it also turns with
  // the dancer's facing (smoothed). Called every drawn frame, so it reuses its vectors.
  follow() {
    const now = this.hipsNow || (this.hipsNow = new THREE.Vector3());
    const delta = this.hipsDelta || (this.hipsDelta = new THREE.Vector3());
    if (!this.hipsCentre(now)) return;
    if (!this.lastHips) {
      this.lastHips = now.clone();  // new figures: the camera moves with them from here
      return;
    }
    delta.subVectors(now, this.lastHips);
    delta.y = 0;
    this.camera.position.add(delta);
    this.controls.target.add(delta);
    this.lastHips.copy(now);
    if (this.view !== 'follow') return;
    const forward = this.facing();
    if (!forward) return;
    const offset = delta.subVectors(this.camera.position, this.controls.target);
    const height = offset.y;
    offset.y = 0;
    const length = offset.length();
    const current = Math.atan2(offset.x, offset.z), wanted = Math.atan2(forward.x, forward.z);
    let turn = wanted - current;
    turn = Math.atan2(Math.sin(turn), Math.cos(turn));
    const heading = current + 0.1 * turn;  // a tenth of the way each frame: turns follow without jerks
    this.camera.position.set(this.controls.target.x + length * Math.sin(heading), this.controls.target.y + height,
                             this.controls.target.z + length * Math.cos(heading));
  }

  // The camera as tests read it: the view, the horizontal direction from the target to the camera, the dancer's
  // facing and the direction of its toes.
  cameraReport() {
    const toCamera = new THREE.Vector3().subVectors(this.camera.position, this.controls.target);
    const height = toCamera.y;
    toCamera.y = 0;
    toCamera.normalize();
    const flat = (v) => (v ? [v.x, v.z] : null);
    return { view: this.view, toCamera: flat(toCamera), height, facing: flat(this.facing()), toes: flat(this.toes()) };
  }

  render() {
    this.resize();
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
    const t = performance.now();
    this.frameTimes.push(t);
    while (this.frameTimes.length && this.frameTimes[0] < t - 2000) this.frameTimes.shift();
  }

  // The share of the canvas's pixels that the figure changes: drawn once without it and once with it. For tests
  // ("the canvas shows the figure") and the status line.
  figureCoverage() {
    if (!this.model) return 0;
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const read = () => {
      this.renderer.render(this.scene, this.camera);
      const pixels = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      return pixels;
    };
    const show = (visible) => { for (const figure of this.figures) figure.model.visible = visible; };
    show(false);
    const without = read();
    show(true);
    const withFigure = read();
    let changed = 0;
    for (let i = 0; i < without.length; i += 4) {
      if (Math.abs(without[i] - withFigure[i]) + Math.abs(without[i + 1] - withFigure[i + 1]) +
          Math.abs(without[i + 2] - withFigure[i + 2]) > 24) changed++;
    }
    return changed / (w * h);
  }

  // Frames drawn per second over the last two seconds.
  fps() {
    const n = this.frameTimes.length;
    return n > 1 ? ((n - 1) * 1000) / (this.frameTimes[n - 1] - this.frameTimes[0]) : 0;
  }
}
