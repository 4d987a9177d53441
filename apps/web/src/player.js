// The LTMC player: plays an .ltmc file (?src=URL, a chosen or dropped file) at its frame rate with
// three.js, as LTMCLoader's first user. The loader decodes in a Web Worker while the file
// downloads, so the first frame shows before the last byte arrives; this page only draws.
// ?texture=checker draws a file's texture coordinates with a checker texture.
//
// For tests and scripts: window.ltmcDecodeAll(url) resolves to every frame as ltmc-dec --stream
// writes them (also where WebGL is unavailable); window.ltmcPlayer exposes the state (frames shown,
// bytes received at the first frame, the error) and a few controls (load, pause, seek, showFrame,
// setView, snapshot).
import * as THREE from 'three';
import { OrbitControls } from './OrbitControls.js';
import { decodeAll } from './ltmc.js';
import { LTMCLoader } from './ltmc_three.js';

// Decoding needs no WebGL: this comes first, whatever happens below.
window.ltmcDecodeAll = (url) => decodeAll(url);

const view = document.getElementById('view');
const hud = document.getElementById('hud');
const errorBox = document.getElementById('error');
const playButton = document.getElementById('play');
const scrub = document.getElementById('scrub');
const frameLabel = document.getElementById('frame-label');
const openBox = document.getElementById('open');

// The loader starts compiling the decoder now, while the page sets up and the file downloads.
const loader = new LTMCLoader().preload();

// No WebGL (turned off, or the GPU blocklisted): the page says so in words instead of staying blank.
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (error) {
  document.getElementById('bar').style.display = 'none';
  const box = document.getElementById('no-webgl');
  box.textContent = 'This player needs WebGL to draw the mesh, and this browser cannot give it any ' +
    `(${error.message}). WebGL may be turned off, or the graphics driver blocked: turn on hardware ` +
    'acceleration or try another browser. Decoding works without it: scripts can call window.ltmcDecodeAll(url).';
  box.style.display = 'block';
  window.ltmcPlayer = { state: { webgl: false, error: { message: box.textContent } }, loader };
}
if (renderer) startPlayer(renderer);

