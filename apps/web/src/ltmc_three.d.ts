// Type declarations of ltmc_three.js (`ltmc/three`): LTMCLoader and LTMCSequence for three.js.
import { AnimationClip, BufferAttribute, BufferGeometry, EventDispatcher, Loader, LoadingManager, Mesh,
         MeshStandardMaterial } from 'three';
import { LtmcError, LtmcInfo } from './ltmc.js';

export { LtmcError };

export interface LTMCSequenceEventMap {
  /** A frame has been put into the geometry. */
  frame: { frame: number };
  /** The worker has decoded the last frame (then, with loop, it starts again from frame 0). */
  end: {};
  /** The file cannot be decoded further; the frames before stay playable until dispose(). */
  error: { error: LtmcError | Error };
}

/** One animated mesh. Its positions and normals change in `mesh.geometry` as it plays. */
export declare class LTMCSequence extends EventDispatcher<LTMCSequenceEventMap> {
  /**
   * An indexed BufferGeometry (position, normal, and uv for a file with texture coordinates), with a
   * default MeshStandardMaterial; frustumCulled is off.
   */
  readonly mesh: Mesh<BufferGeometry, MeshStandardMaterial>;
  readonly geometry: BufferGeometry;
  readonly info: LtmcInfo | null;
  /** 0 for an open-ended (live) file until its end has arrived. */
  readonly frameCount: number;
  readonly fps: number;
  /** The file's vertices. */
  readonly vertexCount: number;
  /** The geometry's: more than the file's where texture coordinates have seams (a copy per further uv). */
  readonly geometryVertexCount: number;
  readonly faceCount: number;
  /** The frame now in the geometry. */
  readonly currentFrame: number;
  readonly playing: boolean;
  /** Start again from frame 0 after the last frame (default true); set with setLoop. */
  readonly loop: boolean;
  readonly error: LtmcError | Error | null;
  /** Frames handed over by the worker, and frames put into the geometry. */
  readonly framesReceived: number;
  readonly framesShown: number;
  /** Bytes of the file downloaded so far, and its size once known (0 before, and for parse()). */
  readonly bytesReceived: number;
  readonly byteLength: number;
  /** The worker's milliseconds for the latest frame: decoding (with any wait for its bytes), then normals. */
  readonly lastDecodeMs: number;
  readonly lastNormalsMs: number;
  /**
   * When the first frame's steps ended, in performance.now() milliseconds: start (load() called),
   * worker, compiled, open, response, wasm, info (header and key frame decoded), frame.
   */
  readonly timings: Record<string, number>;

  play(): this;
  pause(): this;
  setLoop(loop: boolean): this;
  /** Call from the render loop: shows the frame due at the file's rate after `deltaSeconds` more. */
  update(deltaSeconds: number): this;
  /**
   * Resolves once `frame`'s positions and normals are in the geometry, and `currentFrame` is `frame`,
   * wherever it is called: before the first frame (onLoad then comes with this frame), in onLoad or
   * a 'frame' listener, while playing. Rejects with a RangeError for a frame outside the file; the
   * sequence goes on (called before the header has arrived: once it has, from frame 0; past the end
   * of an open-ended file, whose count is not known before its end: once the end has arrived, from
   * its last frame). Rejects with a DOMException named 'AbortError' when a later seek() supersedes it
   * before its frame is shown; with an Error after dispose() (or the loader's), and with the
   * sequence's error if decoding fails.
   */
  seek(frame: number): Promise<this>;
  /**
   * For short clips, what three.js's MDDLoader gives: every frame as a morph target (and its normals)
   * and a clip for an AnimationMixer (frame i at i / fps). Rejects with a RangeError, saying so, when
   * that would take more than `maxBytes` (default 256 MiB).
   */
  toMorphAnimation(options?: { maxBytes?: number; normals?: boolean }):
    Promise<{ morphTargets: BufferAttribute[]; morphNormals: BufferAttribute[] | null; clip: AnimationClip }>;
  /**
   * Ends decoding (the worker session) and frees the geometry and the default material. Pending
   * seek() and toMorphAnimation() calls reject; before the first frame, onError gets a DOMException
   * named 'AbortError' (so loadAsync and parse reject, and the loading manager's item ends).
   */
  dispose(): void;
}

export declare class LTMCLoader extends Loader<LTMCSequence> {
  constructor(manager?: LoadingManager);
  /** A folder serving ltmc_worker.js, ltmc_range.js, ltmc.js, ltmc_wasm.js and ltmc_wasm.wasm (default: beside ltmc_three.js). */
  setDecoderPath(path: string): this;
  /** At most this many Web Workers (default 4); sequences beyond share them. */
  setWorkerLimit(limit: number): this;
  /** Frames decoded ahead of the one shown, per sequence (default 4). */
  setRingSize(frames: number): this;
  /**
   * Whether seek() may use HTTP range requests (default true): a seek past what the stream has brought
   * fetches the seek index from the file's end and then that frame's GOP, where the server answers
   * range requests; elsewhere it waits for the whole file.
   */
  setRangeRequests(enabled: boolean): this;
  /**
   * Gets the decoder ready before the first load() (load() does it too): compiles the WebAssembly
   * and starts a worker that runs it once on a tiny built-in file, so that the first frame does not
   * wait for the code to compile. The worker ends with dispose(), or with the first sequence it decodes.
   */
  preload(): this;
  /**
   * `onLoad` once the first frame is in the geometry (the rest is still downloading). `onError` gets
   * an LtmcError for a damaged file, also after onLoad, once the frames before the damage are in.
   */
  load(url: string, onLoad?: (sequence: LTMCSequence) => void, onProgress?: (event: ProgressEvent) => void,
       onError?: (error: unknown) => void): LTMCSequence;
  /**
   * Resolves at onLoad, rejects with an error before it. An error after it (damage further on) is
   * the sequence's 'error' event and `error`; it is logged with console.error if nothing listens.
   */
  loadAsync(url: string, onProgress?: (event: ProgressEvent) => void): Promise<LTMCSequence>;
  /** A whole file in memory; the buffer is transferred to a worker. Settles as loadAsync. */
  parse(buffer: ArrayBuffer, onLoad?: (sequence: LTMCSequence) => void, onError?: (error: unknown) => void): Promise<LTMCSequence>;
  /**
   * Ends every worker; sequences keep the frame they show and stop. What they had pending settles:
   * loads before their first frame get an AbortError in onError, seeks and toMorphAnimation reject.
   */
  dispose(): this;
  /** Web Workers running now. */
  readonly workerCount: number;
}
