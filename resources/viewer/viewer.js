// The 3D replay in report.html: reads the run's replay.glb (embedded in the page as base64, so
// the report stays one file that opens offline) with three.js and plays its animation. Controls:
// play/pause, a time slider, playback speed, obstacle opacity and a section plane through the
// obstacles. Bundled by the build (esbuild) into one script that the report embeds.
//
// `report.html#replay-selftest` renders the first and the last state once loaded and writes what
// it saw (lit pixels, pixels that changed, errors) into <pre id="replay-selftest"> for the tests.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const errors = [];
window.addEventListener('error', (e) => errors.push(String(e.message || e)));
window.addEventListener('unhandledrejection', (e) => errors.push(String(e.reason)));
for (const level of ['error', 'warn']) {
  const original = console[level].bind(console);
  console[level] = (...args) => {
    errors.push(level + ': ' + args.map(String).join(' '));
    original(...args);
  };
}

function decodeBase64(text) {
  const s = atob(text.replace(/\s+/g, ''));
  const bytes = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) bytes[i] = s.charCodeAt(i);
  return bytes.buffer;
}

const $ = (id) => document.getElementById(id);

function say(text) {
  const status = $('replay-status');
  if (status) status.textContent = text;
}

function start() {
  const root = $('replay');
  const data = $('replay-glb');
  if (!root || !data) return;
  const canvas = $('replay-canvas');
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    say('The 3D replay needs WebGL, which this browser does not offer (' + e.message + '); the key frames and the video below show the run.');
    return;
  }
  renderer.localClippingEnabled = true;
  renderer.setPixelRatio(1);
  const width = canvas.clientWidth || canvas.width, height = canvas.clientHeight || canvas.height;
  renderer.setSize(width, height, false);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf7f7f5);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a84, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  scene.add(sun);

  new GLTFLoader().parse(decodeBase64(data.textContent), '', (gltf) => {
    try {
      play(gltf);
    } catch (e) {
      errors.push(String(e));
      say('The 3D replay failed: ' + e.message);
      selfTest(null);
    }
  }, (e) => {
    errors.push(String(e));
    say('replay.glb could not be read: ' + (e.message || e));
    selfTest(null);
  });

  function play(gltf) {
    const info = (gltf.scene.userData && gltf.scene.userData.protoplan) || {};
    scene.add(gltf.scene);
    scene.updateMatrixWorld(true);

    const view = info.view || {};
    const camera = new THREE.PerspectiveCamera(view.fov_deg || 40, width / height, 1e-4, 1e4);
    const eye = new THREE.Vector3().fromArray(view.eye || [1, 1, 1]);
    const target = new THREE.Vector3().fromArray(view.target || [0, 0, 0]);
    camera.position.copy(eye);
    camera.up.set(0, 1, 0);
    const span = eye.distanceTo(target);
    camera.near = Math.max(span * 1e-3, 1e-5);
    camera.far = span * 100;
    camera.updateProjectionMatrix();
    sun.position.copy(eye).add(new THREE.Vector3(span, span * 2, span * 0.5));
    const controls = new OrbitControls(camera, canvas);
    controls.target.copy(target);
    controls.update();

    // Obstacles: see-through and cut by the section plane; the robots stay whole and opaque.
    const obstacleMaterials = new Set();
    gltf.scene.traverse((o) => {
      if (!o.isMesh) return;
      let n = o;
      while (n && !(n.userData && n.userData.role)) n = n.parent;
      if (!n || n.userData.role !== 'obstacle') return;
      o.material = o.material.clone();
      o.material.userData.baseOpacity = o.material.opacity;
      o.material.side = THREE.DoubleSide;
      obstacleMaterials.add(o.material);
    });
    const plane = new THREE.Plane(new THREE.Vector3(1, 0, 0), 0);
    const box = new THREE.Box3().setFromObject(gltf.scene);
    const opacity = $('replay-opacity'), axis = $('replay-section-axis'), cut = $('replay-section'), flip = $('replay-section-flip');
    if (info.see_through) opacity.value = String(Math.round(100 * info.see_through));
    function applyObstacles() {
      const a = Number(opacity.value) / 100;
      const which = axis.value;
      let planes = [];
      if (which !== 'off') {
        // Axes in the study's frame (z up); the glTF scene is y up: x -> x, y -> -z, z -> y.
        const n = { x: [1, 0, 0], y: [0, 0, -1], z: [0, 1, 0] }[which];
        // Keeps the part below the plane (above it with "flip").
        const normal = new THREE.Vector3().fromArray(n).multiplyScalar(flip.checked ? 1 : -1);
        const f = Number(cut.value) / 1000;
        const along = new THREE.Vector3().fromArray(n);
        const minP = Math.min(box.min.dot(along), box.max.dot(along)), maxP = Math.max(box.min.dot(along), box.max.dot(along));
        const at = minP + f * (maxP - minP);
        plane.normal.copy(normal);
        plane.constant = flip.checked ? -at : at;
        planes = [plane];
      }
      for (const m of obstacleMaterials) {
        const o = Math.min(m.userData.baseOpacity, a);
        m.transparent = o < 1;
        m.opacity = o;
        m.depthWrite = o >= 1;
        m.clippingPlanes = planes;
        m.needsUpdate = true;
      }
    }
    for (const el of [opacity, axis, cut, flip]) el.addEventListener('input', () => { applyObstacles(); draw(); });
    applyObstacles();

    const mixer = new THREE.AnimationMixer(gltf.scene);
    const clip = gltf.animations[0];
    const duration = clip ? clip.duration : 0;
    if (clip) mixer.clipAction(clip).play();
    const t0 = info.start_time || 0;
    let time = 0, playing = false;
    const slider = $('replay-time'), clock = $('replay-clock'), button = $('replay-play'), speed = $('replay-speed');
    function setTime(t) {
      time = Math.max(0, Math.min(duration, t));
      // The clip loops; its very end would wrap to the start.
      mixer.setTime(Math.min(time, duration * (1 - 1e-9)));
      slider.value = String(duration > 0 ? Math.round(1000 * time / duration) : 0);
      clock.textContent = (t0 + time).toFixed(3) + ' s';
    }
    function draw() { renderer.render(scene, camera); }
    slider.addEventListener('input', () => { setTime(duration * Number(slider.value) / 1000); draw(); });
    button.addEventListener('click', () => {
      if (!playing && time >= duration) setTime(0);
      playing = !playing;
      button.textContent = playing ? 'Pause' : 'Play';
    });
    controls.addEventListener('change', draw);
    let last = performance.now();
    function frame(now) {
      const dt = (now - last) / 1000;
      last = now;
      if (playing) {
        setTime(time + dt * Number(speed.value));
        if (time >= duration) {
          playing = false;
          button.textContent = 'Play';
        }
        draw();
      }
      requestAnimationFrame(frame);
    }
    setTime(0);
    draw();
    say('');
    requestAnimationFrame(frame);
    window.protoplanReplay = { duration, setTime: (t) => { setTime(t); draw(); } };
    selfTest({ duration, setTime, draw, renderer });
  }
}

// Counts the pixels that differ from the background, and those that differ between the first
// and the last state, from the canvas itself.
function selfTest(viewer) {
  if (location.hash !== '#replay-selftest') return;
  const out = { errors };
  if (viewer) {
    const gl = viewer.renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const grab = (t) => {
      viewer.setTime(t);
      viewer.draw();
      const px = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
      return px;
    };
    const a = grab(0), b = grab(viewer.duration);
    const bg = [a[0], a[1], a[2]];
    let litA = 0, litB = 0, changed = 0;
    const far = (p, i, q) => Math.abs(p[i] - q[0]) + Math.abs(p[i + 1] - q[1]) + Math.abs(p[i + 2] - q[2]) > 24;
    for (let i = 0; i < a.length; i += 4) {
      if (far(a, i, [0xf7, 0xf7, 0xf5])) ++litA;
      if (far(b, i, [0xf7, 0xf7, 0xf5])) ++litB;
      if (far(a, i, [b[i], b[i + 1], b[i + 2]])) ++changed;
    }
    Object.assign(out, { width: w, height: h, duration: viewer.duration, corner: bg, lit_first: litA, lit_last: litB, changed });
  }
  const pre = document.createElement('pre');
  pre.id = 'replay-selftest';
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
}

start();
