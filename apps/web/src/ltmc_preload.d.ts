// Type declarations of ltmc_preload.js (`ltmc/preload`): LTMC's decoding worker, started before the
// rest of the app has loaded.

/**
 * Starts a decoding worker now, which fetches and compiles the WebAssembly and warms it up, for the
 * first LTMCLoader with the same decoder path to take (its preload(), load() or parse()). Call it
 * before three.js has loaded, so that the worker starts while the rest downloads: with a bundler
 * (Vite), first thing in the entry module, which then imports the app with `import('./app.js')`;
 * unbundled, from a small `<script type="module" async>` at the top of the page.
 * @param decoderPath a folder holding ltmc_worker.js and ltmc_wasm.wasm (as LTMCLoader.setDecoderPath); by default beside this module
 */
export declare function preloadLTMCWorker(decoderPath?: string): void;
