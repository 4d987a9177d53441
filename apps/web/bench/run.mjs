// The web decoder's and player's figures against Draco, all measured in one run. Usage:
//   node apps/web/bench/run.mjs WEB_DIR NATIVE_BUILD_DIR [--runs 5] [--out docs/web/bench.md]
// WEB_DIR is what apps/web/build.sh built; NATIVE_BUILD_DIR holds ltmc-enc, ltmc-play and
// ltmc-bench. Crane and elephant-gallop come from ../shared/data. --out (relative to the current
// folder; the repository's docs/web/bench.md by default) gets the tables as markdown, which are
// printed too. Every figure is a median of --runs runs (range in brackets).
//
//  1. crane's 175 frames decoded in one Chromium page: LTMC's WebAssembly module (the file opened
//     once, then seek(0) and every frame, the key frame included) against draco3d's own decoder on
//     the same frames coded by draco_encoder one by one at qp 7 and 10, read out as three.js's
//     DRACOLoader does. Every input is in memory first; one untimed pass of each warms the code up.
//  2. native: ltmc-play --loops 5, and ltmc-bench's LTMC and Draco decode rates with glibc's heap
//     trimming off, so that Draco runs at its best (NOTES.md, section 4).
//  3. download size: gzip -9 of each decoder's .wasm and JavaScript.
//  4. time to the player's first frame with crane served at 10 Mbit/s, a fresh page each time.
//  5. the player's frame rate (decode, normals, draw) with ?fps=max, and at the file's own rate.
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser } from '../test/browser.mjs';
import { startServer } from '../test/static_server.mjs';
import { fmt, fmtStat, run, stat } from './bench_common.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../../..');
const args = process.argv.slice(2);
const option = (name) => (args.includes(name) ? args[args.indexOf(name) + 1] : null);
const [webDir, nativeDir] = args.filter((a, i) => !a.startsWith('--') && !(i > 0 && args[i - 1].startsWith('--')));
const runs = Number(option('--runs') ?? 5);
const outFile = path.resolve(option('--out') ?? path.join(repo, 'docs/web/bench.md'));
if (!webDir || !nativeDir || !(runs >= 1)) {
  console.error('usage: run.mjs WEB_DIR NATIVE_BUILD_DIR [--runs 5] [--out docs/web/bench.md]');
  process.exit(2);
}
const tool = (name) => path.resolve(nativeDir, 'apps', name);
const draco3d = path.join(here, '../node_modules/draco3d');
const RATE = 1250000;     // 10 Mbit/s, in bytes per second
const PLAY_SECONDS = 5;   // of play measured per player page
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ltmc-web-bench-'));
process.on('exit', () => fs.rmSync(work, { recursive: true, force: true }));  // also after a failure
const log = (line) => console.error(`[bench] ${line}`);
const ratio = (a, b) => `${fmt(a / b, 2)}×`;
const loadBefore = run('uptime', []).trim();

// ---- inputs: the sequences, LTMC at the encoder's defaults, Draco frame by frame ----
const dataDir = run(path.join(repo, '../shared/data/unpack'), ['crane', 'elephant-gallop']).trim();
const craneDir = path.join(dataDir, 'crane');
const files = { '/bench.html': path.join(here, 'page.html'), '/bench/draco_frame.js': path.join(here, 'draco_frame.js') };  // URL path -> file, for the server
for (const name of ['draco_decoder_nodejs.js', 'draco_decoder.wasm']) files[`/draco3d/${name}`] = path.join(draco3d, name);
const ltmc = {};
for (const name of ['crane', 'elephant-gallop']) {
  const file = path.join(work, `${name}.ltmc`);
  log(`ltmc-enc ${name}`);
  run(tool('ltmc-enc'), [path.join(dataDir, name), '-o', file, '-y']);
  ltmc[name] = { file, url: `/f/${name}.ltmc`, bytes: fs.statSync(file).size };
  files[ltmc[name].url] = file;
}
const craneObjs = fs.readdirSync(craneDir).filter((f) => f.endsWith('.obj'))
  .sort((a, b) => a.localeCompare(b, 'en', { numeric: true }));
