// LTMC's decoding worker, used by ltmc_three.js (LTMCLoader). It fetches and decodes a file, computes
// each frame's normals, and hands frames to the main thread as transferred buffers: positions and
// normals, float32 x y z per vertex. It imports nothing but the decoder, so it runs unbundled (no
// import map reaches a worker) as well as bundled.
//
// Flow control: each sequence owns a small ring of buffer pairs. The worker decodes only into a
// free pair; the main thread gives a pair back once it has copied the frame into its geometry. So
// at most `ring` frames are decoded ahead, and memory does not grow with the sequence.
//
// Messages in: init {wasmUrl}; open {id, url | buffer, headers,
// credentials, ring, loop, ranges, and the download begun: body, status, total, encoding};
// give {id, positions, normals}; seek {id, frame, token}; loop {id, loop}; morph {id, request,
// normals}; close {id}.
// Messages out: progress {id, loaded, total}; info {id, info, faces, uv, geometryVertexCount};
// frame {id, index, token, positions, normals, bounds (with the first)}; end {id, frameCount};
// seek-refused {id, token, frame, frameCount} (past the end of an open-ended file);
// morph {id, request, frameCount, positions, normals | error}; error {id, error}; closed {id}.
import { LtmcDecoder, LtmcError, Status, loadLtmc } from './ltmc.js';
import { NoRangeSupport, RangeFile } from './ltmc_range.js';
import { warmupFile } from './ltmc_warmup.js';

// The WebAssembly module, once 'init' has said where it is, it has been compiled and instantiated
// here, and the warm-up below has run; sessions that open before then start their download and
// wait for it.
let initialise;
const wasmReady = new Promise((resolve) => (initialise = resolve));
const sessions = new Map();
// For the first frame's timings, in ms since the page's time origin: when the module was
// instantiated, and when the warm-up ended (null: it failed, or a session came first).
let compiledAt = null;
let warmedAt = null;

// Decodes a tiny built-in file (ltmc_warmup.js: 81 vertices, 8 frames) once, with its normals and
// bounds, while no file is open. The browser compiles a WebAssembly function when it is first
// called, and the first frame of a file calls hundreds (Draco's decoder, the key frame, the
// reconstruction): compiled here, before a file's bytes arrive (LTMCLoader.preload, ltmc_preload.js),
// they are ready when they do.
// It stops as soon as a session opens (checked between its steps), as that session's own decode
// then compiles the same code; a failure only loses the time.
async function warmUp() {
  const idle = async () => (await new Promise((resolve) => setTimeout(resolve, 0)), sessions.size === 0);
  let decoder = null;
  try {
    if (!(await idle())) return;
    decoder = await LtmcDecoder.fromArrayBuffer(Uint8Array.from(atob(warmupFile), (c) => c.charCodeAt(0)).buffer);
    const { vertexCount } = decoder.getInfo();
    const positions = new Float32Array(3 * vertexCount), normals = new Float32Array(3 * vertexCount);
    while ((await idle()) && (await decoder.nextFrame(positions))) decoder.vertexNormals(normals);
    // The first frame's bounds are computed in JavaScript: run cold, by the engine's interpreter, they
    // take 15-25 ms on crane's 10k vertices; a few dozen calls here have the loop compiled.
    for (let i = 0; i < 32; ++i) computeBounds(positions);
    warmedAt = performance.timeOrigin + performance.now();
  } catch {
    warmedAt = null;
  } finally {
    decoder?.close();
  }
}

