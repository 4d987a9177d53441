// One sequence's figures in Chromium: its decode in a Web Worker against draco3d's on the same
// frames, and the player playing it. For sequences larger than run.mjs's crane (the production-size
// ones of tests/bench/large_sequences.sh). Usage:
//   node apps/web/bench/sequence.mjs WEB_DIR FILE.ltmc FRAMES.pc2 --rest REST.obj [--name NAME]
//        [--made-by 'ENCODE COMMAND'] [--runs 5] [--qp 10] [--seconds 10] [--native BUILD_DIR]
//        [--screenshot FILE.png] [--out docs/web/bench-large.md]
// WEB_DIR is what apps/web/build.sh built. FILE.ltmc is the sequence coded by ltmc-enc; FRAMES.pc2
// and REST.obj (its faces) are what it was coded from, and draco_encoder (Debian's `draco`) codes
// each of those frames on its own at --qp with -cl 7, as run.mjs does crane's. --out (relative to
// the current folder) gets the tables as markdown, which are printed too; --made-by, the command
// that made FILE.ltmc, is recorded with them.
//
//  1. decoding, in one dedicated worker of one page (sequence_worker.js), with every input in memory
//     first: LTMC from open (a fresh decoder each run, so that each factors the key frame's system
//     again) through every frame, and draco3d on every frame, read out as three.js's DRACOLoader
//     does; in turns, --runs times, after an untimed run of each that warms the code up. Per frame
//     after the first GOP's first intermediate frame is each run's median over those frames (GOP
//     starts and their first intermediate frames left out), open to that frame is from the call
//     that opens the file; the tables give the median over runs (range in brackets).
//  2. the player (index.html?src=...), --runs page loads: when its first two frames are shown,
//     then over --seconds of play from its third frame the frames shown per second and the
//     worker's decode and normals per frame shown, as the player's state records them, and then,
//     paused, how often it can draw the picture at all. It draws with WebGL on SwiftShader, on the
//     same cores. --screenshot keeps a picture of the first load's last frame.
//  3. with --native BUILD_DIR (a Release build with frame_time_bench and ltmc-bench), before the
//     browser starts: `frame_time_bench timeline FILE --runs RUNS` and `ltmc-bench FRAMES --rest REST
//     --no-ltmc --draco-qp QP --runs RUNS` (Draco's library), with glibc's heap trimming held off as
//     tests/bench/scale.sh runs them, for the native figures beside the browser's.
// Nothing here takes tests/bench's lock: on a shared machine run it under
// `flock /tmp/ltmc-bench.lock node ...`, so that it does not overlap another benchmark.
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
const valued = ['--rest', '--name', '--made-by', '--runs', '--qp', '--seconds', '--native', '--screenshot', '--out'];
const option = (name) => (args.includes(name) ? args[args.indexOf(name) + 1] : null);
const positional = args.filter((a, i) => !a.startsWith('--') && !(i > 0 && valued.includes(args[i - 1])));
const [webDir, ltmcFile, pc2File] = positional;
const restFile = option('--rest');
const runs = Number(option('--runs') ?? 5), qp = Number(option('--qp') ?? 10), seconds = Number(option('--seconds') ?? 10);
const name = option('--name') ?? path.basename(path.dirname(path.resolve(pc2File ?? '.')));
const outFile = path.resolve(option('--out') ?? path.join(repo, 'docs/web/bench-large.md'));
const screenshot = option('--screenshot'), nativeDir = option('--native'), madeBy = option('--made-by');
if (!webDir || !ltmcFile || !pc2File || !restFile || !(runs >= 1) || !(seconds > 0) || !(qp >= 1)) {
  console.error('usage: sequence.mjs WEB_DIR FILE.ltmc FRAMES.pc2 --rest REST.obj [--name NAME] [--made-by CMD] [--runs 5] ' +
                '[--qp 10] [--seconds 10] [--native BUILD_DIR] [--screenshot FILE.png] [--out docs/web/bench-large.md]');
  process.exit(2);
}
const draco3d = path.join(here, '../node_modules/draco3d');
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ltmc-web-sequence-'));
process.on('exit', () => fs.rmSync(work, { recursive: true, force: true }));  // also after a failure
const log = (line) => console.error(`[sequence] ${line}`);
const loadBefore = run('uptime', []).trim();

