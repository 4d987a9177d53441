// LTMCLoader: .ltmc files in three.js, with three.js's loader conventions (as DRACOLoader's).
//
//   const loader = new LTMCLoader();
//   loader.load('crane.ltmc', (sequence) => { scene.add(sequence.mesh); sequence.play(); });
//   // in the render loop: sequence.update(clock.getDelta());
//
// Decoding runs in Web Workers (ltmc_worker.js): a worker fetches the file, decodes it as its bytes
// arrive, computes each frame's normals, and transfers positions and normals to the main thread,
// which only copies them into the geometry. onLoad is called as soon as the first frame is in the
// geometry, while the rest of the file is still downloading. A seek past what has arrived uses
// range requests where the server answers them (ltmc_range.js).
import { AnimationClip, Box3, BufferAttribute, BufferGeometry, DoubleSide, DynamicDrawUsage, EventDispatcher, Loader, Mesh,
         MeshStandardMaterial, NumberKeyframeTrack, Sphere, Vector3 } from 'three';
import { LtmcError, Status } from './ltmc.js';
import { startLTMCWorker, takePreloadedWorker } from './ltmc_preload.js';

const DEFAULT_WORKER_LIMIT = 4;
const DEFAULT_RING = 4;  // frames decoded ahead of the one shown, per sequence
const DEFAULT_MORPH_BYTES = 256 * 1024 * 1024;

// Web Workers shared by one loader's sequences: up to `limit` of them, each running the sequences
// given to it in turn. A worker with no sequence left is ended, so that none keeps running (or
// holds a file's bytes) after its sequences are disposed or have failed.
class WorkerPool {
  constructor() {
    this.limit = DEFAULT_WORKER_LIMIT;
    this.decoderPath = '';
    this.workers = [];  // { worker, sessions: Map(id -> LTMCSequence) }
  }

  // Starts a worker, which compiles and instantiates the module and warms its code up: the first
  // load() then waits for none of it.
  preload() {
    if (!this.workers.length) this.createWorker();
  }

  // Another decoder path: the workers started from the old one are not used again.
  setDecoderPath(path) {
    if (path === this.decoderPath) return;
    this.decoderPath = path;
    for (const record of this.workers.filter((r) => r.sessions.size === 0)) this.end(record);
  }

  // A worker preloaded from this decoder path (ltmc_preload.js), or a new one.
  createWorker() {
    const { worker, createdAt } = takePreloadedWorker(this.decoderPath) ?? startLTMCWorker(this.decoderPath);
    const record = { worker, sessions: new Map(), createdAt };
    worker.onmessage = ({ data }) => record.sessions.get(data.id)?.receive(data);
    worker.onerror = (event) => {
      event.preventDefault?.();
      const error = new Error(`the LTMC worker failed: ${event.message ?? 'it could not be loaded'}`);
      for (const sequence of [...record.sessions.values()]) sequence.fail(error);
      this.end(record);
    };
    this.workers.push(record);
    return record;
  }

  // The worker for a new sequence: a new one while under the limit, else the least busy.
  acquire(sequence) {
    const idle = this.workers.find((r) => r.sessions.size === 0);
    const record = idle ?? (this.workers.length < this.limit ? this.createWorker()
      : this.workers.reduce((a, b) => (b.sessions.size < a.sessions.size ? b : a)));
    record.sessions.set(sequence.id, sequence);
    return record;
  }

  release(record, id) {
    if (!record.sessions.delete(id)) return;
    record.worker.postMessage({ type: 'close', id });
    if (record.sessions.size === 0) this.end(record);
  }

  end(record) {
    record.worker.terminate();
    this.workers = this.workers.filter((r) => r !== record);
  }

  get workerCount() {
    return this.workers.length;
  }

  // Ends every worker. Their sequences keep the frame they show; what they had pending settles
  // (LTMCSequence.abort), so that no load, seek or toMorphAnimation waits for ever.
  dispose() {
    for (const record of [...this.workers]) {
      for (const sequence of [...record.sessions.values()])
        sequence.abort(new DOMException('the loader was disposed before the first frame was shown', 'AbortError'),
                       new Error('the loader has been disposed'));
      record.worker.terminate();
    }
    this.workers = [];
  }
}