// The axis-aligned box of 3 × n positions, and the sphere about its centre that holds them all, as
// three.js's computeBoundingBox and computeBoundingSphere form them: [minX, minY, minZ, maxX, maxY,
// maxZ, radius]. Sent with a sequence's first frame, so that the main thread need not go over its
// vertices (tens of ms of cold JavaScript for 42k of them). Warmed up with the decoder (warmUp).
export function computeBounds(positions) {
  let minX = Infinity, minY = Infinity, minZ = Infinity, maxX = -Infinity, maxY = -Infinity, maxZ = -Infinity;
  const n = positions.length;
  for (let i = 0; i < n; i += 3) {
    const x = positions[i], y = positions[i + 1], z = positions[i + 2];
    if (x < minX) minX = x;
    if (x > maxX) maxX = x;
    if (y < minY) minY = y;
    if (y > maxY) maxY = y;
    if (z < minZ) minZ = z;
    if (z > maxZ) maxZ = z;
  }
  const cx = (minX + maxX) / 2, cy = (minY + maxY) / 2, cz = (minZ + maxZ) / 2;
  let r2 = 0;
  for (let i = 0; i < n; i += 3) {
    const dx = positions[i] - cx, dy = positions[i + 1] - cy, dz = positions[i + 2] - cz;
    const d2 = dx * dx + dy * dy + dz * dz;
    if (d2 > r2) r2 = d2;
  }
  return [minX, minY, minZ, maxX, maxY, maxZ, Math.sqrt(r2)];
}

// A geometry for three.js, whose attributes are per vertex, from a file whose texture coordinates
// are per corner: a vertex whose corners name one table entry keeps its index, and each further
// entry of a vertex on a seam becomes a copy of it, appended after the file's vertices. Gives the
// copies' source vertices, the faces on the geometry's vertices and its uv attribute (u v per
// vertex; a vertex in no face gets 0 0).
export function splitAtSeams(faces, vertexCount, { uvs, indices }) {
  const entryOf = new Int32Array(vertexCount).fill(-1);  // the entry a file vertex keeps
  const copies = new Map();  // "vertex entry" -> the geometry vertex of that pair
  const sources = [];
  const geometryFaces = new Uint32Array(faces.length);
  for (let c = 0; c < faces.length; ++c) {
    const v = faces[c], e = indices[c];
    if (entryOf[v] < 0) entryOf[v] = e;
    let g = v;
    if (entryOf[v] !== e) {
      const key = `${v} ${e}`;
      g = copies.get(key);
      if (g === undefined) copies.set(key, (g = vertexCount + sources.length)), sources.push(v);
    }
    geometryFaces[c] = g;
  }
  const uv = new Float32Array(2 * (vertexCount + sources.length));
  for (let c = 0; c < faces.length; ++c) {
    const g = geometryFaces[c], e = indices[c];
    uv[2 * g] = uvs[2 * e], uv[2 * g + 1] = uvs[2 * e + 1];
  }
  return { sources: Uint32Array.from(sources), faces: geometryFaces, uv };
}

// Fills the seam copies (splitAtSeams' sources) of a frame's positions and normals, whose first
// 3 × vertexCount values are the file's vertices.
function fillSeamCopies(sources, vertexCount, positions, normals) {
  for (let k = 0; k < sources.length; ++k) {
    const from = 3 * sources[k], to = 3 * (vertexCount + k);
    for (let i = 0; i < 3; ++i) (positions[to + i] = positions[from + i]), normals && (normals[to + i] = normals[from + i]);
  }
}

// An error for the main thread, which makes it an LtmcError again. What is not the file's fault (the
// decoder's WebAssembly not loading, say) stays a plain Error (`plain`), so that its message does
// not blame the file.
function errorMessage(error, framesDecoded) {
  if (error instanceof LtmcError)
    return { status: error.status, statusName: error.statusName, decoderMessage: error.decoderMessage,
             framesDecoded: error.framesDecoded, message: error.message };
  if (error instanceof DecoderUnavailable) return { plain: true, message: error.message };
  const io = new LtmcError(Status.IO, 'input/output error', String(error?.message ?? error), framesDecoded);
  return { status: io.status, statusName: io.statusName, decoderMessage: io.decoderMessage, framesDecoded,
           message: io.message };
}

// The WebAssembly module could not be fetched or instantiated (a wrong decoder path, a server that
// does not serve the .wasm): every session's load fails with this, not with an error about its file.
class DecoderUnavailable extends Error {}
let wasmUrl = null;
async function wasmModule() {
  try {
    return await wasmReady;
  } catch (error) {
    throw new DecoderUnavailable(`the LTMC decoder could not be loaded from ${wasmUrl}: ${error?.message ?? error}`);
  }
}

