// LTMC's decoder in the browser: an ES module over the C API (codec/include/ltmc/ltmc.h), which
// runs as WebAssembly (ltmc_wasm.js + ltmc_wasm.wasm). It opens a file from a URL, an ArrayBuffer or
// a ReadableStream. A stream is decoded in push mode as its bytes arrive, so the first frames come
// out before the file has arrived. Errors are LtmcError exceptions carrying the C status and the
// decoder's message; damaged data never takes the page down.
import createLtmcWasm from './ltmc_wasm.js';

// C status codes (ltmc.h); the numbers are stable.
export const Status = Object.freeze({
  OK: 0, END: 1, NEED_DATA: 2, INVALID_ARGUMENT: -1, IO: -2, NOT_LTMC: -3, VERSION: -4, TRUNCATED: -5,
  DAMAGED: -6, LIMIT: -7, MALFORMED: -8, OUT_OF_MEMORY: -9, STATE: -10,
});
export const FaceOrder = Object.freeze({ INPUT: 0, KEY_FRAME: 1 });

// ltmc_info's layout (ltmc.h): nine 32-bit fields, then reserved bytes; 64 bytes in all.
const INFO_SIZE = 64;

// What a failure means to someone who opened the file, in words (LtmcError's summary; its message
// adds the decoder's own, which names the chunk, as the detail). The byte offset is the decoder's
// ("at byte N"), where it gives one. null for calls the program got wrong (a bad argument, the
// wrong state): their message keeps the status name.
function summarise(status, statusName, detail, framesDecoded) {
  const at = /\bat byte (\d+)/.exec(detail ?? '');
  const where = at ? ` at byte ${at[1]}` : '';
  const there = at ? 'the data there' : 'part of its data';
  // The frames before the damage, in file order; 0 also where it is not known (a range request's
  // failure), so nothing is said then.
  const shown = framesDecoded > 1 ? `, so only its first ${framesDecoded} frames can be shown`
    : framesDecoded === 1 ? ', so only its first frame can be shown' : '';
  if (statusName === 'internal error')  // a trap in the module (guard): a decoder bug, not the file
    return 'The decoder failed on this file (an internal error; please report it with the file)';
  switch (status) {
    case Status.DAMAGED:
      return `The file is damaged${where}: ${there} does not match its checksum${shown}`;
    case Status.MALFORMED:
      return `The file is damaged${where}: ${there} is not valid LTMC data${shown}`;
    case Status.TRUNCATED:
      return `The file is cut short${at ? `: it ends in the middle of the part that starts${where}` : ''}${shown} ` +
             '(was its download or copy interrupted?)';
    case Status.NOT_LTMC:
      return 'This is not an .ltmc file';
    case Status.VERSION:
      return 'The file uses a newer version of the .ltmc format than this decoder reads: update the ltmc package';
    case Status.LIMIT:
      return `The file is larger than this decoder's limits allow${shown}`;
    case Status.OUT_OF_MEMORY:
      return `The decoder ran out of memory${shown.replace('its first', 'the file\'s first')}`;
    case Status.IO:
      return 'The file could not be read';
    default:
      return null;
  }
}

export class LtmcError extends Error {
  constructor(status, statusName, message, framesDecoded) {
    const summary = summarise(status, statusName, message, framesDecoded);
    super(summary === null ? (message ? `${statusName}: ${message}` : statusName)
                           : message ? `${summary} (detail: ${message})` : summary);
    this.summary = summary ?? this.message;  // the words alone, without the decoder's detail
    this.name = 'LtmcError';
    this.status = status;          // the C status (a negative number)
    this.statusName = statusName;  // ltmc_status_string's name for it
    this.decoderMessage = message; // ltmc_decoder_error_message, with the chunk, byte offset and frame
    this.framesDecoded = framesDecoded;
    const at = /\bat byte (\d+)/.exec(message ?? '');
    this.byteOffset = at ? Number(at[1]) : null;  // where the decoder found the damage, if it says
  }
}

let modulePromise = null;

