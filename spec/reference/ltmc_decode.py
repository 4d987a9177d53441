#!/usr/bin/python3
"""An independent LTMC decoder, written from spec/ltmc-format.md (version 1.5, then 1.6-1.8's new
text) alone.

    /usr/bin/python3 spec/reference/ltmc_decode.py IN.ltmc > OUT.raw
    /usr/bin/python3 spec/reference/ltmc_decode.py - < IN.ltmc > OUT.raw
    /usr/bin/python3 spec/reference/ltmc_decode.py --check-sidx IN.ltmc

writes what `ltmc-dec --stream IN.ltmc` writes: for every frame, V x y z triples of float32
little-endian (§4 "Output"), frames back to back, no header; in a segmented file (1.8, §3.2c)
each frame has its own segment's V vertices, so the frames differ in size.  On a file that breaks a
must-reject rule it prints one line on stderr, exits with status 1, and has written only the
frames completed before the offending chunk (§4 "Conformance", R10).

Dependencies: NumPy, SciPy; zstd through the `zstandard` module or else the `zstd` tool; Draco
through the `draco_decoder` tool (Debian package `draco`, the Draco 1.5.5 library), asked for a
binary PLY, which keeps Draco's point order, face order and corner order and the binary32
positions exactly (its OBJ output deduplicates and prints six decimals, so it is unusable).

Layers, as the spec's sections: §1 primitives (varints, CRC-32C, zstd blocks), §3 the container
and chunk order, §3.1-§3.6 one parser per chunk, §3.3 the key frame and the per-GOP solver,
§3.4 intermediate frames, §3.3/§3.3a residual modes, §4 output.
"""

import copy
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components

try:
    import zstandard
except ImportError:  # fallback: the zstd command-line tool
    zstandard = None


class LtmcError(Exception):
    """A must-reject rule was broken (the message names the rule)."""


def fail(rule, msg):
    raise LtmcError(f"{rule}: {msg}" if rule else msg)


# ----------------------------------------------------------------------------------------------
# §1 Conventions: integers, varints, svarints, CRC-32C, zstd blocks
# ----------------------------------------------------------------------------------------------

BOUND40 = 1 << 40          # every quantised value lies within ±2^40 (§1, §3.3, §3.4)
I32_MIN, I32_MAX = -(1 << 31), (1 << 31) - 1   # residuals must be signed 32-bit (R13, R14)
FLT_MAX = 3.4028234663852886e38                 # §4: largest finite binary32


def _crc32c_table():
    table = []
    for n in range(256):
        c = n
        for _ in range(8):
            c = (c >> 1) ^ (0x82F63B78 if c & 1 else 0)
        table.append(c)
    return table


_CRC_TABLE = _crc32c_table()


def crc32c(data):
    """§1: reflected polynomial 0x82F63B78, init and final XOR 0xFFFFFFFF (table form of §6.2)."""
    c = 0xFFFFFFFF
    t = _CRC_TABLE
    for b in data:
        c = t[(c ^ b) & 0xFF] ^ (c >> 8)
    return c ^ 0xFFFFFFFF


assert crc32c(b"123456789") == 0xE3069283


class Reader:
    """A bounded reader over one chunk payload; running past its end is a rejection."""

    def __init__(self, data, what, rule):
        self.data = data
        self.pos = 0
        self.what = what
        self.rule = rule   # the rule that a short payload breaks

    def need(self, n):
        if n < 0 or self.pos + n > len(self.data):
            fail(self.rule, f"{self.what} cut short")

    def u8(self):
        self.need(1)
        v = self.data[self.pos]
        self.pos += 1
        return v

    def i8(self):
        v = self.u8()
        return v - 256 if v >= 128 else v

    def u32(self):
        self.need(4)
        v = struct.unpack_from("<I", self.data, self.pos)[0]
        self.pos += 4
        return v

    def bytes(self, n):
        self.need(n)
        b = self.data[self.pos:self.pos + n]
        self.pos += n
        return b

    def f32s(self, n):
        self.need(4 * n)
        a = np.frombuffer(self.data, dtype="<f4", count=n, offset=self.pos)
        self.pos += 4 * n
        return a

    def varint(self):
        """§1 varint: unsigned LEB128, at most 10 bytes, value within 64 bits (R1)."""
        v = 0
        for i in range(10):
            b = self.u8()
            v |= (b & 0x7F) << (7 * i)
            if not b & 0x80:
                if v >> 64:
                    fail("R1", f"{self.what}: varint above 64 bits")
                return v
        fail("R1", f"{self.what}: varint longer than 10 bytes")

    def svarint(self):
        u = self.varint()
        return (u >> 1) ^ -(u & 1)

    def done(self):
        if self.pos != len(self.data):
            fail(self.rule, f"{self.what}: {len(self.data) - self.pos} bytes after the last field")


def decode_varints(buf, what, signed):
    """All varints of a byte string at once (§1), as int64 (signed: zigzag-decoded) or uint64.

    The block contents of §3.2-§3.4 are nothing but varints, so this vectorised form reads a whole
    block; a block that ends inside a varint is rejected (the caller checks the count)."""
    a = np.frombuffer(buf, dtype=np.uint8)
    if a.size == 0:
        return np.zeros(0, np.int64 if signed else np.uint64)
    ends = np.flatnonzero(a < 0x80)
    if ends.size == 0 or ends[-1] != a.size - 1:
        fail("", f"{what}: ends inside a varint")
    starts = np.empty_like(ends)
    starts[0] = 0
    starts[1:] = ends[:-1] + 1
    lengths = ends - starts + 1
    if lengths.max() > 10:
        fail("R1", f"{what}: varint longer than 10 bytes")
    if np.any(a[ends[lengths == 10]] > 1):
        fail("R1", f"{what}: varint above 64 bits")
    group = np.repeat(np.arange(ends.size), lengths)
    pos = np.arange(a.size) - starts[group]
    parts = (a & 0x7F).astype(np.uint64) << (7 * pos).astype(np.uint64)
    u = np.bitwise_or.reduceat(parts, starts)
    if not signed:
        return u
    return (u >> np.uint64(1)).astype(np.int64) ^ -(u & np.uint64(1)).astype(np.int64)


def _zstd_frame_extent(buf, what):
    """Walks one zstd frame's structure (RFC 8878 §3.1.1) to find where it ends and what content
    size its header records. Returns (frame length, content size)."""
    if len(buf) < 4 or buf[:4] != b"\x28\xb5\x2f\xfd":
        # A skippable frame (magic 0x184D2A5?) is not a zstd block either (§1).
        fail("R2", f"{what}: not a zstd frame")
    p = 4
    if p >= len(buf):
        fail("R2", f"{what}: zstd frame cut short")
    fhd = buf[p]
    p += 1
    fcs_flag = fhd >> 6
    single = (fhd >> 5) & 1
    checksum = (fhd >> 2) & 1
    dict_flag = fhd & 3
    if (fhd >> 3) & 1:
        fail("R2", f"{what}: zstd frame header reserved bit set")
    if not single:
        p += 1                                   # window descriptor
    p += (0, 1, 2, 4)[dict_flag]
    fcs_size = (1 if single else 0, 2, 4, 8)[fcs_flag]
    if fcs_size == 0:
        fail("R2", f"{what}: zstd frame does not record its content size")
    if p + fcs_size > len(buf):
        fail("R2", f"{what}: zstd frame cut short")
    content = int.from_bytes(buf[p:p + fcs_size], "little")
    if fcs_size == 2:
        content += 256
    p += fcs_size
    while True:
        if p + 3 > len(buf):
            fail("R2", f"{what}: zstd frame cut short")
        bh = int.from_bytes(buf[p:p + 3], "little")
        p += 3
        last, btype, bsize = bh & 1, (bh >> 1) & 3, bh >> 3
        if btype == 3:
            fail("R2", f"{what}: reserved zstd block type")
        p += 1 if btype == 1 else bsize
        if p > len(buf):
            fail("R2", f"{what}: zstd frame cut short")
        if last:
            break
    if checksum:
        p += 4
    if p > len(buf):
        fail("R2", f"{what}: zstd frame cut short")
    return p, content


def zstd_block(buf, bound, what):
    """§1 zstd block: exactly one (non-skippable) frame that records its content size, nothing
    after it, content size within `bound` (R2)."""
    length, content = _zstd_frame_extent(buf, what)
    if length != len(buf):
        fail("R2", f"{what}: {len(buf) - length} bytes after the zstd frame")
    if content > bound:
        fail("R2", f"{what}: zstd content of {content} bytes above its bound of {bound}")
    if zstandard is not None:
        try:
            out = zstandard.ZstdDecompressor().decompress(bytes(buf), max_output_size=max(content, 1))
        except zstandard.ZstdError as e:
            fail("R2", f"{what}: zstd: {e}")
    else:
        r = subprocess.run(["zstd", "-d", "-c", "-q"], input=bytes(buf), capture_output=True)
        if r.returncode != 0:
            fail("R2", f"{what}: zstd: {r.stderr.decode(errors='replace').strip()}")
        out = r.stdout
    if len(out) != content:
        fail("R2", f"{what}: zstd content is not the size its header records")
    return out


def read_block(rd, bound, what):
    """`varint + zstd block` as it appears in the chunk tables."""
    n = rd.varint()
    return zstd_block(rd.bytes(n), bound, what)


