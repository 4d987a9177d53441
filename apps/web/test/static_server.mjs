// A static HTTP server on 127.0.0.1 for the browser tests: serves a folder, and files given by
// name from anywhere (the .ltmc files under test). `?rate=BYTES_PER_SECOND` on a request throttles
// its body, so that a test can watch a file arrive slowly. Content-Length is always sent.
// Range requests (one range, `Range: bytes=A-B`, `bytes=A-` or `bytes=-N`) are answered with 206
// and Accept-Ranges is sent, unless the request has `?ranges=0`, which serves the whole file as a
// server without range support does. `requests` records each request's bytes sent.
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
    const record = requests.at(-1);
    record.bytes = 0;
    fs.readFile(file, (error, whole) => {
      if (error) return response.writeHead(404).end('not found');
      const headers = { 'Content-Type': TYPES[path.extname(file)] ?? 'application/octet-stream', 'Cache-Control': 'no-store' };
      const ranges = url.searchParams.get('ranges') !== '0';
      let body = whole, status = 200;
      if (ranges) headers['Accept-Ranges'] = 'bytes';
      const range = ranges && /^bytes=(\d*)-(\d*)$/.exec(request.headers.range ?? '');
      if (range && (range[1] || range[2])) {
        const start = range[1] ? Number(range[1]) : Math.max(0, whole.length - Number(range[2]));
        const end = range[1] && range[2] ? Math.min(Number(range[2]), whole.length - 1) : whole.length - 1;
        if (start > end || start >= whole.length) {
          return response.writeHead(416, { 'Content-Range': `bytes */${whole.length}` }).end();
        }
        body = whole.subarray(start, end + 1), (status = 206);
        headers['Content-Range'] = `bytes ${start}-${end}/${whole.length}`;
      }
      headers['Content-Length'] = body.length;
      response.writeHead(status, headers);
      const rate = Number(url.searchParams.get('rate'));
      if (!rate) return (record.bytes = body.length), response.end(body);
      // Pieces every 20 ms at the given rate.
      const piece = Math.max(1, Math.round(rate / 50));
      let offset = 0;
      const send = () => {
        if (response.destroyed) return clearInterval(timer);
        const part = body.subarray(offset, offset + piece);
        response.write(part);
        record.bytes += part.length;
        offset += piece;
        if (offset >= body.length) clearInterval(timer), response.end();
      };
      const timer = setInterval(send, 20);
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
