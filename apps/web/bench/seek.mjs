// Issue 21's seek figure: crane joined to itself 20 times (ltmc-cat, 3 500 frames) served at
// 10 Mbit/s; in a fresh page, LTMCLoader.load then seek(3400). The time from load() until
// frame 3 400 is in the geometry, and the bytes the server sent, with range requests and with the
// server's range support off. Medians of RUNS runs (interleaved), each checked against ltmc-dec.
// Usage: node apps/web/bench/seek.mjs WEB_DIR NATIVE_BUILD_DIR [--runs N] [--rate BYTES_PER_SECOND]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser } from '../test/browser.mjs';
import { SEEK_FRAME, compareFrame, joinCrane, nativeFrame, seekInPage } from '../test/range_tests.mjs';
import { startServer } from '../test/static_server.mjs';

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const args = process.argv.slice(2);
const option = (name, fallback) => (args.includes(name) ? Number(args[args.indexOf(name) + 1]) : fallback);
const [webDir, nativeDir] = args.filter((a, i) => !a.startsWith('--') && !(i > 0 && args[i - 1].startsWith('--')));
const runs = option('--runs', 5), rate = option('--rate', 1250000);
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ltmc-seek-bench-'));
const data = execFileSync(path.join(repo, '../shared/data/unpack'), ['crane'], { encoding: 'utf8' }).trim();
const crane = path.join(work, 'crane.ltmc');
execFileSync(path.join(nativeDir, 'apps/ltmc-enc'), [path.join(data, 'crane'), '-o', crane, '-y'], { stdio: 'ignore' });
const joined = joinCrane(nativeDir, crane, work);
const size = fs.statSync(joined).size;
const ref = await nativeFrame(path.join(nativeDir, 'apps/ltmc-dec'), joined, SEEK_FRAME, 10002);
const server = await startServer(path.resolve(webDir), { '/f/crane-x20.ltmc': joined });
const { browser, close } = await launchBrowser();
// 'at once': seek(3400) right after load(), before onLoad (an app opening the file at a frame);
// the others seek right after onLoad.
const modes = { ranges: [`rate=${rate}`, false], 'no ranges': [`rate=${rate}&ranges=0`, false],
                'ranges, at once': [`rate=${rate}`, true], 'no ranges, at once': [`rate=${rate}&ranges=0`, true] };
const samples = Object.fromEntries(Object.keys(modes).map((m) => [m, []]));
try {
  for (let r = 0; r < runs; ++r)
    for (const [mode, [query, immediate]] of Object.entries(modes)) {
      const page = await browser.newPage();
      await page.goto(`${server.url}/index.html`);  // its import map gives ltmc_three.js its three
      await page.waitForFunction(() => window.ltmcPlayer !== undefined);
      const before = server.requests.length;
      const got = await seekInPage(page, `/f/crane-x20.ltmc?${query}`, SEEK_FRAME, [], immediate);
      await new Promise((done) => setTimeout(done, 500));  // the cancelled stream's last pieces
      const sent = server.requests.slice(before).filter((q) => q.path === '/f/crane-x20.ltmc');
      const cmp = compareFrame(got, ref);
      if (!cmp.sameLength || cmp.relative > 1e-5) throw new Error(`${mode}: frame ${SEEK_FRAME} differs (${cmp.relative})`);
      samples[mode].push({ ms: got.seekMs, firstMs: got.loadMs, bytes: sent.reduce((n, q) => n + q.bytes, 0),
                           rangeBytes: sent.filter((q) => q.headers.range).reduce((n, q) => n + q.bytes, 0), requests: sent.length });
      await page.close();
    }
} finally {
  await close();
  await server.close();
  fs.rmSync(work, { recursive: true, force: true });
}
const median = (xs) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
console.log(`crane x20: ${size} bytes, 3500 frames; ${rate} bytes/s; ${runs} runs; ${os.cpus().length} x ${os.cpus()[0].model}; ` +
            execFileSync('uptime', { encoding: 'utf8' }).trim());
for (const [mode, s] of Object.entries(samples))
  console.log(`${mode}: frame ${SEEK_FRAME} after ${median(s.map((x) => x.ms)).toFixed(0)} ms (runs ${s.map((x) => x.ms.toFixed(0)).join(' ')}), ` +
              `first frame ${median(s.map((x) => x.firstMs)).toFixed(0)} ms, bytes sent ${median(s.map((x) => x.bytes))} ` +
              `(${(100 * median(s.map((x) => x.bytes)) / size).toFixed(1)} %; by range requests ${median(s.map((x) => x.rangeBytes))}), ` +
              `${median(s.map((x) => x.requests))} requests`);