def label_changes_bound(F, k):
    """§3.4: the most bytes one frame's label changes take."""
    return (F + 7) // 8 + F * (1 if k <= 256 else 2)


def parse_label_changes(content, pos, F, k, rule):
    """§3.4 label changes at content[pos:]: the mask, then a label per set bit (u8, or u16 for
    k > 256). Returns the changed faces, their new labels and the position after them."""
    w = 1 if k <= 256 else 2
    nb = (F + 7) // 8
    if len(content) - pos < nb:
        fail(rule, "label block shorter than its mask")
    mask = np.unpackbits(np.frombuffer(content[pos:pos + nb], np.uint8), bitorder="little")
    if mask[F:].any():
        fail(rule, "label block mask padding bits set")
    changed = np.flatnonzero(mask[:F])
    end = pos + nb + changed.size * w
    if end > len(content):
        fail(rule, "label count differs from the mask's set bits")
    new = np.frombuffer(content[pos + nb:end], np.uint8 if w == 1 else "<u2").astype(np.int64)
    if new.size and new.max() >= k:
        fail(rule, "a label >= k")
    return changed, new, end


def check_residuals(vals, what, rule):
    if vals.size and (vals.min() < I32_MIN or vals.max() > I32_MAX):
        fail(rule, f"{what}: a residual outside the signed 32-bit range")


def read_gaps(rd, limit, what, rule):
    """§3.3 gaps: an ascending list stored as x0, x1 - x0 - 1, ...; every entry below `limit`."""
    n = rd.varint()
    if n > limit:
        fail(rule, f"{what}: {n} entries, at most {limit}")
    out = np.empty(n, np.int64)
    x = -1
    for i in range(n):
        x = x + 1 + rd.varint()
        if x >= limit:
            fail(rule, f"{what} out of range")
        out[i] = x
    return out


# ----------------------------------------------------------------------------------------------
# §5 Limits (the reference decoder's defaults)
# ----------------------------------------------------------------------------------------------

class Limits:
    V = 1 << 24
    F = 1 << 25
    frames = 1 << 24
    clusters = 1 << 16
    anchors = 1 << 20
    chunk = 1 << 30
    memory = 1024 << 20   # ltmc-dec --max-memory 1024 (MiB)


# ----------------------------------------------------------------------------------------------
# §3.1 SEQH
# ----------------------------------------------------------------------------------------------

class SequenceHeader:
    def __init__(self, payload, limits):
        if len(payload) != 36:
            fail("R11", f"SEQH payload of {len(payload)} bytes, not 36")
        (self.V, self.F, self.frame_count, self.fps, self.gop_length, self.max_clusters,
         self.key_qp, self.s, flags, self.h) = struct.unpack("<IIIfIIBBHd", payload)
        # §3.1, since 1.8: the u16 that was reserved is flags, bit 0 `segmented`, bits 1-15 reserved
        if flags & ~1:
            fail("R11", f"SEQH reserved flag bits set (flags 0x{flags:04x})")
        self.segmented = bool(flags & 1)
        self.first_frame = 0        # the first frame of the segment these V, F, h belong to
        for name, v, lim in (("vertex_count", self.V, limits.V), ("face_count", self.F, limits.F),
                             ("frame_count", self.frame_count, limits.frames),
                             ("max_clusters", self.max_clusters, limits.clusters)):
            if (v == 0 and name != "frame_count") or v > lim:
                fail("R11" if v == 0 else "R17", f"SEQH {name} {v} is 0 or above the limit {lim}")
        # §2.2: frame_count 0 is an open-ended file; the frame limit bounds frame indices until FEND
        self.frame_bound = self.frame_count or limits.frames
        if not (math.isfinite(self.fps) and self.fps > 0):
            fail("R11", "SEQH frame rate is not a finite positive number")
        if not (math.isfinite(self.h) and self.h > 0):
            fail("R11", "SEQH anchor step is not a finite positive number")
        if self.s > 30:
            fail("R11", f"SEQH matrix_step_log2 {self.s} above 30")
        self.memory = 1024 * self.V + 256 * self.F + 256 * self.max_clusters
        if self.memory > limits.memory:
            fail("R17", f"decoding needs about {self.memory >> 20} MiB, above the limit")

    def segment(self, payload, next_frame, limits):
        """§3.2c SEGM (since 1.8): a copy of this header with the new segment's V, F and h; the
        file's fields (frame_count, max_clusters, s, ...) stay. Checks R22's fields (the payload
        size, the reserved field, the frame_index, V and F against §5's limits and the memory
        estimate with the file's max_clusters, the anchor step) before anything is allocated."""
        if len(payload) != 24:
            fail("R22", f"SEGM payload of {len(payload)} bytes, not 24")
        frame_index, V, F, reserved, h = struct.unpack("<IIIId", payload)
        if reserved:
            fail("R22", "SEGM reserved field is not zero (R3)")
        if frame_index != next_frame:
            fail("R22", f"SEGM frame_index {frame_index} is not the next frame {next_frame}")
        if frame_index >= self.frame_bound:
            fail("R22", f"SEGM frame_index {frame_index} not below frame_count")
        for name, v, lim in (("vertex_count", V, limits.V), ("face_count", F, limits.F)):
            if v == 0 or v > lim:
                fail("R22", f"SEGM {name} {v} is 0 or above the limit {lim} (R17)")
        memory = 1024 * V + 256 * F + 256 * self.max_clusters
        if memory > limits.memory:
            fail("R22", f"the segment needs about {memory >> 20} MiB, above the limit (R17)")
        if not (math.isfinite(h) and h > 0):
            fail("R22", "SEGM anchor step is not a finite positive number")
        seg = copy.copy(self)
        seg.V, seg.F, seg.h, seg.memory, seg.first_frame = V, F, h, memory, frame_index
        return seg


# ----------------------------------------------------------------------------------------------
# §3.2a TEXC (since 1.5)
# ---------------------------------------------------------------------------------------------

def parse_texc(payload, faces, seq):
    """§3.2a: the texture coordinates, per corner of the decoder's faces. Returns (uv, corners):
    uv an (T, 2) float32 array of the table in first-use order, corners (3F,) table entries."""
    rd = Reader(payload, "TEXC", "R20")
    if rd.u8() != 0:
        fail("R3", "TEXC reserved flag bits set")
    bits = rd.u8()
    if not 1 <= bits <= 24:
        fail("R20", f"TEXC bits {bits} outside 1 ... 24")
    mn = struct.unpack("<2d", rd.bytes(16))
    st = struct.unpack("<2d", rd.bytes(16))
    if not all(math.isfinite(x) for x in mn + st) or not all(x > 0 for x in st):
        fail("R20", "TEXC minimum or step not finite, or a step not above 0")
    T = rd.varint()
    C = 3 * seq.F
    if not 1 <= T <= C:
        fail("R20", f"TEXC table size {T} outside 1 ... 3F")
    codes = decode_varints(read_block(rd, 10 * C, "TEXC corner block"), "TEXC corner block", signed=False)
    res = decode_varints(read_block(rd, 20 * T, "TEXC value block"), "TEXC value block", signed=True)
    rd.done()
    largest = (1 << bits) - 1
    flat = faces.reshape(-1).tolist()
    codes, res = codes.tolist(), res.tolist()
    made = {}                   # vertex -> the entries it made, in order
    values = []                 # per entry: [qu, qv]
    corner_q = []               # per corner: (qu, qv)
    opposite = {}               # edge (as a vertex set) -> the corner opposite it in the latest face
    corners = []
    ci = ri = 0
    for c, v in enumerate(flat):
        mine = made.get(v)
        code = 0
        if mine is not None:
            if ci == len(codes):
                fail("R20", "TEXC corner block has the wrong length")
            code = codes[ci]
            ci += 1
        if code == 0:
            if len(values) == T:
                fail("R20", "TEXC corners make more table entries than the table holds")
            j, k = divmod(c, 3)
            o = opposite.get(frozenset((flat[3 * j + (k + 1) % 3], flat[3 * j + (k + 2) % 3])))
            if o is not None:   # parallelogram across the edge opposite the corner
                f0 = o - o % 3
                p1, p2 = corner_q[f0 + (o + 1) % 3], corner_q[f0 + (o + 2) % 3]
                pred = [min(max(p1[a] + p2[a] - corner_q[o][a], 0), largest) for a in range(2)]
            elif k == 2:        # else the face's earlier corners, else the corner before
                pred = [(corner_q[c - 2][a] + corner_q[c - 1][a]) >> 1 for a in range(2)]
            elif c > 0:
                pred = list(corner_q[c - 1])
            else:
                pred = [0, 0]
            if ri + 2 > len(res):
                fail("R20", "TEXC value block has the wrong length")
            q = [pred[a] + res[ri + a] for a in range(2)]
            ri += 2
            if not all(0 <= x <= largest for x in q):
                fail("R20", "TEXC value out of range")
            entry = len(values)
            values.append(q)
            made.setdefault(v, []).append(entry)
        else:
            if code > len(mine):
                fail("R20", "TEXC corner names an entry its vertex does not have")
            entry = mine[code - 1]
        corners.append(entry)
        corner_q.append(tuple(values[entry]))
        if c % 3 == 2:          # the face is done: its edges, each with the corner opposite it
            j = c // 3
            for k in range(3):
                opposite[frozenset((flat[3 * j + (k + 1) % 3], flat[3 * j + (k + 2) % 3]))] = 3 * j + k
    if ci != len(codes):
        fail("R20", "TEXC corner block has the wrong length")
    if ri != len(res):
        fail("R20", "TEXC value block has the wrong length")
    if len(values) != T:
        fail("R20", "TEXC corners make fewer table entries than the table holds")
    q = np.array(values, np.float64).reshape(-1, 2)
    uv = (np.array(mn) + q * np.array(st)).astype(np.float32)   # binary64, then binary32
    return uv, np.array(corners, np.int64)


