// The app's entry module: it starts LTMC's decoding worker first, then imports the rest of the app.
// Bundled by Vite, this module is a small chunk of its own (ltmc/preload imports nothing), and the
// dynamic import() makes the app with three.js another: the worker fetches and compiles the
// WebAssembly while three.js downloads and runs. (Vite merges every module script of a page into
// one bundle, so a second <script type="module" async> for the preload is not a way to do this.)
import { preloadLTMCWorker } from 'ltmc/preload';

preloadLTMCWorker();
window.preloadedAt = performance.now();  // for the browser tests: when the worker was started
import('./app.js');
