// LTMC's decoding worker, started before anything else of the app has loaded (`ltmc/preload`).
// With a bundler (Vite), first thing in the entry module, the app imported after it:
//
//   import { preloadLTMCWorker } from 'ltmc/preload';
//   preloadLTMCWorker();
//   import('./app.js');  // three.js and the rest: a chunk of its own, which downloads meanwhile
//
// Unbundled (an import map), a module script at the top of the page does the same:
//
//   <script type="module" async>import { preloadLTMCWorker } from 'ltmc/preload'; preloadLTMCWorker();</script>
//
// (Vite merges every module script of a page into one bundle, and warns "Mixed async and defer script
// modules" for that tag: the preload would then wait for three.js.)
//
// A worker takes a hundred milliseconds or more to start, fetch its modules, compile the
// WebAssembly and warm its code up (ltmc_worker.js). LTMCLoader.preload() starts one, but only once
// three.js and the app have been fetched and run. This module imports nothing, so a page can start
// the worker as its first step, while three.js is still downloading; the first LTMCLoader with the
// same decoder path then takes that worker instead of starting one (LTMCLoader.preload, load).
const preloaded = [];  // started by preloadLTMCWorker and not yet taken: { worker, wasmUrl, createdAt }

function baseUrl() {
  return globalThis.document?.baseURI ?? globalThis.location?.href;
}

// Where the WebAssembly is for `decoderPath` (a folder holding ltmc_worker.js and ltmc_wasm.wasm;
// '' for beside this file). Each `new URL(..., import.meta.url)` here is written out in full so that
// bundlers (Vite, webpack) see the .wasm and the worker and emit them as files.
function wasmUrlOf(decoderPath) {
  return (decoderPath ? new URL('ltmc_wasm.wasm', new URL(decoderPath, baseUrl())) : new URL('./ltmc_wasm.wasm', import.meta.url)).href;
}

// A decoding worker from `decoderPath`, told where its WebAssembly is.
export function startLTMCWorker(decoderPath = '') {
  const worker = decoderPath ? new Worker(new URL('ltmc_worker.js', new URL(decoderPath, baseUrl())), { type: 'module' })
                             : new Worker(new URL('./ltmc_worker.js', import.meta.url), { type: 'module' });
  const wasmUrl = wasmUrlOf(decoderPath);
  // The worker compiles the module itself (compileStreaming, as it downloads): on the main thread
  // the compile's end would wait for whatever the page runs meanwhile (three.js's start, say).
  worker.postMessage({ type: 'init', wasmUrl });
  const started = { worker, wasmUrl, createdAt: performance.now(), failed: false };
  // Until a loader takes it and listens: a worker that could not start is not handed out.
  worker.onerror = (event) => (event.preventDefault?.(), (started.failed = true));
  return started;
}

// Starts a worker now for the first LTMCLoader that uses `decoderPath` to take. It waits, idle,
// until one does.
export function preloadLTMCWorker(decoderPath = '') {
  preloaded.push(startLTMCWorker(decoderPath));
}

// A worker that preloadLTMCWorker started from `decoderPath`, now the caller's; null if none.
export function takePreloadedWorker(decoderPath = '') {
  const wasmUrl = wasmUrlOf(decoderPath);
  for (const failed of preloaded.filter((p) => p.failed)) failed.worker.terminate();
  preloaded.splice(0, preloaded.length, ...preloaded.filter((p) => !p.failed));
  const index = preloaded.findIndex((p) => p.wasmUrl === wasmUrl);
  return index < 0 ? null : preloaded.splice(index, 1)[0];
}