# §3.2 CONN, §3.2b CONK
# ----------------------------------------------------------------------------------------------

def parse_conn(payload, seq):
    """§3.2: 3F svarints; a = a(j-1) + d0, b = a + d1, c = a + d2."""
    content = zstd_block(payload, 30 * seq.F, "CONN block")
    d = decode_varints(content, "CONN block", signed=True)
    if d.size != 3 * seq.F:
        fail("R12", f"CONN block holds {d.size / 3:g} faces, not {seq.F}")
    d = d.reshape(seq.F, 3)
    with np.errstate(over="ignore"):
        a = np.cumsum(d[:, 0])
        faces = np.stack([a, a + d[:, 1], a + d[:, 2]], axis=1)
    if faces.min() < 0 or faces.max() >= seq.V:
        fail("R12", "CONN corner outside 0 ... V-1")
    return faces


def parse_conk(payload, seq):
    """§3.2b: flags (reserved), then the listed points (Draco point -> input vertex)."""
    rd = Reader(payload, "CONK", "R18")
    if rd.u8():
        fail("R3", "CONK reserved flag bits set")
    n = rd.varint()
    if n > 3 * seq.F:
        fail("R18", "CONK lists more points than 3F")
    listed = {}
    p = -1
    for _ in range(n):
        p = p + 1 + rd.varint()
        v = rd.varint()
        if p >= 3 * seq.F:
            fail("R18", "CONK listed point at or above 3F")
        if v >= seq.V:
            fail("R18", "CONK listed vertex at or above V")
        listed[p] = v
    rd.done()
    return listed


def faces_from_conk(listed, draco_faces, npoints, vmap, seq):
    """§3.2b: a corner on Draco point p is the vertex listed for p, or else the lowest input
    vertex i with map[i] == p + 1."""
    if draco_faces.shape[0] != seq.F:
        fail("R18", f"first key frame's Draco mesh has {draco_faces.shape[0]} faces, not F = {seq.F}")
    if listed and max(listed) >= npoints:
        fail("R18", "CONK listed point at or above the Draco point count")
    point_vertex = np.full(npoints, -1, np.int64)
    mapped = np.flatnonzero(vmap > 0)
    pts = vmap[mapped] - 1
    # lowest vertex per point: assign in descending vertex order so that the lowest wins
    point_vertex[pts[::-1]] = mapped[::-1]
    for p, v in listed.items():
        point_vertex[p] = v
    faces = point_vertex[draco_faces]
    if faces.size and faces.min() < 0:
        fail("R18", "a face corner on a Draco point that stands for no input vertex")
    return faces


def lower_neighbours(faces, V):
    """§3.3 residual modes: for each v, the vertices u < v sharing a face with v, once each."""
    f = faces
    a = np.concatenate([f[:, 0], f[:, 0], f[:, 1], f[:, 1], f[:, 2], f[:, 2]])
    b = np.concatenate([f[:, 1], f[:, 2], f[:, 0], f[:, 2], f[:, 0], f[:, 1]])
    keep = b < a
    m = sp.csr_matrix((np.ones(int(keep.sum()), np.int8), (a[keep], b[keep])), shape=(V, V))
    m.sum_duplicates()
    m.sort_indices()
    return m.indptr, m.indices


def depth_first_order(faces, V):
    """§3.3, since 1.7: the depth-first walk (from each unvisited vertex in ascending order, visit
    it, then repeatedly the lowest unvisited neighbour of the latest visited vertex that has one),
    and each position's earlier neighbours as positions: (indptr, indices, order), order[k] the
    vertex at position k."""
    lo_ptr, lo_idx = lower_neighbours(faces, V)
    rows = np.repeat(np.arange(V), np.diff(lo_ptr))
    adj = sp.csr_matrix((np.ones(2 * rows.size, np.int8),
                         (np.concatenate([rows, lo_idx]), np.concatenate([lo_idx, rows]))), shape=(V, V))
    adj.sort_indices()
    ptr, idx = adj.indptr, adj.indices
    position = np.full(V, -1, np.int64)
    order = []
    cursor = ptr[:-1].copy()
    for root in range(V):
        if position[root] >= 0:
            continue
        position[root] = len(order)
        order.append(root)
        stack = [root]
        while stack:
            v = stack[-1]
            c, end = cursor[v], ptr[v + 1]
            while c < end and position[idx[c]] >= 0:
                c += 1
            cursor[v] = c
            if c == end:
                stack.pop()
            else:
                u = idx[c]
                position[u] = len(order)
                order.append(u)
                stack.append(u)
    e_ptr, e_idx = lower_neighbours(position[faces] if faces.size else faces, V)
    return e_ptr, e_idx, np.array(order, np.int64)


# ----------------------------------------------------------------------------------------------
# Draco (§3.3 step 1, R13): the header check, then draco_decoder to a binary PLY
# ----------------------------------------------------------------------------------------------

def _draco_varint(buf, pos):
    v = 0
    for i in range(10):
        if pos >= len(buf):
            fail("R13", "Draco header cut short")
        b = buf[pos]
        pos += 1
        v |= (b & 0x7F) << (7 * i)
        if not b & 0x80:
            return v, pos
    fail("R13", "Draco header varint too long")


def check_draco_header(drc, seq):
    """R13: DRACO, 2.2, encoder type 1 (mesh), method 1 (edgebreaker), flags 0; the traversal
    type, then num_encoded_vertices <= 3F and num_faces <= F, read before decoding."""
    if len(drc) < 11 or drc[:5] != b"DRACO":
        fail("R13", "key frame is not a Draco bitstream")
    if (drc[5], drc[6]) != (2, 2) or drc[7] != 1 or drc[8] != 1:
        fail("R13", "key frame is not a Draco 2.2 edgebreaker triangle mesh")
    if drc[9] or drc[10]:
        fail("R13", "Draco header flags are not zero")
    if len(drc) < 12:
        fail("R13", "Draco header cut short")
    nv, pos = _draco_varint(drc, 12)
    nf, pos = _draco_varint(drc, pos)
    if nf > seq.F or nv > 3 * seq.F:
        fail("R13", f"Draco mesh declares {nf} faces and {nv} vertices, above F and 3F")


def draco_decode(drc):
    """Decodes a Draco mesh with draco_decoder into a binary PLY and returns (points as float32
    (n, 3), faces as int64 (f, 3)), in Draco's point, face and corner order (§3.2b)."""
    tool = shutil.which("draco_decoder")
    if tool is None:
        raise RuntimeError("draco_decoder not found (Debian package draco)")
    with tempfile.TemporaryDirectory(prefix="ltmc-py-") as d:
        src, dst = os.path.join(d, "k.drc"), os.path.join(d, "k.ply")
        with open(src, "wb") as f:
            f.write(drc)
        r = subprocess.run([tool, "-i", src, "-o", dst], capture_output=True)
        if r.returncode != 0 or not os.path.exists(dst):
            fail("R13", "Draco decoding failed: "
                 + (r.stdout + r.stderr).decode(errors="replace").strip().replace("\n", " "))
        with open(dst, "rb") as f:
            ply = f.read()
    return parse_ply(ply)


_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "<i2",
              "int16": "<i2", "ushort": "<u2", "uint16": "<u2", "int": "<i4", "int32": "<i4",
              "uint": "<u4", "uint32": "<u4", "float": "<f4", "float32": "<f4",
              "double": "<f8", "float64": "<f8"}


def parse_ply(ply):
    """The binary little-endian PLY that Draco's PlyEncoder writes: `vertex` (x y z and possibly
    more properties) then `face` (one list)."""
    end = ply.find(b"end_header\n")
    if end < 0:
        fail("R13", "draco_decoder wrote no PLY header")
    header = ply[:end].decode("ascii").split("\n")
    body = ply[end + len(b"end_header\n"):]
    if "format binary_little_endian 1.0" not in header:
        fail("R13", "draco_decoder wrote a PLY that is not binary little-endian")
    elements = []
    for line in header:
        w = line.split()
        if not w:
            continue
        if w[0] == "element":
            elements.append((w[1], int(w[2]), []))
        elif w[0] == "property":
            elements[-1][2].append(w[1:])
    points = faces = None
    pos = 0
    for name, count, props in elements:
        if props and props[0][0] == "list":
            if len(props) != 1:
                fail("R13", "unexpected PLY face layout")
            ct, it = _PLY_TYPES[props[0][1]], _PLY_TYPES[props[0][2]]
            dt = np.dtype([("n", ct), ("i", it, (3,))])
            arr = np.frombuffer(body, dtype=dt, count=count, offset=pos)
            if count and np.any(arr["n"] != 3):
                fail("R13", "Draco mesh has a face that is not a triangle")
            pos += dt.itemsize * count
            if name == "face":
                faces = arr["i"].astype(np.int64)
        else:
            dt = np.dtype([(p[1], _PLY_TYPES[p[0]]) for p in props])
            arr = np.frombuffer(body, dtype=dt, count=count, offset=pos)
            pos += dt.itemsize * count
            if name == "vertex":
                names = [p[1] for p in props]
                if names[:3] != ["x", "y", "z"] or any(p[0] not in ("float", "float32")
                                                       for p in props[:3]):
                    fail("R13", "Draco position attribute is not three float32 components")
                points = np.stack([arr["x"], arr["y"], arr["z"]], axis=1).astype(np.float32)
    if points is None:
        fail("R13", "Draco mesh has no positions")
    if faces is None:
        faces = np.zeros((0, 3), np.int64)
    if faces.size and (faces.min() < 0 or faces.max() >= points.shape[0]):
        fail("R13", "Draco face on a point that does not exist")
    return points, faces


