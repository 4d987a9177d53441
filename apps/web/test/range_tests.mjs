// Seeking by range requests (issue 21), in the player's page with LTMCLoader: crane joined to
// itself 20 times (ltmc-cat: 3 500 frames, a key frame every 175), served throttled; right after
// onLoad, seek(3400). With range support the loader fetches the seek index and the GOP of frame
// 3 400 and stops the stream; with the server's range support off (?ranges=0) it reads the
// stream to its end. Both must give ltmc-dec --stream's frame 3 400, and playback goes on from it.
// Also used by bench/seek.mjs for the figures (time and bytes, medians of several runs).
import { spawn } from 'node:child_process';
import { execFileSync } from 'node:child_process';
import path from 'node:path';

export const SEEK_FRAME = 3400;

// crane.ltmc joined 20 times; returns its path.
export function joinCrane(nativeDir, crane, work) {
  const out = path.join(work, 'crane-x20.ltmc');
  execFileSync(path.resolve(nativeDir, 'apps/ltmc-cat'), [...Array(20).fill(crane), '-o', out, '-y'], { stdio: 'ignore' });
  return out;
}

// Frames of ltmc-dec --stream, read from its output as it goes (the whole is 420 MB): a Map from
// frame to positions, or one frame's positions when `frames` is a number.
export function nativeFrame(dec, file, frames, vertexCount) {
  const wanted = [].concat(frames).sort((a, b) => a - b), frameBytes = 12 * vertexCount;
  const last = (wanted.at(-1) + 1) * frameBytes;
  return new Promise((resolve, reject) => {
    const child = spawn(dec, ['--stream', file], { stdio: ['ignore', 'pipe', 'inherit'] });
    const kept = new Map(wanted.map((f) => [f, []]));
    let offset = 0, done = false;
    child.stdout.on('data', (data) => {
      if (done) return;
      for (const [f, parts] of kept) {
        const from = Math.max(f * frameBytes - offset, 0), to = Math.min((f + 1) * frameBytes - offset, data.length);
        if (to > from) parts.push(data.subarray(from, to));
      }
      offset += data.length;
      if (offset < last) return;
      done = true;
      child.kill();
      const out = new Map([...kept].map(([f, parts]) => {
        const bytes = Buffer.concat(parts);
        return [f, new Float32Array(bytes.buffer, bytes.byteOffset, vertexCount * 3)];
      }));
      resolve(typeof frames === 'number' ? out.get(frames) : out);
    });
    child.on('exit', () => done || reject(new Error(`ltmc-dec ended before frame ${last / frameBytes - 1}`)));
  });
}

// In a page beside ltmc_three.js: load, seek, read the frame; then play on for a moment.
// `more`: [[seek to, play to], ...] after that, whose frames are returned in `more` by number.
// `immediate`: seek(frame) at once after load(), before onLoad, as an app opening a file at a
// frame does (onLoad then comes with that frame).
export async function seekInPage(page, url, frame, more = [], immediate = false) {
  return page.evaluate(async (url, frame, more_, immediate) => {
    const { LTMCLoader } = await import('./ltmc_three.js');
    const loader = new LTMCLoader();
    const start = performance.now();
    let loaded, sequence, firstShown;
    if (immediate) {
      const onLoad = new Promise((resolve, reject) => {
        sequence = loader.load(url, (s) => ((loaded = performance.now()), (firstShown = s.currentFrame), resolve()), undefined, reject);
      });
      await Promise.all([sequence.seek(frame), onLoad]);
    } else {
      sequence = await loader.loadAsync(url);
      loaded = performance.now();
      firstShown = sequence.currentFrame;
      await sequence.seek(frame);
    }
    const sought = performance.now();
    if (window.__seekDone) await window.__seekDone();  // the test counts the bytes up to here
    const positions = Array.from(sequence.geometry.getAttribute('position').array);
    const faces = Array.from(sequence.geometry.getIndex().array);
    sequence.play();
    for (let i = 0; i < 10; ++i) {
      await new Promise((done) => setTimeout(done, 50));
      sequence.update(1 / sequence.fps);
    }
    const after = sequence.currentFrame;
    // Then: back to an earlier GOP, and across a GOP boundary from the frame before a key frame.
    const more = {};
    for (const [target, playTo] of more_ ?? []) {
      await sequence.seek(target);
      more[target] = Array.from(sequence.geometry.getAttribute('position').array);
      while (sequence.currentFrame < playTo) {  // every frame shown on the way (update may skip one)
        await new Promise((done) => setTimeout(done, 20));
        const before = sequence.currentFrame;
        sequence.update(1 / sequence.fps);
        if (sequence.currentFrame !== before) more[sequence.currentFrame] = Array.from(sequence.geometry.getAttribute('position').array);
      }
    }
    sequence.dispose();
    loader.dispose();
    return { loadMs: loaded - start, seekMs: sought - start, positions, faces, after, frameCount: sequence.frameCount, more,
             firstShown };
  }, url, frame, more, immediate);
}