// ---- the original frames (PC2) and faces (the rest OBJ's, polygons as fans) ----
const pc2 = fs.readFileSync(pc2File);
if (pc2.toString('latin1', 0, 11) !== 'POINTCACHE2') throw new Error(`${pc2File} is not a PC2 file`);
const vertexCount = pc2.readInt32LE(16), frameCount = pc2.readInt32LE(28);
if (pc2.length !== 32 + 12 * vertexCount * frameCount) throw new Error(`${pc2File}: ${pc2.length} bytes, not 32 + 12·V·F`);
const frameOf = (f) => new Float32Array(pc2.buffer.slice(pc2.byteOffset + 32 + 12 * vertexCount * f,
                                                         pc2.byteOffset + 32 + 12 * vertexCount * (f + 1)));
const faceLines = [];
let restVertices = 0;
for (const line of fs.readFileSync(restFile, 'utf8').split('\n')) {
  if (line.startsWith('v ')) restVertices++;
  if (!line.startsWith('f ')) continue;
  const corners = line.trim().split(/\s+/).slice(1).map((c) => c.split('/')[0]);
  for (let k = 2; k < corners.length; ++k) faceLines.push(`f ${corners[0]} ${corners[k - 1]} ${corners[k]}`);
}
if (restVertices !== vertexCount) throw new Error(`${restFile} has ${restVertices} vertices, ${pc2File} ${vertexCount}`);
const faces = faceLines.join('\n') + '\n';

// ---- Draco: each frame coded on its own, from an OBJ of the original positions and the faces ----
log(`draco_encoder -qp ${qp} -cl 7 on ${frameCount} frames of ${vertexCount} vertices`);
const obj = path.join(work, 'frame.obj'), drc = path.join(work, 'frame.drc');
const dracoFrames = [];
for (let f = 0; f < frameCount; ++f) {
  const p = frameOf(f), lines = new Array(vertexCount);
  for (let v = 0; v < vertexCount; ++v) lines[v] = `v ${p[3 * v]} ${p[3 * v + 1]} ${p[3 * v + 2]}`;
  fs.writeFileSync(obj, lines.join('\n') + '\n' + faces);
  run('draco_encoder', ['-i', obj, '-o', drc, '-qp', String(qp), '-cl', '7']);
  dracoFrames.push(fs.readFileSync(drc));
}
const dracoBin = path.join(work, 'draco.bin');
fs.writeFileSync(dracoBin, Buffer.concat(dracoFrames));
const dracoSizes = dracoFrames.map((f) => f.length);
const ltmcBytes = fs.statSync(ltmcFile).size, dracoBytes = dracoSizes.reduce((a, b) => a + b, 0);
// The boxes of the first, middle and last original frames, which both decoders' must match.
const checkFrames = [0, frameCount >> 1, frameCount - 1];
const box = (p) => [0, 1, 2].flatMap((k) => {
  let low = Infinity, high = -Infinity;
  for (let i = k; i < p.length; i += 3) low = Math.min(low, p[i]), (high = Math.max(high, p[i]));
  return [low, high];
});
const originalBoxes = Object.fromEntries(checkFrames.map((f) => [f, box(frameOf(f))]));

// ---- native, before the browser, so that the two never share the cores ----
let native = null;
if (nativeDir) {
  const heap = { MALLOC_TRIM_THRESHOLD_: '1073741824', MALLOC_MMAP_THRESHOLD_: '268435456' };
  log(`native: frame_time_bench timeline, ltmc-bench --no-ltmc --draco-qp ${qp}, ${runs} runs`);
  const line = run(path.resolve(nativeDir, 'apps/frame_time_bench'), ['timeline', ltmcFile, '--runs', String(runs)], heap);
  const timeline = /open to frame 1 ([\d.]+) ms, frames 2\.\. ([\d.]+) ms each/.exec(line);
  if (!timeline) throw new Error(`frame_time_bench said: ${line}`);
  const json = path.join(work, 'bench.json');
  run(path.resolve(nativeDir, 'apps/ltmc-bench'), [pc2File, '--rest', restFile, '--no-ltmc', '--draco-qp', String(qp),
                                                   '--runs', String(runs), '--json', json], heap);
  const dracoFps = JSON.parse(fs.readFileSync(json, 'utf8')).methods[`draco-qp${qp}`].decode_fps;
  native = { firstIntermediateMs: Number(timeline[1]), frameMs: Number(timeline[2]), dracoMs: 1000 / dracoFps };
}

