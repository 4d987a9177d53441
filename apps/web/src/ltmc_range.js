// Seeking by HTTP range requests, for the decoding worker (ltmc_worker.js). A video player's way: read
// the seek index (sidx, spec §3.5) from the file's end, then only the GOP that holds the frame asked
// for, and decode from its key frame.
//
// The decoder is the ordinary memory decoder, over a buffer of the file's size in which only the
// fetched ranges are filled: the start (header, SEQH, the connectivity and what the stream had
// brought), the end (sidx, FEND) and the GOPs asked for. The rest stays zero, so a chunk read from
// there fails its CRC (R6) instead of being misread. Before a frame is decoded its GOP is fetched,
// and the next one as well when the frame is its GOP's last; the one after is fetched ahead. Key
// frames that the decoder passes on its way back to the vertex map in force are stood in for by
// placeholders with their real frame index and flags (see placeholder).
import { LtmcDecoder, LtmcError, Status } from './ltmc.js';

const TAIL_BYTES = 4096;  // read from the end to find FEND and sidx (sidx: a few bytes per GOP), more if needed

// Thrown when the server answers a range request with the whole file (200): no range support.
export class NoRangeSupport extends Error {}

// CRC-32C (Castagnoli, reflected 0x82F63B78), as chunks carry it (spec §1).
const CRC_TABLE = (() => {
  const table = new Uint32Array(256);
  for (let i = 0; i < 256; ++i) {
    let c = i;
    for (let k = 0; k < 8; ++k) c = c & 1 ? (c >>> 1) ^ 0x82f63b78 : c >>> 1;
    table[i] = c >>> 0;
  }
  return table;
})();
function crc32c(bytes) {
  let crc = 0xffffffff;
  for (const b of bytes) crc = CRC_TABLE[(crc ^ b) & 0xff] ^ (crc >>> 8);
  return (crc ^ 0xffffffff) >>> 0;
}

const fourCC = (bytes, at) => String.fromCharCode(bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]);
const u32 = (bytes, at) => (bytes[at] | (bytes[at + 1] << 8) | (bytes[at + 2] << 16) | (bytes[at + 3] << 24)) >>> 0;

// sidx's entries as {frame, offset}: n, then per KEYF the increases of its frame and byte offset.
function parseSeekIndex(payload) {
  let at = 0;
  const varint = () => {
    let value = 0, scale = 1, byte;
    do {
      if (at >= payload.length) throw new Error('sidx is cut short');
      byte = payload[at++];
      value += (byte & 0x7f) * scale;
      scale *= 128;
    } while (byte & 0x80);
    return value;
  };
  const count = varint(), entries = [];
  let frame = 0, offset = 0;
  for (let i = 0; i < count; ++i) entries.push({ frame: (frame += varint()), offset: (offset += varint()) });
  return entries;
}

export class RangeFile {
  // `prefix`: the bytes from the start of the file that the stream has brought. Returns a RangeFile
  // with its seek index read, or throws NoRangeSupport.
  static async open({ url, headers, credentials, size, prefix }) {
    const file = new RangeFile(url, headers, credentials, size);
    file.write(0, prefix);
    // The end of the file: 4 KB, or 1 MB if the seek index starts before that.
    for (const length of [TAIL_BYTES, 1 << 20]) {
      const tailStart = Math.max(0, size - length);
      const tail = await file.fetchRange(tailStart, size);
      file.write(tailStart, tail);
      const fend = tail.length - 16;
      if (fend < 0 || fourCC(tail, fend) !== 'FEND')
        throw new LtmcError(Status.MALFORMED, 'malformed data', 'the file does not end with FEND', 0);
      // sidx ends where FEND begins: find its header, whose length reaches exactly there.
      for (let p = fend - 12; p >= 0; --p)
        if (tail[p] === 0x73 && fourCC(tail, p) === 'sidx' && u32(tail, p + 4) === fend - p - 12) {
          file.keyFrames = parseSeekIndex(tail.subarray(p + 8, fend - 4));
          file.indexStart = tailStart + p;
          return file;
        }
      if (tailStart === 0) break;
    }
    throw new NoRangeSupport('the file has no seek index near its end');
  }

  constructor(url, headers, credentials, size) {
    this.url = url;
    this.headers = headers;
    this.credentials = credentials;
    this.size = size;
    this.bytes = new Uint8Array(size);  // until a decoder holds the copy it reads
    this.decoder = null;
    this.present = [];                  // filled [start, end) ranges, sorted, disjoint
    this.gops = new Map();              // GOP number -> Promise of its bytes being in place
    this.fetchedBytes = 0;              // bytes brought by range requests
  }

  async fetchRange(start, end) {
    const response = await fetch(this.url, { headers: { ...this.headers, Range: `bytes=${start}-${end - 1}` },
                                             credentials: this.credentials });
    if (response.status === 200) {
      response.body?.cancel().catch(() => {});
      throw new NoRangeSupport('the server answers range requests with the whole file');
    }
    if (response.status !== 206)
      throw new LtmcError(Status.IO, 'input/output error', `${this.url}: HTTP ${response.status} for bytes ${start}-${end - 1}`, 0);
    const got = new Uint8Array(await response.arrayBuffer());
    if (got.length !== end - start)
      throw new LtmcError(Status.IO, 'input/output error', `${this.url}: ${got.length} bytes for a range of ${end - start}`, 0);
    this.fetchedBytes += got.length;
    return got;
  }

  has(start, end) {
    return this.present.some(([a, b]) => a <= start && end <= b);
  }

