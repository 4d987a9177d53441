// Vite's settings for the consumer app. three.js alone is over Vite's default 500 kB chunk warning
// once minified (the app chunk is about 550 kB), which no split of this app can change; the limit is
// raised so that the build's output is empty unless something else is wrong (the test checks it).
export default { build: { chunkSizeWarningLimit: 1024 } };