// ---- the browser ----
const files = { '/bench.html': path.join(here, 'page.html'), '/bench/sequence_worker.js': path.join(here, 'sequence_worker.js'),
  '/bench/draco_frame.js': path.join(here, 'draco_frame.js'),
                '/f/sequence.ltmc': path.resolve(ltmcFile), '/f/draco.bin': dracoBin };
for (const f of ['draco_decoder_nodejs.js', 'draco_decoder.wasm']) files[`/draco3d/${f}`] = path.join(draco3d, f);
const server = await startServer(path.resolve(webDir), files);
const { browser, close } = await launchBrowser();
const chromium = await browser.version();
let decode, player = [];
try {
  log(`decoding in a worker, ${runs} runs of each decoder`);
  const page = await browser.newPage();
  page.on('pageerror', (error) => log(`page error: ${error.message}`));
  await page.goto(`${server.url}/bench.html`);
  decode = await page.evaluate(async ({ sizes, runs, checkFrames }) => {
    const [ltmc, draco] = await Promise.all(['/f/sequence.ltmc', '/f/draco.bin'].map(async (u) => (await fetch(u)).arrayBuffer()));
    const worker = new Worker('/bench/sequence_worker.js');
    const result = await new Promise((resolve) => {
      worker.onmessage = ({ data }) => resolve(data);
      worker.onerror = (event) => resolve({ error: event.message });
      worker.postMessage({ ltmc, draco, sizes, runs, checkFrames }, [draco]);
    });
    worker.terminate();
    return result;
  }, { sizes: dracoSizes, runs, checkFrames });
  await page.close();
  if (decode.error) throw new Error(`the decoding worker: ${decode.error}`);

  for (let r = 0; r < runs; ++r) {
    log(`player, load ${r + 1} of ${runs}: ${seconds} s of play`);
    const p = await browser.newPage();
    p.on('pageerror', (error) => log(`player page error: ${error.message}`));
    await p.setViewport({ width: 960, height: 640 });
    await p.goto(`${server.url}/index.html?src=${encodeURIComponent('/f/sequence.ltmc')}`);
    await p.evaluate(() => {  // when each frame is first shown, from the first (ms since navigation)
      window.benchShown = {};
      const watch = () => {
        const s = window.ltmcPlayer?.sequence;
        if (!s || window.ltmcPlayer.state.framesShown === 0) return setTimeout(watch, 1);
        window.benchShown[0] = window.ltmcPlayer.state.startTime + window.ltmcPlayer.state.firstFrameTime;
        s.addEventListener('frame', ({ frame }) => (window.benchShown[frame] ??= performance.now()));
      };
      watch();
    });
    await p.waitForFunction(() => window.ltmcPlayer?.state.error || Object.keys(window.benchShown).some((f) => f >= 2), { timeout: 300000 });
    const sample = await p.evaluate(async (seconds) => {
      const s = window.ltmcPlayer.state, sleep = (ms) => new Promise((done) => setTimeout(done, ms));
      if (s.error) return { error: s.error };
      const t0 = performance.now(), shown0 = s.framesShown, from = s.decodeMs.length;
      await sleep(seconds * 1000);
      const median = (xs) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
      const result = { fps: (s.framesShown - shown0) * 1000 / (performance.now() - t0), decodeMs: median(s.decodeMs.slice(from)),
                       normalsMs: median(s.normalsMs.slice(from)), drawMs: median(s.drawMs.slice(from)),
                       firstFrameMs: window.benchShown[0], secondFrameMs: Math.min(...Object.entries(window.benchShown).filter(([f]) => f > 0).map(([, t]) => t)), error: s.error };
      // Paused, with the picture drawn again on every animation frame: what drawing alone allows.
      window.ltmcPlayer.pause();
      let drawing = true;
      const redraw = () => drawing && (window.ltmcPlayer.setView(...Object.values(window.ltmcPlayer.getView())), requestAnimationFrame(redraw));
      redraw();
      await sleep(500);
      const t1 = performance.now(), ticks1 = s.ticks;
      await sleep(3000);
      drawing = false;
      return { ...result, drawOnly: (s.ticks - ticks1) * 1000 / (performance.now() - t1) };
    }, seconds);
    if (sample.error) throw new Error(`player: ${sample.error.message}`);
    if (r === 0 && screenshot) await p.screenshot({ path: path.resolve(screenshot) });
    player.push(sample);
    await p.close();
  }
} finally {
  await Promise.all([close(), server.close()]);
}