let nextId = 1;

function baseUrl() {
  return globalThis.document?.baseURI ?? globalThis.location?.href;
}

// One animated mesh, as LTMCLoader gives it. `mesh` is in the scene's hands; the sequence puts each
// frame's positions and normals into mesh.geometry. Events: 'frame' {frame}, 'end', 'error' {error}.
export class LTMCSequence extends EventDispatcher {
  constructor(pool, callbacks, ring) {
    super();
    this.id = nextId++;
    this.pool = pool;
    this.callbacks = callbacks;
    this.ring = ring;
    this.geometry = new BufferGeometry();
    this.defaultMaterial = new MeshStandardMaterial({ color: 0xc9c2b8, roughness: 0.55, metalness: 0, side: DoubleSide });
    this.mesh = new Mesh(this.geometry, this.defaultMaterial);
    this.mesh.name = 'LTMCSequence';
    // The positions change every frame, so bounds computed from one frame would go stale.
    this.mesh.frustumCulled = false;
    this.info = null;
    this.frameCount = 0;      // 0 for an open-ended (live) file until its end has arrived
    this.fps = 0;
    this.vertexCount = 0;       // the file's; the geometry has more where texture coordinates have seams
    this.geometryVertexCount = 0;
    this.faceCount = 0;
    this.currentFrame = -1;   // the frame in the geometry
    this.playing = false;
    this.loop = true;
    this.error = null;
    this.framesReceived = 0;  // frames the worker has handed over (the first one, then what play needs)
    this.framesShown = 0;
    this.bytesReceived = 0;
    this.byteLength = 0;      // the file's size, once known
    this.lastDecodeMs = 0;    // the worker's time for the latest frame: decoding, then normals
    this.lastNormalsMs = 0;
    // When the first frame's steps ended, in ms of the page's clock: load() (start), the worker
    // created (worker; before start if preloaded), the module instantiated in it (compiled) and its
    // warm-up done (warm), the session opened there (open), the response's headers (response), the
    // session going on with the module (wasm), the header and first key frame decoded (info), the
    // first frame handed over (frame).
    this.timings = { start: performance.now() };
    this.queue = [];          // decoded frames not yet shown, in order
    this.token = 0;           // the latest seek's; frames from before it are given back unshown
    this.awaitingShow = true; // the next frame of this token goes straight into the geometry
    this.clock = 0;           // frames due but not yet shown (fractional)
    this.seeks = [];          // pending seek()s: { frame, token (null until sent), resolve, reject }
    this.loaded = false;
    this.disposed = false;
    this.record = null;
    this.waiting = null;
  }

  open(message, transfer = []) {
    this.record = this.pool.acquire(this);
    this.timings.worker = this.record.createdAt;
    this.record.worker.postMessage({ type: 'open', id: this.id, ring: this.ring, loop: this.loop, ...message }, transfer);
  }

  // Starts the download here, while the worker starts, and hands its body over to the worker.
  openUrl(message) {
    this.record = this.pool.acquire(this);
    this.timings.worker = this.record.createdAt;
    const opening = { type: 'open', id: this.id, ring: this.ring, loop: this.loop, ...message };
    this.waiting = [];  // messages (a seek) given before the worker has the session: sent after it
    fetch(message.url, { headers: message.headers, credentials: message.credentials }).then((response) => {
      if (!this.record) return void response.body?.cancel().catch(() => {});  // disposed meanwhile
      const started = { ...opening, status: response.status, total: Number(response.headers.get('Content-Length')) || 0,
                        encoding: response.headers.get('Content-Encoding') };
      try {
        this.record.worker.postMessage({ ...started, body: response.body }, [response.body]);
      } catch {
        response.body?.cancel().catch(() => {});  // no transferable streams here: the worker fetches
        this.record.worker.postMessage(opening);
      }
      for (const [queued, transfer] of this.waiting.splice(0)) this.record.worker.postMessage(queued, transfer);
      this.waiting = null;
    }, (error) => this.fail(new LtmcError(Status.IO, 'input/output error', `${message.url}: ${error.message}`, 0)));
  }

