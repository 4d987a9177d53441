// The web player's tests, in Debian's Chromium against a server on 127.0.0.1 that this script
// starts and stops. Usage:
//   node apps/web/test/browser_tests.mjs WEB_DIR NATIVE_BUILD_DIR [--screenshot PNG] [--no-consumer]
// WEB_DIR is what apps/web/build.sh built; NATIVE_BUILD_DIR holds ltmc-enc and ltmc-dec (the
// CHOLMOD build), whose `ltmc-dec --stream` is the reference. Crane comes from ../shared/data
// (or $LTMC_DATA); without it the crane tests are skipped, and say so.
//
// What is checked:
//  - every conformance vector and the bundled sample decode in the page (ltmcDecodeAll, Eigen's
//    solver) to within 1e-5 of the mean edge length of ltmc-dec --stream (CHOLMOD's);
//  - a truncated file and a file with one changed byte show an error in the page after exactly the
//    frames ltmc-dec gives before the damage, in words ("The file is damaged at byte N: ...", N
//    ltmc-dec's) with the decoder's message as the detail; ltmcDecodeAll rejects with the decoder's
//    message, and the page neither crashes nor hangs;
//  - served at a throttled rate, the first frame is drawn before the last byte has arrived;
//  - the player playing crane is not blank (pixel variance) and shows the mesh (pixel coverage);
//  - without WebGL the page says so in words, and ltmcDecodeAll still decodes;
//  - LTMCLoader's conventions, toMorphAnimation, and seeking by range requests (range_tests.mjs);
//  - seek() resolves with ltmc-dec's frame in the geometry wherever it is called, and every promise
//    and callback of the loader settles as documented (loader_contract_tests.mjs);
//  - a textured sample (a seam in its texture coordinates): the geometry's uv attribute split at the
//    seam, against ltmc-dec's OBJ, and the player's checker texture in the picture (texture_tests.mjs);
//  - while elephant-gallop plays, no main-thread task over 50 ms after the first frame, by the Long
//    Tasks API on a page that runs only LTMC (main_thread_tests.mjs);
//  - the npm package in a three.js app outside the repository, bundled by Vite and unbundled
//    (consumer_tests.mjs; --no-consumer skips it, as it installs three and Vite from npm).
// With --screenshot PNG, pictures are written to PNG and beside it (PNG without .png, then -NAME.png).
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser } from './browser.mjs';
import { runConsumerTests } from './consumer_tests.mjs';
import { runLoaderContractTests } from './loader_contract_tests.mjs';
import { runMainThreadTests } from './main_thread_tests.mjs';
import { runRangeTests } from './range_tests.mjs';
import { runTextureTests } from './texture_tests.mjs';
import { startServer } from './static_server.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const args = process.argv.slice(2);
const option = (name) => (args.includes(name) ? args[args.indexOf(name) + 1] : null);
const [webDir, nativeDir] = args.filter((a, i) => !a.startsWith('--') && !(i > 0 && args[i - 1].startsWith('--')));
if (!webDir || !nativeDir) {
  console.error('usage: browser_tests.mjs WEB_DIR NATIVE_BUILD_DIR [--screenshot PNG]');
  process.exit(2);
}
const enc = path.resolve(nativeDir, 'apps/ltmc-enc');
const dec = path.resolve(nativeDir, 'apps/ltmc-dec');
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ltmc-web-test-'));
const TOLERANCE = 1e-5;  // of the mean edge length (spec: the conformance tolerance)

let failures = 0;
function check(condition, what, detail = '') {
  console.log(`${condition ? 'PASS' : 'FAIL'} ${what}${detail ? ` (${detail})` : ''}`);
  if (!condition) failures++;
}

// ltmc-dec --stream's bytes, also for a damaged file (then: the whole frames before the damage).
function nativeStream(file) {
  try {
    return { bytes: execFileSync(dec, ['--stream', file], { maxBuffer: 1 << 30, stdio: ['ignore', 'pipe', 'pipe'] }),
             failed: false };
  } catch (error) {
    return { bytes: error.stdout, failed: true, message: String(error.stderr).trim() };
  }
}