// ---- checks and tables ----
const { info } = decode;
if (info.vertexCount !== vertexCount || info.frameCount !== frameCount)
  throw new Error(`${ltmcFile} has ${info.vertexCount} vertices and ${info.frameCount} frames, ${pc2File} ${vertexCount} and ${frameCount}`);
const diagonal = (b) => Math.hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]);
let boxDifference = 0;
for (const f of checkFrames)
  for (const decoded of [decode.boxes.ltmc[f], decode.boxes.draco[f]])
    for (let k = 0; k < 6; ++k)
      boxDifference = Math.max(boxDifference, Math.abs(decoded[k] - originalBoxes[f][k]) / diagonal(originalBoxes[f]));
if (boxDifference > 0.01) throw new Error(`a decoder's frames are not the original's: boxes differ by ${boxDifference} of the diagonal`);
const gop = info.gopLength || frameCount;
const steady = (frameMs) => stat(frameMs.filter((_, f) => f % gop > 1)).median;  // past each GOP's first intermediate frame
const ltmcFrame = stat(decode.ltmc.map((r) => steady(r.frameMs)));
const dracoFrame = stat(decode.draco.map((ms) => stat(ms).median));
const ratioPerRun = stat(decode.ltmc.map((r, i) => stat(decode.draco[i]).median / steady(r.frameMs)));
const open = stat(decode.ltmc.map((r) => r.openMs));
const firstIntermediate = stat(decode.ltmc.map((r) => r.firstIntermediateMs));
const frame1 = stat(decode.ltmc.map((r) => r.frameMs[1]));
const inDracoFrames = stat(decode.ltmc.map((r, i) => r.firstIntermediateMs / stat(decode.draco[i]).median));
const of = (key) => stat(player.map((s) => s[key]));
let commit = 'unknown';
try { commit = run('git', ['-C', repo, 'rev-parse', '--short', 'HEAD']).trim(); } catch { /* not a checkout */ }
const buildInfo = fs.existsSync(path.join(webDir, 'BUILD-INFO.txt'))
  ? fs.readFileSync(path.join(webDir, 'BUILD-INFO.txt'), 'utf8').split('\n')[0] : 'no BUILD-INFO.txt';
const MiB = (bytes) => fmt(bytes / 1048576, 0);
const markdown = `# A production-size sequence in the browser against Draco

*Written by \`node apps/web/bench/sequence.mjs\` (the command below) at the commit and date below, which it
records; it needs the web build (\`bash apps/web/build.sh OUTDIR\`), Chromium and \`draco_encoder\`.
Both decoders run in one Web Worker of one Chromium page, in turns, on the same frames: the ratios are what to compare.*

${new Date().toISOString()}, commit ${commit}, web build: ${buildInfo}. ${os.cpus().length} × ${os.cpus()[0].model},
${chromium} (headless, SwiftShader WebGL, 960 × 640 viewport). Medians of ${runs} runs, range in brackets.
Load before: \`${loadBefore}\`; after: \`${run('uptime', []).trim()}\`.
Command: \`node apps/web/bench/sequence.mjs ${args.map((a) => (/[\s']/.test(a) ? `'${a}'` : a)).join(' ')}\`${madeBy ? `
The .ltmc file: \`${madeBy}\` (${ltmcBytes} bytes).` : ''}

## Decoding ${name} (${frameCount} frames, ${vertexCount} vertices, ${info.faceCount} faces, GOP ${gop}) in a worker, ms