  post(message, transfer = []) {
    if (!this.record) return;
    if (this.waiting) this.waiting.push([{ id: this.id, ...message }, transfer]);
    else this.record.worker.postMessage({ id: this.id, ...message }, transfer);
  }

  play() {
    if (this.error) return this;
    if (!this.playing) this.clock = 0;
    this.playing = true;
    return this;
  }

  pause() {
    this.playing = false;
    return this;
  }

  setLoop(loop) {
    this.loop = loop;
    this.post({ type: 'loop', loop });
    return this;
  }

  // Call from the render loop with the seconds since the last call: shows the frame due at the
  // file's rate. A frame that is not decoded yet holds the picture (no catching up in a rush); a
  // main thread that fell behind skips to the latest frame due.
  update(deltaSeconds) {
    if (!this.playing || this.awaitingShow) return this;
    if (this.error && !this.queue.length) return this.pause();
    this.clock += deltaSeconds * (this.fps || 30);
    let next = null;
    while (this.clock >= 1 && this.queue.length) {
      if (next) this.give(next);
      next = this.queue.shift();
      this.clock -= 1;
    }
    if (this.clock > 1) this.clock = 1;
    if (next) this.show(next);
    return this;
  }

  // Resolves once `frame` is in mesh.geometry (positions and normals), wherever it is called from:
  // before the first frame (which is then this one), in onLoad, in a 'frame' listener, while playing.
  // A seek() superseded by a later one before its frame was shown rejects with a DOMException named
  // 'AbortError' (as a media element's play() does when interrupted), so that no promise resolves
  // with another frame in the geometry than its own. dispose() and a decoding error reject it too.
  seek(frame) {
    if (this.error) return Promise.reject(this.error);
    if (this.disposed || !this.record) return Promise.reject(new Error('the sequence has been disposed'));
    if (!Number.isInteger(frame) || frame < 0 || (this.frameCount && frame >= this.frameCount))
      return Promise.reject(new RangeError(`frame ${frame} is not in 0 … ${this.frameCount - 1}`));
    for (const older of this.seeks.splice(0))
      older.reject(new DOMException(`seek(${older.frame}) was superseded by seek(${frame}) before its frame was shown`,
                                    'AbortError'));
    return new Promise((resolve, reject) => {
      const pending = { frame, token: null, resolve, reject };
      this.seeks.push(pending);
      // Before the header is in, the frame count is not known: the seek is checked and sent then.
      if (this.info) this.sendSeek(pending);
    });
  }

  sendSeek(pending) {
    pending.token = ++this.token;
    for (const queued of this.queue) this.give(queued);
    this.queue = [];
    this.awaitingShow = true;
    this.clock = 0;
    this.post({ type: 'seek', frame: pending.frame, token: pending.token });
  }

  // For short clips: every frame as a morph target, as three.js's MDDLoader gives them, and a clip
  // that shows frame i at i / fps, for an AnimationMixer:
  //   geometry.morphAttributes.position = morphTargets; mesh.updateMorphTargets();
  //   mixer.clipAction(clip).play();
  // Resolves to { morphTargets, morphNormals, clip } (morphNormals null with { normals: false }).
  // Refuses, with a message, when it would take more than `maxBytes` (default 256 MiB).
  toMorphAnimation({ maxBytes = DEFAULT_MORPH_BYTES, normals = true } = {}) {
    if (this.error) return Promise.reject(this.error);
    if (!this.record || !this.info) return Promise.reject(new Error('toMorphAnimation: the sequence is not open'));
    const frames = this.frameCount, name = this.mesh.name;
    if (!frames)
      return Promise.reject(new Error('toMorphAnimation: the frame count is not known before the end of an open-ended file'));
    const bytes = frames * this.geometryVertexCount * 12 * (normals ? 2 : 1) + frames * frames * 4 + frames * 4;
    if (bytes > maxBytes)
      return Promise.reject(new RangeError(
        `toMorphAnimation: ${frames} frames of ${this.vertexCount} vertices would take ${bytes} bytes as morph targets, ` +
        `more than maxBytes (${maxBytes}); play the sequence with update() instead, or allow more`));
    const request = (this.morphRequests = (this.morphRequests ?? 0) + 1);
    this.post({ type: 'morph', request, normals });
    return new Promise((resolve, reject) => {
      (this.morphs ??= new Map()).set(request, { resolve, reject, name });
    });
  }

