// A static HTTP server on 127.0.0.1 for the browser tests: serves a folder, and files given by
// name from anywhere (the .ltmc files under test). `?rate=BYTES_PER_SECOND` on a request throttles
// its body, so that a test can watch a file arrive slowly. Content-Length is always sent.
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript',
  '.wasm': 'application/wasm', '.json': 'application/json', '.png': 'image/png', '.ltmc': 'application/octet-stream',
  '.bin': 'application/octet-stream', '.drc': 'application/octet-stream',
};

// root: the folder served at /; files: { '/name': '/absolute/path' } served as well.
// The returned `requests` lists each request's path and headers, for tests of what a client sent.
export function startServer(root, files = {}) {
  const requests = [];
  const server = http.createServer((request, response) => {
    const url = new URL(request.url, 'http://127.0.0.1');
    requests.push({ path: url.pathname, headers: request.headers });
    const name = decodeURIComponent(url.pathname);
    const file = files[name] ?? path.join(root, path.normalize(name === '/' ? '/index.html' : name));
    if (!(name in files) && !file.startsWith(root)) return response.writeHead(403).end();
    fs.readFile(file, (error, body) => {
      if (error) return response.writeHead(404).end('not found');
      response.writeHead(200, { 'Content-Type': TYPES[path.extname(file)] ?? 'application/octet-stream',
                                'Content-Length': body.length, 'Cache-Control': 'no-store' });
      const rate = Number(url.searchParams.get('rate'));
      if (!rate) return response.end(body);
      // Pieces every 20 ms at the given rate.
      const piece = Math.max(1, Math.round(rate / 50));
      let offset = 0;
      const timer = setInterval(() => {
        if (response.destroyed) return clearInterval(timer);
        response.write(body.subarray(offset, offset + piece));
        offset += piece;
        if (offset >= body.length) clearInterval(timer), response.end();
      }, 20);
    });
  });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({ url: `http://127.0.0.1:${port}`, server, requests,
                close: () => new Promise((done) => (server.close(done), server.closeAllConnections())) });
    });
  });
}