// Where ltmc_wasm.wasm is by default: beside this file. Written as `new URL(..., import.meta.url)`
// so that bundlers (Vite, webpack, Rollup) copy the file into their build and rewrite the address.
export function defaultWasmUrl() {
  return new URL('./ltmc_wasm.wasm', import.meta.url).href;
}

// Compiles the WebAssembly module from `url` while it downloads (compileStreaming), falling back to
// a whole download where the server does not send application/wasm. The result can be posted to
// Web Workers, which then instantiate it without compiling again.
export async function compileLtmc(url = defaultWasmUrl(), fetchOptions = {}) {
  if (WebAssembly.compileStreaming) {
    try {
      return await WebAssembly.compileStreaming(fetch(url, fetchOptions));
    } catch (error) {
      if (!(error instanceof TypeError)) throw error;  // TypeError: wrong MIME type; try again below
    }
  }
  const response = await fetch(url, fetchOptions);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return WebAssembly.compile(await response.arrayBuffer());
}

// Loads the WebAssembly module once. `wasmUrl` defaults to ltmc_wasm.wasm beside this file;
// `wasmModule` (a WebAssembly.Module, or a Promise of one, from compileLtmc) is instantiated instead
// of fetching and compiling again.
export function loadLtmc(options = {}) {
  if (!modulePromise) {
    const wasmUrl = options.wasmUrl ?? defaultWasmUrl();
    const settings = { locateFile: () => wasmUrl };
    // Emscripten waits for ever when instantiateWasm fails: the race rejects instead.
    let failure = new Promise(() => {});
    if (options.wasmModule) {
      failure = new Promise((resolve, reject) => {
        settings.instantiateWasm = (imports, receive) => {
          Promise.resolve(options.wasmModule)
            .then((module) => WebAssembly.instantiate(module, imports).then((instance) => receive(instance, module)))
            .catch(reject);
          return {};  // the exports come through receive()
        };
      });
    }
    modulePromise = Promise.race([createLtmcWasm(settings), failure]);
    modulePromise.catch(() => (modulePromise = null));  // a failed load may be tried again
  }
  return modulePromise;
}

// One decoder. Make it with LtmcDecoder.fromUrl, fromArrayBuffer or fromStream.
export class LtmcDecoder {
  constructor(wasm) {
    this.wasm = wasm;
    this.handle = 0;
    this.memory = 0;       // the file's bytes inside the module's heap (memory decoders)
    this.reader = null;    // push mode: the stream the bytes come from
    this.streamDone = true;
    this.chunks = [];      // push mode: every byte pushed, kept so that seek can reopen in memory
    this.bytesReceived = 0;
    this.byteLength = 0;   // the file's size, once known
    this.framesDecoded = 0;
    this.info = null;
    this.frameBuffer = 0;
    this.frameCapacity = 0;
    this.frameReady = false;  // frameBuffer holds the frame the last nextFrame gave
    this.faceBuffer = 0;      // the faces and a frame's normals, for vertexNormals
    this.normalBuffer = 0;
    this.failed = null;
    this.pumping = null;   // push mode: the read in progress
  }

  // Opens a complete file held in memory. Seek works at once.
  static async fromArrayBuffer(buffer, options = {}) {
    const decoder = new LtmcDecoder(await loadLtmc(options));
    return decoder.closeOnError(() => decoder.openMemory(new Uint8Array(buffer)));
  }

  // Opens a stream of the file's bytes (a fetch() body, say) in push mode: info() and the first
  // frames are ready as soon as their bytes have arrived. Seek waits for the whole stream.
  static async fromStream(stream, options = {}) {
    const decoder = new LtmcDecoder(await loadLtmc(options));
    return decoder.closeOnError(async () => {
      decoder.openPush(stream.getReader());
      await decoder.waitForInfo();
    });
  }

  // Fetches `url` and decodes its body as it arrives. The module loads while the request goes out.
  static async fromUrl(url, options = {}) {
    const [, response] = await Promise.all([loadLtmc(options), fetch(url)]);
    if (!response.ok) throw new LtmcError(Status.IO, 'input/output error', `${url}: HTTP ${response.status}`, 0);
    const decoder = await LtmcDecoder.fromStream(response.body, options);
    const length = Number(response.headers.get('Content-Length'));
    if (length > 0) decoder.byteLength = length;
    return decoder;
  }

