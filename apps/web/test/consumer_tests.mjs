// The npm package as a user meets it: a three.js app outside the repository (test/consumer, copied
// to a temporary folder) installs the packed ltmc-VERSION.tgz beside three, Vite and TypeScript
// from npm; its types.ts type-checks (tsc); `vite build` builds it without a warning, its entry
// (main.js) starting the decoding worker before it imports the app and three.js (app.js); and it
// runs twice: built by Vite, and unbundled with an import map. In each:
//  - the worker ltmc/preload started is the loader's, and it started before three.js had run;
//  - nothing logs a warning from three.js (THREE.Clock's deprecation, say: the app uses THREE.Timer);
//  - LTMCLoader loads crane; seeks to frames 0, 100 and 174 each match ltmc-dec --stream within
//    1e-5 of the mean edge length, with normals as three.js's computeVertexNormals gives them;
//  - it plays for a second, and the picture is not blank;
//  - a damaged file calls onError with an LtmcError after the frames before the damage, the page
//    keeps answering, and no worker is left running.
// Called by browser_tests.mjs, which owns the browser, the files and the reference decodes.
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer } from './static_server.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const TOLERANCE = 1e-5;  // of the mean edge length

// Eq. 12's L̄: the mean length of the faces' edges over all frames of `frames` (float32 x y z).
function meanEdgeLength(frames, faces, vertexCount) {
  let sum = 0, count = 0;
  for (let base = 0; base < frames.length; base += 3 * vertexCount)
    for (let t = 0; t < faces.length; t += 3)
      for (let k = 0; k < 3; ++k) {
        const a = base + 3 * faces[t + k], b = base + 3 * faces[t + (k + 1) % 3];
        sum += Math.hypot(frames[a] - frames[b], frames[a + 1] - frames[b + 1], frames[a + 2] - frames[b + 2]);
        count++;
      }
  return sum / count;
}

// Sets up the app: copies it, installs from npm, builds it with Vite. Returns its folder.
export function buildConsumerApp(webDir) {
  const tgz = fs.readdirSync(webDir).find((f) => /^ltmc-\d+\.\d+\.\d+.*\.tgz$/.test(f));
  if (!tgz) throw new Error(`no ltmc-VERSION.tgz in ${webDir} (apps/web/build.sh writes it)`);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'ltmc-consumer-'));
  for (const f of fs.readdirSync(path.join(here, 'consumer'))) fs.copyFileSync(path.join(here, 'consumer', f), path.join(dir, f));
  const npm = (...a) => execFileSync('npm', [...a, '--no-audit', '--no-fund', '--loglevel=error'],
                                     { cwd: dir, stdio: ['ignore', 'ignore', 'inherit'] });
  npm('ci');
  npm('install', '--no-save', path.resolve(webDir, tgz));
  // Warnings and errors only: the output must be empty (a preload <script> that Vite merges into
  // the main bundle warns "Mixed async and defer script modules").
  const vite = spawnSync(path.join(dir, 'node_modules/.bin/vite'), ['build', '--logLevel', 'warn'], { cwd: dir, encoding: 'utf8' });
  if (vite.status !== 0) throw new Error(`vite build failed: ${vite.stderr}`);
  return { dir, tgz, viteOutput: `${vite.stdout}${vite.stderr}`.trim() };
}