class Session {
  constructor(message) {
    this.id = message.id;
    this.loop = message.loop !== false;
    this.ringSize = Math.max(1, message.ring ?? 4);
    this.free = [];         // buffer pairs the main thread has given back
    this.seekTo = null;     // {frame, token}: the latest seek asked for
    this.token = 0;         // frames carry the token of the seek they follow
    this.closed = false;
    this.wake = null;       // resolves the run loop's wait for a pair, a seek or a close
    this.decoder = null;
    this.loaded = 0;        // bytes downloaded so far, by the stream and by range requests
    this.ranges = message.ranges !== false;  // may seek by range requests (LTMCLoader.setRangeRequests)
    this.range = null;      // the RangeFile, once a seek has switched to range requests
    this.source = null;     // {url, headers, credentials, size} of a fetched file
    this.timings = {};      // when the first frame's steps ended (performance.timeOrigin-based ms)
  }

  // Seeks `decoder` to `frame`; returns the decoder to go on with. A stream still downloading is
  // left for range requests where the server answers them (the seek index, then the GOP that holds
  // the frame); otherwise it is read to its end first.
  async seekIn(decoder, frame) {
    if (this.range) {
      await this.range.ensure(frame);
      await decoder.seek(frame);
      return decoder;
    }
    if (this.ranges && this.source?.size && decoder.reader && !decoder.streamDone) {
      const prefix = new Uint8Array(decoder.bytesReceived);
      let offset = 0;
      for (const chunk of decoder.chunks) prefix.set(chunk, offset), (offset += chunk.length);
      let range;
      try {
        range = await RangeFile.open({ ...this.source, prefix });
      } catch (error) {
        if (!(error instanceof NoRangeSupport)) throw error;
        this.ranges = false;  // read on to the end, as without range requests
      }
      if (range) {
        // The server answers range requests: the stream's download ends here, so as not to share
        // the link with the GOP asked for.
        const streamed = decoder.bytesReceived;
        decoder.close();
        this.range = range;
        this.loaded = streamed;
        await range.ensure(frame);
        const ranged = (this.decoder = await range.openDecoder());
        await ranged.seek(frame);
        return ranged;
      }
    }
    await decoder.seek(frame);
    return decoder;
  }

  progressBytes() {
    return this.loaded + (this.range?.fetchedBytes ?? 0);
  }

  post(message, transfer = []) {
    if (!this.closed) self.postMessage({ id: this.id, ...message }, transfer);
  }

  notify() {
    if (this.wake) this.wake(), (this.wake = null);
  }

  wait() {
    return new Promise((resolve) => (this.wake = resolve));
  }

  // Milliseconds since the page's time origin (the worker's clock starts later), for the timings of
  // the first frame that the first frame message carries.
  mark(name) {
    this.timings[name] = performance.timeOrigin + performance.now();
  }

  async open(message) {
    this.mark('open');
    if (message.buffer) {
      await wasmModule();
      return LtmcDecoder.fromArrayBuffer(message.buffer);
    }
    // The main thread starts the download and hands over its body (a transferred stream), so that
    // it runs while this worker starts; where streams cannot be transferred, the worker fetches.
    let { body, status, total, encoding } = message;
    if (!body) {
      const response = await fetch(message.url, { headers: message.headers, credentials: message.credentials });
      ({ body, status } = response);
      total = Number(response.headers.get('Content-Length')) || 0;
      encoding = response.headers.get('Content-Encoding');
    }
    this.mark('response');
    if (status < 200 || status > 299) {
      body?.cancel().catch(() => {});
      throw new LtmcError(Status.IO, 'input/output error', `${message.url}: HTTP ${status}`, 0);
    }
    // Range requests address the bytes as stored: not with a Content-Encoding.
    this.source = { url: message.url, headers: message.headers, credentials: message.credentials,
                    size: !encoding || encoding === 'identity' ? total : 0 };
    // Progress as the bytes arrive, for the loader's onProgress.
    let lastPost = 0;
    const counted = body.pipeThrough(new TransformStream({
      transform: (chunk, controller) => {
        const loaded = (this.loaded += chunk.length);
        const now = performance.now();
        if (now - lastPost > 50 || loaded === total) this.post({ type: 'progress', loaded, total }), (lastPost = now);
        controller.enqueue(chunk);
      },
    }));
    await wasmModule();
    this.mark('wasm');
    // Both perhaps before load() (preload); 'wasm' is when this session could go on.
    this.timings.compiled = compiledAt;
    if (warmedAt !== null) this.timings.warm = warmedAt;
    const decoder = await LtmcDecoder.fromStream(counted);
    if (total) decoder.byteLength = total;
    return decoder;
  }