  morphDone(message) {
    const pending = this.morphs?.get(message.request);
    if (!pending) return;
    this.morphs.delete(message.request);
    if (message.error) {
      const e = message.error;
      return pending.reject(e.plain ? new Error(e.message)
        : Object.assign(new LtmcError(e.status, e.statusName, e.decoderMessage, e.framesDecoded), { message: e.message }));
    }
    const { frameCount: frames } = message, floats = 3 * this.geometryVertexCount;
    const split = (all, prefix) => Array.from({ length: frames }, (_, i) => {
      const attribute = new BufferAttribute(all.subarray(i * floats, (i + 1) * floats), 3);
      attribute.name = `${prefix}_${i}`;
      return attribute;
    });
    // As MDDLoader's: one track over all influences, frame i's key giving influence i alone.
    const times = new Float32Array(frames), values = new Float32Array(frames * frames);
    for (let i = 0; i < frames; ++i) (times[i] = i / (this.fps || 30)), (values[frames * i + i] = 1);
    const clip = new AnimationClip(pending.name, times[frames - 1], [new NumberKeyframeTrack('.morphTargetInfluences', times, values)]);
    pending.resolve({ morphTargets: split(message.positions, 'morph'),
                      morphNormals: message.normals ? split(message.normals, 'morphNormal') : null, clip });
  }

  dispose() {
    this.abort(new DOMException('the sequence was disposed before its first frame was shown', 'AbortError'),
               new Error('the sequence has been disposed'));
    this.geometry.dispose();
    this.defaultMaterial.dispose();
  }

  // ---- internals ----

  // Ends decoding for good (dispose, or the loader's dispose): pending seeks and toMorphAnimation
  // calls reject with `pendingError`, and a load that has not reached its first frame ends with
  // `loadError` in onError (so loadAsync and parse reject, and the loading manager's item ends).
  abort(loadError, pendingError) {
    if (this.disposed) return;
    this.disposed = true;
    this.detach();
    for (const { reject } of [...this.seeks.splice(0), ...(this.morphs?.values() ?? [])]) reject(pendingError);
    this.morphs?.clear();
    if (!this.loaded && !this.error) this.callbacks.onError?.(loadError);
  }

  // Ends decoding: the worker session is closed, the frame in the geometry stays.
  detach() {
    this.playing = false;
    this.queue = [];
    if (this.record) this.pool.release(this.record, this.id);
    this.record = null;
  }

  give(frame) {
    this.post({ type: 'give', positions: frame.positions, normals: frame.normals },
              [frame.positions.buffer, frame.normals.buffer]);
  }

  show(frame) {
    const position = this.geometry.getAttribute('position');
    const normal = this.geometry.getAttribute('normal');
    position.array.set(frame.positions);
    normal.array.set(frame.normals);
    position.needsUpdate = normal.needsUpdate = true;
    this.currentFrame = frame.index;
    this.framesShown++;
    this.give(frame);
    // The seek this frame answers is settled before anything else runs (a 'frame' listener, onLoad):
    // a seek() they make is a later one, answered by a later frame.
    for (const pending of this.seeks.filter((p) => p.token === frame.token)) {
      this.seeks.splice(this.seeks.indexOf(pending), 1);
      pending.resolve(this);
    }
    if (this.framesShown === 1) {
      // Bounds for culling and framing, from the first frame the worker decoded (it has gone over
      // its vertices already, and on the main thread that would take tens of ms for a large mesh).
      const b = this.firstBounds;
      if (b) {
        this.geometry.boundingBox = new Box3(new Vector3(b[0], b[1], b[2]), new Vector3(b[3], b[4], b[5]));
        this.geometry.boundingSphere = new Sphere(this.geometry.boundingBox.getCenter(new Vector3()), b[6]);
      } else {
        this.geometry.computeBoundingBox();
        this.geometry.computeBoundingSphere();
      }
    }
    this.dispatchEvent({ type: 'frame', frame: frame.index });
  }

