#!/usr/bin/python3
"""Joins .ltmc files of one topology each into one segmented file (spec/ltmc-format.md 1.8, §3.2c),
written from the spec alone, to test decoders of segments before an encoder writes them.

    /usr/bin/python3 spec/reference/make_segmented.py -o OUT.ltmc PIECE.ltmc PIECE.ltmc [...]
        [--allow-informative] [--no-sidx]

OUT holds the pieces' frames one after another, each piece a segment:
- the file header with minor version 8;
- the first piece's SEQH with `segmented` set (flags bit 0), frame_count the sum of the pieces'
  frames (FEND's count, so open-ended pieces join too), max_clusters the largest of the pieces';
  then its TEXC (if any), its CONN or CONK, and its KEYF, RMOD, INTF and INTG chunks;
- for each later piece: a SEGM (frame_index: the frames before it; its SEQH's V, F and anchor
  step), its TEXC (if any), its CONN or CONK, then its KEYF, RMOD, INTF and INTG chunks with each
  chunk's leading u32 frame_index moved on by the frames before it, and its CRC-32C recomputed;
- a new sidx (§3.5): one entry per KEYF, then the segment list (for each later segment the place
  of its first KEYF's entry, as gaps, and the bytes from its SEGM to that KEYF); then FEND with
  the total.
The pieces' own sidx and every other ancillary chunk are left out.

Pieces must be files of one topology (SEQH's `segmented` clear, no SEGM), each first KEYF carrying
a vertex map (their encoders always write one). SEQH fields other than V, F, frame_count,
anchor_step and max_clusters must be equal in all pieces, or the join is refused (frames_per_second,
gop_length, key_frame_qp, matrix_step_log2): the segmented file has one of each. With
--allow-informative, gop_length and key_frame_qp, which §3.1 calls informative (they bind no
decoding), may differ and the first piece's are written. --no-sidx leaves out the seek index.
Exit status 1 with one line on stderr on a refusal or a piece that is not a well-formed file.
"""

import os
import struct
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ltmc_decode import MAGIC, crc32c  # noqa: E402

SEQH_FORMAT = "<IIIfIIBBHd"   # §3.1: V F frame_count fps gop_length max_clusters key_qp s flags h
FIELDS = ("vertex_count", "face_count", "frame_count", "frames_per_second", "gop_length",
          "max_clusters", "key_frame_qp", "matrix_step_log2", "flags", "anchor_step")
BODY = ("KEYF", "RMOD", "INTF", "INTG")   # chunks that start with a u32 frame_index


class Refused(Exception):
    pass


def varint(u):
    out = bytearray()
    while True:
        b = u & 0x7F
        u >>= 7
        if u:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def chunk(name, payload):
    """§3: type, length, payload, CRC-32C of the three."""
    head = name.encode("latin-1") + struct.pack("<I", len(payload))
    return head + payload + struct.pack("<I", crc32c(head + payload))


def read_chunks(path, data):
    """The chunks of a file as (type, payload), checking the framing and CRCs (R6, R7, R10)."""
    if len(data) < 12 or data[:8] != MAGIC:
        raise Refused(f"{path}: not an LTMC file")
    major, _ = struct.unpack_from("<HH", data, 8)
    if major != 1:
        raise Refused(f"{path}: major version {major}")
    out, pos = [], 12
    while pos < len(data):
        if pos + 12 > len(data):
            raise Refused(f"{path}: chunk at offset {pos} cut short")
        name, length = struct.unpack_from("<4sI", data, pos)
        name = name.decode("latin-1")
        if pos + 12 + length > len(data):
            raise Refused(f"{path}: chunk {name!r} at offset {pos} cut short")
        if crc32c(data[pos:pos + 8 + length]) != struct.unpack_from("<I", data, pos + 8 + length)[0]:
            raise Refused(f"{path}: chunk {name!r} at offset {pos}: CRC mismatch")
        out.append((name, data[pos + 8:pos + 8 + length]))
        pos += 12 + length
        if name == "FEND" and pos != len(data):
            raise Refused(f"{path}: bytes after FEND")
    if not out or out[-1][0] != "FEND":
        raise Refused(f"{path}: the file ends before FEND")
    return out