  async run(message) {
    let decoder;
    try {
      decoder = this.decoder = await this.open(message);
      if (this.closed) return decoder.close();
      this.mark('info');  // the header and the first key frame are decoded by now
      const info = decoder.getInfo();
      const faces = decoder.getFaces();
      // With texture coordinates, the geometry's vertices are split where there are seams.
      const uvs = decoder.getUvs();
      const split = uvs ? splitAtSeams(faces, info.vertexCount, uvs) : null;
      this.seamSources = split?.sources ?? null;
      this.geometryVertexCount = info.vertexCount + (split?.sources.length ?? 0);
      const geometryFaces = split ? split.faces : faces;
      this.post({ type: 'info', info, faces: geometryFaces, uv: split?.uv ?? null, geometryVertexCount: this.geometryVertexCount },
                split ? [geometryFaces.buffer, split.uv.buffer] : [faces.buffer]);
      const floats = this.geometryVertexCount * 3;
      for (let i = 0; i < this.ringSize; ++i)
        this.free.push({ positions: new Float32Array(floats), normals: new Float32Array(floats) });
      let index = 0, ended = false;
      while (!this.closed) {
        if (this.seekTo) {
          const { frame, token } = this.seekTo;
          this.seekTo = null;
          let to = frame;
          try {
            decoder = await this.seekIn(decoder, frame);
          } catch (error) {
            // Past the end of an open-ended file, whose count the main thread could not check: the
            // seek is refused (its promise rejects) and the sequence goes on from the last frame, as
            // a media element clamps a time past its end. The decoder is this.decoder (seekIn may
            // have replaced it), and the whole file has come, so its count is known.
            const count = this.decoder?.getInfo().frameCount;
            if (!(error instanceof LtmcError && error.status === Status.INVALID_ARGUMENT) || !count || frame < count) throw error;
            info.frameCount = count;
            this.post({ type: 'seek-refused', token, frame, frameCount: count });
            decoder = await this.seekIn(this.decoder, (to = count - 1));
          }
          index = to, (this.token = token), (ended = false);
          if (this.range) this.post({ type: 'progress', loaded: this.progressBytes(), total: this.source.size });
          continue;
        }
        if (ended || !this.free.length) {
          await this.wait();
          continue;
        }
        if (this.range) await this.range.ensure(index);
        const pair = this.free.pop();
        const start = performance.now();
        if (!(await decoder.nextFrame(pair.positions))) {
          this.free.push(pair);
          if (!info.frameCount) info.frameCount = decoder.getInfo().frameCount;  // open-ended: known now
          this.post({ type: 'end', frameCount: decoder.getInfo().frameCount });
          if (this.loop && index > 0 && !this.seekTo) this.seekTo = { frame: 0, token: this.token };
          else ended = true;
          continue;
        }
        if (this.seekTo) {  // asked for while this frame was waiting for its bytes
          this.free.push(pair);
          continue;
        }
        const decoded = performance.now();
        decoder.vertexNormals(pair.normals);
        if (this.seamSources) fillSeamCopies(this.seamSources, info.vertexCount, pair.positions, pair.normals);
        if (index === 0 && !this.timingsSent) this.mark('frame');
        // decodeMs includes any wait for the frame's bytes.
        const first = index === 0 && this.timings.frame !== undefined && !this.timingsSent;
        this.timingsSent ||= first;
        const bounds = this.boundsSent ? undefined : computeBounds(pair.positions);
        this.boundsSent = true;
        this.post({ type: 'frame', index: index++, token: this.token, positions: pair.positions, normals: pair.normals,
                    decodeMs: decoded - start, normalsMs: performance.now() - decoded, bytesReceived: this.progressBytes(),
                    timings: first ? this.timings : undefined, bounds },
                  [pair.positions.buffer, pair.normals.buffer]);
      }
    } catch (error) {
      this.post({ type: 'error', error: errorMessage(error, decoder?.framesDecoded ?? 0) });
    } finally {
      decoder?.close();
      if (this.decoder !== decoder) this.decoder?.close();  // a seek's new decoder, if it failed on the way
      this.decoder = null;
      sessions.delete(this.id);
      this.closed = true;
    }
  }
}