  // The sequence: vertexCount, faceCount, frameCount, fps, gopLength, versionMajor, versionMinor,
  // faceOrder (FaceOrder.INPUT or FaceOrder.KEY_FRAME).
  getInfo() {
    return this.info;
  }

  // 3 × faceCount vertex indices, in the order info.faceOrder names.
  getFaces() {
    return this.copyOut(Uint32Array, this.info.faceCount * 3,
                        (pointer, n) => this.wasm._ltmc_decoder_get_faces(this.handle, pointer, n));
  }

  // The texture coordinates (format 1.5; null for a file without them), the same for every frame:
  // `uvs`, u v per table entry (2 × info.uvCount), and `indices`, one table entry per corner of
  // getFaces() (3 × faceCount). A vertex on a seam has corners with different entries.
  getUvs() {
    if (!this.info.uvCount) return null;
    const uvs = this.copyOut(Float32Array, 2 * this.info.uvCount,
                             (pointer, n) => this.wasm._ltmc_decoder_get_uvs(this.handle, pointer, n));
    const indices = this.copyOut(Uint32Array, 3 * this.info.faceCount,
                                 (pointer, n) => this.wasm._ltmc_decoder_get_uv_indices(this.handle, pointer, n));
    return { uvs, indices };
  }

  // Runs `get(pointer, count)`, which fills `count` elements of a scratch buffer in the module's
  // heap, and gives them back as a `Type` array of their own.
  copyOut(Type, count, get) {
    const pointer = this.allocate(Math.max(count, 1) * Type.BYTES_PER_ELEMENT);
    try {
      this.check(this.guard(() => get(pointer, count)));
      return new Type(this.wasm.HEAPU8.buffer, pointer, count).slice();
    } finally {
      this.wasm._free(pointer);
    }
  }

  // Decodes the next frame into `xyz` (a Float32Array of at least 3 × vertexCount): true, or false
  // after the last frame. In push mode it waits for the frame's bytes.
  async nextFrame(xyz) {
    const needed = this.info.vertexCount * 3;
    if (!(xyz instanceof Float32Array) || xyz.length < needed)
      throw new LtmcError(Status.INVALID_ARGUMENT, 'invalid argument', `nextFrame needs a Float32Array of ${needed}`,
                          this.framesDecoded);
    for (;;) {
      const status = this.guard(() => this.wasm._ltmc_decoder_next_frame(this.handle, this.frameBuffer, needed));
      if (status === Status.OK) {
        xyz.set(new Float32Array(this.wasm.HEAPU8.buffer, this.frameBuffer, needed));
        this.frameReady = true;
        this.framesDecoded++;
        return true;
      }
      if (status === Status.END) {
        if (!this.info.frameCount) this.readInfo();  // an open-ended file's count is known at its end
        return false;
      }
      if (status !== Status.NEED_DATA) this.check(status);
      await this.pump();
    }
  }

  // Writes the vertex normals of the frame the last nextFrame gave into `normals` (a Float32Array of
  // at least 3 × vertexCount): area-weighted, as three.js's computeVertexNormals forms them. They
  // are computed in the module (ltmc_vertex_normals): its compiled code takes a fraction of what
  // the same loop takes in JavaScript before the engine has optimised it, as for a first frame.
  vertexNormals(normals) {
    const { vertexCount, faceCount } = this.info;
    if (!(normals instanceof Float32Array) || normals.length < vertexCount * 3 || !this.frameReady)
      throw new LtmcError(Status.INVALID_ARGUMENT, 'invalid argument',
                          this.frameReady ? `vertexNormals needs a Float32Array of ${vertexCount * 3}`
                            : 'no frame decoded since the file was opened or sought', this.framesDecoded);
    if (!this.normalBuffer) {
      this.faceBuffer = this.allocate(Math.max(faceCount * 12, 1));
      this.check(this.guard(() => this.wasm._ltmc_decoder_get_faces(this.handle, this.faceBuffer, faceCount * 3)));
      this.normalBuffer = this.allocate(vertexCount * 12);
    }
    this.check(this.guard(() => this.wasm._ltmc_vertex_normals(this.frameBuffer, vertexCount, this.faceBuffer, faceCount,
                                                                this.normalBuffer)));
    normals.set(new Float32Array(this.wasm.HEAPU8.buffer, this.normalBuffer, vertexCount * 3));
  }