export function compareFrame(got, ref) {
  let largest = 0, edges = 0, count = 0;
  for (let i = 0; i < ref.length; i += 3)
    largest = Math.max(largest, Math.hypot(got.positions[i] - ref[i], got.positions[i + 1] - ref[i + 1], got.positions[i + 2] - ref[i + 2]));
  for (let t = 0; t < got.faces.length; t += 3)
    for (let k = 0; k < 3; ++k) {
      const a = 3 * got.faces[t + k], b = 3 * got.faces[t + (k + 1) % 3];
      edges += Math.hypot(ref[a] - ref[b], ref[a + 1] - ref[b + 1], ref[a + 2] - ref[b + 2]);
      count++;
    }
  return { relative: largest / (edges / count), sameLength: got.positions.length === ref.length };
}

export async function runRangeTests({ browser, server, serve, check, nativeDir, crane, work, rate }) {
  const started = Date.now();
  const joined = joinCrane(nativeDir, crane, work);
  const urlPath = serve('crane-x20.ltmc', joined);
  const size = (await import('node:fs')).statSync(joined).size;
  // After the seek: back to frame 1 000 (GOP 5), then from 3 323 across the key frame at 3 325.
  const MORE = [[1000, 1000], [3323, 3326]];
  const refs = await nativeFrame(path.resolve(nativeDir, 'apps/ltmc-dec'), joined, [SEEK_FRAME, 1000, 3323, 3324, 3325, 3326, 3327], 10002);
  const ref = refs.get(SEEK_FRAME);
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(`${server.url}/index.html`);
  await page.waitForFunction(() => window.ltmcPlayer !== undefined);
  const results = {};
  let atSeek = [];
  await page.exposeFunction('__seekDone', () => (atSeek = [...server.requests]));
  for (const [mode, query, immediate] of [['with range requests', `rate=${rate}`, false],
                                          ['without (the server answers none)', `rate=${rate}&ranges=0`, false],
                                          ['with range requests, seek(3400) at once after load()', `rate=${rate}`, true]]) {
    const before = server.requests.length;
    const got = await seekInPage(page, `${urlPath}?${query}`, SEEK_FRAME, immediate ? [] : MORE, immediate);
    await new Promise((done) => setTimeout(done, 300));  // the cancelled stream's last pieces
    const requests = atSeek.slice(before).filter((r) => r.path === urlPath);  // those up to the seek's end
    const bytes = requests.reduce((n, r) => n + r.bytes, 0);
    const rangeBytes = requests.filter((r) => r.headers.range).reduce((n, r) => n + r.bytes, 0);
    const cmp = compareFrame(got, ref);
    results[mode] = { ...got, bytes, rangeBytes, streamBytes: bytes - rangeBytes, requests: requests.length };
    check(cmp.sameLength && cmp.relative <= 1e-5 && got.after > SEEK_FRAME && got.frameCount === 3500,
          `3 500 frames ${mode}: seek(${SEEK_FRAME}) right after onLoad gives ltmc-dec's frame, and playback goes on`,
          `${cmp.relative.toExponential(2)} of the mean edge; at ${got.seekMs.toFixed(0)} ms (onLoad at ${got.loadMs.toFixed(0)}), ` +
          `then frame ${got.after}; ` +
          `${requests.length} requests, ${bytes} of ${size} bytes sent`);
    if (immediate) {
      check(got.firstShown === SEEK_FRAME && results[mode].rangeBytes < 0.25 * size && results[mode].streamBytes < size,
            `3 500 frames ${mode}: onLoad comes with frame ${SEEK_FRAME}; the stream stops`,
            `onLoad with frame ${got.firstShown}; ${results[mode].rangeBytes} bytes by range requests after ` +
            `${results[mode].streamBytes} streamed`);
      continue;
    }
    const shown = Object.keys(got.more).map(Number).filter((f) => refs.has(f));
    const others = shown.map((f) => ({ f, ...compareFrame({ positions: got.more[f], faces: got.faces }, refs.get(f)) }));
    check(others.every((o) => o.sameLength && o.relative <= 1e-5) && shown.includes(1000) && shown.includes(3323) &&
          shown.filter((f) => f > 3323).length >= 2 && Object.keys(got.more).every((f) => refs.has(Number(f))),
          `3 500 frames ${mode}: then seek(1000) back, and seek(3323) playing on across the key frame at 3325, give ltmc-dec's frames`,
          others.map((o) => `${o.f}: ${o.sameLength ? o.relative.toExponential(1) : 'missing'}`).join(', '));
  }
  const withRanges = results['with range requests'], without = results['without (the server answers none)'];
  // Without: the stream, and the one range request that got the whole file (200) and was cancelled.
  // The stream had brought some of the file by onLoad (the browser reads ahead); range requests
  // then bring the seek index, the GOP, and the key frames back to the latest with a vertex map.
  // (Times are reported, not asserted: bench/seek.mjs measures them.)
  check(withRanges.rangeBytes < 0.25 * size && withRanges.streamBytes < size && without.bytes >= size,
        'with range requests the stream stops and the seek index and the GOP come instead of the file; ' +
        'without them the whole file comes',
        `${withRanges.rangeBytes} bytes by ${withRanges.requests - 1} range requests after ${withRanges.streamBytes} streamed, ` +
        `frame ${SEEK_FRAME} at ${withRanges.seekMs.toFixed(0)} ms; without: ${without.bytes} bytes at ${without.seekMs.toFixed(0)} ms`);
  check(errors.length === 0, 'range seeking: no uncaught error in the page', errors.join('; '));
  await page.close();
  console.log(`range tests: ${((Date.now() - started) / 1000).toFixed(1)} s`);
}