// Every frame, for toMorphAnimation: decoded by a second decoder over the whole file, so that
// playback goes on meanwhile. Positions (and normals), frames back to back.
async function decodeMorph(session, request, withNormals) {
  let decoder = null;
  try {
    if (!session.decoder) throw new LtmcError(Status.STATE, 'call not valid in this decoder state', 'not open yet', 0);
    await session.range?.loadAll();  // range requests have brought only some GOPs
    const bytes = await session.decoder.fileBytes();
    decoder = await LtmcDecoder.fromArrayBuffer(bytes.buffer);
    const { vertexCount, frameCount } = decoder.getInfo();
    const floats = 3 * session.geometryVertexCount;  // with the seam copies, as the geometry has them
    const positions = new Float32Array(frameCount * floats);
    const normals = withNormals ? new Float32Array(frameCount * floats) : null;
    for (let f = 0; f < frameCount; ++f) {
      const frame = positions.subarray(f * floats, (f + 1) * floats);
      const frameNormals = normals?.subarray(f * floats, (f + 1) * floats);
      if (!(await decoder.nextFrame(frame)))
        throw new LtmcError(Status.TRUNCATED, 'the data is cut short', `the file ends after ${f} frames`, f);
      if (normals) decoder.vertexNormals(frameNormals);
      if (session.seamSources) fillSeamCopies(session.seamSources, vertexCount, frame, frameNormals);
    }
    session.post({ type: 'morph', request, frameCount, positions, normals },
                 normals ? [positions.buffer, normals.buffer] : [positions.buffer]);
  } catch (error) {
    session.post({ type: 'morph', request, error: errorMessage(error, 0) });
  } finally {
    decoder?.close();
  }
}

self.onmessage = ({ data: message }) => {
  const session = sessions.get(message.id);
  switch (message.type) {
    case 'init': {
      wasmUrl = message.wasmUrl;
      const loaded = loadLtmc({ wasmUrl });
      loaded.then(() => (compiledAt = performance.timeOrigin + performance.now()), () => {});
      initialise(loaded.then(warmUp).then(() => loaded, () => loaded));  // a failed load: the sessions report it
      break;
    }
    case 'open': {
      const created = new Session(message);
      sessions.set(message.id, created);
      created.run(message);
      break;
    }
    case 'give':
      if (session) session.free.push({ positions: message.positions, normals: message.normals }), session.notify();
      break;
    case 'seek':
      if (session) (session.seekTo = { frame: message.frame, token: message.token }), session.notify();
      break;
    case 'morph':
      if (session) decodeMorph(session, message.request, message.normals);
      break;
    case 'loop':
      if (session) (session.loop = message.loop), session.notify();
      break;
    case 'close':
      if (session) {
        session.closed = true;
        session.decoder?.close();  // also cancels a download in progress
        session.notify();
      }
      self.postMessage({ type: 'closed', id: message.id });
      break;
  }
};
