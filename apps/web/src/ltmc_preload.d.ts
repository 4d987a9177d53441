// Type declarations of ltmc_preload.js (`ltmc/preload`): LTMC's decoding worker, started before the
// rest of the app has loaded.

/**
 * Starts a decoding worker now, which fetches and compiles the WebAssembly and warms it up, for the
 * first LTMCLoader with the same decoder path to take (its preload(), load() or parse()). Import it
 * from a small module script at the top of the page, before three.js, so that the worker starts
 * while the rest downloads.
 * @param decoderPath a folder holding ltmc_worker.js and ltmc_wasm.wasm (as LTMCLoader.setDecoderPath); by default beside this module
 */
export declare function preloadLTMCWorker(decoderPath?: string): void;