export async function runConsumerTests({ webDir, browser, check, files, crane, damaged, screenshotPrefix }) {
  const started = Date.now();
  const { dir, tgz, viteOutput } = buildConsumerApp(webDir);
  console.log(`consumer app: ${tgz} installed with three and Vite from npm, built in ${((Date.now() - started) / 1000).toFixed(1)} s`);
  const assets = fs.readdirSync(path.join(dir, 'dist/assets'));
  const entry = /src="\/assets\/([^"]+\.js)"/.exec(fs.readFileSync(path.join(dir, 'dist/index.html'), 'utf8'))?.[1];
  const kb = (name) => (fs.statSync(path.join(dir, 'dist/assets', name)).size / 1024).toFixed(1);
  check(viteOutput === '' && entry && assets.some((a) => a.startsWith('app-')),
        'vite build: no warning; the entry (the worker\'s preload) and the app with three.js are chunks of their own',
        viteOutput ? viteOutput.split('\n').slice(0, 2).join(' | ')
          : `entry ${entry} ${entry && kb(entry)} KB, ${assets.filter((a) => a.endsWith('.js')).map((a) => `${a} ${kb(a)} KB`).join(', ')}`);
  // The package's types: an app using its API (types.ts) type-checks under tsc --strict against
  // @types/three, the .d.ts files included (skipLibCheck off).
  let tsc = '';
  try {
    execFileSync(path.join(dir, 'node_modules/.bin/tsc'), ['-p', 'tsconfig.json'], { cwd: dir, encoding: 'utf8', stdio: 'pipe' });
  } catch (error) {
    tsc = `${error.stdout ?? ''}${error.stderr ?? ''}`.trim() || error.message;
  }
  check(tsc === '', 'the package\'s TypeScript declarations type-check an app that uses them (tsc --strict, @types/three)',
        tsc.split('\n').slice(0, 3).join(' | '));
  const craneRef = crane ? new Float32Array(new Uint8Array(crane.reference).buffer.slice(0)) : null;
  let meanEdge = null;
  try {
    for (const [mode, root, pagePath] of [['bundled by Vite', path.join(dir, 'dist'), '/index.html'],
                                          ['unbundled, import map', dir, '/unbundled.html']]) {
      const server = await startServer(root, files);
      const page = await browser.newPage();
      const errors = [];
      page.on('pageerror', (error) => errors.push(error.message));
      page.on('error', (error) => errors.push(`crash: ${error.message}`));
      const threeWarnings = [];
      page.on('console', (message) => /^THREE\./.test(message.text()) && threeWarnings.push(message.text()));
      try {
        await page.setViewport({ width: 640, height: 480 });
        // Counts the workers the page makes: the one ltmc/preload starts must be the loader's.
        await page.evaluateOnNewDocument(() => {
          const BrowserWorker = window.Worker;
          window.workersMade = 0;
          window.Worker = class extends BrowserWorker {
            constructor(...args) {
              super(...args);
              window.workersMade++;
            }
          };
        });
        await page.goto(`${server.url}${pagePath}`);
        await page.waitForFunction(() => window.app !== undefined, { timeout: 30000 });
        if (crane) {
          const info = await page.evaluate((url) => window.app.load(url), crane.url);
          check(info.isMesh && info.indexed && info.frameCount === 175 && info.currentFrame === 0 &&
                info.material === 'MeshStandardMaterial',
                `${mode}: LTMCLoader loads crane; onLoad comes with frame 0 in an indexed mesh`,
                `${info.frameCount} frames at ${info.fps} fps, ${info.vertexCount} vertices, onLoad after ` +
                `${info.firstFrameMs.toFixed(0)} ms and ${info.bytesReceived} of ${info.byteLength} bytes`);
          const workersMade = await page.evaluate(() => window.workersMade);
          const order = await page.evaluate(() => ({ preloadedAt: window.preloadedAt, appStartedAt: window.appStartedAt }));
          check(workersMade === 1 && order.preloadedAt < order.appStartedAt,
                `${mode}: LTMCLoader decodes with the worker that ltmc/preload started, before three.js had run`,
                `${workersMade} workers made; the worker started at ${order.preloadedAt?.toFixed(1)} ms, ` +
                `three.js and the app had run at ${order.appStartedAt?.toFixed(1)} ms`);
          const vertexCount = info.vertexCount;
          meanEdge ??= meanEdgeLength(craneRef, info.faces, vertexCount);
          for (const frame of [0, 100, 174]) {
            const got = await page.evaluate((f) => window.app.seek(f), frame);
            const ref = craneRef.subarray(frame * 3 * vertexCount, (frame + 1) * 3 * vertexCount);
            let largest = 0;
            for (let i = 0; i < ref.length; i += 3)
              largest = Math.max(largest, Math.hypot(got.positions[i] - ref[i], got.positions[i + 1] - ref[i + 1],
                                                     got.positions[i + 2] - ref[i + 2]));
            check(got.currentFrame === frame && got.positions.length === ref.length && largest / meanEdge <= TOLERANCE &&
                  got.largestNormalDegrees < 0.01,
                  `${mode}: seek(${frame}) puts ltmc-dec's frame ${frame} into the geometry, with three.js's normals`,
                  `largest vertex difference ${(largest / meanEdge).toExponential(2)} of the mean edge, ` +
                  `normals within ${got.largestNormalDegrees.toExponential(2)}°`);
          }
          // Playing is the frames it moves on by at the file's 30 fps (update() skips to the frame due when
          // the render loop falls behind): SwiftShader on a busy 2-core machine draws crane only 4-7 times
          // a second, so the frames drawn say more about the machine than about playing.
          const played = await page.evaluate(() => window.app.play(1));
          const advanced = (played.to - played.from + info.frameCount) % info.frameCount;
          check(played.framesShown >= 3 && advanced >= 10,
                `${mode}: crane plays for a second`,
                `${played.framesShown} frames shown, frame ${played.from} to ${played.to} (${advanced} on, 30 due)`);
          const picture = await page.evaluate(() => window.app.picture());
          check(picture.variance > 100 && picture.coverage > 0.03 && picture.coverage < 0.8,
                `${mode}: the picture is not blank and shows the mesh`,
                `luminance variance ${picture.variance.toFixed(0)}, mesh on ${(100 * picture.coverage).toFixed(1)} % of the pixels`);
          if (screenshotPrefix) {
            const file = `${screenshotPrefix}-${mode.split(/[ ,]/)[0]}.png`;
            await page.screenshot({ path: file });
            console.log(`screenshot: ${file}`);
          }
          const left = await page.evaluate(() => window.app.disposeAll());
          check(left === 0, `${mode}: no worker runs after dispose()`, `${left} in the loader`);
        }
        for (const d of damaged) {
          const got = await page.evaluate((url) => window.app.loadDamaged(url), d.url);
          check(got.isLtmcError && got.sameClass && got.status < 0 && got.loaded &&
                got.framesDecoded === d.nativeFrames && got.framesReceived === d.nativeFrames,
                `${mode}, ${d.name}: onError gets an LtmcError after the ${d.nativeFrames} frames before the damage`,
                `${got.name} status ${got.status} after ${got.framesDecoded} decoded, ${got.framesReceived} handed over: ${got.message}`);
          await new Promise((done) => setTimeout(done, 200));
          const workers = { listed: page.workers().length, loader: await page.evaluate(() => window.app.workerCount) };
          check(workers.listed === 0 && workers.loader === 0 && (await page.evaluate(() => 6 * 7)) === 42,
                `${mode}, ${d.name}: the page keeps answering and no worker is left running`,
                `${workers.listed} workers listed, ${workers.loader} in the loader`);
          await page.evaluate(() => window.app.disposeAll());
        }
        check(errors.length === 0, `${mode}: no uncaught error in the page`, errors.join('; '));
        check(threeWarnings.length === 0, `${mode}: three.js logs no warning (the render loop's THREE.Timer)`,
              threeWarnings.join('; '));
      } finally {
        await page.close();
        await server.close();
      }
    }
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
  console.log(`consumer app tests: ${((Date.now() - started) / 1000).toFixed(1)} s`);
}
