// The player's main thread, before and after LTMCLoader (issue 21): per frame shown, the time LTMC's
// JavaScript takes on the main thread; the Long Tasks (> 50 ms) while playing after the first frame;
// and the first frame after load() on crane at 10 Mbit/s in a fresh page. Medians of RUNS page loads.
// Usage:
//   node apps/web/bench/main_thread.mjs NATIVE_BUILD_DIR LABEL=WEB_DIR [LABEL=WEB_DIR ...] [--runs N] [--seconds S]
// Each WEB_DIR is a build of the player (apps/web/build.sh). The old player (decoding on the main
// thread) is rebuilt beside the new one by copying a build and replacing its index.html, player.js
// and ltmc.js with those of an older commit (git show COMMIT:apps/web/src/FILE).
// Its main-thread time per frame is decodeMs + drawMs (decode, then positions and normals); the
// new player's is drawMs (the sequence's update, which copies a decoded frame into the geometry).
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser } from '../test/browser.mjs';
import { startServer } from '../test/static_server.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const args = process.argv.slice(2);
const option = (name, fallback) => (args.includes(name) ? Number(args[args.indexOf(name) + 1]) : fallback);
const runs = option('--runs', 5), seconds = option('--seconds', 5);
const nativeDir = args[0];
const sites = args.slice(1).filter((a) => a.includes('=')).map((a) => ({ label: a.split('=')[0], dir: path.resolve(a.split('=')[1]) }));
if (!nativeDir || !sites.length) {
  console.error('usage: main_thread.mjs NATIVE_BUILD_DIR LABEL=WEB_DIR [LABEL=WEB_DIR ...] [--runs N] [--seconds S]');
  process.exit(2);
}
const RATE = 1250000;  // 10 Mbit/s in bytes per second
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ltmc-main-thread-'));
const files = {};
for (const name of ['crane', 'elephant-gallop']) {
  const data = execFileSync(path.join(repo, '../shared/data/unpack'), [name], { encoding: 'utf8' }).trim();
  const file = path.join(work, `${name}.ltmc`);
  execFileSync(path.join(nativeDir, 'apps/ltmc-enc'), [path.join(data, name), '-o', file, '-y'], { stdio: 'ignore' });
  files[`/f/${name}.ltmc`] = file;
}
const median = (xs) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
const results = [];
const { browser, close } = await launchBrowser();
const servers = [];
try {
  for (const site of sites) servers.push(await startServer(site.dir, files));
  const open = async (server, query) => {
    const page = await browser.newPage();
    await page.evaluateOnNewDocument(() => {
      window.__longTasks = [];
      new PerformanceObserver((list) => window.__longTasks.push(...list.getEntries().map((e) => ({ start: e.startTime, ms: e.duration }))))
        .observe({ type: 'longtask', buffered: true });
    });
    await page.setViewport({ width: 960, height: 640 });
    await page.goto(`${server.url}/index.html?${query}`);
    await page.waitForFunction(() => window.ltmcPlayer?.state && (window.ltmcPlayer.state.framesShown > 0 || window.ltmcPlayer.state.error),
                               { timeout: 120000 });
    return page;
  };
  // Runs interleaved between the builds, so that a change in the machine's load touches both alike.
  // The first frame at 10 Mbit/s, each in a fresh page.
  const first = sites.map(() => []);
  for (let r = 0; r < runs; ++r)
    for (const [i, server] of servers.entries()) {
      const page = await open(server, `src=${encodeURIComponent(`/f/crane.ltmc?rate=${RATE}`)}`);
      first[i].push(await page.evaluate(() => ({ ms: window.ltmcPlayer.state.firstFrameTime, bytes: window.ltmcPlayer.state.firstFrameBytes })));
      await page.close();
    }
  for (const [i, site] of sites.entries())
    results.push({ site: site.label, what: 'crane first frame at 10 Mbit/s', firstMs: median(first[i].map((f) => f.ms)),
                   firstMsAll: first[i].map((f) => Math.round(f.ms)), bytes: median(first[i].map((f) => f.bytes)) });
  for (const name of ['crane', 'elephant-gallop']) {
    const perRun = sites.map(() => []);
    for (let r = 0; r < runs; ++r)
      for (const [i, server] of servers.entries()) {
        const page = await open(server, `src=${encodeURIComponent(`/f/${name}.ltmc`)}`);
        perRun[i].push(await page.evaluate(async (seconds) => {
          const s = window.ltmcPlayer.state;
          const from = s.drawMs.length, t0 = performance.now(), shown0 = s.framesShown;
          await new Promise((done) => setTimeout(done, seconds * 1000));
          const draw = s.drawMs.slice(from), decode = s.decodeMs.slice(from);
          // The old player decodes on the main thread: its time per frame is decode + draw.
          const mainThreadDecode = !s.normalsMs;
          const perFrame = draw.map((d, k) => d + (mainThreadDecode ? decode[k] ?? 0 : 0));
          const tasks = window.__longTasks.filter((t) => t.start >= t0);
          return { perFrame, fps: (s.framesShown - shown0) * 1000 / (performance.now() - t0), longest: Math.max(0, ...tasks.map((t) => t.ms)),
                   over50: tasks.length, workerDecode: mainThreadDecode ? null : decode, error: s.error };
        }, seconds));
        await page.close();
      }
    for (const [i, site] of sites.entries()) {
      const runsOf = perRun[i];
      results.push({ site: site.label, what: name, mainMsMedian: median(runsOf.map((r) => median(r.perFrame))),
                     mainMsMean: median(runsOf.map((r) => mean(r.perFrame))), frames: runsOf.reduce((n, r) => n + r.perFrame.length, 0),
                     mainMsMax: Math.max(...runsOf.flatMap((r) => r.perFrame)),  // LTMC's longest main-thread step
                     fps: median(runsOf.map((r) => r.fps)), longestTaskMs: median(runsOf.map((r) => r.longest)),
                     longestTaskMax: Math.max(...runsOf.map((r) => r.longest)), longTasks: runsOf.map((r) => r.over50),
                     workerDecodeMs: runsOf[0].workerDecode ? median(runsOf.map((r) => median(r.workerDecode))) : null,
                     errors: runsOf.map((r) => r.error).filter(Boolean).length });
    }
  }
} finally {
  await close();
  for (const server of servers) await server.close();
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(`${runs} runs, ${seconds} s of play each; ${os.cpus().length} × ${os.cpus()[0].model}; ${execFileSync('uptime', { encoding: 'utf8' }).trim()}`);
for (const r of results) console.log(JSON.stringify(r));