function encode(input, output, extra = []) {
  execFileSync(enc, [input, '-o', output, '-y', ...extra], { stdio: ['ignore', 'ignore', 'pipe'] });
  return output;
}

// ---- the files under test ----
const files = {};  // URL path -> file
const serve = (name, file) => ((files[`/f/${name}`] = file), `/f/${name}`);
const vectors = fs.readdirSync(path.join(repo, 'tests/vectors')).filter((f) => f.endsWith('.ltmc')).sort();
const decodeCases = vectors.map((name) => ({ name, file: path.join(repo, 'tests/vectors', name) }));
execFileSync('tar', ['-xJf', path.join(repo, 'tests/data/pcow-excerpt.tar.xz'), '-C', work]);
const sampleDir = path.join(work, 'pcow-excerpt');
const sampleVertices = fs.readFileSync(path.join(sampleDir, '1.obj'), 'utf8').split('\n').filter((l) => l.startsWith('v ')).length;
decodeCases.push({ name: 'sample.ltmc', file: encode(sampleDir, path.join(work, 'sample.ltmc')) });
// Short GOPs, so that there are whole frames before the damage.
const gop10 = fs.readFileSync(encode(sampleDir, path.join(work, 'sample-gop10.ltmc'), ['--gop', '10']));
const truncated = path.join(work, 'sample-truncated.ltmc');
fs.writeFileSync(truncated, gop10.subarray(0, Math.floor(gop10.length * 0.7)));
const flipped = path.join(work, 'sample-flipped.ltmc');
const changed = Buffer.from(gop10);
changed[Math.floor(changed.length * 0.8)] ^= 0x20;
fs.writeFileSync(flipped, changed);

let crane = null;
try {
  const dataDir = execFileSync(path.join(repo, '../shared/data/unpack'), ['crane'], { encoding: 'utf8' }).trim();
  crane = encode(path.join(dataDir, 'crane'), path.join(work, 'crane.ltmc'));
} catch (error) {
  console.log(`SKIP crane tests: no crane sequence (${String(error.message).split('\n')[0]})`);
}
let elephant = null;
try {
  const dataDir = execFileSync(path.join(repo, '../shared/data/unpack'), ['elephant-gallop'], { encoding: 'utf8' }).trim();
  elephant = encode(path.join(dataDir, 'elephant-gallop'), path.join(work, 'elephant-gallop.ltmc'));
} catch (error) {
  console.log(`SKIP the main-thread test on elephant-gallop: no such sequence (${String(error.message).split('\n')[0]})`);
}

for (const c of decodeCases) {
  const reference = nativeStream(c.file);
  if (reference.failed) throw new Error(`ltmc-dec fails on ${c.name}: ${reference.message}`);
  c.url = serve(c.name, c.file);
  c.refUrl = serve(`${c.name}.raw`, path.join(work, `${c.name}.raw`));
  fs.writeFileSync(files[c.refUrl], reference.bytes);
}

// A decoder folder with everything but the .wasm, for the loader's answer when it cannot load.
for (const name of ['ltmc_worker.js', 'ltmc.js', 'ltmc_wasm.js', 'ltmc_range.js', 'ltmc_warmup.js'])
  files[`/no-wasm/${name}`] = path.resolve(webDir, name);
const server = await startServer(path.resolve(webDir), files);
const { browser, close } = await launchBrowser();
const pageErrors = [];
async function openPlayer(query = '') {
  const page = await browser.newPage();
  page.on('pageerror', (error) => pageErrors.push(error.message));
  page.on('error', (error) => pageErrors.push(`crash: ${error.message}`));
  await page.setViewport({ width: 960, height: 640 });
  await page.goto(`${server.url}/index.html${query}`);
  await page.waitForFunction(() => window.ltmcPlayer !== undefined);
  return page;
}

