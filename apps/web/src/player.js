// The LTMC player: plays an .ltmc file (?src=URL, a chosen or dropped file) at its frame rate with
// three.js. The file is decoded while it downloads, so the first frame shows before the last byte
// arrives. Each frame's positions go into one BufferGeometry, whose normals are recomputed.
//
// For tests and scripts: window.ltmcDecodeAll(url) resolves to every frame as ltmc-dec --stream
// writes them; window.ltmcPlayer exposes the state (frames shown, bytes received at the first
// frame, the error) and a few controls (load, pause, seek, showFrame, setView, snapshot).
import * as THREE from 'three';
import { OrbitControls } from './OrbitControls.js';
import { LtmcDecoder, decodeAll, loadLtmc } from './ltmc.js';

const view = document.getElementById('view');
const hud = document.getElementById('hud');
const errorBox = document.getElementById('error');
const playButton = document.getElementById('play');
const scrub = document.getElementById('scrub');
const frameLabel = document.getElementById('frame-label');
const openBox = document.getElementById('open');

// ---- the scene: one mesh, a fixed light rig, a camera fitted to the first frame ----
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1d1f24);
scene.add(new THREE.HemisphereLight(0xdde6ff, 0x30281e, 0.9));
const keyLight = new THREE.DirectionalLight(0xffffff, 1.6);
keyLight.position.set(1.5, 2.0, 2.5);
scene.add(keyLight);
const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
const controls = new OrbitControls(camera, renderer.domElement);
const geometry = new THREE.BufferGeometry();
const material = new THREE.MeshStandardMaterial({ color: 0xc9c2b8, roughness: 0.55, metalness: 0.0,
                                                  side: THREE.DoubleSide });
const mesh = new THREE.Mesh(geometry, material);
mesh.frustumCulled = false;  // the positions change every frame; a bounding sphere would go stale
scene.add(mesh);

function resize() {
  const { clientWidth: w, clientHeight: h } = view;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

// Frames the first frame's bounding sphere in a three-quarter view (35° from +z towards −x, 10°
// up), which shows the shading of a surface better than a view straight on.
function fitCamera() {
  geometry.computeBoundingSphere();
  const { center, radius } = geometry.boundingSphere;
  const distance = radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.05;
  const azimuth = THREE.MathUtils.degToRad(-35), elevation = THREE.MathUtils.degToRad(10);
  const direction = [Math.sin(azimuth) * Math.cos(elevation), Math.sin(elevation), Math.cos(azimuth) * Math.cos(elevation)];
  setView(direction.map((d, k) => center.getComponent(k) + distance * d), [center.x, center.y, center.z]);
}

function setView(position, target) {
  camera.position.set(...position);
  controls.target.set(...target);
  const distance = Math.hypot(position[0] - target[0], position[1] - target[1], position[2] - target[2]);
  camera.near = 0.01 * distance;
  camera.far = 100 * distance;
  camera.updateProjectionMatrix();
  controls.update();
}

function setMesh(faces, vertexCount) {
  geometry.setIndex(new THREE.BufferAttribute(faces, 1));
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(vertexCount * 3), 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(new Float32Array(vertexCount * 3), 3));
}

function drawFrame(xyz) {
  const position = geometry.getAttribute('position');
  position.array.set(xyz);
  position.needsUpdate = true;
  geometry.computeVertexNormals();
}

// ---- playback ----
const state = {
  src: null, info: null, bpvf: null, frame: -1, framesShown: 0, playing: false, error: null,
  firstFrameTime: null, firstFrameBytes: null, startTime: null, decodeMs: [], finished: false,
  drawMs: [],  // per frame: positions in and normals recomputed (the GPU's work comes after)
  ticks: 0,    // animation frames rendered since the page opened
};
let decoder = null;
let frame = null;
let loadId = 0;
let busy = false;     // a decode is running: ticks wait for it
let nextDue = 0;      // when the next frame should show, in performance.now() milliseconds
// ?fps=max: a new frame on every animation frame the decoder is free for, not at the file's rate,
// so that frames shown per second measure what decoding and drawing allow (apps/web/bench).
const fpsMax = new URLSearchParams(location.search).get('fps') === 'max';

function showError(error) {
  state.error = { message: error.message, status: error.status ?? null, framesDecoded: error.framesDecoded ?? 0 };
  errorBox.textContent = error.message;
  errorBox.style.display = 'block';
  setPlaying(false);
  playButton.disabled = true;
}

function updateHud() {
  const info = state.info;
  if (!info) return (hud.textContent = state.src ? `loading ${state.src}` : '');
  const recent = state.decodeMs.slice(-30);
  const ms = recent.length ? recent.reduce((a, b) => a + b, 0) / recent.length : 0;
  const received = decoder ? decoder.bytesReceived : 0;
  const total = decoder && decoder.byteLength ? decoder.byteLength : 0;
  const loaded = total && received < total ? `  loaded ${(100 * received / total).toFixed(0)} %` : '';
  // bpvf counts the whole file, so it shows once the file's size is known.
  // An open-ended file (a live stream) has no frame count until its end: "?" until then.
  const frames = info.frameCount || '?';
  state.bpvf = total && info.frameCount ? 8 * total / (info.vertexCount * info.frameCount) : null;
  hud.textContent =
    `frame ${state.frame + 1} / ${frames}   ${info.vertexCount} vertices   ${info.fps} fps\n` +
    `${state.bpvf === null ? '–' : state.bpvf.toFixed(3)} bpvf   decode ${ms.toFixed(2)} ms/frame${loaded}`;
  frameLabel.textContent = `${state.frame + 1} / ${frames}`;
  scrub.value = String(Math.max(state.frame, 0));
}

