// A three.js app that uses the ltmc package as its README shows, with hooks for the browser tests
// (window.app). main.js, the entry, has started the decoding worker for the loader below to take
// (the test counts the workers made). The same files run bundled by Vite (index.html) and unbundled
// (unbundled.html).
import * as THREE from 'three';
import { LTMCLoader, LtmcError } from 'ltmc/three';
import { LtmcError as DecoderError, Status } from 'ltmc';

window.appStartedAt = performance.now();  // for the browser tests: three.js has been fetched and run

const width = 640, height = 480;
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setSize(width, height);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x202226);
scene.add(new THREE.HemisphereLight(0xffffff, 0x303030, 1.0));
const light = new THREE.DirectionalLight(0xffffff, 1.5);
light.position.set(1, 2, 3);
scene.add(light);
const camera = new THREE.PerspectiveCamera(40, width / height, 0.01, 100);
// THREE.Timer, not THREE.Clock (deprecated since r183): update() once per animation frame with its
// timestamp, then getDelta(); connect(document) keeps the delta small after the tab was hidden.
const timer = new THREE.Timer();
timer.connect(document);
const loader = new LTMCLoader();
const sequences = new Set();
renderer.setAnimationLoop((time) => {
  timer.update(time);
  const delta = timer.getDelta();
  for (const sequence of sequences) sequence.update(delta);
  renderer.render(scene, camera);
});

let current = null;
const sleep = (ms) => new Promise((done) => setTimeout(done, ms));

function frameCamera(geometry) {
  const { center, radius } = geometry.boundingSphere;
  camera.position.set(center.x, center.y + 0.2 * radius, center.z + 3 * radius);
  camera.lookAt(center);
}

window.app = {
  Status,
  get workerCount() {
    return loader.workerCount;
  },
  // Resolves once onLoad has been called (the first frame is in the geometry).
  load(url) {
    const start = performance.now();
    let progress = 0;
    return new Promise((resolve, reject) => {
      loader.load(url, (sequence) => {
        current = sequence;
        sequences.add(sequence);
        scene.add(sequence.mesh);
        frameCamera(sequence.geometry);
        const index = sequence.geometry.getIndex();
        resolve({ firstFrameMs: performance.now() - start, progressEvents: progress, frameCount: sequence.frameCount,
                  fps: sequence.fps, vertexCount: sequence.vertexCount, currentFrame: sequence.currentFrame,
                  faces: Array.from(index.array), bytesReceived: sequence.bytesReceived, byteLength: sequence.byteLength,
                  isMesh: sequence.mesh.isMesh, indexed: index !== null, material: sequence.mesh.material.type });
      }, () => progress++, reject);
    });
  },
  // Seeks, then reads the frame back out of the geometry, with the largest angle between its normals
  // and those three.js's computeVertexNormals gives on the same positions.
  async seek(frame) {
    await current.seek(frame);
    const geometry = current.geometry;
    const positions = Array.from(geometry.getAttribute('position').array);
    const normals = geometry.getAttribute('normal').array;
    const check = new THREE.BufferGeometry();
    check.setIndex(geometry.getIndex());
    check.setAttribute('position', geometry.getAttribute('position').clone());
    check.computeVertexNormals();
    const expected = check.getAttribute('normal').array;
    let largest = 0;
    for (let i = 0; i < normals.length; i += 3) {
      // atan2(|a × b|, a · b): acos(a · b) cannot tell float32's not quite unit vectors from an angle.
      const [ax, ay, az] = [normals[i], normals[i + 1], normals[i + 2]], [bx, by, bz] = [expected[i], expected[i + 1], expected[i + 2]];
      const cross = Math.hypot(ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx);
      largest = Math.max(largest, Math.atan2(cross, ax * bx + ay * by + az * bz) * 180 / Math.PI);
    }
    return { currentFrame: current.currentFrame, positions, largestNormalDegrees: largest };
  },
  async play(seconds) {
    const shown = current.framesShown, from = current.currentFrame;
    current.play();
    await sleep(seconds * 1000);
    current.pause();
    return { framesShown: current.framesShown - shown, from, to: current.currentFrame };
  },
  // Luminance variance and the share of pixels that are not the background.
  picture() {
    const copy = document.createElement('canvas');
    copy.width = renderer.domElement.width, copy.height = renderer.domElement.height;
    const context = copy.getContext('2d');
    context.drawImage(renderer.domElement, 0, 0);
    const pixels = context.getImageData(0, 0, copy.width, copy.height).data;
    let sum = 0, squares = 0, mesh = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      const y = 0.299 * pixels[i] + 0.587 * pixels[i + 1] + 0.114 * pixels[i + 2];
      sum += y, (squares += y * y);
      if (Math.abs(pixels[i] - 0x20) + Math.abs(pixels[i + 1] - 0x22) + Math.abs(pixels[i + 2] - 0x26) > 40) mesh++;
    }
    const n = pixels.length / 4, mean = sum / n;
    return { variance: squares / n - mean * mean, coverage: mesh / n };
  },
  // Loads and plays a damaged file; resolves when onError is called.
  loadDamaged(url) {
    let loaded = false;
    return new Promise((resolve) => {
      const sequence = loader.load(url, (s) => {
        loaded = true;
        sequences.add(s);
        s.play();
      }, undefined, (error) => {
        resolve({ loaded, isLtmcError: error instanceof LtmcError, sameClass: LtmcError === DecoderError,
                  name: error.name, status: error.status, framesDecoded: error.framesDecoded, message: error.message,
                  framesReceived: sequence.framesReceived, workerCount: loader.workerCount });
      });
    });
  },
  disposeAll() {
    for (const sequence of sequences) scene.remove(sequence.mesh), sequence.dispose();
    sequences.clear();
    current = null;
    return loader.workerCount;
  },
};