// Each qp's frames go to the page as one file and a list of sizes; the page cuts it into frames.
const draco = [];
for (const qp of [7, 10]) {
  log(`draco_encoder -qp ${qp} -cl 7 on ${craneObjs.length} frames`);
  const drc = path.join(work, 'frame.drc');
  const frames = craneObjs.map((obj) => {
    run('draco_encoder', ['-i', path.join(craneDir, obj), '-o', drc, '-qp', String(qp), '-cl', '7']);
    return fs.readFileSync(drc);
  });
  const url = `/f/crane-qp${qp}.bin`;
  files[url] = path.join(work, `crane-qp${qp}.bin`);
  fs.writeFileSync(files[url], Buffer.concat(frames));
  draco.push({ name: `qp${qp}`, url, sizes: frames.map((f) => f.length) });
}

// ---- 2. native, before the browser, so that the two never share the cores ----
log(`ltmc-play --loops 5, ${runs} runs; ltmc-bench`);
const nativePlay = stat(Array.from({ length: runs }, () => {
  const played = spawnSync(tool('ltmc-play'), [ltmc.crane.file, '--loops', '5'], { encoding: 'utf8' });
  const rate = `${played.stdout}${played.stderr}`.match(/([\d.]+) frames per second/);  // it reports on stderr
  if (played.status !== 0 || !rate) throw new Error(`ltmc-play failed: ${played.stderr}`);
  return Number(rate[1]);
}));
const benchJson = path.join(work, 'bench.json');
run(tool('ltmc-bench'), [craneDir, '--clusters', '32', '--labels', 'gop', '--draco-qp', '7,10', '--runs', String(runs),
                         '--json', benchJson], { MALLOC_TRIM_THRESHOLD_: '1073741824', MALLOC_MMAP_THRESHOLD_: '268435456' });
const methods = JSON.parse(fs.readFileSync(benchJson, 'utf8')).methods;
const nativeFps = { ltmc: Object.entries(methods).find(([key]) => key.startsWith('ltmc'))[1].decode_fps,
                    qp7: methods['draco-qp7'].decode_fps, qp10: methods['draco-qp10'].decode_fps };

// ---- 3. download size ----
const gzipBytes = (file) => execFileSync('gzip', ['-9', '-n', '-c', file], { maxBuffer: 1 << 26 }).length;
const sizeOf = (dir, names) => ({ names, bytes: names.reduce((n, f) => n + fs.statSync(path.join(dir, f)).size, 0),
                                  gzip: names.reduce((n, f) => n + gzipBytes(path.join(dir, f)), 0) });
const sizes = { ltmc: sizeOf(webDir, ['ltmc_wasm.wasm', 'ltmc_wasm.js', 'ltmc.js']),
                draco: sizeOf(draco3d, ['draco_decoder.wasm', 'draco_decoder_nodejs.js']) };

