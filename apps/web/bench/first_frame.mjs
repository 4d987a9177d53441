// The first frame after load() in a fresh page (issue 21): crane served at 10 Mbit/s to the player
// page, RUNS page loads per build, interleaved between the builds so that a change in the
// machine's load touches them alike. Prints, per build, the median time to the first frame and the
// median of each step the loader records (LTMCSequence.timings: the worker started, the
// response's headers, the WebAssembly instantiated, the header and first key frame decoded, the
// first frame handed over), all in ms after load().
// --preload MS: the page opens without a file and the player's load() comes MS ms later, as in an
// app that calls LTMCLoader.preload() before it knows which file to load (the player preloads at
// its start); by default the file is in the page's address and load() comes as the page starts.
// Usage:
//   node apps/web/bench/first_frame.mjs NATIVE_BUILD_DIR LABEL=WEB_DIR [LABEL=WEB_DIR ...] [--runs N]
//        [--rate BYTES_PER_S] [--preload MS]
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
const runs = option('--runs', 9), rate = option('--rate', 1250000), preloadMs = option('--preload', null);
const nativeDir = args[0];
const sites = args.slice(1).filter((a) => a.includes('=')).map((a) => ({ label: a.split('=')[0], dir: path.resolve(a.split('=')[1]) }));
if (!nativeDir || !sites.length) {
  console.error('usage: first_frame.mjs NATIVE_BUILD_DIR LABEL=WEB_DIR [LABEL=WEB_DIR ...] [--runs N] [--rate BYTES_PER_S] [--preload MS]');
  process.exit(2);
}
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ltmc-first-frame-'));
const data = execFileSync(path.join(repo, '../shared/data/unpack'), ['crane'], { encoding: 'utf8' }).trim();
const crane = path.join(work, 'crane.ltmc');
execFileSync(path.join(nativeDir, 'apps/ltmc-enc'), [path.join(data, 'crane'), '-o', crane, '-y'], { stdio: 'ignore' });
const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b), m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};
const results = sites.map(() => []);
const { browser, close } = await launchBrowser();
const servers = [];
try {
  for (const site of sites) servers.push(await startServer(site.dir, { '/f/crane.ltmc': crane }));
  for (let r = 0; r < runs; ++r)
    for (const [i, server] of servers.entries()) {
      const page = await browser.newPage();
      await page.setViewport({ width: 960, height: 640 });
      const url = `/f/crane.ltmc?rate=${rate}`;
      if (preloadMs === null) {
        await page.goto(`${server.url}/index.html?src=${encodeURIComponent(url)}`);
      } else {
        await page.goto(`${server.url}/index.html`);
        await page.waitForFunction(() => window.ltmcPlayer !== undefined);
        await new Promise((done) => setTimeout(done, preloadMs));
        await page.evaluate((u) => window.ltmcPlayer.load(u), url);
      }
      await page.waitForFunction(() => window.ltmcPlayer?.state && (window.ltmcPlayer.state.firstFrameTime !== null || window.ltmcPlayer.state.error),
                                 { timeout: 120000 });
      results[i].push(await page.evaluate(() => {
        const s = window.ltmcPlayer.state;
        return { ms: s.firstFrameTime, bytes: s.firstFrameBytes, steps: s.firstFrameTimings, error: s.error };
      }));
      await page.close();
    }
} finally {
  await close();
  for (const server of servers) await server.close();
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(`${runs} page loads per build at ${rate} bytes/s${preloadMs === null ? '' : `, load() ${preloadMs} ms after the page`}; ` +
            `${os.cpus().length} × ${os.cpus()[0].model}; ${execFileSync('uptime', { encoding: 'utf8' }).trim()}`);
for (const [i, site] of sites.entries()) {
  const ok = results[i].filter((r) => !r.error);
  const steps = {};
  for (const key of Object.keys(ok[0]?.steps ?? {})) steps[key] = Math.round(median(ok.map((r) => r.steps[key])));
  console.log(JSON.stringify({ site: site.label, firstFrameMs: Math.round(median(ok.map((r) => r.ms))),
                               all: ok.map((r) => Math.round(r.ms)), bytes: median(ok.map((r) => r.bytes)), steps,
                               errors: results[i].length - ok.length, error: results[i].find((r) => r.error)?.error }));
}