  // The next nextFrame gives frame `frame`, bit-identical to a sequential decode. A stream is
  // read to its end first.
  async seek(frame) {
    this.frameReady = false;
    if (this.reader) {
      while (!this.streamDone) await this.pump();
      const whole = new Uint8Array(this.bytesReceived);
      let offset = 0;
      for (const chunk of this.chunks) whole.set(chunk, offset), (offset += chunk.length);
      this.releaseHandle();
      this.chunks = [];
      this.reader = null;
      this.openMemory(whole);
      this.framesDecoded = 0;  // reopened at the start, whether or not the seek below succeeds
    }
    this.check(this.guard(() => this.wasm._ltmc_decoder_seek(this.handle, frame)));
    this.framesDecoded = frame;
  }

  // A copy of the whole file's bytes; a stream is read to its end first (without disturbing
  // nextFrame, which reads from what has been pushed).
  async fileBytes() {
    if (this.reader) {
      while (!this.streamDone) await this.pump();
      const whole = new Uint8Array(this.bytesReceived);
      let offset = 0;
      for (const chunk of this.chunks) whole.set(chunk, offset), (offset += chunk.length);
      return whole;
    }
    return this.wasm.HEAPU8.slice(this.memory, this.memory + this.byteLength);
  }

  close() {
    if (this.reader && !this.streamDone) this.reader.cancel().catch(() => {});
    this.releaseHandle();
  }

  // ---- internals ----

  // Runs an opening step; if it fails, the decoder's memory goes back to the module before the
  // error reaches the caller, who never got a decoder to close.
  async closeOnError(step) {
    try {
      await step();
      return this;
    } catch (error) {
      this.close();
      throw error;
    }
  }

  openMemory(bytes) {
    this.memory = this.allocate(Math.max(bytes.length, 1));
    this.wasm.HEAPU8.set(bytes, this.memory);
    this.byteLength = bytes.length;
    this.bytesReceived = bytes.length;
    this.openWith((out) => this.wasm._ltmc_decoder_open_memory_with(this.memory, bytes.length, 0, out));
    this.readInfo();
  }

  openPush(reader) {
    this.reader = reader;
    this.streamDone = false;
    this.openWith((out) => this.wasm._ltmc_decoder_open_push(0, out));
  }

  // ltmc.h hands out a decoder also when open fails, so that its message can be read.
  openWith(open) {
    const out = this.allocate(4);
    let status;
    try {
      status = this.guard(() => open(out));
      this.handle = this.wasm.HEAPU32[out >> 2];
    } finally {
      this.wasm._free(out);
    }
    if (!this.handle) throw new LtmcError(Status.OUT_OF_MEMORY, 'out of memory', '', 0);
    this.check(status);
  }

  async waitForInfo() {
    for (;;) {
      const status = this.tryReadInfo();
      if (status === Status.OK) return;
      if (status !== Status.NEED_DATA) this.check(status);
      await this.pump();
    }
  }

  readInfo() {
    this.check(this.tryReadInfo());
  }

  tryReadInfo() {
    const pointer = this.allocate(INFO_SIZE);
    try {
      const status = this.guard(() => this.wasm._ltmc_decoder_get_info(this.handle, pointer));
      if (status !== Status.OK) return status;
      const u32 = new Uint32Array(this.wasm.HEAPU8.buffer, pointer, 9);
      const f32 = new Float32Array(this.wasm.HEAPU8.buffer, pointer, 9);
      this.info = {
        vertexCount: u32[0], faceCount: u32[1], frameCount: u32[2], fps: f32[3], gopLength: u32[4],
        versionMajor: u32[5], versionMinor: u32[6], faceOrder: u32[7], uvCount: u32[8],
      };
    } finally {
      this.wasm._free(pointer);
    }
    this.frameCapacity = this.info.vertexCount * 3;
    if (!this.frameBuffer) this.frameBuffer = this.allocate(this.frameCapacity * 4);
    return Status.OK;
  }