// ---- the scene: one mesh, a fixed light rig, a camera fitted to the first frame ----
function startPlayer(renderer) {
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
  // showFrame's mesh (a frame given from outside); a sequence brings its own.
  const stillGeometry = new THREE.BufferGeometry();
  const material = new THREE.MeshStandardMaterial({ color: 0xc9c2b8, roughness: 0.55, metalness: 0.0,
                                                    side: THREE.DoubleSide });
  const stillMesh = new THREE.Mesh(stillGeometry, material);
  stillMesh.frustumCulled = false;

  // The picture is drawn again only when something in it has changed (a frame, the camera, the
  // scene, the size), not on every animation frame: a frame drawn for nothing takes the main
  // thread and the GPU from the decoder's start (a software renderer's frame is milliseconds).
  let redraw = true;
  const draw = () => (redraw = true);
  controls.addEventListener('change', draw);

  function resize() {
    draw();
    const { clientWidth: w, clientHeight: h } = view;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();

  // Frames a geometry's bounding sphere in a three-quarter view (35° from +z towards −x, 10° up),
  // which shows the shading of a surface better than a view straight on.
  function fitCamera(geometry) {
    if (!geometry.boundingSphere) geometry.computeBoundingSphere();  // a sequence's comes with its first frame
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
    draw();
  }

  // ---- playback ----
  const state = {
    webgl: true, src: null, info: null, bpvf: null, frame: -1, framesShown: 0, framesReceived: 0, playing: false,
    error: null, firstFrameTime: null, firstFrameBytes: null, startTime: null, finished: false,
    decodeMs: [],  // per frame shown: the worker's decoding time (with any wait for bytes)
    normalsMs: [], // the worker's normals
    drawMs: [],    // the main thread's part, per frame shown: the sequence's update, which copies it into the geometry
    ticks: 0,      // animation frames rendered since the page opened
  };
  let sequence = null;
  let loadId = 0;
  // ?fps=max: a new frame on every animation frame the decoder has one ready for, not at the file's
  // rate, so that frames shown per second measure what decoding and drawing allow (apps/web/bench).
  const fpsMax = new URLSearchParams(location.search).get('fps') === 'max';
  // ?texture=checker: a sequence with texture coordinates is drawn with a checker texture (8 × 8
  // squares over the unit square), which shows the coordinates and any seam.
  const checker = new URLSearchParams(location.search).get('texture') === 'checker' ? checkerMaterial() : null;

  function checkerMaterial() {
    const canvas = document.createElement('canvas');
    canvas.width = canvas.height = 512;
    const context = canvas.getContext('2d');
    for (let i = 0; i < 8; ++i)
      for (let j = 0; j < 8; ++j) {
        context.fillStyle = (i + j) % 2 ? '#2c5d8a' : '#e8dcc4';
        context.fillRect(64 * i, 64 * j, 64, 64);
      }
    const map = new THREE.CanvasTexture(canvas);
    map.colorSpace = THREE.SRGBColorSpace;
    map.anisotropy = 4;
    return new THREE.MeshStandardMaterial({ map, roughness: 0.6, metalness: 0, side: THREE.DoubleSide });
  }

  // A decoding error says what happened in words (LtmcError's summary: "The file is damaged at byte
  // N: ..."), with the decoder's message, which names the chunk, below it as the detail.
  function showError(error) {
    state.error = { message: error.message, summary: error.summary ?? error.message, detail: error.decoderMessage ?? null,
                    byteOffset: error.byteOffset ?? null, status: error.status ?? null, framesDecoded: error.framesDecoded ?? 0 };
    const summary = document.createElement('div');
    summary.textContent = state.error.summary;
    errorBox.replaceChildren(summary);
    if (state.error.detail && state.error.summary !== error.message) {
      const detail = document.createElement('div');
      detail.className = 'detail';
      detail.textContent = `Detail: ${state.error.detail}`;
      errorBox.append(detail);
    }
    errorBox.style.display = 'block';
    playButton.disabled = true;
    updateHud();
  }

  function updateHud() {
    const info = state.info;
    if (!info) return (hud.textContent = state.src ? `loading ${state.src}` : '');
    const recent = state.decodeMs.slice(-30);
    const ms = recent.length ? recent.reduce((a, b) => a + b, 0) / recent.length : 0;
    const received = sequence ? sequence.bytesReceived : 0;
    const total = sequence ? sequence.byteLength : 0;
    const loaded = total && received < total ? `  loaded ${(100 * received / total).toFixed(0)} %` : '';
    // bpvf counts the whole file, so it shows once the file's size is known. An open-ended file (a
    // live stream) has no frame count until its end: "?" until then.
    const frameCount = sequence?.frameCount || 0;
    const frames = frameCount || '?';
    state.bpvf = total && frameCount ? 8 * total / (info.vertexCount * frameCount) : null;
    hud.textContent =
      `frame ${state.frame + 1} / ${frames}   ${info.vertexCount} vertices   ${info.fps} fps\n` +
      `${state.bpvf === null ? '–' : state.bpvf.toFixed(3)} bpvf   decode ${ms.toFixed(2)} ms/frame (worker)${loaded}`;
    frameLabel.textContent = `${state.frame + 1} / ${frames}`;
    scrub.value = String(Math.max(state.frame, 0));
  }

  function setPlaying(playing) {
    state.playing = playing;
    playButton.textContent = playing ? 'Pause' : 'Play';
    if (sequence) playing ? sequence.play() : sequence.pause();
  }

  // The scrub bar spans the frames once their count is known (an open-ended file's only at its end).
  function setFrameCount(count) {
    state.info = { ...state.info, frameCount: count };
    scrub.max = String(Math.max(count - 1, 0));
    scrub.disabled = count === 0;
  }

  function seekTo(target) {
    if (!sequence || state.error) return Promise.resolve();
    setPlaying(false);
    // A seek superseded by the next one (the scrub bar dragged on) rejects with an AbortError.
    return sequence.seek(target).catch((error) => error instanceof RangeError || error.name === 'AbortError' || showError(error));
  }

  let last = performance.now();
  function tick(now) {
    requestAnimationFrame(tick);
    state.ticks++;
    const delta = (now - last) / 1000;
    last = now;
    if (sequence) {
      const start = performance.now(), shown = sequence.framesShown;
      sequence.update(fpsMax ? 1 / (sequence.fps || 30) : delta);
      if (sequence.framesShown !== shown) state.drawMs.push(performance.now() - start);
      if (state.playing && !sequence.playing) setPlaying(false);  // stopped: the frames before an error have played
    }
    controls.update();
    if (redraw) (redraw = false), renderer.render(scene, camera);
  }
  requestAnimationFrame(tick);

  // Opens the file at a URL and starts playing as soon as its first frame is in.
  function load(source) {
    const id = ++loadId;
    if (sequence) scene.remove(sequence.mesh), sequence.dispose();
    sequence = null;
    scene.remove(stillMesh);
    draw();
    Object.assign(state, { src: typeof source === 'string' ? source : source.name, info: null, bpvf: null, frame: -1,
                           framesShown: 0, framesReceived: 0, error: null, firstFrameTime: null, firstFrameBytes: null,
                           startTime: performance.now(), decodeMs: [], normalsMs: [], drawMs: [], finished: false });
    errorBox.style.display = 'none';
    openBox.style.display = 'none';
    setPlaying(false);
    updateHud();
    const opened = (s) => {
      if (id !== loadId) return s.dispose();
      state.firstFrameBytes = s.bytesReceived;
      state.firstFrameTimings = Object.fromEntries(Object.entries(s.timings).map(([k, t]) => [k, t - state.startTime]));
      showFirstFrame(s);
      updateHud();
    };
    const failed = (error) => id === loadId && showError(error);
    sequence = loader.load(source, opened, undefined, failed);
    watch(sequence, id);
  }

  // A sequence whose first frame is in: it goes into the scene, framed by the camera, and plays.
  function showFirstFrame(s) {
    state.firstFrameTime = performance.now() - state.startTime;
    state.info = { ...s.info };
    state.textured = Boolean(checker && s.geometry.getAttribute('uv'));
    if (state.textured) s.mesh.material = checker;
    setFrameCount(s.frameCount);
    fitCamera(s.geometry);
    scene.add(s.mesh);
    draw();
    playButton.disabled = false;
    setPlaying(true);
  }

  // Follows a sequence's frames and end into the state.
  function watch(s, id) {
    s.addEventListener('frame', ({ frame }) => {
      if (id !== loadId) return;
      draw();
      state.frame = frame;
      state.framesShown++;
      state.framesReceived = s.framesReceived;
      state.decodeMs.push(s.lastDecodeMs);
      state.normalsMs.push(s.lastNormalsMs);
      frameLabel.textContent = `${frame + 1} / ${s.frameCount || '?'}`;
    });
    s.addEventListener('end', () => {
      if (id !== loadId) return;
      state.finished = true;
      if (!state.info?.frameCount && s.frameCount) setFrameCount(s.frameCount);  // an open-ended file's, at its end
      updateHud();
    });
    s.addEventListener('error', () => id === loadId && (state.framesReceived = s.framesReceived));
  }

  playButton.addEventListener('click', () => setPlaying(!state.playing));
  scrub.addEventListener('input', () => seekTo(Number(scrub.value)).then(updateHud));
  document.getElementById('file').addEventListener('change', (event) => event.target.files[0] && loadFile(event.target.files[0]));
  window.addEventListener('dragover', (event) => event.preventDefault());
  window.addEventListener('drop', (event) => {
    event.preventDefault();
    if (event.dataTransfer.files[0]) loadFile(event.dataTransfer.files[0]);
  });
  setInterval(updateHud, 250);

  // A chosen or dropped file, held in memory: parse() gives the sequence once its first frame is in.
  async function loadFile(file) {
    const id = ++loadId;
    if (sequence) scene.remove(sequence.mesh), sequence.dispose();
    sequence = null;
    draw();
    Object.assign(state, { src: file.name, info: null, frame: -1, framesShown: 0, framesReceived: 0, error: null,
                           startTime: performance.now(), decodeMs: [], normalsMs: [], drawMs: [], finished: false });
    errorBox.style.display = 'none';
    openBox.style.display = 'none';
    try {
      const s = await loader.parse(await file.arrayBuffer());
      if (id !== loadId) return s.dispose();
      sequence = s;
      watch(s, id);
      state.framesShown = 1, (state.frame = 0);
      showFirstFrame(s);
      s.addEventListener('error', ({ error }) => id === loadId && showError(error));
    } catch (error) {
      if (id === loadId) showError(error);
    }
  }

  // ---- for tests and scripts ----
  window.ltmcPlayer = {
    state,
    load: (source) => (typeof source === 'string' ? load(source) : loadFile(source)),
    pause: () => setPlaying(false),
    seek: (target) => seekTo(target),
    get sequence() {
      return sequence;
    },
    loader,
    // Shows one frame given outside the decoder (an original, or another codec's), for comparisons
    // with the same camera and lights: positions as float32 x y z, faces as uint32 triples.
    showFrame(positions, faces) {
      loadId++;
      if (sequence) scene.remove(sequence.mesh), sequence.dispose();
      sequence = null;
      setPlaying(false);
      openBox.style.display = 'none';
      stillGeometry.setIndex(new THREE.BufferAttribute(new Uint32Array(faces), 1));
      stillGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(positions), 3));
      stillGeometry.computeVertexNormals();
      scene.add(stillMesh);
      draw();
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

  const src = new URLSearchParams(location.search).get('src');
  if (src) load(src);
  else openBox.style.display = 'block';
}