  receive(message) {
    if (this.error) return;
    switch (message.type) {
      case 'progress':
        this.bytesReceived = message.loaded;
        this.byteLength = message.total;
        this.callbacks.onProgress?.(new ProgressEvent('progress', { loaded: message.loaded, total: message.total,
                                                                    lengthComputable: message.total > 0 }));
        break;
      case 'info': {
        const { info, faces, uv, geometryVertexCount } = message;
        this.info = info;
        Object.assign(this, { frameCount: info.frameCount, fps: info.fps, vertexCount: info.vertexCount,
                              faceCount: info.faceCount, geometryVertexCount });
        const floats = 3 * geometryVertexCount;
        this.geometry.setIndex(new BufferAttribute(faces, 1));
        if (uv) this.geometry.setAttribute('uv', new BufferAttribute(uv, 2));
        this.geometry.setAttribute('position', new BufferAttribute(new Float32Array(floats), 3).setUsage(DynamicDrawUsage));
        this.geometry.setAttribute('normal', new BufferAttribute(new Float32Array(floats), 3).setUsage(DynamicDrawUsage));
        // A seek() made before the header: now its frame can be checked against the count, and sent.
        for (const pending of this.seeks.filter((p) => p.token === null)) {
          if (this.frameCount && pending.frame >= this.frameCount) {
            this.seeks.splice(this.seeks.indexOf(pending), 1);
            pending.reject(new RangeError(`frame ${pending.frame} is not in 0 … ${this.frameCount - 1}`));
          } else {
            this.sendSeek(pending);
          }
        }
        break;
      }
      case 'frame':
        this.framesReceived++;
        this.lastDecodeMs = message.decodeMs;
        this.lastNormalsMs = message.normalsMs;
        this.bytesReceived = Math.max(this.bytesReceived, message.bytesReceived);
        this.firstBounds ??= message.bounds;
        if (message.timings)  // the worker's clock: since the page's time origin
          for (const [k, t] of Object.entries(message.timings))
            this.timings[k] = t - performance.timeOrigin;
        if (message.token !== this.token) return this.give(message);
        if (!this.awaitingShow) return void this.queue.push(message);
        this.awaitingShow = false;
        this.show(message);
        if (!this.loaded) {
          this.loaded = true;
          this.callbacks.onLoad?.(this);
        }
        break;
      case 'morph':
        this.morphDone(message);
        break;
      case 'seek-refused':  // past the end of an open-ended file; its frames go on from the last
        this.frameCount = message.frameCount;
        for (const pending of this.seeks.filter((p) => p.token === message.token)) {
          this.seeks.splice(this.seeks.indexOf(pending), 1);
          pending.reject(new RangeError(`frame ${pending.frame} is not in 0 … ${this.frameCount - 1}`));
        }
        break;
      case 'end':
        if (message.frameCount) this.frameCount = message.frameCount;
        this.dispatchEvent({ type: 'end' });
        break;
      case 'error': {
        const e = message.error;
        this.fail(e.plain ? new Error(e.message)
          : Object.assign(new LtmcError(e.status, e.statusName, e.decoderMessage, e.framesDecoded), { message: e.message }));
        break;
      }
    }
  }

  // The file cannot be decoded further: the worker session ends, and the error goes to onError, also
  // when onLoad has been called already (damage after the start). Frames received before it still
  // play (update), then playing stops.
  fail(error) {
    if (this.error || this.disposed) return;
    this.error = error;
    if (this.record) this.pool.release(this.record, this.id);
    this.record = null;
    for (const { reject } of [...this.seeks.splice(0), ...(this.morphs?.values() ?? [])]) reject(error);
    this.morphs?.clear();
    this.callbacks.onError?.(error);
    this.dispatchEvent({ type: 'error', error });
  }
}

// An error after the first frame that no promise can take any more: logged, as load() without
// onError does, unless the app listens to the sequence's 'error' event (three.js's EventDispatcher
// keeps its listeners in _listeners).
function unheard(sequence, error) {
  if (!sequence?._listeners?.error?.length && error?.name !== 'AbortError') console.error(error);
}

export class LTMCLoader extends Loader {
  constructor(manager) {
    super(manager);
    this.pool = new WorkerPool();
    this.ring = DEFAULT_RING;
    this.rangeRequests = true;
  }

