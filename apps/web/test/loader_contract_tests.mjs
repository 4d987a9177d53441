// LTMCLoader's promises and callbacks keep their word (ltmc_three.d.ts): each settles once, when what
// it says has happened, and none waits for ever. Run in a page of the player's (its import map gives
// 'three'), on the sample (40 frames), against ltmc-dec --stream's frames:
//  - seek(k) resolves with ltmc-dec's frame k in the geometry at that moment (within 1e-5 of the mean
//    edge length, and far from the frame that was there before), called in onLoad, before the first
//    frame (onLoad then comes with frame k), while playing (playing goes on from k), and twice in a
//    row (the first rejects with an AbortError, the second resolves with its frame);
//  - a seek before the header to a frame past the end rejects with a RangeError, and the load goes on;
//  - seek() after dispose() rejects; dispose() during a load gives onError an AbortError and ends the
//    loading manager's item; loader.dispose() rejects loadAsync before its first frame and a pending seek;
//  - a decoder path whose .wasm is missing rejects loadAsync with an Error that names the decoder,
//    not the file, and leaves no worker;
//  - an open-ended (live) file: a seek past its end rejects with a RangeError once the end has come,
//    and the sequence goes on (a seek then gives ltmc-dec's frame);
//  - damage after loadAsync has resolved is logged (console.error) unless the app listens to the
//    sequence's 'error' event;
//  - parse() resolves even when the app's onLoad throws (that error stays uncaught, the app's).
// Called by browser_tests.mjs with its page, which it leaves open.
const TOLERANCE = 1e-5;  // of the mean edge length