  write(start, bytes) {
    if (!bytes.length) return;
    if (this.decoder) this.decoder.wasm.HEAPU8.set(bytes, this.decoder.memory + start);
    else this.bytes.set(bytes, start);
    const merged = [];
    let [s, e] = [start, start + bytes.length];
    for (const [a, b] of this.present) {
      if (b < s || a > e) merged.push([a, b]);
      else (s = Math.min(s, a)), (e = Math.max(e, b));
    }
    merged.push([s, e]);
    this.present = merged.sort((x, y) => x[0] - y[0]);
  }

  // The memory decoder over the buffer; from now on, fetched bytes go into its copy.
  async openDecoder() {
    const decoder = await LtmcDecoder.fromArrayBuffer(this.bytes.buffer);
    this.decoder = decoder;
    this.bytes = null;
    return decoder;
  }

  gopOf(frame) {
    let k = 0;
    while (k + 1 < this.keyFrames.length && this.keyFrames[k + 1].frame <= frame) k++;
    return k;
  }

  gopRange(k) {
    return [this.keyFrames[k].offset, k + 1 < this.keyFrames.length ? this.keyFrames[k + 1].offset : this.indexStart];
  }

  peek(start, length) {
    return this.decoder ? this.decoder.wasm.HEAPU8.slice(this.decoder.memory + start, this.decoder.memory + start + length)
                        : this.bytes.slice(start, start + length);
  }

  // The first 13 bytes of KEYF j (type, length, frame index, flags), from what is in place or
  // fetched (then not kept, as a placeholder may go there).
  async keyFrameHeader(j) {
    const at = this.keyFrames[j].offset;
    return this.has(at, at + 13) ? this.peek(at, 13) : this.fetchRange(at, at + 13);
  }

  // Where KEYF j is not in place: a chunk with its frame index and flags alone, and a valid CRC.
  // The decoder's seek reads only these fields of the key frames it passes on its way back to the
  // latest vertex map (spec §3.5). The range stays marked missing: if GOP j is asked for, its real
  // bytes replace the placeholder.
  placeholder(j, header) {
    const at = this.keyFrames[j].offset;
    if (this.has(at, at + 12 + u32(header, 4))) return;
    const chunk = new Uint8Array(17);
    chunk.set(header.subarray(0, 4));                        // "KEYF"
    chunk.set([5, 0, 0, 0], 4);                               // length: frame index and flags
    chunk.set(header.subarray(8, 13), 8);                     // frame index, flags
    const crc = crc32c(chunk.subarray(0, 13));
    chunk.set([crc & 0xff, (crc >>> 8) & 0xff, (crc >>> 16) & 0xff, crc >>> 24], 13);
    if (this.decoder) this.decoder.wasm.HEAPU8.set(chunk, this.decoder.memory + at);
    else this.bytes.set(chunk, at);
  }

  // Fetches GOP k once. If its KEYF has no vertex map (flag bit 0), the decoder reads the KEYFs
  // before it, back to the latest that has one, whose map applies (spec §3.5): that one is fetched
  // whole; for those between, their headers (8 at a time) give placeholders.
  loadGop(k) {
    if (k < 0 || k >= this.keyFrames.length) return Promise.resolve();
    if (!this.gops.has(k)) {
      const [start, end] = this.gopRange(k);
      const loading = (async () => {
        if (!this.has(start, end)) this.write(start, await this.fetchRange(start, end));
        if (this.peek(start + 12, 1)[0] & 1) return;
        for (let j = k - 1; j >= 0; j -= 8) {
          const batch = Array.from({ length: Math.min(8, j + 1) }, (_, i) => j - i);
          const headers = await Promise.all(batch.map((i) => this.keyFrameHeader(i)));
          for (let b = 0; b < batch.length; ++b) {
            const at = this.keyFrames[batch[b]].offset;
            if (fourCC(headers[b], 0) !== 'KEYF' || u32(headers[b], 8) !== this.keyFrames[batch[b]].frame)
              throw new LtmcError(Status.MALFORMED, 'malformed data', `the seek index names no KEYF at byte ${at}`, 0);
            if (!(headers[b][12] & 1)) {
              this.placeholder(batch[b], headers[b]);
              continue;
            }
            const chunkEnd = at + 12 + u32(headers[b], 4);
            if (!this.has(at, chunkEnd)) this.write(at, await this.fetchRange(at, chunkEnd));
            return;
          }
        }
        throw new LtmcError(Status.MALFORMED, 'malformed data', `no key frame up to frame ${this.keyFrames[k].frame} has a vertex map`, 0);
      })();
      loading.catch(() => this.gops.delete(k));  // a failed fetch may be tried again
      this.gops.set(k, loading);
    }
    return this.gops.get(k);
  }

  // Every GOP (for toMorphAnimation, which decodes the whole file).
  async loadAll() {
    for (let k = 0; k < this.keyFrames.length; ++k) await this.loadGop(k);
  }

  // Before frame `frame` is decoded: its GOP, the next one if `frame` ends its GOP (the decoder
  // reads the next chunk's header), and the one after ahead of need.
  async ensure(frame) {
    const k = this.gopOf(frame);
    const ends = k + 1 < this.keyFrames.length && this.keyFrames[k + 1].frame === frame + 1;
    await this.loadGop(k);
    const ahead = this.loadGop(k + 1);  // only once this GOP is in: it does not share the link with it
    ahead.catch(() => {});
    if (ends) await ahead;
  }
}