class Piece:
    """One input file: its SEQH fields, TEXC, connectivity chunk, GOP chunks and frame count."""

    def __init__(self, path):
        with open(path, "rb") as f:
            data = f.read()
        self.path = path
        critical = [(n, p) for n, p in read_chunks(path, data) if "A" <= n[0] <= "Z"]
        names = [n for n, _ in critical]
        if names[0] != "SEQH" or len(critical[0][1]) != 36:
            raise Refused(f"{path}: the first chunk is not a SEQH of 36 bytes")
        self.seq = dict(zip(FIELDS, struct.unpack(SEQH_FORMAT, critical[0][1])))
        if self.seq["flags"]:
            raise Refused(f"{path}: SEQH flags 0x{self.seq['flags']:04x}: not a file of one topology")
        i = 1
        self.texc = None
        if names[i] == "TEXC":
            self.texc = critical[i][1]
            i += 1
        if names[i] not in ("CONN", "CONK"):
            raise Refused(f"{path}: no CONN or CONK after SEQH (and TEXC)")
        self.conn = critical[i]
        self.body = critical[i + 1:-1]
        for n, p in self.body:
            if n not in BODY:
                raise Refused(f"{path}: a {n} chunk where KEYF, RMOD, INTF or INTG may come")
            if len(p) < 4:
                raise Refused(f"{path}: a {n} chunk without a frame_index")
        if not self.body or self.body[0][0] != "KEYF":
            raise Refused(f"{path}: the connectivity is not followed by a KEYF")
        if len(self.body[0][1]) < 5 or not self.body[0][1][4] & 1:
            raise Refused(f"{path}: the first KEYF has no vertex map (has_vertex_map clear)")
        fend = critical[-1][1]
        if len(fend) != 4:
            raise Refused(f"{path}: FEND payload is not 4 bytes")
        self.frames = struct.unpack("<I", fend)[0]
        if self.frames == 0 or (self.seq["frame_count"] and self.frames != self.seq["frame_count"]):
            raise Refused(f"{path}: FEND count {self.frames}, SEQH says {self.seq['frame_count']}")


def join(pieces, allow_informative=False, sidx=True):
    """The bytes of the segmented file of the pieces (Piece objects), in order."""
    if len(pieces) < 2:
        raise Refused("give at least two pieces")
    first = pieces[0].seq
    must_match = ["frames_per_second", "matrix_step_log2"]
    if not allow_informative:
        must_match += ["gop_length", "key_frame_qp"]
    for p in pieces[1:]:
        for name in must_match:
            a, b = first[name], p.seq[name]
            if (struct.pack("<f", a) != struct.pack("<f", b)) if name == "frames_per_second" else a != b:
                raise Refused(f"{p.path}: SEQH {name} {b} differs from {pieces[0].path}'s {a}; "
                              "a segmented file has one" +
                              (" (--allow-informative lets gop_length and key_frame_qp differ)"
                               if name in ("gop_length", "key_frame_qp") else ""))
    total = sum(p.frames for p in pieces)
    if total >= 1 << 32:
        raise Refused("more than 2^32 - 1 frames")
    seq = dict(first, frame_count=total, flags=1,
               max_clusters=max(p.seq["max_clusters"] for p in pieces))
    out = bytearray(MAGIC + struct.pack("<HH", 1, 8))
    out += chunk("SEQH", struct.pack(SEQH_FORMAT, *(seq[f] for f in FIELDS)))
    keyfs, segms = [], []          # (frame_index, offset) per KEYF; (offset, KEYF number) per SEGM
    frames = 0
    for k, p in enumerate(pieces):
        if k:
            segms.append((len(out), len(keyfs)))
            out += chunk("SEGM", struct.pack("<IIIId", frames, p.seq["vertex_count"],
                                             p.seq["face_count"], 0, p.seq["anchor_step"]))
        if p.texc is not None:
            out += chunk("TEXC", p.texc)
        out += chunk(*p.conn)
        for name, payload in p.body:
            fi = struct.unpack_from("<I", payload)[0] + frames
            if name == "KEYF":
                keyfs.append((fi, len(out)))
            out += chunk(name, struct.pack("<I", fi) + payload[4:])
        frames += p.frames
    if sidx:   # §3.5: entries as increases over the previous (the first over frame 0, offset 0)
        body = bytearray(varint(len(keyfs)))
        f0 = o0 = 0
        for f, o in keyfs:
            body += varint(f - f0) + varint(o - o0)
            f0, o0 = f, o
        body += varint(len(segms))   # since 1.8: the segments after the first
        prev = -1
        for off, place in segms:      # the first entry's place as gaps, then SEGM to that KEYF
            body += varint(place - prev - 1) + varint(keyfs[place][1] - off)
            prev = place
        out += chunk("sidx", bytes(body))
    out += chunk("FEND", struct.pack("<I", total))
    return bytes(out)


def main(argv):
    args = argv[1:]
    allow = "--allow-informative" in args
    no_sidx = "--no-sidx" in args
    args = [a for a in args if a not in ("--allow-informative", "--no-sidx")]
    if "-o" not in args or args.index("-o") + 1 >= len(args) or args[0] in ("-h", "--help"):
        sys.stderr.write(__doc__)
        return 2
    i = args.index("-o")
    out_path = args[i + 1]
    paths = args[:i] + args[i + 2:]
    try:
        pieces = [Piece(p) for p in paths]
        data = join(pieces, allow, not no_sidx)
    except Refused as e:
        sys.stderr.write(f"make_segmented.py: refused: {e}\n")
        return 1
    except OSError as e:
        sys.stderr.write(f"make_segmented.py: error: {e}\n")
        return 1
    with open(out_path, "wb") as f:
        f.write(data)
    sys.stderr.write(f"make_segmented.py: {out_path}: {len(pieces)} segments, "
                     f"{sum(p.frames for p in pieces)} frames, {len(data)} bytes\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