try {
  // ---- decoding in the page against ltmc-dec --stream ----
  const page = await openPlayer();
  for (const c of decodeCases) {
    const result = await page.evaluate(async ({ url, refUrl }) => {
      const { LtmcDecoder } = await import('./ltmc.js');
      const all = new Float32Array(await window.ltmcDecodeAll(url));
      const ref = new Float32Array(await (await fetch(refUrl)).arrayBuffer());
      const decoder = await LtmcDecoder.fromUrl(url);
      const faces = decoder.getFaces();
      const { vertexCount } = decoder.getInfo();
      decoder.close();
      // Eq. 12's L̄: the mean length of the faces' edges over all frames.
      let edgeSum = 0, edgeCount = 0;
      const frames = ref.length / (3 * vertexCount);
      for (let f = 0; f < frames; ++f) {
        const base = f * 3 * vertexCount;
        for (let t = 0; t < faces.length; t += 3)
          for (let k = 0; k < 3; ++k) {
            const a = base + 3 * faces[t + k], b = base + 3 * faces[t + (k + 1) % 3];
            edgeSum += Math.hypot(ref[a] - ref[b], ref[a + 1] - ref[b + 1], ref[a + 2] - ref[b + 2]);
            edgeCount++;
          }
      }
      let largest = 0;
      if (all.length === ref.length)
        for (let i = 0; i < ref.length; i += 3)
          largest = Math.max(largest, Math.hypot(all[i] - ref[i], all[i + 1] - ref[i + 1], all[i + 2] - ref[i + 2]));
      return { floats: all.length, refFloats: ref.length, frames, largest, meanEdge: edgeSum / edgeCount };
    }, c);
    const relative = result.largest / result.meanEdge;
    check(result.floats === result.refFloats && relative <= TOLERANCE, `${c.name} decodes in the page as ltmc-dec does`,
          `${result.frames} frames, largest vertex difference ${relative.toExponential(2)} of the mean edge`);
  }
  await page.close();

  // ---- LTMCLoader's three.js conventions, in the player's page (its import map gives 'three') ----
  {
    const sample = decodeCases.find((c) => c.name === 'sample.ltmc');
    const page = await openPlayer();
    const requestsBefore = server.requests.length;
    const got = await page.evaluate(async (dir) => {
      const THREE = await import('three');
      const { LTMCLoader } = await import('./ltmc_three.js');
      const { LtmcError, Status } = await import('./ltmc.js');
      const events = { start: 0, progress: 0, error: 0, onProgress: 0 };
      const manager = new THREE.LoadingManager();
      manager.onStart = () => events.start++;
      manager.onProgress = () => events.progress++;
      manager.onError = () => events.error++;
      const loader = new LTMCLoader(manager).setPath(dir).setRequestHeader({ 'X-Ltmc-Test': 'header-1' })
        .setWithCredentials(true).setWorkerLimit(1);
      const streamed = await loader.loadAsync('sample.ltmc', () => events.onProgress++);
      const parsed = await loader.parse(await (await fetch(`${dir}sample.ltmc`)).arrayBuffer());
      const sharedWorkers = loader.workerCount;  // the limit is 1: both sequences in one worker
      await Promise.all([streamed.seek(7), parsed.seek(7)]);
      const a = streamed.geometry.getAttribute('position').array, b = parsed.geometry.getAttribute('position').array;
      const same = a.length === b.length && a.every((v, i) => v === b[i]);
      let missing = null;
      try {
        await loader.loadAsync('no-such-file.ltmc');
      } catch (error) {
        missing = { ltmc: error instanceof LtmcError, status: error.status, message: error.message };
      }
      streamed.dispose(), parsed.dispose();
      const afterDispose = loader.workerCount;
      // Served from a folder of its own: here the page's folder, which holds the decoder's files.
      const elsewhere = new LTMCLoader().setDecoderPath('./');
      const fromPath = await elsewhere.loadAsync(`${dir}sample.ltmc`);
      const fromPathOk = fromPath.frameCount > 0 && fromPath.currentFrame === 0;
      elsewhere.dispose();
      // A folder without them: the worker cannot start, and load() says so instead of waiting.
      const nowhere = new LTMCLoader().setDecoderPath('./no-such-folder/');
      const noWorker = await Promise.race([
        nowhere.loadAsync(`${dir}sample.ltmc`).then(() => 'loaded', (error) => `rejected: ${error.message}`),
        new Promise((done) => setTimeout(() => done('no answer in 20 s'), 20000))]);
      const noWorkerLeft = nowhere.workerCount;
      return { events, sharedWorkers, same, missing, afterDispose, fromPathOk, afterLoaderDispose: elsewhere.workerCount,
               noWorker, noWorkerLeft,
               io: Status.IO, frames: [streamed.frameCount, parsed.frameCount] };
    }, '/f/');
    // The stream's request, and the range requests of the seek to frame 7 if it came before the end.
    const sent = server.requests.slice(requestsBefore).filter((r) => r.path === '/f/sample.ltmc');
    const withHeader = sent.filter((r) => r.headers['x-ltmc-test'] === 'header-1').length;
    check(withHeader >= 1 && sent.length - withHeader === 3, 'LTMCLoader: setPath and setRequestHeader reach the requests',
          `${withHeader} request(s) with the header, the page's fetch for parse() and the two setDecoderPath loaders without: ${sent.map((r) => `${r.headers.range ?? "whole"} ${r.headers["x-ltmc-test"] ?? "-"}`).join(", ")}`);
    check(got.events.start >= 1 && got.events.progress === 2 && got.events.error === 1 && got.events.onProgress >= 1,
          'LTMCLoader: the loading manager and onProgress see the loads', JSON.stringify(got.events));
    check(got.sharedWorkers === 1 && got.afterDispose === 0 && got.afterLoaderDispose === 0,
          'LTMCLoader: setWorkerLimit(1) runs two sequences in one worker; dispose() leaves none',
          `${got.sharedWorkers} worker(s) for two, ${got.afterDispose} after dispose`);
    check(got.same && got.frames[0] === got.frames[1] && got.frames[0] > 7,
          'LTMCLoader: loadAsync (streamed) and parse (in memory) give the same frame 7', `${got.frames[0]} frames`);
    check(got.missing?.ltmc && got.missing.status === got.io, 'LTMCLoader: a missing file rejects with an LtmcError',
          got.missing?.message);
    check(got.fromPathOk, 'LTMCLoader: setDecoderPath serves the worker and the .wasm from the folder given');
    check(got.noWorker.startsWith('rejected') && got.noWorkerLeft === 0,
          'LTMCLoader: a decoder path without the worker rejects the load, leaving no worker', got.noWorker);

    // ltmcPlayer.showFrame (docs/web's comparison pictures): a frame given from outside is drawn.
    const still = await page.evaluate(async ({ url, refUrl }) => {
      const { LtmcDecoder } = await import('./ltmc.js');
      const decoder = await LtmcDecoder.fromUrl(url);
      const faces = decoder.getFaces();
      decoder.close();
      const ref = await (await fetch(refUrl)).arrayBuffer();
      const n = faces.length && new Float32Array(ref).length / 40;  // frame 0 of the sample's 40
      const xyz = new Float32Array(ref.slice(0, 4 * n));
      window.ltmcPlayer.showFrame(xyz.buffer.slice(0), faces.buffer);
      // A view as compare_pictures.mjs sets one: from the frame's centre, 3 bounding-box diagonals away.
      const low = [Infinity, Infinity, Infinity], high = [-Infinity, -Infinity, -Infinity];
      for (let i = 0; i < xyz.length; ++i) low[i % 3] = Math.min(low[i % 3], xyz[i]), (high[i % 3] = Math.max(high[i % 3], xyz[i]));
      const centre = low.map((l, k) => (l + high[k]) / 2), diagonal = Math.hypot(...low.map((l, k) => high[k] - l));
      window.ltmcPlayer.setView([centre[0], centre[1], centre[2] + 3 * diagonal], centre);
      await new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)));
      const copy = window.ltmcPlayer.snapshot();
      const pixels = copy.getContext('2d').getImageData(0, 0, copy.width, copy.height).data;
      let mesh = 0;
      for (let i = 0; i < pixels.length; i += 4)
        if (Math.abs(pixels[i] - 0x1d) + Math.abs(pixels[i + 1] - 0x1f) + Math.abs(pixels[i + 2] - 0x24) > 40) mesh++;
      return mesh / (pixels.length / 4);
    }, decodeCases.find((c) => c.name === 'sample.ltmc'));
    check(still > 0.005, 'the player draws a frame given to showFrame', `mesh on ${(100 * still).toFixed(1)} % of the pixels`);

    // A file chosen or dropped on the page: read into memory and given to parse().
    const dropped = await page.evaluate(async (url) => {
      const file = new File([await (await fetch(url)).arrayBuffer()], 'dropped.ltmc');
      await window.ltmcPlayer.load(file);
      const s = window.ltmcPlayer.state;
      const start = performance.now();
      while (s.framesShown < 3 && !s.error && performance.now() - start < 20000) await new Promise((done) => setTimeout(done, 50));
      return { shown: s.framesShown, error: s.error, src: s.src, frames: s.info?.frameCount };
    }, '/f/sample.ltmc');
    check(!dropped.error && dropped.shown >= 3 && dropped.src === 'dropped.ltmc' && dropped.frames === got.frames[0],
          'the player plays a dropped file (parse)', `${dropped.shown} frames shown of ${dropped.frames}`);

    // toMorphAnimation, played by an AnimationMixer: at frame 10's time the mesh's vertices (with
    // its morph targets applied, as three.js's getVertexPosition does) are ltmc-dec's frame 10.
    const morph = await page.evaluate(async ({ url, refUrl }) => {
      const THREE = await import('three');
      const { LTMCLoader } = await import('./ltmc_three.js');
      const loader = new LTMCLoader();
      const sequence = await loader.loadAsync(url);
      const { morphTargets, morphNormals, clip } = await sequence.toMorphAnimation();
      const ref = new Float32Array(await (await fetch(refUrl)).arrayBuffer());
      const geometry = sequence.geometry.clone();
      geometry.morphAttributes.position = morphTargets;
      geometry.morphAttributes.normal = morphNormals;
      const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial());
      mesh.updateMorphTargets();
      const mixer = new THREE.AnimationMixer(mesh);
      mixer.clipAction(clip).play();
      const frame = 10, floats = 3 * sequence.vertexCount;
      mixer.setTime(frame / sequence.fps);
      const influences = Array.from(mesh.morphTargetInfluences);
      const v = new THREE.Vector3();
      let largest = 0;
      for (let i = 0; i < sequence.vertexCount; ++i) {
        mesh.getVertexPosition(i, v);
        const r = frame * floats + 3 * i;
        largest = Math.max(largest, Math.hypot(v.x - ref[r], v.y - ref[r + 1], v.z - ref[r + 2]));
      }
      let refused = null;
      try {
        await sequence.toMorphAnimation({ maxBytes: 100000 });
      } catch (error) {
        refused = { range: error instanceof RangeError, message: error.message };
      }
      const result = { targets: morphTargets.length, normals: morphNormals.length, frames: sequence.frameCount,
                       duration: clip.duration, fps: sequence.fps, largest, refused,
                       influence: influences[frame], others: influences.reduce((a, b) => a + b, 0) - influences[frame] };
      sequence.dispose();
      loader.dispose();
      return result;
    }, sample);
    check(morph.targets === morph.frames && morph.normals === morph.frames &&
          Math.abs(morph.duration - (morph.frames - 1) / morph.fps) < 1e-6 &&
          Math.abs(morph.influence - 1) < 1e-6 && Math.abs(morph.others) < 1e-6 && morph.largest < 1e-6,
          'toMorphAnimation: an AnimationMixer at frame 10\'s time shows ltmc-dec\'s frame 10',
          `${morph.targets} morph targets, clip ${morph.duration.toFixed(3)} s, influence ${morph.influence}, ` +
          `largest vertex difference ${morph.largest.toExponential(2)}`);
    check(morph.refused?.range && /maxBytes/.test(morph.refused.message),
          'toMorphAnimation refuses, with a message, beyond maxBytes', morph.refused?.message);

    // seek(), loadAsync, dispose and a decoder that cannot load: each promise settles as documented.
    await runLoaderContractTests({ page, check, sample, live: decodeCases.find((c) => c.name.includes('-live-')),
                                   damagedUrl: serve(path.basename(flipped), flipped), noWasmPath: '/no-wasm/' });
    await page.close();
  }

  // ---- damaged files: an error shown after the frames before the damage; no crash, no hang ----
  for (const [name, file] of [['truncated', truncated], ['one changed byte', flipped]]) {
    const native = nativeStream(file);
    const frameBytes = 12 * sampleVertices;
    const nativeFrames = native.bytes.length / frameBytes;
    const url = serve(path.basename(file), file);
    const player = await openPlayer(`?src=${encodeURIComponent(url)}`);
    // The error comes when the worker reaches the damage; the frames before it that were handed
    // over still play, then the player stops.
    const shown = await player.waitForFunction(() => window.ltmcPlayer.state.error && !window.ltmcPlayer.state.playing,
                                               { timeout: 30000 }).then(() => true, () => false);
    const state = await player.evaluate(() => ({
      error: window.ltmcPlayer.state.error, framesReceived: window.ltmcPlayer.state.framesReceived,
      lastFrame: window.ltmcPlayer.state.frame,
      visible: getComputedStyle(document.getElementById('error')).display !== 'none',
      text: document.getElementById('error').textContent,
    }));
    check(native.failed && nativeFrames > 0, `${name}: ltmc-dec gives ${nativeFrames} frames, then fails`,
          native.message);
    check(shown && state.visible && state.text.length > 0, `${name}: the player shows the error`, state.text);
    // In words first (what happened, where, what still plays), the decoder's message (ltmc-dec's,
    // which names the chunk) only as the detail below.
    const nativeDetail = native.message.slice(native.message.indexOf(`${file}: `) + file.length + 2);
    const nativeByte = Number(/at byte (\d+)/.exec(nativeDetail)?.[1]);
    const chunkName = /^(\w{4}) chunk/.exec(nativeDetail)?.[1];
    const summary = state.error.summary ?? '';
    check(/^The file is (damaged|cut short)\b/.test(summary) && summary.includes(`at byte ${nativeByte}`) &&
          state.error.byteOffset === nativeByte && summary.includes(`first ${nativeFrames} frames`) &&
          chunkName && !summary.includes(chunkName) && state.text === `${summary}Detail: ${nativeDetail}`,
          `${name}: the player says in words where the file is damaged, the chunk only in the detail`,
          `"${state.text}"; ltmc-dec: "${nativeDetail}"`);
    check(state.framesReceived === nativeFrames && state.error.framesDecoded === nativeFrames &&
          state.lastFrame === nativeFrames - 1,
          `${name}: the player gets the frames before the damage, plays them, and stops at the last`,
          `${state.framesReceived} received, error after ${state.error.framesDecoded}, stopped at frame ` +
          `${state.lastFrame + 1}; ${nativeFrames} expected`);
    // Puppeteer lists the page's dedicated workers; the loader's count must agree.
    await new Promise((done) => setTimeout(done, 200));
    const workers = { listed: player.workers().length, loader: await player.evaluate(() => window.ltmcPlayer.loader.workerCount) };
    check(workers.listed === 0 && workers.loader === 0, `${name}: no worker is left running after the error`,
          `${workers.listed} listed, ${workers.loader} in the loader`);
    const rejected = await player.evaluate(async (u) => {
      try {
        await window.ltmcDecodeAll(u);
        return { rejected: false };
      } catch (error) {
        return { rejected: true, message: error.message, status: error.status, frames: error.framesDecoded };
      }
    }, url);
    check(rejected.rejected && rejected.status < 0 && rejected.frames === nativeFrames && rejected.message.length > 0,
          `${name}: ltmcDecodeAll rejects with the decoder's status and message`,
          `status ${rejected.status}, after ${rejected.frames} frames: ${rejected.message}`);
    check(await player.evaluate(() => 6 * 7) === 42, `${name}: the page still answers`);
    await player.close();
  }

  // ---- an open-ended file (a live stream, format 1.4): it plays, and its count shows at its end ----
  const openEnded = decodeCases.find((c) => c.name.includes('-live-'));
  if (openEnded) {
    const live = await openPlayer(`?src=${encodeURIComponent(openEnded.url)}`);
    await live.waitForFunction(() => (window.ltmcPlayer.state.finished &&
                                      window.ltmcPlayer.state.frame + 1 === window.ltmcPlayer.state.info.frameCount) ||
                               window.ltmcPlayer.state.error, { timeout: 30000 });
    const liveState = await live.evaluate(() => ({
      error: window.ltmcPlayer.state.error, frames: window.ltmcPlayer.state.info.frameCount,
      shown: window.ltmcPlayer.state.framesShown, label: document.getElementById('frame-label').textContent,
    }));
    const expected = nativeStream(openEnded.file).bytes.length / (12 * sampleVertices);
    check(!liveState.error && liveState.frames === expected && liveState.shown > 0 &&
          liveState.label.endsWith(`/ ${expected}`),
          `${openEnded.name}: the player plays an open-ended file and learns its count at the end`,
          `${liveState.shown} frames shown, count ${liveState.frames} (${expected} expected), label "${liveState.label}"`);
    await live.close();
  }

  // ---- throttled: the first frame is drawn before the last byte arrives ----
  const slowFile = crane ?? decodeCases.find((c) => c.name === 'sample.ltmc').file;
  const slowUrl = serve(path.basename(slowFile), slowFile);
  const size = fs.statSync(slowFile).size;
  const rate = Math.ceil(size / 4);  // four seconds for the whole file
  const slow = await openPlayer(`?src=${encodeURIComponent(`${slowUrl}?rate=${rate}`)}`);
  await slow.waitForFunction(() => window.ltmcPlayer.state.framesShown > 0 || window.ltmcPlayer.state.error,
                             { timeout: 60000 });
  const first = await slow.evaluate(() => window.ltmcPlayer.state);
  check(!first.error && first.firstFrameBytes < size,
        `${path.basename(slowFile)} at ${rate} bytes/s: the first frame is drawn before the last byte arrives`,
        `after ${first.firstFrameBytes} of ${size} bytes (${(100 * first.firstFrameBytes / size).toFixed(1)} %), ` +
        `${first.firstFrameTime.toFixed(0)} ms`);
  await slow.close();

  // ---- a picture of crane playing: not blank, and the mesh is in it ----
  if (crane) {
    const player = await openPlayer(`?src=${encodeURIComponent(serve('crane.ltmc', crane))}`);
    await player.waitForFunction(() => window.ltmcPlayer.state.framesShown >= 20 || window.ltmcPlayer.state.error,
                                 { timeout: 60000 });
    await player.evaluate(() => window.ltmcPlayer.pause());
    const picture = await player.evaluate(() => {
      const copy = window.ltmcPlayer.snapshot();
      const pixels = copy.getContext('2d').getImageData(0, 0, copy.width, copy.height).data;
      let sum = 0, squares = 0, mesh = 0;
      const n = pixels.length / 4;
      for (let i = 0; i < pixels.length; i += 4) {
        const y = 0.299 * pixels[i] + 0.587 * pixels[i + 1] + 0.114 * pixels[i + 2];
        sum += y, (squares += y * y);
        // The background is #1d1f24; the mesh is lit, far brighter.
        if (Math.abs(pixels[i] - 0x1d) + Math.abs(pixels[i + 1] - 0x1f) + Math.abs(pixels[i + 2] - 0x24) > 40) mesh++;
      }
      const mean = sum / n;
      return { variance: squares / n - mean * mean, coverage: mesh / n, error: window.ltmcPlayer.state.error };
    });
    check(!picture.error && picture.variance > 100, 'crane playing: the picture is not blank',
          `luminance variance ${picture.variance.toFixed(0)}`);
    check(picture.coverage > 0.03 && picture.coverage < 0.8, 'crane playing: the mesh covers part of the picture',
          `${(100 * picture.coverage).toFixed(1)} % of the pixels`);
    const screenshot = option('--screenshot');
    if (screenshot) {
      await player.screenshot({ path: screenshot });
      console.log(`screenshot: ${screenshot}`);
    }
    await player.close();
  }
  check(pageErrors.length === 0, 'no uncaught error or crash in any page', pageErrors.join('; '));

  // ---- texture coordinates: the uv attribute, split at the seam, and a checker texture ----
  const screenshotOption = option('--screenshot');
  await runTextureTests({ openPlayer, serve, check, repo, nativeDir, sampleDir, work,
                          screenshotPrefix: screenshotOption && screenshotOption.replace(/\.png$/, '') });

  // ---- the main thread while a large mesh plays: no long task from LTMC ----
  if (elephant) await runMainThreadTests({ browser, server, serve, check, sequences: [{ name: 'elephant-gallop', file: elephant }] });

  // ---- seeking by range requests, and without them ----
  if (crane) await runRangeTests({ browser, server, serve, check, nativeDir, crane, work, rate: 2000000 });

  // ---- the npm package in an app of its own ----
  if (!args.includes('--no-consumer')) {
    const damaged = [['truncated', truncated], ['one changed byte', flipped]].map(([name, file]) => ({
      name, url: serve(path.basename(file), file), nativeFrames: nativeStream(file).bytes.length / (12 * sampleVertices) }));
    const screenshot = option('--screenshot');
    await runConsumerTests({
      webDir: path.resolve(webDir), browser, check, files, damaged,
      crane: crane && { url: serve('crane.ltmc', crane), reference: nativeStream(crane).bytes },
      screenshotPrefix: screenshot && screenshot.replace(/\.png$/, ''),
    });
  }

  // ---- no WebGL (Chromium with --disable-gpu, as with a blocklisted GPU): a message in words, and
  // decoding still works ----
  const noGl = await launchBrowser({ webgl: false });
  try {
    const page = await noGl.browser.newPage();
    const errors = [];
    page.on('pageerror', (error) => errors.push(error.message));
    await page.goto(`${server.url}/index.html`);
    await page.waitForFunction(() => window.ltmcPlayer !== undefined, { timeout: 30000 });
    const shown = await page.evaluate(() => {
      const box = document.getElementById('no-webgl');
      return { visible: getComputedStyle(box).display !== 'none', text: box.textContent,
               webgl: window.ltmcPlayer.state.webgl };
    });
    check(shown.visible && shown.webgl === false && /needs WebGL/.test(shown.text) && errors.length === 0,
          'without WebGL the page says so in words, with no uncaught error', `"${shown.text.slice(0, 90)}…"`);
    if (option('--screenshot')) {
      const file = option('--screenshot').replace(/\.png$/, '') + '-no-webgl.png';
      await page.screenshot({ path: file });
      console.log(`screenshot: ${file}`);
    }
    const sample = decodeCases.find((c) => c.name === 'sample.ltmc');
    const decoded = await page.evaluate(async ({ url, refUrl }) => {
      const all = new Float32Array(await window.ltmcDecodeAll(url));
      const ref = new Float32Array(await (await fetch(refUrl)).arrayBuffer());
      let largest = 0;
      for (let i = 0; i < ref.length; ++i) largest = Math.max(largest, Math.abs(all[i] - ref[i]));
      return { floats: all.length, refFloats: ref.length, largest };
    }, sample);
    check(decoded.floats === decoded.refFloats && decoded.largest < 1e-4,
          'without WebGL window.ltmcDecodeAll decodes the sample as ltmc-dec does',
          `${decoded.floats / (3 * sampleVertices)} frames, largest coordinate difference ${decoded.largest.toExponential(2)}`);
  } finally {
    await noGl.close();
  }
} finally {
  await close();
  await server.close();
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(failures ? `${failures} browser test(s) failed` : 'all browser tests passed');
process.exit(failures ? 1 : 0);