export async function runLoaderContractTests({ page, check, sample, live, damagedUrl, noWasmPath }) {
  const started = Date.now();
  const got = await page.evaluate(async ({ url, refUrl, live, damagedUrl, noWasmPath, tolerance }) => {
    const THREE = await import('three');
    const { LTMCLoader } = await import('./ltmc_three.js');
    const { LtmcError } = await import('./ltmc.js');
    const ref = new Float32Array(await (await fetch(refUrl)).arrayBuffer());
    const loader = new LTMCLoader();
    const first = await loader.loadAsync(url);
    const n = first.vertexCount, frameCount = first.frameCount, faces = first.geometry.getIndex().array;
    first.dispose();
    // Eq. 12's L̄ over all frames, the unit of the conformance tolerance.
    let edgeSum = 0, edges = 0;
    for (let base = 0; base < ref.length; base += 3 * n)
      for (let t = 0; t < faces.length; t += 3)
        for (let k = 0; k < 3; ++k) {
          const a = base + 3 * faces[t + k], b = base + 3 * faces[t + (k + 1) % 3];
          edgeSum += Math.hypot(ref[a] - ref[b], ref[a + 1] - ref[b + 1], ref[a + 2] - ref[b + 2]), edges++;
        }
    const meanEdge = edgeSum / edges;
    // The largest vertex distance, in mean edge lengths, between `positions` and ltmc-dec's frame f.
    const off = (positions, f) => {
      let largest = 0;
      for (let i = 0, r = 3 * n * f; i < 3 * n; i += 3, r += 3)
        largest = Math.max(largest, Math.hypot(positions[i] - ref[r], positions[i + 1] - ref[r + 1], positions[i + 2] - ref[r + 2]));
      return largest / meanEdge;
    };
    // What the geometry holds at the moment a seek's promise resolves (its then-callback).
    const snapshot = (s, wanted, before) => {
      const positions = s.geometry.getAttribute('position').array;
      return { wanted, currentFrame: s.currentFrame, off: off(positions, wanted), offBefore: off(positions, before) };
    };
    const outcome = (promise) => promise.then(() => 'resolved', (error) => `${error.name}: ${error.message}`);
    const sleep = (ms) => new Promise((done) => setTimeout(done, ms));
    // Waits while `condition` holds, 10 s at most (a broken contract fails the check, not the run).
    const waitWhile = async (condition) => {
      for (const end = Date.now() + 10000; condition() && Date.now() < end;) await sleep(5);
    };
    const results = { frameCount };

    // In onLoad: the frame handler that calls onLoad must not settle the seek just made.
    results.inOnLoad = await new Promise((done, fail) => loader.load(url, (s) => {
      s.seek(25).then((r) => (done(snapshot(r, 25, 0)), r.dispose()), fail);
    }, undefined, fail));

    // Before the first frame: onLoad comes with the seek's frame, and the seek resolves with it.
    {
      let atLoad = null;
      const s = loader.load(url, (r) => (atLoad = { currentFrame: r.currentFrame,
                                                    off: off(r.geometry.getAttribute('position').array, 12) }));
      results.beforeLoad = await s.seek(12).then((r) => snapshot(r, 12, 0));
      results.beforeLoad.atLoad = atLoad;
      s.dispose();
    }

    // Before the header, past the end: refused once the count is known; frame 0 still comes.
    {
      let loaded = null;
      const s = loader.load(url, (r) => (loaded = r.currentFrame));
      results.pastEnd = await outcome(s.seek(frameCount + 5));
      await waitWhile(() => loaded === null && !s.error);
      results.pastEnd = { outcome: results.pastEnd, loadedAt: loaded };
      s.dispose();
    }

    // While playing: the seek's frame at resolution, then playing goes on from there.
    {
      const s = await loader.loadAsync(url);
      s.play();
      const timer = setInterval(() => s.update(1 / 30), 5);  // as a render loop would, faster
      await waitWhile(() => s.currentFrame < 3 && !s.error);
      const from = s.currentFrame;
      results.whilePlaying = await s.seek(30).then((r) => snapshot(r, 30, from));
      const seekEnd = s.currentFrame;
      await waitWhile(() => s.currentFrame === 30 && !s.error);
      clearInterval(timer);
      results.whilePlaying.from = from;
      results.whilePlaying.then = s.currentFrame;
      results.whilePlaying.stillPlaying = s.playing && seekEnd === 30;
      s.dispose();
    }

    // Twice in a row: the first is superseded (AbortError), the second resolves with its frame.
    {
      const s = await loader.loadAsync(url);
      const shown = [];
      s.addEventListener('frame', ({ frame }) => shown.push(frame));
      const earlier = s.seek(5), later = s.seek(35);
      const earlierOutcome = earlier.then(() => 'resolved', (error) => ({ name: error.name, abort: error instanceof DOMException }));
      results.twice = await later.then((r) => snapshot(r, 35, 5));
      results.twice.earlier = await earlierOutcome;
      results.twice.shown = shown;  // frames put into the geometry meanwhile: the superseded 5 is not one
      s.dispose();
    }

    // After dispose(): rejects at once.
    {
      const s = await loader.loadAsync(url);
      s.dispose();
      results.afterDispose = await outcome(s.seek(3));
    }

    // dispose() during the load: onError gets an AbortError, onLoad never comes, the manager's item ends.
    {
      const manager = new THREE.LoadingManager();
      let managerDone = false;
      manager.onLoad = () => (managerDone = true);
      const own = new LTMCLoader(manager);
      let loadCalled = false;
      const error = await Promise.race([new Promise((done) => {
        const s = own.load(url, () => (loadCalled = true), undefined, done);
        s.dispose();
      }), sleep(5000).then(() => ({ name: 'no onError in 5 s' }))]);
      await sleep(50);
      results.disposeDuringLoad = { name: error.name, loadCalled, managerDone, workers: own.workerCount };
      own.dispose();
    }

    // loader.dispose(): loadAsync before its first frame rejects, and so does a pending seek.
    {
      const own = new LTMCLoader();
      const pending = outcome(own.loadAsync(url));
      own.dispose();
      const later = new LTMCLoader();
      const s = await later.loadAsync(url);
      const seek = outcome(s.seek(20));
      later.dispose();
      results.loaderDispose = { load: await Promise.race([pending, sleep(5000).then(() => 'no answer in 5 s')]),
                                seek: await Promise.race([seek, sleep(5000).then(() => 'no answer in 5 s')]) };
    }

    // The decoder's .wasm missing: an Error about the decoder, not an LtmcError about the file.
    {
      const own = new LTMCLoader().setDecoderPath(noWasmPath);
      results.noWasm = await Promise.race([
        own.loadAsync(url).then(() => ({ outcome: 'loaded' }),
                                (error) => ({ outcome: 'rejected', ltmc: error instanceof LtmcError, message: error.message })),
        sleep(20000).then(() => ({ outcome: 'no answer in 20 s' }))]);
      await sleep(50);
      results.noWasm.workers = own.workerCount;
      own.dispose();
    }
    // An open-ended file: its count is 0 until its end, so seek() cannot check the frame itself.
    {
      const liveRef = new Float32Array(await (await fetch(live.refUrl)).arrayBuffer());
      const s = await loader.loadAsync(live.url);
      const frames = liveRef.length / (3 * s.vertexCount);
      const countAtLoad = s.frameCount;
      const past = await outcome(s.seek(frames + 4));
      const then = await s.seek(1).then((r) => {
        let largest = 0;
        const positions = r.geometry.getAttribute('position').array;
        for (let i = 0, k = 3 * r.vertexCount; i < 3 * r.vertexCount; i += 3)
          largest = Math.max(largest, Math.hypot(positions[i] - liveRef[k + i], positions[i + 1] - liveRef[k + i + 1],
                                                 positions[i + 2] - liveRef[k + i + 2]));
        return { currentFrame: r.currentFrame, largest };
      }, (error) => ({ error: error.message }));
      results.live = { frames, countAtLoad, past, then, countAfter: s.frameCount, error: s.error?.message ?? null };
      s.dispose();
    }

    // Damage after loadAsync resolved: logged when nothing listens to 'error', not when something does.
    {
      const logged = [];
      const consoleError = console.error;
      console.error = (error) => logged.push(error?.message ?? String(error));
      const playToError = async (s) => {
        s.play();
        const timer = setInterval(() => s.update(10), 5);  // drains what is decoded: the damage comes soon
        await waitWhile(() => !s.error);
        clearInterval(timer);
        return s.error?.message ?? null;
      };
      try {
        const [unheard, heard] = await Promise.all([loader.loadAsync(damagedUrl), loader.loadAsync(damagedUrl)]);
        let events = 0;
        heard.addEventListener('error', () => events++);
        const [unheardError, heardError] = await Promise.all([playToError(unheard), playToError(heard)]);
        results.afterLoad = { unheardError, heardError, events, logged: [...logged] };
        unheard.dispose(), heard.dispose();
      } finally {
        console.error = consoleError;
      }
    }
    loader.dispose();
    results.tolerance = tolerance;
    return results;
  }, { url: sample.url, refUrl: sample.refUrl, live, damagedUrl, noWasmPath, tolerance: TOLERANCE });

  // parse() with an onLoad that throws: its promise still resolves. The throw is the app's and stays
  // uncaught; the page's error handler takes it (preventDefault), so that it is not counted as one
  // of LTMC's uncaught errors.
  got.parseThrow = await page.evaluate(async (url) => {
    const { LTMCLoader } = await import('./ltmc_three.js');
    const loader = new LTMCLoader();
    const uncaught = [];
    // The throw comes from this evaluated function, so the page sees it muted ("Script error."): any
    // error while this runs is taken as it.
    const take = (event) => (event.preventDefault(), uncaught.push(event.error?.message ?? event.message));
    window.addEventListener('error', take);
    const buffer = await (await fetch(url)).arrayBuffer();
    const result = await Promise.race([
      loader.parse(buffer, () => { throw new Error('the app\'s onLoad failed'); }).then((s) => `resolved at frame ${s.currentFrame}`),
      new Promise((done) => setTimeout(() => done('no answer in 5 s'), 5000))]);
    await new Promise((done) => setTimeout(done, 0));  // the throw is reported after the promise's callbacks ran
    window.removeEventListener('error', take);
    loader.dispose();
    return { result, uncaught };
  }, sample.url);

  // Each frame asked for must be told apart from the one before it by far more than the tolerance.
  const matches = (r) => r && r.currentFrame === r.wanted && r.off <= TOLERANCE && r.offBefore > 100 * TOLERANCE;
  const detail = (r) => r && `frame ${r.currentFrame} in the geometry; ${r.off.toExponential(2)} of the mean edge from ` +
    `ltmc-dec's frame ${r.wanted}, ${r.offBefore.toExponential(2)} from the frame before`;
  check(matches(got.inOnLoad), 'seek(25) called in onLoad resolves with ltmc-dec\'s frame 25 in the geometry',
        detail(got.inOnLoad));
  check(matches(got.beforeLoad) && got.beforeLoad.atLoad?.currentFrame === 12 && got.beforeLoad.atLoad.off <= TOLERANCE,
        'seek(12) called before the first frame resolves with frame 12 in the geometry, and onLoad comes with it',
        `${detail(got.beforeLoad)}; at onLoad frame ${got.beforeLoad.atLoad?.currentFrame}`);
  check(/^RangeError/.test(got.pastEnd.outcome) && got.pastEnd.loadedAt === 0,
        'seek() past the end before the header rejects with a RangeError once the count is known, and frame 0 loads',
        `${got.pastEnd.outcome}; onLoad at frame ${got.pastEnd.loadedAt}`);
  check(matches(got.whilePlaying) && got.whilePlaying.stillPlaying && got.whilePlaying.then > 30,
        'seek(30) while playing resolves with frame 30 in the geometry, and playing goes on from there',
        `from frame ${got.whilePlaying.from}: ${detail(got.whilePlaying)}; then frame ${got.whilePlaying.then}`);
  check(matches(got.twice) && got.twice.earlier?.name === 'AbortError' && got.twice.earlier.abort &&
        got.twice.shown.join() === '35',
        'seek(5) then seek(35): the first rejects with an AbortError, the second resolves with frame 35 in the geometry',
        `${JSON.stringify(got.twice.earlier)}; frames shown meanwhile: ${got.twice.shown.join(', ')}; ${detail(got.twice)}`);
  check(/^Error: .*disposed/.test(got.afterDispose), 'seek() after dispose() rejects', got.afterDispose);
  check(got.disposeDuringLoad.name === 'AbortError' && !got.disposeDuringLoad.loadCalled && got.disposeDuringLoad.managerDone &&
        got.disposeDuringLoad.workers === 0,
        'dispose() during a load: onError gets an AbortError, no onLoad, the loading manager\'s item ends, no worker left',
        JSON.stringify(got.disposeDuringLoad));
  check(/^AbortError/.test(got.loaderDispose.load) && /^Error: .*disposed/.test(got.loaderDispose.seek),
        'loader.dispose() rejects a loadAsync before its first frame (AbortError) and a pending seek',
        `load: ${got.loaderDispose.load}; seek: ${got.loaderDispose.seek}`);
  check(got.noWasm.outcome === 'rejected' && !got.noWasm.ltmc && /decoder could not be loaded/.test(got.noWasm.message) &&
        got.noWasm.workers === 0,
        'a decoder path without the .wasm rejects loadAsync with an Error naming the decoder, leaving no worker',
        got.noWasm.message ?? got.noWasm.outcome);
  const l = got.live;
  check(l.countAtLoad === 0 && /^RangeError/.test(l.past) && l.countAfter === l.frames && l.then.currentFrame === 1 &&
        l.then.largest < 1e-4 && l.error === null,
        'an open-ended file: seek() past its end rejects with a RangeError once its end has come, and the sequence goes on',
        `count ${l.countAtLoad} at onLoad, ${l.countAfter} after (ltmc-dec: ${l.frames}); ${l.past}; then seek(1): ` +
        (l.then.error ?? `frame ${l.then.currentFrame}, largest coordinate difference ${l.then.largest.toExponential(2)}`));
  const a = got.afterLoad;
  check(a.unheardError && a.heardError && a.events === 1 && a.logged.length === 1 && a.logged[0] === a.unheardError,
        'damage after loadAsync resolved: logged when nothing listens to \'error\', only the event when something does',
        `${a.logged.length} logged for the two sequences, ${a.events} event for the one listened to: ${a.unheardError}`);
  check(got.parseThrow.result === 'resolved at frame 0' && got.parseThrow.uncaught.length === 1,
        'parse() resolves when the app\'s onLoad throws (the throw stays the app\'s, uncaught)',
        `${got.parseThrow.result}; uncaught: ${got.parseThrow.uncaught.join('; ')}`);
  console.log(`loader contract tests: ${((Date.now() - started) / 1000).toFixed(1)} s`);
}