  // Push mode: hands the next piece of the stream to the decoder, or tells it the end. One read at
  // a time: a second caller waits for the read in progress (its caller then looks again).
  pump() {
    if (!this.pumping) this.pumping = this.pumpOnce().finally(() => (this.pumping = null));
    return this.pumping;
  }

  async pumpOnce() {
    if (!this.reader || this.streamDone)
      throw new LtmcError(Status.STATE, 'call not valid in this decoder state', 'no more data to wait for',
                          this.framesDecoded);
    let piece;
    try {
      piece = await this.reader.read();
    } catch (error) {
      throw new LtmcError(Status.IO, 'input/output error', `the stream failed: ${error.message}`, this.framesDecoded);
    }
    if (piece.done) {
      this.streamDone = true;
      if (!this.byteLength) this.byteLength = this.bytesReceived;  // no Content-Length: now it is known
      this.check(this.wasm._ltmc_decoder_push_end(this.handle));
      return;
    }
    const bytes = piece.value;
    this.chunks.push(bytes);
    this.bytesReceived += bytes.length;
    const pointer = this.allocate(Math.max(bytes.length, 1));
    try {
      this.wasm.HEAPU8.set(bytes, pointer);
      this.check(this.guard(() => this.wasm._ltmc_decoder_push(this.handle, pointer, bytes.length)));
    } finally {
      this.wasm._free(pointer);
    }
  }

  allocate(size) {
    const pointer = this.wasm._malloc(size);
    if (!pointer) throw new LtmcError(Status.OUT_OF_MEMORY, 'out of memory', `${size} bytes`, this.framesDecoded);
    return pointer;
  }

  // A call into the module. A WebAssembly trap (which the C API's checks should make impossible)
  // becomes an LtmcError too, so a page never sees anything else.
  guard(call) {
    if (this.failed) throw this.failed;
    try {
      return call();
    } catch (error) {
      this.failed = new LtmcError(Status.MALFORMED, 'internal error', `the decoder stopped: ${error.message}`,
                                  this.framesDecoded);
      throw this.failed;
    }
  }

  check(status) {
    if (status >= 0) return status;
    const name = this.wasm.UTF8ToString(this.wasm._ltmc_status_string(status));
    const message = this.handle ? this.wasm.UTF8ToString(this.wasm._ltmc_decoder_error_message(this.handle)) : '';
    throw new LtmcError(status, name, message, this.framesDecoded);
  }

  releaseHandle() {
    if (this.handle) this.wasm._ltmc_decoder_close(this.handle);
    if (this.memory) this.wasm._free(this.memory);
    for (const pointer of [this.frameBuffer, this.faceBuffer, this.normalBuffer]) if (pointer) this.wasm._free(pointer);
    this.handle = this.memory = this.frameBuffer = this.faceBuffer = this.normalBuffer = 0;
  }
}

// Every frame of the file at `url`, as one ArrayBuffer of float32 x y z per vertex, frames back to
// back: exactly what `ltmc-dec --stream` writes. Rejects with an LtmcError on a damaged file.
export async function decodeAll(url, options = {}) {
  const decoder = await LtmcDecoder.fromUrl(url, options);
  try {
    const { vertexCount, frameCount } = decoder.getInfo();
    const frameFloats = vertexCount * 3;
    // An open-ended file (a live stream, frameCount 0) gives its count at its end: grow as it comes.
    let all = new Float32Array(frameFloats * Math.max(frameCount, 1));
    const frame = new Float32Array(frameFloats);
    let count = 0;
    while (await decoder.nextFrame(frame)) {
      if (frameCount && count === frameCount)
        throw new LtmcError(Status.MALFORMED, 'malformed data', 'more frames than the header says', count);
      if ((count + 1) * frameFloats > all.length) {
        const grown = new Float32Array(all.length * 2);
        grown.set(all);
        all = grown;
      }
      all.set(frame, count++ * frameFloats);
    }
    return all.buffer.slice(0, count * frameFloats * 4);
  } finally {
    decoder.close();
  }
}
