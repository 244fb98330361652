// The figure: a three.js scene with the GLB's body and its animation on a floor grid, an orbit camera that follows
// the dancer's hips, and the measures tests read (figureCoverage, fps). It knows nothing of the page's state:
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
    this.model = null;
    this.mixer = null;
    this.action = null;
    this.hips = null;
    this.lastHips = null;
    this.frameTimes = [];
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

  // Replaces the figure with the GLB's body and its animation.
  async show(arrayBuffer) {
    const gltf = await this.loader.parseAsync(arrayBuffer, '');
    if (this.model) {
      this.scene.remove(this.model);
      this.model.traverse((o) => { if (o.geometry) o.geometry.dispose(); });
    }
    this.model = gltf.scene;
    this.scene.add(this.model);
    this.mixer = new THREE.AnimationMixer(this.model);
    this.action = gltf.animations.length ? this.mixer.clipAction(gltf.animations[0]) : null;
    if (this.action) this.action.play();
    this.hips = this.model.getObjectByName('Hips');
    this.lastHips = null;
  }

  pose(timeSeconds) {
    if (!this.action) return;
    this.action.time = Math.min(Math.max(0, timeSeconds), this.action.getClip().duration);
    this.mixer.update(0);
  }

  // The camera keeps its angle and distance and moves with the dancer's hips. Called every drawn frame, so it
  // reuses its vectors (getWorldPosition updates the hips' own chain of matrices, not the whole figure's).
  follow() {
    if (!this.hips) return;
    const now = this.hipsNow || (this.hipsNow = new THREE.Vector3());
    const delta = this.hipsDelta || (this.hipsDelta = new THREE.Vector3());
    this.hips.getWorldPosition(now);
    if (this.lastHips) {
      delta.subVectors(now, this.lastHips);
      delta.y = 0;
      this.camera.position.add(delta);
      this.controls.target.add(delta);
      this.lastHips.copy(now);
    } else {
      delta.subVectors(this.camera.position, this.controls.target);
      this.controls.target.set(now.x, 0.9, now.z);
      this.camera.position.copy(this.controls.target).add(delta);
      this.lastHips = now.clone();
    }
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
    this.model.visible = false;
    const without = read();
    this.model.visible = true;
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