| | LTMC (${fmt(8 * ltmcBytes / (vertexCount * frameCount), 3)} bpvf) | draco3d qp ${qp} (${fmt(8 * dracoBytes / (vertexCount * frameCount), 2)} bpvf) | LTMC ÷ Draco, speed |
|---|---|---|---|
| per frame after the GOP's first intermediate frame | ${fmtStat(ltmcFrame, 1)} | ${fmtStat(dracoFrame, 1)} | ${fmt(ratioPerRun.median, 2)}× (${fmt(ratioPerRun.min, 2)}–${fmt(ratioPerRun.max, 2)}) |
| open (the header and the key frame) | ${fmtStat(open, 0)} | | |
| the first intermediate frame | ${fmtStat(frame1, 0)} | | |
| open to the first intermediate frame | ${fmtStat(firstIntermediate, 0)} | | ${fmt(inDracoFrames.median, 1)} of Draco's frame times |
| coded bytes | ${ltmcBytes} | ${dracoBytes} | |
${native ? `| native, per frame after the GOP's first intermediate frame (frame_time_bench; ltmc-bench's Draco) | ${fmt(native.frameMs, 1)} | ${fmt(native.dracoMs, 1)} | ${fmt(native.dracoMs / native.frameMs, 2)}× |
| native, open to the first intermediate frame | ${fmt(native.firstIntermediateMs, 0)} | | ${fmt(native.firstIntermediateMs / native.dracoMs, 1)} of Draco's frame times |
` : ''}
LTMC's per-frame time is each run's median over frames 2–${frameCount - 1} of the GOP, from a fresh decoder's open; it
includes the copy out of the module's heap (\`nextFrame\`), no normals. Draco's is each run's median over all
${frameCount} frames, each decoded and read out (positions and indices) as DRACOLoader's worker does; it is draco3d
${JSON.parse(fs.readFileSync(path.join(draco3d, 'package.json'), 'utf8')).version}, coded by \`draco_encoder -qp ${qp} -cl 7\` from the original frames
(${decode.counts.dracoPoints} points, ${decode.counts.dracoFaces} faces). The ratio is Draco's time over LTMC's within each run.${native ? `
The native rows are medians of ${runs} decodes from open (frame_time_bench) and Draco's library decoding the same frames
coded at qp ${qp} -cl 7 (ltmc-bench), with glibc's heap trimming held off for both, run before the browser started.` : ''}
In the fresh worker, before the code had warmed up, open took ${fmt(decode.cold.openMs, 0)} ms and the first intermediate frame came
${fmt(decode.cold.firstIntermediateMs, 0)} ms after open. The module's heap ended at ${MiB(decode.heap.ltmc)} MiB (its limit is 2 GiB),
draco3d's at ${MiB(decode.heap.draco)} MiB. The frames' bounding boxes (first, middle and last) match the original's within
${fmt(100 * boxDifference, 2)} % of the diagonal for both.

## The player playing it, ${runs} page loads (${seconds} s of play from its third frame)

| | |
|---|---|
| the first frame (the key frame) shown, after navigation | ${fmtStat(of('firstFrameMs'), 0)} ms |
| the next frame shown (the first intermediate frame, or a later one if the player skipped it), after the first | ${fmtStat(stat(player.map((s) => s.secondFrameMs - s.firstFrameMs)), 0)} ms |
| frames shown per second, from the third frame on | ${fmtStat(of('fps'), 2)} |
| drawing alone (paused, the picture drawn again on every animation frame), per second | ${fmtStat(of('drawOnly'), 2)} |
| the worker's decode / normals, ms per frame shown | ${fmt(of('decodeMs').median, 1)} / ${fmt(of('normalsMs').median, 1)} |
| the main thread's update (the frame copied into the geometry), ms per frame shown | ${fmt(of('drawMs').median, 1)} |

The file's rate is ${info.fps} fps. The player draws with WebGL on SwiftShader (software, on the same cores as the worker); the
drawing-alone row is what that allows with no decoding at all. The worker decodes up to 4 frames ahead of the one shown, and
its times per frame are those of the latest frame it had sent when each was shown. The first intermediate frame waits for
the key frame's system to be factored in a fresh page, before the code has warmed up: compare the decoding table's
open to the first intermediate frame, and the same in the fresh worker.
`;
console.log(markdown);
fs.mkdirSync(path.dirname(outFile), { recursive: true });
fs.writeFileSync(outFile, markdown);
log(`written to ${outFile}`);