# ----------------------------------------------------------------------------------------------
# §3.3, §3.3a residual modes
# ----------------------------------------------------------------------------------------------

class ResidualModes:
    """r modes over L intermediate frames: vertex v of intermediate frame m gains
    sum_i Q_i(v) h 2^e * B_i(m) 2^-s_b (§3.3)."""

    def __init__(self, rd, seq, frame_index, lower, what, rule, limits, split, by_mode=False):
        """lower: (indptr, indices, order) of coefficient_order(); by_mode: KEYF flag bit 6."""
        r = rd.u8()
        e = rd.i8()
        s_b = rd.u8()
        L = rd.varint()
        if not 1 <= r <= 64:
            fail(rule, f"{what}: r = {r} outside 1 ... 64")
        if not -30 <= e <= 30:
            fail(rule, f"{what}: e = {e} outside -30 ... 30")
        if not 1 <= s_b <= 30:
            fail(rule, f"{what}: s_b = {s_b} outside 1 ... 30")
        if not 1 <= L <= seq.frame_bound - 1 - frame_index or 3 * r * L > (1 << 22):
            fail(rule, f"{what}: L = {L} out of range")
        # §5 / R17: 20 bytes per coefficient and mode value on top of the estimate
        if seq.memory + 20 * (r * seq.V + 3 * r * L) > limits.memory:
            fail("R17", f"{what}: the residual modes take decoding past the memory limit")
        self.r, self.L = r, L
        # Mode values: frame by frame, mode by mode, x y z; residuals against 2B' - B''.
        # Since 1.7 (by_mode), mode by mode, x y z, frame by frame, against B'.
        vals = decode_varints(read_block(rd, 30 * r * L, f"{what} mode values"),
                              f"{what} mode values", signed=True)
        if vals.size != 3 * r * L:
            fail(rule, f"{what}: mode value block without exactly 3rL = {3 * r * L} values")
        check_residuals(vals, f"{what} mode values", rule)
        if by_mode:   # since 1.7: mode by mode, x y z, frame by frame; residuals against the frame before
            B = np.ascontiguousarray(np.cumsum(vals.reshape(r, 3, L), axis=2).transpose(2, 0, 1))
            if np.abs(B).max() > BOUND40:   # every partial sum is a value; |sum| < 2^31 L: exact
                fail(rule, f"{what}: a mode value outside ±2^40")
        else:
            res = vals.reshape(L, r, 3)
            B = np.empty((L, r, 3), np.int64)
            b1 = np.zeros((r, 3), np.int64)   # B'
            b2 = np.zeros((r, 3), np.int64)   # B''
            for m in range(L):
                q = 2 * b1 - b2 + res[m]
                if np.abs(q).max() > BOUND40:
                    fail(rule, f"{what}: a mode value outside ±2^40")
                B[m] = q
                b2, b1 = b1, q
        # Mode coefficients: mode by mode, vertex by vertex; residuals against the rounded mean
        # of the lower neighbours (P = 0 without any). Since 1.7 (depth_first), position by
        # position along the depth-first walk, against the mean of the earlier neighbours.
        V = seq.V
        if split:   # since 1.6: a significance mask, then the nonzero residuals moved towards 0
            nb = (r * V + 7) // 8
            mask = read_block(rd, nb, f"{what} mode coefficient mask")
            if len(mask) != nb:
                fail(rule, f"{what}: coefficient mask of {len(mask)} bytes, not ceil(rV/8) = {nb}")
            bits = np.unpackbits(np.frombuffer(mask, np.uint8), bitorder="little")
            if bits[r * V:].any():
                fail(rule, f"{what}: coefficient mask padding bits set")
            nonzero = np.flatnonzero(bits[:r * V])
            moved = decode_varints(read_block(rd, 10 * nonzero.size, f"{what} mode coefficient values"),
                                   f"{what} mode coefficient values", signed=True)
            if moved.size != nonzero.size:
                fail(rule, f"{what}: {moved.size} nonzero coefficients, not the mask's {nonzero.size}")
            cvals = np.zeros(r * V, np.int64)
            cvals[nonzero] = np.where(moved >= 0, moved + 1, moved)
        else:
            cvals = decode_varints(read_block(rd, 10 * r * V, f"{what} mode coefficients"),
                                   f"{what} mode coefficients", signed=True)
            if cvals.size != r * V:
                fail(rule, f"{what}: coefficient block without exactly rV = {r * V} values")
        check_residuals(cvals, f"{what} mode coefficients", rule)
        res = cvals.reshape(r, V)
        Q = np.zeros((r, V), np.int64)
        indptr, indices, order = lower
        for v in range(V):
            nb = indices[indptr[v]:indptr[v + 1]]
            c = nb.size
            if c == 0:
                q = res[:, v].copy()
            else:
                if c < (1 << 22):        # |S| <= c 2^40 < 2^63: exact in int64
                    S = Q[:, nb].sum(axis=1)
                    half = c // 2
                    P = np.where(S >= 0, (S + half) // c, -((-S + half) // c))
                else:                    # exact big-integer sums (§3.3: can need > 64 bits)
                    P = np.array([_round_div(sum(int(x) for x in Q[i, nb]), c) for i in range(r)],
                                 np.int64)
                q = P + res[:, v]
            if np.abs(q).max() > BOUND40:
                fail(rule, f"{what}: a mode coefficient outside ±2^40")
            Q[:, v] = q
        if order is not None:     # positions to vertices
            Qv = np.empty_like(Q)
            Qv[:, order] = Q
            Q = Qv
        # binary64 factors of the term: c_i(v) = Q h 2^e, b_i(m) = B 2^-s_b
        self.C = Q.T.astype(np.float64) * (seq.h * 2.0 ** e)        # (V, r)
        self.B = B.astype(np.float64) * 2.0 ** (-s_b)                # (L, r, 3)

    def term(self, m):
        return self.C @ self.B[m]                                     # (V, 3)


def _round_div(S, c):
    half = c // 2
    return (S + half) // c if S >= 0 else -((-S + half) // c)


# ----------------------------------------------------------------------------------------------
# §3.3 KEYF: the key frame, and the GOP's solver (steps 2 and 3)
# ----------------------------------------------------------------------------------------------

C4 = np.array([[-1, -1, -1], [1, 0, 0], [0, 1, 0], [0, 0, 1]], np.float64)


class GopSolver:
    """§3.3 steps 2-3. For each non-skipped face, D_j = C V_j^-1 (4x3). Each coordinate separates:
    minimise sum_j |D_j^T x_j - s_j|^2 with x_j = (corner 1, corner 2, corner 3, fourth point).
    Eliminating the fourth point (a 4x4 Schur complement) leaves, per face, the 3x3 block
    A - b b^T / c of D D^T and the right-hand side (D_3 - b d_4^T / c) s. The V x V sum is
    factored once per KEYF (SciPy's SuperLU, reused for every frame of the GOP)."""

    def __init__(self, K, faces, skipped, anchors, V):
        keep = np.ones(faces.shape[0], bool)
        keep[skipped] = False
        self.face_ids = np.flatnonzero(keep)
        f = faces[self.face_ids]
        P = K.astype(np.float64)
        p1, p2, p3 = P[f[:, 0]], P[f[:, 1]], P[f[:, 2]]
        e1, e2 = p2 - p1, p3 - p1
        n = np.cross(e1, e2)
        nn = np.sqrt(np.einsum("ij,ij->i", n, n))
        with np.errstate(divide="ignore", invalid="ignore"):
            third = np.where(nn[:, None] > 0, n / np.sqrt(nn)[:, None], 0.0)
            Vm = np.stack([e1, e2, third], axis=2)          # columns e1 e2 n/sqrt|n|
            # the adjugate divided by the determinant, in binary64 (step 2)
            a, b, c = Vm[:, 0, 0], Vm[:, 0, 1], Vm[:, 0, 2]
            d, e, g = Vm[:, 1, 0], Vm[:, 1, 1], Vm[:, 1, 2]
            h, i, k = Vm[:, 2, 0], Vm[:, 2, 1], Vm[:, 2, 2]
            A = e * k - g * i
            Bc = -(d * k - g * h)
            Cc = d * i - e * h
            det = a * A + b * Bc + c * Cc
            adj = np.empty_like(Vm)
            adj[:, 0, 0], adj[:, 0, 1], adj[:, 0, 2] = A, -(b * k - c * i), b * g - c * e
            adj[:, 1, 0], adj[:, 1, 1], adj[:, 1, 2] = Bc, a * k - c * h, -(a * g - c * d)
            adj[:, 2, 0], adj[:, 2, 1], adj[:, 2, 2] = Cc, -(a * i - b * h), a * e - b * d
            Vinv = adj / det[:, None, None]
            D = np.einsum("ab,fbc->fac", C4, Vinv)            # (F', 4, 3)
            piv = np.einsum("fk,fk->f", D[:, 3, :], D[:, 3, :])
        bad = ~np.all(np.isfinite(D.reshape(len(f), -1)), axis=1) | ~(piv > 0)
        if bad.any():
            j = self.face_ids[np.flatnonzero(bad)[0]]
            fail("R13", f"face {j} is not skipped but its local frame is singular")
        G = np.einsum("fak,fbk->fab", D, D)                  # D D^T (4x4)
        bvec = G[:, :3, 3]
        cpiv = G[:, 3, 3]
        Gred = G[:, :3, :3] - bvec[:, :, None] * bvec[:, None, :] / cpiv[:, None, None]
        self.W = D[:, :3, :] - (bvec / cpiv[:, None])[:, :, None] * D[:, 3, None, :]   # (F',3,3)

        # every vertex an anchor or a corner of a non-skipped face; every part anchored (R13)
        is_anchor = np.zeros(V, bool)
        is_anchor[anchors] = True
        covered = np.zeros(V, bool)
        covered[f.ravel()] = True
        lonely = np.flatnonzero(~covered & ~is_anchor)
        if lonely.size:
            fail("R13", f"vertex {lonely[0]} is neither an anchor nor a corner of a non-skipped face")
        rows = np.repeat(f, 3, axis=1).ravel()
        cols = np.tile(f, (1, 3)).ravel()
        Lmat = sp.csr_matrix((Gred.ravel(), (rows, cols)), shape=(V, V))
        adj_graph = sp.csr_matrix((np.ones(rows.size, np.int8), (rows, cols)), shape=(V, V))
        ncomp, comp = connected_components(adj_graph, directed=False)
        anchored = np.zeros(ncomp, bool)
        anchored[comp[anchors]] = True
        if not anchored.all():
            fail("R13", "a connected part of the non-skipped faces has no anchor")

        self.anchors = anchors
        self.free = np.flatnonzero(~is_anchor)
        self.V = V
        Lff = Lmat[self.free][:, self.free].tocsc()
        self.Lfa = Lmat[self.free][:, anchors].tocsr()
        self.lu = spla.splu(Lff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                            options={"SymmetricMode": True}) if self.free.size else None
        # scatter of the per-face corner contributions to the vertices: (V x 3F')
        self.scatter = sp.csr_matrix((np.ones(f.size), (f.ravel(), np.arange(f.size))),
                                     shape=(V, f.size))

    def solve(self, S_faces, anchor_pos):
        """S_faces: (F', 3, 3) targets of the non-skipped faces, row r = coordinate r."""
        contrib = np.einsum("fik,frk->fir", self.W, S_faces)      # corner i, coordinate r
        rhs = self.scatter @ contrib.reshape(-1, 3)
        X = np.empty((self.V, 3))
        X[self.anchors] = anchor_pos
        if self.lu is not None:
            X[self.free] = self.lu.solve(rhs[self.free] - self.Lfa @ anchor_pos)
        return X


def check_loose_count(loose_count, vmap):
    nzero = int(np.count_nonzero(vmap == 0))
    if loose_count != nzero:
        fail("R13", f"loose_count {loose_count} is not the map's {nzero} zeros")


def vertex_map_from_neighbours(symbols, escapes, dfaces, npoints):
    """§3.3, since 1.6: the map from its symbols and escapes. N(p) is p's neighbours in the Draco
    faces (points sharing a face with p, p itself not), ascending, of which the first 32 are looked
    at; R the points of the up to 6 vertices before i with a non-zero entry, latest first. C, the
    candidates, not named by an earlier vertex and each once: the points of N(R0) that are in N(R1),
    then N(R0), N(R1), ..., then for each q of N(R0) in order, N(q)."""
    nb = [set() for _ in range(npoints)]
    for f in dfaces.tolist():
        for c in range(3):
            a, b = f[c], f[(c + 1) % 3]
            if a != b:
                nb[a].add(b)
                nb[b].add(a)
    N = [sorted(x)[:32] for x in nb]
    named = bytearray(npoints)
    V = symbols.size
    vmap = np.zeros(V, np.int64)
    e = 0
    for i in range(V):
        s = int(symbols[i])
        if s == 0:
            entry = (int(vmap[i - 1]) if i else 0) + int(escapes[e])
            e += 1
            if entry < 0 or entry > npoints:
                fail("R13", f"vertex map entry {entry} outside 0 ... the Draco point count {npoints}")
        else:
            R = [int(vmap[j]) - 1 for j in range(i - 1, max(i - 7, -1), -1) if vmap[j] != 0]
            C, listed = [], set()
            def add(points):
                for q in points:
                    if not named[q] and q not in listed:
                        listed.add(q)
                        C.append(q)
            if len(R) >= 2:
                add([q for q in N[R[0]] if q in N[R[1]]])
            for r in R:
                add(N[r])
            if R:
                for q in N[R[0]]:
                    add(N[q])
            if s > len(C):
                fail("R13", f"vertex map symbol {s} past its {len(C)} candidates")
            entry = C[s - 1] + 1
        vmap[i] = entry
        if entry:
            named[entry - 1] = 1
    return vmap


class KeyFrame:
    def __init__(self, payload, dec):
        seq = dec.seq
        rd = Reader(payload, "KEYF", "R13")
        self.frame_index = rd.u32()
        if self.frame_index != dec.next_frame:
            fail("R13", f"KEYF frame_index {self.frame_index} is not the next frame {dec.next_frame}")
        if self.frame_index >= seq.frame_bound:
            fail("R13", f"KEYF frame_index {self.frame_index} past SEQH's frame_count")
        flags = rd.u8()
        if flags & ~0x7F:   # bits 0-2, bits 3 and 4 since 1.6, bits 5 and 6 since 1.7
            fail("R3", "KEYF reserved flag bits set")
        has_map, has_modes, map_deltas = flags & 1, flags & 2, flags & 4
        self.split_coefficients = bool(flags & 8)   # §3.3, since 1.6: the GOP's, here or in RMOD
        self.depth_first = bool(flags & 32)         # §3.3, since 1.7: the coefficients' order
        self.values_by_mode = bool(flags & 64)      # §3.3, since 1.7: the mode values' layout
        map_neighbours = flags & 16
        if map_deltas and not has_map:
            fail("R13", "KEYF vertex_map_deltas without has_vertex_map")
        if map_neighbours and not has_map:
            fail("R13", "KEYF vertex_map_neighbours without has_vertex_map")
        if map_neighbours and map_deltas:
            fail("R13", "KEYF vertex_map_neighbours with vertex_map_deltas")
        drc = rd.bytes(rd.varint())
        check_draco_header(drc, seq)
        neighbour_code = None
        if map_neighbours:   # §3.3, since 1.6: symbols, then escapes; the map needs the Draco faces
            symbols = decode_varints(read_block(rd, 5 * seq.V, "vertex map symbols"), "vertex map symbols",
                                     signed=False)
            if symbols.size != seq.V:
                fail("R13", f"vertex map symbols block holds {symbols.size} varints, not V = {seq.V}")
            n_escapes = int(np.count_nonzero(symbols == 0))
            escapes = decode_varints(read_block(rd, 5 * n_escapes, "vertex map escapes"), "vertex map escapes",
                                     signed=True)
            if escapes.size != n_escapes:
                fail("R13", f"vertex map escapes block holds {escapes.size} svarints, not {n_escapes}")
            check_residuals(escapes, "vertex map escapes", "R13")
            neighbour_code = (symbols, escapes)
            vmap = None
        elif has_map:
            content = read_block(rd, 5 * seq.V, "vertex map")
            m = decode_varints(content, "vertex map", signed=bool(map_deltas))
            if m.size != seq.V:
                fail("R13", f"vertex map block holds {m.size} varints, not V = {seq.V}")
            if map_deltas:   # §3.3, since 1.4: differences of consecutive entries, from map(-1) = 0
                if m.size and (m.min() < -Limits.V or m.max() > Limits.V):
                    fail("R13", "vertex map entry outside 0 ... the vertex limit")
                m = np.cumsum(m)
                if m.size and (m.min() < 0 or m.max() > Limits.V):
                    fail("R13", "vertex map entry outside 0 ... the vertex limit")
            if m.size and m.max() > 3 * seq.F:   # points <= 3F (checked exactly below)
                fail("R13", "vertex map entry above the Draco mesh's point count")
            vmap = m.astype(np.int64)
        else:
            if dec.vmap is None:   # the file's first KEYF, or (since 1.8) a segment's (R13, R22)
                if dec.seq.first_frame:
                    fail("R22", f"the first KEYF of the segment at frame {dec.seq.first_frame} has "
                         "no vertex map (R13)")
                fail("R13", "the first KEYF has no vertex map")
            vmap = dec.vmap
        loose_count = rd.varint()
        if vmap is not None:
            check_loose_count(loose_count, vmap)
        elif loose_count > seq.V:
            fail("R13", f"loose_count {loose_count} above V")
        loose = rd.f32s(3 * loose_count).reshape(-1, 3)
        skipped = read_gaps(rd, seq.F, "skipped faces", "R13")
        anchors = read_gaps(rd, seq.V, "anchors", "R13")
        if anchors.size > Limits.anchors:
            fail("R17", "too many anchors")
        self.modes_fields = None
        if has_modes:
            self.modes_fields = rd   # read after the connectivity is known (below)
        # Decode the Draco mesh (step 1)
        points, dfaces = draco_decode(drc)
        if neighbour_code is not None:
            vmap = vertex_map_from_neighbours(*neighbour_code, dfaces, points.shape[0])
            check_loose_count(loose_count, vmap)
        if vmap.size and vmap.max() > points.shape[0]:
            fail("R13", "vertex map entry above the Draco mesh's point count")
        K = np.empty((seq.V, 3), np.float32)
        mapped = vmap > 0
        K[mapped] = points[vmap[mapped] - 1]
        K[~mapped] = loose                    # the loose positions, in vertex order
        if not np.all(np.isfinite(K)):
            fail("R13", "a key-frame position is not finite")
        self.K, self.vmap, self.anchors, self.skipped = K, vmap, anchors, skipped
        self.draco_points, self.draco_faces = points, dfaces
        self.rd = rd


# ----------------------------------------------------------------------------------------------
# The decoder: §2 / §3 chunk order, §3.4 INTF, §4 output
# ----------------------------------------------------------------------------------------------

MAGIC = b"\x89LTMC\r\n\x1a"


class Decoder:
    def __init__(self, data, out, limits=Limits):
        self.data = data
        self.out = out              # called with each frame's bytes (V x 3 float32)
        self.limits = limits
        self.seq = None             # SEQH, or since 1.8 SEQH with the segment's V, F, h (§3.1)
        self.faces = None           # (F, 3) input vertex indices, §3.2 / §3.2b
        self.conk = None            # listed points, until the first KEYF completes the faces
        self.texc = None            # TEXC's payload (§3.2a), until the faces are known
        self.uvs = None             # (uv table, per-corner entries) once read
        self.orders = {}      # coefficient_order(): False, True (depth-first, 1.7)
        self.vmap = None
        self.next_frame = 0
        self.frames_out = 0
        self.gop = None
        # Since 1.8, per segment: its first frame, V, F, faces and texture coordinates (the
        # one-topology file has one); and the offsets of the KEYF and SEGM chunks, and the
        # last sidx payload, for check_seek_index().
        self.segments = []
        self.keyf_offsets = []      # (frame_index, offset)
        self.segm_offsets = []      # offset of each SEGM
        self.sidx = None

    # -- §3 chunks --------------------------------------------------------------------------
    def chunks(self):
        data, pos = self.data, 12
        while True:
            if pos == len(data):
                fail("R10", "the file ends before FEND")
            if pos + 8 > len(data):
                fail("R7", f"chunk at offset {pos} cut short by the end of the data")
            ctype, length = struct.unpack_from("<4sI", data, pos)
            name = ctype.decode("latin-1")
            if length > self.limits.chunk:
                fail("R7", f"chunk {name!r} at offset {pos}: length {length} above the limit")
            if pos + 12 + length > len(data):
                fail("R7", f"chunk {name!r} at offset {pos} cut short by the end of the data")
            stored = struct.unpack_from("<I", data, pos + 8 + length)[0]
            if crc32c(data[pos:pos + 8 + length]) != stored:
                fail("R6", f"chunk {name!r} at offset {pos}: CRC mismatch")
            yield name, data[pos + 8:pos + 8 + length], pos
            pos += 12 + length
            if name == "FEND":
                if pos != len(data):
                    fail("R10", f"{len(data) - pos} bytes after FEND")
                return

    def run(self):
        data = self.data
        if len(data) < 12 or data[:8] != MAGIC:
            fail("R4", "not an LTMC file (too short or wrong magic)")
        major, minor = struct.unpack_from("<HH", data, 8)
        if major != 1:
            fail("R5", f"major version {major}, this decoder implements 1")
        # What the next critical chunk must be: SEQH; CONN (TEXC, then CONN or CONK); KEYF1 (the
        # file's first KEYF); BODY (GOPs); since 1.8, after a SEGM: SEGCONN (the segment's TEXC,
        # then its CONN or CONK) and SEGKEYF (the segment's first KEYF).
        state = "SEQH"
        after_keyf = False      # the previous critical chunk was a KEYF (RMOD may follow)
        for name, payload, off in self.chunks():
            critical = "A" <= name[0] <= "Z"
            if not critical:
                # R9: no ancillary chunk before CONN/CONK, nor between CONK and the first KEYF;
                # since 1.8 likewise in each later segment (§2, R22): none between its SEGM and
                # its connectivity, nor between its CONK and its KEYF. After CONN, they are skipped.
                if state in ("SEQH", "CONN") or (state in ("KEYF1", "SEGKEYF") and self.conk is not None):
                    fail("R9", f"ancillary chunk {name!r} at offset {off} before the connectivity is complete")
                if state == "SEGCONN":
                    fail("R22", f"ancillary chunk {name!r} at offset {off} between a SEGM and its connectivity")
                if name == "sidx":
                    self.sidx = (payload, off)
                continue        # R8: skip an unknown ancillary chunk (sidx is ignored, §3.5)
            # §3.2c, R22: after a SEGM come its TEXC (optional) and its CONN or CONK, then its
            # first KEYF, nothing else (a TEXC elsewhere is R20's, below)
            if state == "SEGCONN" and name not in ("TEXC", "CONN", "CONK"):
                fail("R22", f"{name} at offset {off}: a SEGM not followed by a TEXC, CONN or CONK")
            if state == "SEGKEYF" and name not in ("KEYF", "TEXC"):
                fail("R22", f"{name} at offset {off}: the segment's connectivity is not followed by "
                     "its first KEYF")
            if name == "TEXC":
                if state not in ("CONN", "SEGCONN"):
                    fail("R20", f"TEXC at offset {off} not between SEQH or a SEGM and the connectivity")
                if self.texc is not None:
                    if state == "SEGCONN":
                        fail("R22", f"TEXC at offset {off}: a SEGM followed by two TEXCs (R20)")
                    fail("R20", f"TEXC at offset {off} again")
                self.texc = payload
                continue
            if name == "SEQH":
                if state != "SEQH":
                    fail("R9", "SEQH again")
                self.seq = SequenceHeader(payload, self.limits)
                self.segments.append({"frame": 0, "V": self.seq.V, "F": self.seq.F,
                                      "faces": None, "uvs": None})
                state = "CONN"
            elif name in ("CONN", "CONK"):
                if state not in ("CONN", "SEGCONN"):
                    fail("R9", f"{name} at offset {off} out of order (the connectivity again)")
                if name == "CONN":
                    self.faces = parse_conn(payload, self.seq)
                    self.read_texc()
                else:
                    self.conk = parse_conk(payload, self.seq)
                state = "KEYF1" if state == "CONN" else "SEGKEYF"
            elif name == "SEGM":
                # §3.2c (since 1.8): a new segment; R22
                if self.seq is None:
                    fail("R9", f"the first chunk is {name}, not SEQH")
                if not self.seq.segmented:
                    fail("R22", f"SEGM at offset {off} in a file whose SEQH has `segmented` clear")
                if state in ("CONN", "KEYF1"):
                    fail("R22", f"SEGM at offset {off} before the file's first KEYF")
                self.end_gop("SEGM", "R22")
                self.seq = self.seq.segment(payload, self.next_frame, self.limits)
                # From here on the decoder knows nothing of the segment before.
                self.faces = self.conk = self.texc = self.uvs = self.vmap = self.gop = None
                self.orders = {}
                self.segments.append({"frame": self.next_frame, "V": self.seq.V, "F": self.seq.F,
                                      "faces": None, "uvs": None})
                self.segm_offsets.append(off)
                state = "SEGCONN"
            elif name == "KEYF":
                if state not in ("KEYF1", "BODY", "SEGKEYF"):
                    fail("R9", f"KEYF at offset {off} out of order")
                if state == "SEGKEYF" and len(payload) >= 4 and \
                        struct.unpack_from("<I", payload)[0] != self.seq.first_frame:
                    fail("R22", f"KEYF at offset {off}: the segment's first KEYF is not of its "
                         f"SEGM's frame_index {self.seq.first_frame}")
                self.end_gop("KEYF")
                self.key_frame(payload)
                self.keyf_offsets.append((self.next_frame - 1, off))
                state = "BODY"
                after_keyf = True
                continue
            elif name == "RMOD":
                if state != "BODY" or not after_keyf:
                    fail("R19", f"RMOD at offset {off} is not the first critical chunk after a KEYF")
                self.rmod(payload)
            elif name == "INTF":
                if state != "BODY":
                    fail("R14", f"INTF at offset {off} before any KEYF")
                self.intermediate_frame(payload)
            elif name == "INTG":
                if state != "BODY":
                    fail("R21", f"INTG at offset {off} before any KEYF")
                self.intermediate_gop(payload)
            elif name == "FEND":
                if state != "BODY":
                    fail("R9", "FEND out of order")
                self.end_gop("FEND")
                if len(payload) != 4:
                    fail("R15", "FEND payload is not 4 bytes")
                n = struct.unpack("<I", payload)[0]
                if n != self.frames_out or n == 0 or (self.seq.frame_count and n != self.seq.frame_count):
                    fail("R15", f"FEND count {n}; SEQH says {self.seq.frame_count}, "
                         f"{self.frames_out} frames decoded")
            else:
                fail("R8", f"unknown critical chunk {name!r} at offset {off}")
            after_keyf = False

    def read_texc(self):
        """Once the segment's faces are known (at CONN, or at the first KEYF after CONK)."""
        self.segments[-1]["faces"] = self.faces
        if self.texc is not None:
            self.uvs = parse_texc(self.texc, np.asarray(self.faces), self.seq)
            self.segments[-1]["uvs"] = self.uvs

    def end_gop(self, what, rule="R13"):
        g = self.gop
        if g is not None and g["modes"] is not None and g["m"] < g["modes"].L:
            fail(rule, f"{what} arrives while the GOP's residual modes still cover "
                 f"{g['modes'].L - g['m']} frames")

    # -- §3.3 -------------------------------------------------------------------------------
    def key_frame(self, payload):
        seq = self.seq
        kf = KeyFrame(payload, self)
        if self.faces is None:        # §3.2b: the first KEYF completes CONK's connectivity
            self.faces = faces_from_conk(self.conk, kf.draco_faces, kf.draco_points.shape[0],
                                         kf.vmap, seq)
            self.read_texc()
        modes = None
        if kf.modes_fields is not None:
            modes = ResidualModes(kf.rd, seq, kf.frame_index, self.coefficient_order(kf.depth_first), "KEYF", "R13",
                                  self.limits, kf.split_coefficients, kf.values_by_mode)
        kf.rd.done()
        self.vmap = kf.vmap
        K64 = kf.K.astype(np.float64)
        # anchor state seeded with round(K[a] / h), binary64 quotient, halves away from zero
        qa = K64[kf.anchors] / seq.h
        if qa.size and np.abs(qa).max() > BOUND40:
            fail("R13", "a key-frame anchor with |K[a]/h| above 2^40")
        qa = _llround(qa)
        solver = GopSolver(kf.K, self.faces, kf.skipped, kf.anchors, seq.V)
        self.gop = {"solver": solver, "modes": modes, "m": 0, "had_modes": kf.modes_fields is not None,
                    "labels": np.zeros(seq.F, np.int64), "k": None,
                    "M1": None, "M2": None, "P1": qa.copy(), "P2": qa.copy(),
                    "A": kf.anchors.size, "K": K64, "split": kf.split_coefficients,
                    "depth_first": kf.depth_first, "by_mode": kf.values_by_mode, "intermediates": None}
        self.emit(K64, key=True)

    def coefficient_order(self, depth_first):
        """§3.3: the order of the mode coefficients and each one's earlier neighbours, formed from
        the faces at the first GOP that needs it."""
        if depth_first not in self.orders:
            if depth_first:
                self.orders[True] = depth_first_order(self.faces, self.seq.V)
            else:
                self.orders[False] = lower_neighbours(self.faces, self.seq.V) + (None,)
        return self.orders[depth_first]

    def rmod(self, payload):
        g = self.gop
        if g["had_modes"]:
            fail("R19", "RMOD after a KEYF that has has_residual_modes")
        rd = Reader(payload, "RMOD", "R19")
        fi = rd.u32()
        if fi != self.next_frame - 1:
            fail("R19", f"RMOD frame_index {fi} is not its KEYF's")
        g["modes"] = ResidualModes(rd, self.seq, fi, self.coefficient_order(g["depth_first"]), "RMOD", "R19",
                                   self.limits, g["split"], g["by_mode"])
        g["had_modes"] = True
        rd.done()

    # -- §3.4 -------------------------------------------------------------------------------
    def intermediate_frame(self, payload):
        seq, g = self.seq, self.gop
        if g["intermediates"] == "INTG":
            fail("R21", "INTF after its GOP's INTG")
        g["intermediates"] = "INTF"
        rd = Reader(payload, "INTF", "R14")
        fi = rd.u32()
        if fi != self.next_frame:
            fail("R14", f"INTF frame_index {fi} is not the next frame {self.next_frame}")
        if fi >= seq.frame_bound:
            fail("R14", f"INTF frame_index {fi} past SEQH's frame_count")
        modes = g["modes"]
        if modes is not None and g["m"] >= modes.L:
            fail("R14", "INTF past the frames its GOP's residual modes cover")
        flags = rd.u8()
        if flags & ~3:
            fail("R14", "INTF reserved flag bits set")
        k = rd.varint()
        if not 1 <= k <= seq.max_clusters:
            fail("R14", f"INTF k = {k} outside 1 ... max_clusters")
        changed = None
        if flags & 1:   # label changes: bitmask, then the new labels (u8 or u16)
            content = read_block(rd, label_changes_bound(seq.F, k), "label block")
            changed, new, end = parse_label_changes(content, 0, seq.F, k, "R14")
            if end != len(content):
                fail("R14", "label count differs from the mask's set bits")
        # matrix residuals: 9k svarints
        res = decode_varints(read_block(rd, 90 * k, "matrix block"), "matrix block", signed=True)
        if res.size != 9 * k:
            fail("R14", f"matrix block without exactly 9k = {9 * k} values")
        check_residuals(res, "matrix residuals", "R14")
        # anchor residuals: 3A svarints, in the payload or in a block of their own
        A = g["A"]
        if flags & 2:
            ares = decode_varints(read_block(rd, 30 * A, "anchor block"), "anchor block", signed=True)
            if ares.size != 3 * A:
                fail("R14", f"anchor block without exactly 3A = {3 * A} values")
        else:
            ares = np.array([rd.svarint() for _ in range(3 * A)], np.int64)
        rd.done()
        check_residuals(ares, "anchor residuals", "R14")
        self.decode_intermediate(k, None if changed is None else (changed, new), res, ares)

    def decode_intermediate(self, k, label_changes, res, ares):
        """One intermediate frame from its fields (an INTF's, or one frame of an INTG): §3.4."""
        seq, g = self.seq, self.gop
        modes = g["modes"]
        labels = g["labels"]
        if label_changes is not None:
            labels = labels.copy()
            labels[label_changes[0]] = label_changes[1]
        if labels.size and labels.max() >= k:
            fail("R14", "a face whose kept label is >= k")
        # prediction 2M' - M'' reset to 2^s I (at KEYF / new k)
        if g["k"] != k:
            eye = np.tile(np.eye(3, dtype=np.int64).ravel() << seq.s, (k, 1))
            g["M1"], g["M2"] = eye, eye.copy()
        q = 2 * g["M1"] - g["M2"] + res.reshape(k, 9)
        if np.abs(q).max() > BOUND40:
            fail("R14", "a quantised matrix entry outside ±2^40")
        A = g["A"]
        qa = 2 * g["P1"] - g["P2"] + ares.reshape(A, 3)
        if qa.size and np.abs(qa).max() > BOUND40:
            fail("R14", "a quantised anchor coordinate outside ±2^40")
        anchor_pos = qa.astype(np.float64) * seq.h
        if not np.all(np.isfinite(anchor_pos)):
            fail("R14", "an anchor position is not finite")
        # the state moves on only once the frame is accepted
        g["labels"], g["k"] = labels, k
        g["M2"], g["M1"] = g["M1"], q
        g["P2"], g["P1"] = g["P1"], qa
        S = q.reshape(k, 3, 3).astype(np.float64) * 2.0 ** (-seq.s)    # S_c = q 2^-s
        solver = g["solver"]
        X = solver.solve(S[labels[solver.face_ids]], anchor_pos)
        if modes is not None:
            X = X + modes.term(g["m"])
        g["m"] += 1
        self.emit(X, key=False)

    # -- §3.4a ------------------------------------------------------------------------------
    def intermediate_gop(self, payload):
        """INTG (1.6): the GOP's intermediate frames, each field kind in one block over them all.
        The whole chunk is checked before any of its frames is decoded (R21)."""
        seq, g = self.seq, self.gop
        if g["intermediates"] is not None:
            fail("R21", "INTG after other intermediate frames of its GOP")
        g["intermediates"] = "INTG"
        rd = Reader(payload, "INTG", "R21")
        fi = rd.u32()
        n = rd.varint()
        if rd.u8() != 0:
            fail("R21", "INTG reserved flags set")
        if fi != self.next_frame:
            fail("R21", f"INTG frame_index {fi} is not the next frame {self.next_frame}")
        if fi >= seq.frame_bound:
            fail("R21", f"INTG frame_index {fi} past SEQH's frame_count")
        if n < 1 or n > seq.frame_bound - fi:
            fail("R21", f"INTG n = {n} outside 1 ... frame_count - frame_index")
        modes = g["modes"]
        if modes is not None and n > modes.L - g["m"]:
            fail("R21", "INTG past the frames its GOP's residual modes cover")
        budget = [self.limits.memory - seq.memory]

        def block(bound, what):
            size = rd.varint()
            buf = rd.bytes(size)
            _, content = _zstd_frame_extent(buf, what)
            if content <= bound and content > budget[0]:
                fail("R17", f"INTG {what}: its content takes decoding past the memory limit")
            out = zstd_block(buf, bound, what)
            budget[0] -= len(out)
            return out

        headers = block(11 * n, "frame header block")
        hr = Reader(headers, "INTG frame header block", "R21")
        frames = []
        for _ in range(n):
            flags, k = hr.u8(), hr.varint()
            if flags & ~1:
                fail("R21", "INTG frame header reserved flag bits set")
            if not 1 <= k <= seq.max_clusters:
                fail("R21", f"INTG k = {k} outside 1 ... max_clusters")
            frames.append((flags & 1, k))
        hr.done()
        ks = np.array([k for _, k in frames], np.int64)
        A = g["A"]
        values = 9 * int(ks.sum()) + 3 * A * n
        if 16 * values > budget[0]:     # §5: 16 bytes per residual, before their blocks are read
            fail("R17", "INTG residuals take decoding past the memory limit")
        budget[0] -= 16 * values
        label_bound = sum(label_changes_bound(seq.F, k) for f, k in frames if f)
        labels = block(label_bound, "label block") if label_bound else b""
        # matrix residuals: cluster c, entry i, then the frames with k > c in frame order
        res = decode_varints(zstd_block(rd.bytes(rd.varint()), 90 * int(ks.sum()), "matrix block"),
                             "matrix block", signed=True)
        if res.size != 9 * int(ks.sum()):
            fail("R21", f"INTG matrix block without exactly 9 Σk = {9 * int(ks.sum())} values")
        check_residuals(res, "matrix residuals", "R21")
        mats = [np.empty((k, 9), np.int64) for _, k in frames]
        p = 0
        for c in range(int(ks.max())):
            ms = np.flatnonzero(ks > c)
            run = res[p:p + 9 * ms.size].reshape(9, ms.size)
            p += 9 * ms.size
            for j, m in enumerate(ms):
                mats[m][c] = run[:, j]
        # anchor residuals: anchor a, coordinate, then the frames in order
        ares = decode_varints(zstd_block(rd.bytes(rd.varint()), 30 * A * n, "anchor block"),
                              "anchor block", signed=True)
        if ares.size != 3 * A * n:
            fail("R21", f"INTG anchor block without exactly 3An = {3 * A * n} values")
        check_residuals(ares, "anchor residuals", "R21")
        ares = ares.reshape(3 * A, n).T
        rd.done()
        pos, fields = 0, []
        for m, (has_labels, k) in enumerate(frames):
            changes = None
            if has_labels:
                changed, new, pos = parse_label_changes(labels, pos, seq.F, k, "R21")
                changes = (changed, new)
            fields.append((k, changes, mats[m].ravel(), ares[m]))
        if pos != len(labels):
            fail("R21", "INTG label block longer than its frames' label changes")
        for k, changes, r, a in fields:
            self.decode_intermediate(k, changes, r, a)

    # -- §4 output --------------------------------------------------------------------------
    def emit(self, X, key):
        if not np.all(np.isfinite(X)) or np.abs(X).max(initial=0) > FLT_MAX:
            fail("R14", f"frame {self.next_frame}: a coordinate that is not finite or above "
                 "the largest binary32")
        self.out(X.astype("<f4").tobytes())
        self.next_frame += 1
        self.frames_out += 1


def _llround(x):
    """round() of §1: nearest integer, halves away from zero, exactly (as C's llround)."""
    t = np.trunc(x)
    frac = x - t                    # exact for |x| < 2^52
    up = np.abs(frac) >= 0.5
    return (t + np.where(up, np.sign(x), 0.0)).astype(np.int64)


def check_seek_index(dec):
    """§3.5, for a decoded file: reads its sidx as a reader that uses it must (R16, with the
    segment list of a segmented file since 1.8), then checks that each entry names the KEYF of its
    frame and each listed segment its SEGM. The front-to-back decoding ignores the sidx (§3.5
    allows it); this is for `--check-sidx`. Raises LtmcError on an R16 violation; returns the
    list of entries that name other chunks (which R16 does not reject: a seeking reader then walks
    the chunk headers), empty when the index is right, or None without a sidx."""
    if dec.sidx is None:
        return None
    payload, _ = dec.sidx
    frame_count = dec.seq.frame_count or dec.frames_out   # §2.2: FEND's in an open-ended file
    rd = Reader(payload, "sidx", "R16")
    n = rd.varint()
    if n > frame_count:
        fail("R16", f"sidx: {n} entries, above frame_count {frame_count}")
    entries, f, o = [], 0, 0
    for i in range(n):
        df, do = rd.varint(), rd.varint()
        if i and (df == 0 or do == 0):
            fail("R16", f"sidx entry {i} does not increase in both fields")
        f, o = f + df, o + do
        if f >= frame_count:
            fail("R16", f"sidx entry {i}: frame {f} at or past frame_count {frame_count}")
        entries.append((f, o))
    segments = []
    if dec.seq.segmented:       # since 1.8: m, then per segment after the first two varints
        m = rd.varint()
        if m >= n:
            fail("R16", f"sidx segment list: m = {m} segments, not below n = {n} entries")
        place = -1
        for j in range(m):
            gap, size = rd.varint(), rd.varint()
            prev = place
            place = place + 1 + gap
            if place == 0 or place >= n or place <= prev:
                fail("R16", f"sidx segment {j + 1}: first entry {place} at 0, at or after n = {n}, "
                     "or not above the previous segment's")
            segm = entries[place][1] - size
            if segm <= entries[place - 1][1]:
                fail("R16", f"sidx segment {j + 1}: SEGM offset {segm} at or before the previous "
                     f"entry's KEYF at {entries[place - 1][1]}")
            segments.append((place, segm))
    rd.done()
    wrong = []
    keyfs = dict((o, f) for f, o in dec.keyf_offsets)
    for i, (f, o) in enumerate(entries):
        if keyfs.get(o) != f:
            wrong.append(f"entry {i} (frame {f}, offset {o}) is not the KEYF of frame {f}")
    if len(entries) != len(dec.keyf_offsets):
        wrong.append(f"{len(entries)} entries for {len(dec.keyf_offsets)} KEYFs")
    if dec.seq.segmented:
        firsts = [s["frame"] for s in dec.segments[1:]]
        if len(segments) != len(firsts):
            wrong.append(f"{len(segments)} segments listed, {len(firsts)} SEGMs in the file")
        for j, (place, segm) in enumerate(segments):
            if j < len(firsts) and (entries[place][0] != firsts[j] or segm != dec.segm_offsets[j]):
                wrong.append(f"segment {j + 1}: entry {place} (frame {entries[place][0]}), SEGM at "
                             f"{segm}; the file's SEGM is at {dec.segm_offsets[j]}, frame {firsts[j]}")
    return wrong


def main(argv):
    prog = "ltmc_decode.py"
    opts = [a for a in argv[1:] if a in ("--corner-uvs", "--check-sidx")]
    argv = [argv[0]] + [a for a in argv[1:] if a not in opts]
    corner_uvs, check_sidx = "--corner-uvs" in opts, "--check-sidx" in opts
    if len(argv) != 2 or argv[1] in ("-h", "--help") or (corner_uvs and check_sidx):
        sys.stderr.write(f"usage: {prog} IN.ltmc|- > OUT.raw  (float32 x y z per vertex, frames "
                         "back to back, as ltmc-dec --stream; in a segmented file each frame has "
                         "its segment's V)\n"
                         f"       {prog} --corner-uvs IN.ltmc > OUT.txt  (per corner of the faces, in "
                         "their order: u v as %.9g, from TEXC; nothing without it; in a segmented "
                         "file, per segment after a line '# segment S frame F')\n"
                         f"       {prog} --check-sidx IN.ltmc  (decodes, then checks the seek index "
                         "(R16, §3.5) against the chunks; one line on stderr)\n")
        return 2
    try:
        if argv[1] == "-":
            data = sys.stdin.buffer.read()
        else:
            with open(argv[1], "rb") as f:
                data = f.read()
    except OSError as e:
        sys.stderr.write(f"{prog}: error: {e}\n")
        return 1
    out = sys.stdout.buffer

    def write(b):
        out.write(b)
        out.flush()
    try:
        d = Decoder(data, write if not (corner_uvs or check_sidx) else (lambda b: None))
        d.run()
        if corner_uvs and not d.seq.segmented:
            if d.uvs is not None:
                uv, corners = d.uvs
                out.write("".join("%.9g %.9g\n" % (float(uv[e, 0]), float(uv[e, 1])) for e in corners).encode())
        elif corner_uvs:
            for i, sgm in enumerate(d.segments):
                out.write(f"# segment {i} frame {sgm['frame']}\n".encode())
                if sgm["uvs"] is not None:
                    uv, corners = sgm["uvs"]
                    out.write("".join("%.9g %.9g\n" % (float(uv[e, 0]), float(uv[e, 1]))
                                      for e in corners).encode())
        if check_sidx:
            wrong = check_seek_index(d)
            if wrong is None:
                sys.stderr.write(f"{prog}: {argv[1]}: no sidx\n")
            elif wrong:
                sys.stderr.write(f"{prog}: error: {argv[1]}: sidx: " + "; ".join(wrong) + "\n")
                return 1
            else:
                sys.stderr.write(f"{prog}: {argv[1]}: sidx ok: one entry per KEYF"
                                 + (f", {len(d.segments) - 1} segments listed" if d.seq.segmented else "")
                                 + "\n")
    except LtmcError as e:
        sys.stderr.write(f"{prog}: error: {argv[1]}: {e}\n")
        return 1
    except (RuntimeError, BrokenPipeError) as e:
        sys.stderr.write(f"{prog}: error: {e}\n")
        return 1
    except Exception as e:  # a bug of this decoder, or a hostile input it did not foresee
        sys.stderr.write(f"{prog}: error: {argv[1]}: internal error: {type(e).__name__}: {e}\n")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
