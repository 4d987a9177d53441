// The decoding worker of apps/web/bench/sequence.mjs: LTMC's WebAssembly module and draco3d's
// decoder in one dedicated Web Worker (the player decodes in one, as DRACOLoader does), timed in
// turns on the same frames. A classic worker, so that draco3d's script loads by importScripts;
// ltmc.js, an ES module, by import().
//
// In: { ltmc: ArrayBuffer (the .ltmc file), draco: ArrayBuffer (the frames coded one by one, back
// to back), sizes: [bytes per Draco frame], runs, checkFrames: [frame indices] }.
// Out: { ltmc: [per run: { openMs, frameMs: [ms per frame], firstIntermediateMs }], draco: [per run:
// [ms per frame]], cold: the first (untimed) LTMC run, info, gopStarts, boxes: { ltmc, draco } of
// checkFrames, counts, heap: bytes of each module's heap at the end } or { error }.
importScripts('/draco3d/draco_decoder_nodejs.js', '/bench/draco_frame.js');  // DracoDecoderModule, dracoFrameReader

self.onmessage = async ({ data }) => {
  try {
    self.postMessage(await measure(data));
  } catch (error) {
    self.postMessage({ error: `${error?.message ?? error}\n${error?.stack ?? ''}` });
  }
};

async function measure({ ltmc: file, draco: all, sizes, runs, checkFrames }) {
  const { LtmcDecoder, loadLtmc } = await import('/ltmc.js');
  const wasm = await loadLtmc();
  // Wrapped: the module is promise-like (as DRACOLoader notes).
  const { module: d3 } = await new Promise((resolve) =>
    DracoDecoderModule({ locateFile: (name) => `/draco3d/${name}`, onModuleLoaded: (m) => resolve({ module: m }) }));
  let offset = 0;
  const frames = sizes.map((size) => new Int8Array(all, (offset += size) - size, size));

  const dracoFrame = dracoFrameReader(d3);
  const box = (p) => [0, 1, 2].flatMap((k) => {
    let low = Infinity, high = -Infinity;
    for (let i = k; i < p.length; i += 3) low = Math.min(low, p[i]), (high = Math.max(high, p[i]));
    return [low, high];
  });

  // LTMC from open, as a player that opens the file: open (which decodes the first key frame),
  // then every frame into the caller's buffer, the key frame included. A fresh decoder each run,
  // so that every run factors the key frame's system again. The file's bytes are in memory.
  const ltmcBoxes = {};
  async function ltmcRun(keepBoxes = false) {
    const start = performance.now();
    const decoder = await LtmcDecoder.fromArrayBuffer(file);
    const openMs = performance.now() - start;
    try {
      const { vertexCount, frameCount } = decoder.getInfo();
      const xyz = new Float32Array(3 * vertexCount);
      const frameMs = [];
      let firstIntermediateMs = null;
      for (let f = 0; f < frameCount; ++f) {
        const t = performance.now();
        if (!(await decoder.nextFrame(xyz))) throw new Error(`LTMC ended at frame ${f}`);
        const now = performance.now();
        frameMs.push(now - t);
        if (f === 1) firstIntermediateMs = now - start;  // the first GOP's first intermediate frame, from open
        if (keepBoxes && checkFrames.includes(f)) ltmcBoxes[f] = box(xyz);
      }
      return { openMs, frameMs, firstIntermediateMs, info: decoder.getInfo() };
    } finally {
      decoder.close();
    }
  }
  function dracoRun() {
    return frames.map((frame) => {
      const t = performance.now();
      dracoFrame(frame);
      return performance.now() - t;
    });
  }

  // The first runs, untimed for the tables, warm the code up; LTMC's says what a fresh page pays.
  const cold = await ltmcRun(true);
  dracoRun();
  const dracoBoxes = {};
  let counts = null;
  for (const f of checkFrames) {
    const { positions, index } = dracoFrame(frames[f]);
    dracoBoxes[f] = box(positions);
    counts = { dracoPoints: positions.length / 3, dracoFaces: index.length / 3 };
  }
  await new Promise((done) => setTimeout(done, 1000));  // lets background TurboFan compiles finish
  // In turns, so that a change in the machine's load touches both decoders alike.
  const result = { ltmc: [], draco: [] };
  for (let r = 0; r < runs; ++r) {
    const run = await ltmcRun();
    result.ltmc.push({ openMs: run.openMs, frameMs: run.frameMs, firstIntermediateMs: run.firstIntermediateMs });
    result.draco.push(dracoRun());
  }
  const info = cold.info;
  return { ...result, cold: { openMs: cold.openMs, frameMs: cold.frameMs, firstIntermediateMs: cold.firstIntermediateMs },
           info, boxes: { ltmc: ltmcBoxes, draco: dracoBoxes }, counts,
           heap: { ltmc: wasm.HEAPU8.length, draco: d3.HEAPU8.length } };
}