function setPlaying(playing) {
  state.playing = playing;
  playButton.textContent = playing ? 'Pause' : 'Play';
  nextDue = performance.now();
}

// The scrub bar spans the frames once their count is known (an open-ended file's only at its end).
function setFrameCount(count) {
  state.info = { ...state.info, frameCount: count };
  scrub.max = String(Math.max(count - 1, 0));
  scrub.disabled = count === 0;
}

// Decodes and shows the next frame; at the end, starts again from frame 0.
async function advance() {
  const id = loadId;
  busy = true;
  try {
    const start = performance.now();
    let got = await decoder.nextFrame(frame);
    if (id !== loadId) return;
    if (!got) {
      state.finished = true;
      if (!state.info.frameCount) setFrameCount(decoder.getInfo().frameCount);  // an open-ended file's, at its end
      await decoder.seek(0);
      got = await decoder.nextFrame(frame);
      state.frame = -1;
    }
    state.decodeMs.push(performance.now() - start);
    state.frame += 1;
    const drawStart = performance.now();
    drawFrame(frame);
    state.drawMs.push(performance.now() - drawStart);
    if (state.framesShown++ === 0) {
      fitCamera();
      state.firstFrameTime = performance.now() - state.startTime;
      state.firstFrameBytes = decoder.bytesReceived;
    }
  } catch (error) {
    if (id === loadId) showError(error);
  } finally {
    if (id === loadId) busy = false;
  }
}

async function seekTo(target) {
  if (!decoder || busy) return;
  setPlaying(false);
  busy = true;
  const id = loadId;
  try {
    await decoder.seek(target);
    if (id !== loadId) return;
    state.frame = target - 1;
  } catch (error) {
    if (id === loadId) showError(error);
    return;
  } finally {
    if (id === loadId) busy = false;
  }
  await advance();
}

function tick(now) {
  requestAnimationFrame(tick);
  state.ticks++;
  if (decoder && state.playing && !busy && !state.error && (fpsMax || now >= nextDue)) {
    nextDue = Math.max(nextDue + 1000 / state.info.fps, now - 1000 / state.info.fps);
    advance().then(updateHud);
  }
  controls.update();
  renderer.render(scene, camera);
}
requestAnimationFrame(tick);

// Opens `source` (a URL, or a File) and starts playing as soon as the first frame is in.
async function load(source) {
  const id = ++loadId;
  if (decoder) decoder.close();
  decoder = null;
  Object.assign(state, { src: typeof source === 'string' ? source : source.name, info: null, bpvf: null, frame: -1,
                         framesShown: 0, error: null, firstFrameTime: null, firstFrameBytes: null,
                         startTime: performance.now(), decodeMs: [], drawMs: [], finished: false });
  errorBox.style.display = 'none';
  openBox.style.display = 'none';
  updateHud();
  try {
    const opened = typeof source === 'string' ? await LtmcDecoder.fromUrl(source)
                                              : await LtmcDecoder.fromArrayBuffer(await source.arrayBuffer());
    if (id !== loadId) return opened.close();
    decoder = opened;
    const info = decoder.getInfo();
    state.info = info;
    frame = new Float32Array(info.vertexCount * 3);
    setMesh(decoder.getFaces(), info.vertexCount);
    setFrameCount(info.frameCount);
    playButton.disabled = false;
    await advance();
    if (id !== loadId || state.error) return;
    setPlaying(true);
    updateHud();
  } catch (error) {
    if (id === loadId) showError(error);
  }
}

playButton.addEventListener('click', () => setPlaying(!state.playing));
scrub.addEventListener('input', () => seekTo(Number(scrub.value)).then(updateHud));
document.getElementById('file').addEventListener('change', (event) => event.target.files[0] && load(event.target.files[0]));
window.addEventListener('dragover', (event) => event.preventDefault());
window.addEventListener('drop', (event) => {
  event.preventDefault();
  if (event.dataTransfer.files[0]) load(event.dataTransfer.files[0]);
});
setInterval(updateHud, 250);

// ---- for tests and scripts ----
window.ltmcDecodeAll = (url) => decodeAll(url);
window.ltmcPlayer = {
  state,
  load,
  pause: () => setPlaying(false),
  seek: (target) => seekTo(target),
  // Shows one frame given outside the decoder (an original, or another codec's), for comparisons
  // with the same camera and lights: positions as float32 x y z, faces as uint32 triples.
  showFrame(positions, faces) {
    loadId++;
    if (decoder) decoder.close();
    decoder = null;
    setPlaying(false);
    openBox.style.display = 'none';
    setMesh(new Uint32Array(faces), positions.byteLength / 12);
    drawFrame(new Float32Array(positions));
  },
  setView,
  // The picture as drawn, copied into a 2D canvas (for pixel checks and crops).
  snapshot() {
    const copy = document.createElement('canvas');
    copy.width = renderer.domElement.width, copy.height = renderer.domElement.height;
    copy.getContext('2d').drawImage(renderer.domElement, 0, 0);
    return copy;
  },
  getView: () => ({ position: camera.position.toArray(), target: controls.target.toArray() }),
  hideControls() {
    document.getElementById('bar').style.display = 'none';
    hud.style.display = 'none';
    view.style.inset = '0';
    resize();
  },
};

// Compile the decoder while the page sets up; a failure shows when a file is opened.
loadLtmc().catch(() => {});
const src = new URLSearchParams(location.search).get('src');
if (src) load(src);
else openBox.style.display = 'block';
