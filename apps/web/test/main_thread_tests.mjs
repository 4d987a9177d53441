// The main thread while elephant-gallop (42 321 vertices) plays (issue 21). LTMCLoader decodes and
// computes normals in its worker; the main thread only copies each frame into the geometry. On a
// page that runs nothing but LTMC (main_thread.html: no drawing, so that three.js's rendering,
// which is not LTMC's, does not count), the Long Tasks API must see no task over 50 ms from the
// first frame on, over PLAY_SECONDS of play at the file's rate. So that the test cannot pass by
// showing nothing, at least half the frames due must be shown (the worker's decode keeps up with
// 30 fps on an idle machine; a loaded one slows it). The longest task, LTMC's longest update()
// and the frames shown per second are printed as the figures.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const PLAY_SECONDS = 4;
const here = path.dirname(fileURLToPath(import.meta.url));

export async function runMainThreadTests({ browser, server, serve, check, sequences }) {
  const pageUrl = `${server.url}${serve('main_thread.html', path.join(here, 'main_thread.html'))}`;
  for (const { name, file } of sequences) {
    const page = await browser.newPage();
    await page.goto(pageUrl);
    await page.waitForFunction(() => window.ready === true);
    const got = await page.evaluate((url, seconds) => window.playFor(url, seconds), serve(path.basename(file), file), PLAY_SECONDS);
    await page.close();
    const due = Math.floor(got.seconds * got.fps);
    const longest = Math.max(0, ...got.longTasks.map((t) => t.ms));
    check(!got.error && got.framesShown >= due / 2,
          `${name} (${got.vertexCount} vertices) plays from LTMCLoader's worker`,
          `${got.framesShown} frames shown in ${got.seconds.toFixed(1)} s (${(got.framesShown / got.seconds).toFixed(1)} per s), ` +
          `${due} due at ${got.fps} fps${got.error ? `; ${got.error}` : ''}`);
    check(got.longTasks.length === 0,
          `${name}: no main-thread task over 50 ms after the first frame (Long Tasks API)`,
          `${got.longTasks.length} long task(s), the longest ${longest.toFixed(0)} ms; LTMC's longest update() ${got.longestUpdateMs.toFixed(2)} ms`);
  }
}