  // A folder that holds ltmc_worker.js, ltmc_range.js, ltmc_warmup.js, ltmc.js, ltmc_wasm.js and
  // ltmc_wasm.wasm, for apps that serve them themselves; by default they are found beside this file.
  setDecoderPath(path) {
    this.pool.setDecoderPath(path);
    return this;
  }

  setWorkerLimit(limit) {
    this.pool.limit = Math.max(1, limit);
    return this;
  }

  // Frames decoded ahead of the one shown, per sequence (default 4).
  setRingSize(frames) {
    this.ring = Math.max(1, frames);
    return this;
  }

  // Whether seek() may use HTTP range requests (default true): a seek past what a stream has brought
  // fetches the file's seek index and that frame's GOP instead of waiting for the whole file.
  setRangeRequests(enabled) {
    this.rangeRequests = enabled;
    return this;
  }

  // Gets the decoder ready now, before the first load(): starts a worker that compiles and
  // instantiates the WebAssembly and runs it once on a tiny built-in file, so that the code a first
  // frame needs is compiled. The worker ends with dispose(), or with the first sequence it decodes.
  preload() {
    this.pool.preload();
    return this;
  }

  // onLoad(sequence) once the first frame is in sequence.mesh.geometry; onProgress(ProgressEvent) as
  // bytes arrive; onError(error) with an LtmcError when the file is damaged (also after onLoad, once
  // the frames before the damage have been handed over) or an Error when it cannot be fetched.
  load(url, onLoad, onProgress, onError) {
    let resolved = this.path !== undefined ? this.path + url : url;
    resolved = this.manager.resolveURL(resolved);
    this.manager.itemStart(resolved);
    const sequence = this.start({ onLoad, onProgress, onError }, resolved);
    sequence.openUrl({ url: new URL(resolved, baseUrl()).href, headers: { ...this.requestHeader },
                    credentials: this.withCredentials ? 'include' : 'same-origin', ranges: this.rangeRequests });
    return sequence;
  }

  // As three.js's Loader.loadAsync: resolves with the sequence at onLoad, rejects with an error
  // before it. An error after it (damage further on) cannot reject any more: it is the sequence's
  // 'error' event and `sequence.error`, and it is logged if nothing listens to that event.
  loadAsync(url, onProgress) {
    return new Promise((resolve, reject) => {
      let loaded = false;
      const sequence = this.load(url, (s) => ((loaded = true), resolve(s)), onProgress,
                                 (error) => (loaded ? unheard(sequence, error) : reject(error)));
    });
  }

  // Decodes a whole file held in memory (the buffer is transferred to the worker). Resolves with the
  // sequence once its first frame is in the geometry; rejects with an error before it (after it, as
  // for loadAsync). onLoad and onError, if given, are called as well.
  parse(buffer, onLoad, onError) {
    return new Promise((resolve, reject) => {
      let loaded = false;
      const sequence = this.start({
        onLoad: (s) => {
          loaded = true;
          resolve(s);  // first: an onLoad that throws leaves no promise waiting
          onLoad?.(s);
        },
        onError: (e) => (onError ? onError(e) : loaded ? unheard(sequence, e) : undefined, reject(e)),
      });
      sequence.bytesReceived = sequence.byteLength = buffer.byteLength;
      sequence.open({ buffer }, [buffer]);
    });
  }

  dispose() {
    this.pool.dispose();
    this.pool = Object.assign(new WorkerPool(), { limit: this.pool.limit, decoderPath: this.pool.decoderPath });
    return this;
  }

  get workerCount() {
    return this.pool.workerCount;
  }

  start(callbacks, item = null) {
    this.preload();
    let settled = false;
    const manager = this.manager;
    const done = () => !settled && item !== null && ((settled = true), manager.itemEnd(item));
    return new LTMCSequence(this.pool, {
      onLoad: (s) => (done(), callbacks.onLoad?.(s)),
      onProgress: callbacks.onProgress,
      onError: (e) => {
        if (!settled && item !== null) manager.itemError(item);
        done();
        if (callbacks.onError) callbacks.onError(e);
        else if (e?.name !== 'AbortError') console.error(e);  // an AbortError is the app's own dispose()
      },
    }, this.ring);
  }
}

export { LtmcError };