// ---- the browser ----
const server = await startServer(path.resolve(webDir), files);
const { browser, close } = await launchBrowser();
const chromium = await browser.version();
async function openPage(pathAndQuery) {
  const page = await browser.newPage();
  page.on('pageerror', (error) => log(`page error: ${error.message}`));
  await page.setViewport({ width: 960, height: 640 });
  await page.goto(`${server.url}${pathAndQuery}`);
  return page;
}
async function openPlayer(query) {
  const page = await openPage(`/index.html?${query}`);
  await page.waitForFunction(() => window.ltmcPlayer && (window.ltmcPlayer.state.framesShown > 0 || window.ltmcPlayer.state.error),
                             { timeout: 120000 });
  const error = await page.evaluate(() => window.ltmcPlayer.state.error);
  if (error) throw new Error(`player: ${error.message}`);
  return page;
}
let decode, firstFrame = [], player = [];
try {
  // ---- 1. decoding in one page ----
  log(`decoding in Chromium, ${runs} runs of each decoder`);
  const page = await openPage('/bench.html');
  await page.addScriptTag({ url: '/draco3d/draco_decoder_nodejs.js' });  // a classic script: DracoDecoderModule
  await page.addScriptTag({ url: '/bench/draco_frame.js' });  // dracoFrameReader
  decode = await page.evaluate(async ({ runs, url, draco }) => {
    const { LtmcDecoder } = await import('/ltmc.js');
    // Wrapped: the module is promise-like (as DRACOLoader notes).
    const { module: d3 } = await new Promise((resolve) =>
      DracoDecoderModule({ locateFile: (name) => `/draco3d/${name}`, onModuleLoaded: (m) => resolve({ module: m }) }));
    const file = await (await fetch(url)).arrayBuffer();
    const openStart = performance.now();  // opening decodes the first key frame, here in cold code
    const decoder = await LtmcDecoder.fromArrayBuffer(file);
    const coldOpenMs = performance.now() - openStart;
    const { vertexCount, frameCount, faceCount } = decoder.getInfo();
    const xyz = new Float32Array(3 * vertexCount);
    const sets = {};
    for (const { name, url: binUrl, sizes } of draco) {
      const all = await (await fetch(binUrl)).arrayBuffer();
      let offset = 0;
      sets[name] = sizes.map((size) => new Int8Array(all, (offset += size) - size, size));
    }
    const dracoFrame = dracoFrameReader(d3);
    const passes = { ltmc: async () => {
      await decoder.seek(0);
      for (let f = 0; f < frameCount; ++f) if (!(await decoder.nextFrame(xyz))) throw new Error(`LTMC ended at ${f}`);
    } };
    for (const name of Object.keys(sets)) passes[name] = async () => sets[name].forEach(dracoFrame);
    const timed = async (pass) => { const start = performance.now(); await pass(); return performance.now() - start; };
    for (const pass of Object.values(passes)) await pass();  // the warm-up
    // Untimed: LTMC's time per frame, and a check that both decoders give the same frames
    // (vertex and face counts; bounding boxes of the first, middle and last within 1 % of the diagonal).
    const box = (p) => [0, 1, 2].flatMap((k) => {
      let low = Infinity, high = -Infinity;
      for (let i = k; i < p.length; i += 3) low = Math.min(low, p[i]), (high = Math.max(high, p[i]));
      return [low, high];
    });
    const check = { frames: frameCount, vertices: vertexCount, faces: faceCount, boxDifference: 0, bad: null,
                    frameMs: [], coldOpenMs };
    await decoder.seek(0);
    for (let f = 0; f < frameCount; ++f) {
      const start = performance.now();
      await decoder.nextFrame(xyz);
      check.frameMs.push(performance.now() - start);
      if (f !== 0 && f !== frameCount >> 1 && f !== frameCount - 1) continue;
      const mine = box(xyz), diagonal = Math.hypot(mine[1] - mine[0], mine[3] - mine[2], mine[5] - mine[4]);
      for (const name of Object.keys(sets)) {
        if (sets[name].length !== frameCount) check.bad = `${name} has ${sets[name].length} frames`;
        const { positions, index } = dracoFrame(sets[name][f]);
        if (positions.length !== 3 * vertexCount || index.length !== 3 * faceCount) check.bad = `${name}: other counts`;
        const theirs = box(positions);
        for (let k = 0; k < 6; ++k) check.boxDifference = Math.max(check.boxDifference, Math.abs(mine[k] - theirs[k]) / diagonal);
      }
    }
    await new Promise((done) => setTimeout(done, 1000));  // lets background TurboFan compiles finish
    // Interleaved, so that a change in the machine's load touches every decoder alike.
    const ms = Object.fromEntries(Object.keys(passes).map((name) => [name, []]));
    for (let r = 0; r < runs; ++r) for (const [name, pass] of Object.entries(passes)) ms[name].push(await timed(pass));
    decoder.close();
    return { ms, check };
  }, { runs, url: ltmc.crane.url, draco });
  await page.close();
  if (decode.check.bad || decode.check.boxDifference > 0.01)
    throw new Error(`the decoders disagree on crane: ${decode.check.bad ?? `boxes ${decode.check.boxDifference}`}`);

  // ---- 4. time to the first frame at 10 Mbit/s ----
  log(`first frame at ${RATE} bytes/s, ${runs} page loads`);
  for (let r = 0; r < runs; ++r) {
    const slow = await openPlayer(`src=${encodeURIComponent(`${ltmc.crane.url}?rate=${RATE}`)}`);
    firstFrame.push(await slow.evaluate(() => window.ltmcPlayer.state));
    await slow.close();
  }

  // ---- 5. the player's frame rate: as fast as it goes, and at the file's rate ----
  for (const name of Object.keys(ltmc))
    for (const max of [true, false]) {
      log(`player, ${name}${max ? ', fps=max' : ''}: ${runs} × ${PLAY_SECONDS} s`);
      const samples = [];
      for (let r = 0; r < runs; ++r) {
        const p = await openPlayer(`src=${encodeURIComponent(ltmc[name].url)}${max ? '&fps=max' : ''}`);
        samples.push(await p.evaluate(async (seconds, max) => {
          const s = window.ltmcPlayer.state, sleep = (ms) => new Promise((done) => setTimeout(done, ms));
          const t0 = performance.now(), frames0 = s.framesShown, from = s.decodeMs.length;
          await sleep(seconds * 1000);
          const median = (xs) => xs.sort((a, b) => a - b)[xs.length >> 1];
          const result = { fps: (s.framesShown - frames0) * 1000 / (performance.now() - t0), fileFps: s.info.fps,
                           decodeMs: median(s.decodeMs.slice(from)), drawMs: median((s.drawMs ?? []).slice(from)),
                           vertices: s.info.vertexCount, faces: s.info.faceCount, error: s.error };
          if (!max) return result;
          // Paused, the page still draws every animation frame: what drawing alone allows.
          window.ltmcPlayer.pause();
          const t1 = performance.now(), ticks1 = s.ticks;
          await sleep(2000);
          return { ...result, drawOnly: (s.ticks - ticks1) * 1000 / (performance.now() - t1) };
        }, PLAY_SECONDS, max));
        if (samples.at(-1).error) throw new Error(`player: ${samples.at(-1).error.message}`);
        await p.close();
      }
      const of = (key) => stat(samples.map((s) => s[key]));
      player.push({ name, max, ...samples[0], fps: of('fps'), decodeMs: of('decodeMs'), drawMs: of('drawMs'), drawOnly: of('drawOnly') });
    }
} finally {
  await Promise.all([close(), server.close()]);
}

