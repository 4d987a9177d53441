// Type declarations of ltmc.js, LTMC's decoder as an ES module over WebAssembly.

/** The C status codes of ltmc.h (stable numbers). */
export declare const Status: Readonly<{
  OK: 0; END: 1; NEED_DATA: 2; INVALID_ARGUMENT: -1; IO: -2; NOT_LTMC: -3; VERSION: -4; TRUNCATED: -5;
  DAMAGED: -6; LIMIT: -7; MALFORMED: -8; OUT_OF_MEMORY: -9; STATE: -10;
}>;

/** Which order getFaces gives the triangles in: the input's, or the first key frame's (the default). */
export declare const FaceOrder: Readonly<{ INPUT: 0; KEY_FRAME: 1 }>;

export interface LtmcOptions {
  /** Where ltmc_wasm.wasm is; by default beside ltmc.js. */
  wasmUrl?: string;
  /** A module compiled already (compileLtmc), instantiated instead of fetching and compiling again. */
  wasmModule?: WebAssembly.Module | Promise<WebAssembly.Module>;
}

export interface LtmcInfo {
  vertexCount: number;
  faceCount: number;
  frameCount: number;
  fps: number;
  /** Informative: the encoder's key-frame interval. */
  gopLength: number;
  versionMajor: number;
  versionMinor: number;
  faceOrder: 0 | 1;
  /** Texture coordinate pairs in the file's table (format 1.5); 0: it has none. */
  uvCount: number;
}

/**
 * Thrown by every failing call: the C status, its name and the decoder's message. `message` says
 * what happened in words, then the decoder's message as the detail: "The file is damaged at byte
 * 74253: the data there does not match its checksum, so only its first 30 frames can be shown
 * (detail: KEYF chunk at byte 74253 is damaged (CRC mismatch))".
 */
export declare class LtmcError extends Error {
  readonly status: number;
  readonly statusName: string;
  /** What happened, in words, without the detail (for a page to show). */
  readonly summary: string;
  /** ltmc_decoder_error_message: the chunk, byte offset and frame where known. */
  readonly decoderMessage: string;
  /** Where the decoder found the damage (the "at byte N" of its message); null if it names none. */
  readonly byteOffset: number | null;
  /** Frames handed out before the error. */
  readonly framesDecoded: number;
}

/** The address of ltmc_wasm.wasm beside ltmc.js (a bundler rewrites it to the copy it emits). */
export declare function defaultWasmUrl(): string;

/** Compiles ltmc_wasm.wasm while it downloads (WebAssembly.compileStreaming where the server sends application/wasm). */
export declare function compileLtmc(url?: string, fetchOptions?: RequestInit): Promise<WebAssembly.Module>;

/** Loads the WebAssembly module (once). */
export declare function loadLtmc(options?: LtmcOptions): Promise<unknown>;

export declare class LtmcDecoder {
  /** A complete file in memory; seek works at once. */
  static fromArrayBuffer(buffer: ArrayBuffer, options?: LtmcOptions): Promise<LtmcDecoder>;
  /** Push mode: frames come out as the stream's bytes arrive. Resolves once the header is in. */
  static fromStream(stream: ReadableStream<Uint8Array>, options?: LtmcOptions): Promise<LtmcDecoder>;
  /** fetch(url), then fromStream on its body. */
  static fromUrl(url: string, options?: LtmcOptions): Promise<LtmcDecoder>;

  /** Bytes of the file received so far, and its size once known (0 before). */
  readonly bytesReceived: number;
  readonly byteLength: number;
  readonly framesDecoded: number;

  getInfo(): LtmcInfo;
  /** 3 × faceCount vertex indices (0-based), in the order info.faceOrder names. */
  getFaces(): Uint32Array;
  /**
   * The texture coordinates (format 1.5), the same for every frame, or null for a file without
   * them: `uvs`, u v per table entry (2 × uvCount), and `indices`, the table entry of each corner of
   * getFaces() (3 × faceCount). A vertex on a seam has corners with different entries.
   */
  getUvs(): { uvs: Float32Array; indices: Uint32Array } | null;
  /** Writes the next frame (x y z per vertex, the input's vertex order); false after the last one. */
  nextFrame(xyz: Float32Array): Promise<boolean>;
  /**
   * Writes the vertex normals of the frame the last nextFrame gave (x y z per vertex, unit length,
   * area-weighted as three.js's computeVertexNormals gives them).
   */
  vertexNormals(normals: Float32Array): void;
  /** The next nextFrame gives `frame`. A stream is read to its end first. */
  seek(frame: number): Promise<void>;
  /** A copy of the whole file; a stream is read to its end first. */
  fileBytes(): Promise<Uint8Array>;
  close(): void;
}

/** Every frame of the file at `url`: float32 x y z per vertex, frames back to back, as `ltmc-dec --stream`. */
export declare function decodeAll(url: string, options?: LtmcOptions): Promise<ArrayBuffer>;