// ---- the tables ----
const c = decode.check;
const fps = Object.fromEntries(Object.entries(decode.ms).map(([name, ms]) => [name, stat(ms.map((t) => 1000 * c.frames / t))]));
const bpvf = (bytes) => fmt(8 * bytes / (c.vertices * c.frames), 2);
const dracoBytes = Object.fromEntries(draco.map((d) => [d.name, d.sizes.reduce((a, b) => a + b, 0)]));
const ff = { ms: stat(firstFrame.map((s) => s.firstFrameTime)), nav: stat(firstFrame.map((s) => s.startTime + s.firstFrameTime)),
             bytes: stat(firstFrame.map((s) => s.firstFrameBytes)) };
const buildInfo = fs.existsSync(path.join(webDir, 'BUILD-INFO.txt'))
  ? fs.readFileSync(path.join(webDir, 'BUILD-INFO.txt'), 'utf8').split('\n')[0] : 'no BUILD-INFO.txt';
let commit = 'unknown';
try { commit = run('git', ['-C', repo, 'rev-parse', '--short', 'HEAD']).trim(); } catch { /* not a checkout */ }
const row = (name) => {
  const [max, file] = [true, false].map((m) => player.find((p) => p.name === name && p.max === m));
  return `| ${name} | ${max.vertices} / ${max.faces} | ${fmt(max.decodeMs.median, 1)} / ${fmt(max.drawMs.median, 1)} | ` +
         `${fmtStat(max.fps)} | ${fmtStat(max.drawOnly)} | ${fmtStat(file.fps)} | ${file.fps.median >= 0.97 * file.fileFps ? 'yes' : 'no'} |`;
};
const markdown = `# The web decoder and player against Draco

${new Date().toISOString()}, commit ${commit}, web build: ${buildInfo}. ${os.cpus().length} × ${os.cpus()[0].model},
${chromium} (headless, SwiftShader WebGL, 960 × 640 viewport). Medians of ${runs} runs, range in brackets.
Load before: \`${loadBefore}\`; after: \`${run('uptime', []).trim()}\`.
Command: \`node apps/web/bench/run.mjs ${args.join(' ')}\`

## Decoding crane (${c.frames} frames, ${c.vertices} vertices, ${c.faces} faces), frames per second

| | LTMC (defaults) | Draco qp 7 | Draco qp 10 | LTMC ÷ qp 7 | LTMC ÷ qp 10 | target |
|---|---|---|---|---|---|---|
| WebAssembly, one Chromium page | ${fmtStat(fps.ltmc, 0)} | ${fmtStat(fps.qp7, 0)} | ${fmtStat(fps.qp10, 0)} | ${ratio(fps.ltmc.median, fps.qp7.median)} | ${ratio(fps.ltmc.median, fps.qp10.median)} | ≥ 2× |
| native, ltmc-bench (heap trimming off) | ${fmt(nativeFps.ltmc, 0)} | ${fmt(nativeFps.qp7, 0)} | ${fmt(nativeFps.qp10, 0)} | ${ratio(nativeFps.ltmc, nativeFps.qp7)} | ${ratio(nativeFps.ltmc, nativeFps.qp10)} | |
| native, ltmc-play --loops 5 | ${fmtStat(nativePlay, 0)} | | | | | |
| coded bytes (bpvf) | ${ltmc.crane.bytes} (${bpvf(ltmc.crane.bytes)}) | ${dracoBytes.qp7} (${bpvf(dracoBytes.qp7)}) | ${dracoBytes.qp10} (${bpvf(dracoBytes.qp10)}) | | | |

In the page, after the warm-up, LTMC's first frame (the key frame) took ${fmt(c.frameMs[0], 1)} ms and the others
${fmt(stat(c.frameMs.slice(1)).median, 2)} ms each (median; performance.now() is coarsened to 0.1 ms). Opening the
file, which decodes the key frame, took ${fmt(c.coldOpenMs, 0)} ms in the fresh page, before the code had warmed up.
Draco is draco3d ${JSON.parse(fs.readFileSync(path.join(draco3d, 'package.json'), 'utf8')).version}, each frame read out as
DRACOLoader does (positions and indices); LTMC's faces are fixed and read once.

## Download size, bytes

| decoder | files | as served | gzip -9 |
|---|---|---|---|
| LTMC | ${sizes.ltmc.names.join(' + ')} | ${sizes.ltmc.bytes} | ${sizes.ltmc.gzip} |
| Draco (draco3d) | ${sizes.draco.names.join(' + ')} | ${sizes.draco.bytes} | ${sizes.draco.gzip} |
| LTMC ÷ Draco | | ${ratio(sizes.ltmc.bytes, sizes.draco.bytes)} | ${ratio(sizes.ltmc.gzip, sizes.draco.gzip)} (target ≤ 1.5×) |

## First frame, crane (${ltmc.crane.bytes} bytes) served at 10 Mbit/s (${RATE} bytes/s), ${runs} page loads

| after load() | after navigation start | bytes in at the first frame | share of the file |
|---|---|---|---|
| ${fmtStat(ff.ms, 0)} ms | ${fmtStat(ff.nav, 0)} ms | ${fmtStat(ff.bytes, 0)} | ${fmt(100 * ff.bytes.median / ltmc.crane.bytes, 1)} % |

The whole file takes ${fmt(1000 * ltmc.crane.bytes / RATE, 0)} ms at this rate. The decoder is handed whatever has arrived when
it asks for more, so the bytes in are what had arrived by the first frame, which may be more than it needed.

## The player over ${PLAY_SECONDS} s of play after the first frame, frames per second

| sequence | vertices / faces | ms per frame: decode / normals | ?fps=max | drawing alone (paused) | at the file's rate | keeps up with its ${player[0].fileFps} fps |
|---|---|---|---|---|---|---|
${Object.keys(ltmc).map(row).join('\n')}

The player draws on animation frames, so ?fps=max cannot pass their rate (at most 60 here). Paused, it still draws every
animation frame: that column is what WebGL on SwiftShader (software, on these cores) allows with no decoding at all.

A production-size sequence (169 k vertices) against draco3d, and the player playing it: [bench-large.md](bench-large.md)
(\`apps/web/bench/sequence.mjs\`).
`;
console.log(markdown);
fs.mkdirSync(path.dirname(outFile), { recursive: true });
fs.writeFileSync(outFile, markdown);
log(`written to ${outFile}`);
