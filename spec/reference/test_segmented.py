#!/usr/bin/python3
"""Tests the Python decoder's segments (spec/ltmc-format.md 1.8, §3.2c, R22) on files joined by
make_segmented.py from one-topology pieces, and on damaged variants of them.

    /usr/bin/python3 spec/reference/test_segmented.py [--vectors DIR] [--ltmc-enc PATH] [--out DIR]

- Joins: pieces from the conformance vectors (DIR, default tests/vectors), one-frame pieces cut
  from them (their first KEYF alone), and with --ltmc-enc small meshes of other topologies that
  it encodes (a tetrahedron of 3 frames, of 1 frame, textured with a seam, with CONN; a 9x9 grid
  of 7 frames, with CONK and CONN and at another GOP length). For each join the decoder's output
  must be exactly, byte for byte, the concatenation of its outputs on the pieces; the same
  without the sidx; and the seek index that make_segmented.py wrote must pass R16 and name every
  KEYF and SEGM (check_seek_index).
- Refusals of make_segmented.py: pieces whose SEQH's matrix_step_log2 or gop_length differ.
- Damaged variants: each must be rejected naming its rule, after exactly the frames before the
  offending chunk; a few harmless changes must decode the same.
With --out DIR, every file made is kept there (joins as join-*.ltmc, variants as bad-*.ltmc or
ok-*.ltmc), for compare.py against another decoder. Exit status 1 on any failure.
"""

import math
import os
import struct
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ltmc_decode as L  # noqa: E402
import make_segmented as M  # noqa: E402

FAILURES = []
OUT_DIR = None


def decode(data):
    """(output bytes, frames, error message or None, decoder)."""
    out = []
    d = L.Decoder(data, out.append)
    err = None
    try:
        d.run()
    except L.LtmcError as e:
        err = str(e)
    return b"".join(out), d.frames_out, err, d


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what, flush=True)
    if not cond:
        FAILURES.append(what)


def keep(name, data):
    if OUT_DIR:
        with open(os.path.join(OUT_DIR, name), "wb") as f:
            f.write(data)


# -- chunk lists, to cut and damage files ---------------------------------------------------------

def parse(data):
    """[(type, payload)] of a file whose framing is sound."""
    out, pos = [], 12
    while pos < len(data):
        name, length = struct.unpack_from("<4sI", data, pos)
        out.append((name.decode("latin-1"), data[pos + 8:pos + 8 + length]))
        pos += 12 + length
    return out


def build(header, chunks):
    return header + b"".join(M.chunk(n, p) for n, p in chunks)


def first_key_frame_only(data):
    """A one-frame file: the file's SEQH (frame_count 1), TEXC, connectivity and first KEYF."""
    chunks = parse(data)
    out = []
    for n, p in chunks:
        if n == "SEQH":
            p = p[:8] + struct.pack("<I", 1) + p[12:]
        elif n == "KEYF":
            out.append((n, p))
            break
        elif not ("A" <= n[0] <= "Z"):
            continue
        out.append((n, p))
    out.append(("FEND", struct.pack("<I", 1)))
    return build(data[:12], out)


def strip_vertex_map(keyf):
    """The KEYF payload without its vertex map (flag bits 0, 2 and 4 cleared): the map in force
    would then be the previous KEYF's (§3.3), which a segment's first KEYF does not have."""
    rd = L.Reader(keyf, "KEYF", "")
    rd.u32()
    flags = rd.u8()
    assert flags & 1
    rd.bytes(rd.varint())                     # the Draco mesh
    start = rd.pos
    rd.bytes(rd.varint())                     # the map block, or the symbols block
    if flags & 16:
        rd.bytes(rd.varint())                 # the escapes block
    return keyf[:4] + bytes([flags & ~(1 | 4 | 16)]) + keyf[5:start] + keyf[rd.pos:]


# -- pieces ------------------------------------------------------------------------------------

def tetra(d, n, uv=False):
    os.makedirs(d, exist_ok=True)
    for k in range(n):
        x, z = 0.5 + 0.01 * k, 1.125 + 0.25 * k
        with open(os.path.join(d, f"{k + 1:02d}.obj"), "w") as f:
            for v in ((x, 0.25, 0.125), (x + 1, 0.25, 0.125), (x, 1.25, 0.125), (x, 0.25, z)):
                f.write("v %g %g %g\n" % v)
            if uv:   # vertex 1 on a seam (two coordinates), vertex 0 too
                for t in ((0, 0), (1, 0), (0, 1), (1, 1), (0.5, 0.5), (0.25, 0.75)):
                    f.write("vt %g %g\n" % t)
                f.write("f 1/1 3/3 2/2\nf 1/1 2/5 4/4\nf 2/2 3/3 4/4\nf 3/3 1/1 4/6\n")
            else:
                f.write("f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n")


def grid(d, n, N=9):
    os.makedirs(d, exist_ok=True)
    for k in range(n):
        with open(os.path.join(d, f"{k + 1:02d}.obj"), "w") as f:
            for i in range(N):
                for j in range(N):
                    f.write("v %.6f %.6f %.6f\n" % (i / (N - 1), j / (N - 1), 0.1 * math.sin(
                        3 * i / (N - 1) + 0.4 * k) * math.cos(2 * j / (N - 1) - 0.3 * k)))
            for i in range(N - 1):
                for j in range(N - 1):
                    a = i * N + j + 1
                    f.write(f"f {a} {a + N} {a + 1}\nf {a + 1} {a + N} {a + N + 1}\n")


def encoded_pieces(enc, tmp):
    """Pieces of other topologies, encoded by ENC with the vectors' file fields (30 fps, matrix
    step 2^-5, GOP 3, key frames at qp 14), so that they join the pcow vectors of GOP 3."""
    specs = {
        "tetra3": (lambda d: tetra(d, 3), "--clusters 1 --anchors 0"),
        "tetra3-conn": (lambda d: tetra(d, 3), "--clusters 1 --anchors 0 --keep-face-order"),
        "tetra1": (lambda d: tetra(d, 1), "--clusters 1 --anchors 0"),
        "tetra-uv": (lambda d: tetra(d, 4, uv=True), "--clusters 2 --anchors 0"),
        "grid7": (lambda d: grid(d, 7), "--clusters 6 --anchors 2"),
        "grid7-conn": (lambda d: grid(d, 7), "--clusters 6 --anchors 2 --keep-face-order"),
        "grid7-gop7": (lambda d: grid(d, 7), "--clusters 6 --gop 7"),
    }
    out = {}
    for name, (make, opts) in specs.items():
        src = os.path.join(tmp, "src-" + name.split("-")[0] + ("-uv" if "uv" in name else ""))
        if not os.path.isdir(src):
            make(src)
        path = os.path.join(tmp, name + ".ltmc")
        args = [enc, src, "-o", path, "-y", "--key-qp", "14", "--matrix-bits", "5", "--fps", "30"] \
            + ([] if "--gop" in opts else ["--gop", "3"]) + opts.split()
        r = subprocess.run(args, capture_output=True)
        if r.returncode:
            sys.exit(f"test_segmented.py: {' '.join(args)} failed: {r.stderr.decode().strip()}")
        out[name] = path
    return out


# -- the tests ------------------------------------------------------------------------------------

def test_join(name, paths, allow=False):
    """The join's frames are the pieces' frames, byte for byte; its sidx passes R16 and names
    every KEYF and SEGM; without the sidx it decodes the same."""
    pieces = [M.Piece(p) for p in paths]
    data = M.join(pieces, allow)
    keep(f"join-{name}.ltmc", data)
    expect, counts = b"", []
    for p in paths:
        with open(p, "rb") as f:
            out, n, err, _ = decode(f.read())
        assert err is None, (p, err)
        expect += out
        counts.append(n)
    out, n, err, d = decode(data)
    check(err is None and out == expect,
          f"join {name}: {len(paths)} segments of {counts} frames (V {[p.seq['vertex_count'] for p in pieces]}), "
          f"{n} frames decoded, {'the same bytes as the pieces' if out == expect else 'DIFFERENT bytes'}"
          + (f" ({err})" if err else ""))
    firsts = [sum(counts[:i]) for i in range(len(counts))]
    check([s["frame"] for s in d.segments] == firsts and
          [s["V"] for s in d.segments] == [p.seq["vertex_count"] for p in pieces],
          f"join {name}: segments start at frames {firsts}")
    try:
        wrong = L.check_seek_index(d)
        check(wrong == [], f"join {name}: sidx passes R16 and names every KEYF and SEGM"
              + (f": {wrong}" if wrong else ""))
    except L.LtmcError as e:
        check(False, f"join {name}: sidx: {e}")
    out2, _, err2, _ = decode(M.join(pieces, allow, sidx=False))
    check(err2 is None and out2 == expect, f"join {name}: the same without the sidx")
    return data


def expect_reject(name, data, rule, frames, contains=None):
    keep(f"bad-{name}.ltmc", data)
    _, n, err, _ = decode(data)
    good = err is not None and err.startswith(rule + ":") and n == frames and \
        (contains is None or contains in err)
    check(good, f"reject {name}: {rule} after {frames} frames — got "
          + (f"{err!r} after {n} frames" if err else f"no error, {n} frames"))


def expect_same(name, data, reference):
    keep(f"ok-{name}.ltmc", data)
    out, n, err, _ = decode(data)
    check(err is None and out == reference, f"accept {name}: the same {n} frames"
          + (f" — got {err}" if err else ""))


def replace(chunks, index, payload):
    return chunks[:index] + [(chunks[index][0], payload)] + chunks[index + 1:]


def test_damaged(data, label):
    """Variants of a join whose second segment starts at frame 5 after a GOP with residual modes
    in an RMOD (SEGM [1]); its third segment has CONK or CONN as noted by the caller."""
    header = data[:12]
    chunks = parse(data)
    names = [n for n, _ in chunks]
    good, _, err, _ = decode(data)
    assert err is None
    segm = names.index("SEGM")
    first_frames = struct.unpack_from("<I", chunks[segm][1])[0]
    seqh = chunks[0][1]

    def seqh_with(flags=None, frame_count=None):
        p = bytearray(seqh)
        if flags is not None:
            p[26:28] = struct.pack("<H", flags)
        if frame_count is not None:
            p[8:12] = struct.pack("<I", frame_count)
        return bytes(p)

    def segm_with(i=segm, frame=None, V=None, F=None, reserved=None, h=None, raw=None):
        fi, v, f, r, hh = struct.unpack("<IIIId", chunks[i][1])
        p = struct.pack("<IIIId", fi if frame is None else frame, v if V is None else V,
                        f if F is None else F, r if reserved is None else reserved,
                        hh if h is None else h)
        return replace(chunks, i, raw if raw is not None else p)

    B = lambda c: build(header, c)   # noqa: E731
    f0 = first_frames
    # SEQH flags (§3.1, R11) and the segmented flag (R22)
    expect_reject(f"{label}-seqh-flag-bit1", B(replace(chunks, 0, seqh_with(flags=3))), "R11", 0)
    expect_reject(f"{label}-seqh-flag-bit15", B(replace(chunks, 0, seqh_with(flags=0x8001))), "R11", 0)
    expect_reject(f"{label}-segmented-clear", B(replace(chunks, 0, seqh_with(flags=0))), "R22", f0,
                  "segmented")
    # SEGM fields (R22)
    expect_reject(f"{label}-segm-frame-plus1", B(segm_with(frame=f0 + 1)), "R22", f0, "frame_index")
    expect_reject(f"{label}-segm-frame-minus1", B(segm_with(frame=f0 - 1)), "R22", f0, "frame_index")
    expect_reject(f"{label}-segm-reserved", B(segm_with(reserved=1)), "R22", f0, "reserved")
    expect_reject(f"{label}-segm-28-bytes", B(segm_with(raw=chunks[segm][1] + b"\0" * 4)), "R22", f0,
                  "payload")
    expect_reject(f"{label}-segm-short", B(segm_with(raw=chunks[segm][1][:20])), "R22", f0, "payload")
    expect_reject(f"{label}-segm-V0", B(segm_with(V=0)), "R22", f0, "vertex_count")
    expect_reject(f"{label}-segm-F0", B(segm_with(F=0)), "R22", f0, "face_count")
    expect_reject(f"{label}-segm-V-limit", B(segm_with(V=(1 << 24) + 1)), "R22", f0, "vertex_count")
    expect_reject(f"{label}-segm-memory", B(segm_with(V=1 << 20, F=1 << 22)), "R22", f0, "MiB")
    for hname, h in (("0", 0.0), ("neg", -1e-3), ("nan", float("nan")), ("inf", float("inf"))):
        expect_reject(f"{label}-segm-h-{hname}", B(segm_with(h=h)), "R22", f0, "anchor step")
    expect_reject(f"{label}-segm-at-frame-count", B(replace(chunks, 0, seqh_with(frame_count=f0))),
                  "R22", f0, "frame_count")
    # where a SEGM may come (R22) and what must follow it
    expect_reject(f"{label}-segm-after-seqh", B(chunks[:1] + [chunks[segm]] + chunks[1:]), "R22", 0,
                  "first KEYF")
    conn = next(i for i, n in enumerate(names) if n in ("CONN", "CONK"))
    expect_reject(f"{label}-segm-before-first-keyf",
                  B(chunks[:conn + 1] + [(chunks[segm][0], struct.pack("<IIIId", 0, *struct.unpack(
                      "<IIId", chunks[segm][1][4:])))] + chunks[conn + 1:]), "R22", 0, "first KEYF")
    expect_reject(f"{label}-segm-twice", B(chunks[:segm + 1] + chunks[segm:]), "R22", f0)
    after = segm + 1 + (names[segm + 1] == "TEXC")      # the segment's CONN or CONK
    expect_reject(f"{label}-segm-then-keyf", B(chunks[:segm + 1] + chunks[after + 1:]), "R22", f0)
    expect_reject(f"{label}-segm-then-fend", B(chunks[:segm + 1] + [("FEND", struct.pack("<I", f0))]),
                  "R22", f0)
    texc = [c for c in chunks if c[0] == "TEXC"]
    if texc:
        expect_reject(f"{label}-segm-two-texc", B(chunks[:segm + 1] + texc[:1] + chunks[segm + 1:]
                                                  if names[segm + 1] == "TEXC" else
                                                  chunks[:segm + 1] + texc[:1] + texc[:1] + chunks[segm + 1:]),
                      "R22", f0, "two TEXCs")
        expect_reject(f"{label}-texc-after-segment-conn",
                      B(chunks[:after + 1] + texc[:1] + chunks[after + 1:]), "R20", f0)
    expect_reject(f"{label}-segment-conn-then-intf",
                  B(chunks[:after + 1] + [c for c in chunks[after + 1:] if c[0] in ("INTF", "INTG")][:1]
                    + chunks[after + 1:]), "R22", f0)
    keyf = after + 1
    assert names[keyf] == "KEYF"
    kp = chunks[keyf][1]
    expect_reject(f"{label}-segment-keyf-frame-plus1",
                  B(replace(chunks, keyf, struct.pack("<I", f0 + 1) + kp[4:])), "R22", f0)
    expect_reject(f"{label}-segment-keyf-without-map", B(replace(chunks, keyf, strip_vertex_map(kp))),
                  "R22", f0, "vertex map")
    expect_reject(f"{label}-connectivity-after-segment-keyf",
                  B(chunks[:keyf + 1] + [chunks[after]] + chunks[keyf + 1:]), "R9", f0 + 1)
    # the GOP before the SEGM still has modes to give (R22, as R13 says of a KEYF)
    last_keyf = max(i for i in range(segm) if names[i] == "KEYF")
    if names[last_keyf + 1] == "RMOD" and last_keyf + 2 < segm:
        kf = struct.unpack_from("<I", chunks[last_keyf][1])[0]
        cut = chunks[:last_keyf + 2] + [(chunks[segm][0], struct.pack("<I", kf + 1) + chunks[segm][1][4:])]
        expect_reject(f"{label}-segm-while-modes-cover", B(cut + chunks[segm + 1:]), "R22", kf + 1,
                      "residual modes")
    # ancillary chunks: allowed after a segment's CONN; not between SEGM and its connectivity, nor
    # after its CONK (§2)
    anc = ("tEST", b"hello")
    segm_frame = struct.unpack_from("<I", chunks[segm][1])[0]
    expect_reject(f"{label}-ancillary-after-segm", B(chunks[:segm + 1] + [anc] + chunks[segm + 1:]), "R22",
                  segm_frame)
    if names[segm + 1] == "TEXC":
        expect_reject(f"{label}-ancillary-after-segment-texc",
                      B(chunks[:segm + 2] + [anc] + chunks[segm + 2:]), "R22", segm_frame)
    segms = [i for i, n in enumerate(names) if n == "SEGM"]
    conns = [i for i, n in enumerate(names) if n == "CONN" and i > segm and any(j < i for j in segms)]
    conks = [i for i, n in enumerate(names) if n == "CONK" and i > segm]
    if conns:
        frames_before = struct.unpack_from("<I", chunks[max(j for j in segms if j < conns[0])][1])[0]
        expect_same(f"{label}-ancillary-after-segment-conn",
                    B(chunks[:conns[0] + 1] + [anc] + chunks[conns[0] + 1:]), good)
    if conks:
        frames_before = struct.unpack_from("<I", chunks[max(j for j in segms if j < conks[0])][1])[0]
        expect_reject(f"{label}-ancillary-after-segment-conk",
                      B(chunks[:conks[0] + 1] + [anc] + chunks[conks[0] + 1:]), "R9", frames_before)
    # a sidx with a damaged segment list is ignored by the front-to-back decoder (§3.5), and
    # rejected by a reader that uses it (R16)
    sidx = names.index("sidx")
    rd = L.Reader(chunks[sidx][1], "sidx", "")
    n = rd.varint()
    for _ in range(2 * n):
        rd.varint()
    entries_end = rd.pos
    m = rd.varint()
    seglist = chunks[sidx][1][rd.pos:]
    bad_lists = {
        "m-equal-n": M.varint(n) + seglist,
        "first-entry-0": M.varint(m) + M.varint(0) + seglist[1:] if seglist[0] < 0x80 else None,
        "bytes-after": M.varint(m) + seglist + b"\0",
        "segm-before-previous-keyf": M.varint(m) + seglist[:1] + M.varint(10 ** 9) + seglist[
            1 + len(M.varint(L.Reader(seglist[1:], "", "").varint())):],
        "no-segment-list": b"",
    }
    for bname, tail in bad_lists.items():
        if tail is None:
            continue
        variant = B(replace(chunks, sidx, chunks[sidx][1][:entries_end] + tail))
        keep(f"sidx-{label}-{bname}.ltmc", variant)
        out, _, err, d = decode(variant)
        try:
            L.check_seek_index(d)
            r16 = None
        except L.LtmcError as e:
            r16 = str(e)
        check(err is None and out == good and r16 is not None and r16.startswith("R16:"),
              f"sidx {label}-{bname}: decoded the same, and R16 for a reader that uses it: {r16}")


def main(argv):
    global OUT_DIR
    args = argv[1:]
    vectors = os.path.join(HERE, "..", "..", "tests", "vectors")
    enc = None
    if "--vectors" in args:
        i = args.index("--vectors")
        vectors = args[i + 1]
        del args[i:i + 2]
    if "--ltmc-enc" in args:
        i = args.index("--ltmc-enc")
        enc = args[i + 1]
        del args[i:i + 2]
    if "--out" in args:
        i = args.index("--out")
        OUT_DIR = args[i + 1]
        os.makedirs(OUT_DIR, exist_ok=True)
        del args[i:i + 2]
    if args:
        sys.stderr.write(__doc__)
        return 2
    tmp = tempfile.mkdtemp(prefix="ltmc-seg-")
    v = lambda name: os.path.join(vectors, name + ".ltmc")  # noqa: E731
    rmod, depth = v("pcow-5frames-gop3-k8-rmod-v1.3"), v("pcow-5frames-gop3-k8-depthfirst-v1.7")
    uv, modes12 = v("pcow-5frames-gop3-k8-uv-seam-v1.5"), v("pcow-5frames-gop3-k8-modes-v1.2")
    awkward = v("awkward-6frames-gop3-k4")

    # one-frame pieces, cut from vectors: their first KEYF alone
    one = {}
    for name in ("pcow-5frames-gop3-k8-rmod-v1.3", "pcow-5frames-gop3-k8-depthfirst-v1.7",
                 "pcow-5frames-gop3-k8-uv-seam-v1.5", "pcow-5frames-gop3-k8-neighbours-v1.6",
                 "awkward-6frames-gop3-k4"):
        with open(v(name), "rb") as f:
            full = f.read()
        cut = first_key_frame_only(full)
        one[name] = os.path.join(tmp, name + "-1frame.ltmc")
        with open(one[name], "wb") as f:
            f.write(cut)
        a, _, e1, _ = decode(full)
        b, n, e2, _ = decode(cut)
        check(e1 is None and e2 is None and n == 1 and b == a[:len(b)],
              f"one-frame piece of {name}: its first frame")

    # refusals of make_segmented.py
    for what, paths, allow, field in (
            ("matrix_step_log2 5 and 8", [rmod, awkward], True, "matrix_step_log2"),
            ("gop_length 3 and 5", [rmod, v("pcow-5frames-gop5-k8-perframe-labels-intg-v1.6")], False,
             "gop_length")):
        try:
            M.join([M.Piece(p) for p in paths], allow)
            check(False, f"make_segmented.py refuses pieces of {what}")
        except M.Refused as e:
            check(field in str(e), f"make_segmented.py refuses pieces of {what}: {e}")

    joins = [
        # vectors only: 4 pieces of pcow (CONK, TEXC after none, CONN, depth-first)
        ("rmod-uv-modes-depthfirst", [rmod, uv, modes12, depth], False),
        ("uv-neighbours-uv", [uv, v("pcow-5frames-gop3-k8-neighbours-v1.6"), uv], False),
        ("live-splitcoef-valuesbymode-intg", [v("pcow-5frames-live-gop3-k8-v1.4"),
                                              v("pcow-5frames-gop3-k8-splitcoef-v1.6"),
                                              v("pcow-5frames-gop3-k8-valuesbymode-v1.7"),
                                              v("pcow-5frames-gop3-k8-intg-v1.6")], False),
        ("conk-v11-mapdeltas", [v("pcow-5frames-gop3-k8-conk-v1.2"), v("pcow-5frames-gop2-k8-v1.1"),
                                v("pcow-5frames-gop3-k8-mapdeltas-v1.4")], True),
        # another topology among the vectors: awkward (V 9) with the pcow vectors of step 2^-8
        ("awkward-gop2-perframe-awkward", [awkward, v("pcow-5frames-gop2-k8"),
                                           v("pcow-5frames-perframe-labels"), awkward], True),
        ("perframe-intg-rmod", [v("pcow-5frames-gop5-k8-perframe-labels-intg-v1.6"), rmod], True),
        # one-frame segments
        ("1frame-rmod-1frame", [one["pcow-5frames-gop3-k8-rmod-v1.3"], rmod,
                                one["pcow-5frames-gop3-k8-depthfirst-v1.7"]], False),
        ("uv-1frame-1frame-depthfirst", [uv, one["pcow-5frames-gop3-k8-uv-seam-v1.5"],
                                         one["pcow-5frames-gop3-k8-neighbours-v1.6"], depth], False),
        ("awkward-1frame-awkward", [awkward, one["awkward-6frames-gop3-k4"], awkward], False),
    ]
    damaged = [("rmod-uv-modes-depthfirst", "uvjoin")]
    if enc:
        e = encoded_pieces(enc, tmp)
        joins += [
            ("rmod-tetra3-depthfirst", [rmod, e["tetra3"], depth], False),
            ("tetra1-rmod", [e["tetra1"], rmod], False),
            ("conk-tetra1-grid7conn-tetra1-intg", [v("pcow-5frames-gop3-k8-conk-v1.2"), e["tetra1"],
                                                   e["grid7-conn"], e["tetra1"],
                                                   v("pcow-5frames-gop3-k8-intg-v1.6")], False),
            ("uv-tetrauv-modes-uv", [uv, e["tetra-uv"], modes12, uv], False),
            ("grid7-grid7gop7-tetra3conn-grid7", [e["grid7"], e["grid7-gop7"], e["tetra3-conn"],
                                                  e["grid7"]], True),
            ("tetra3-tetrauv-tetra3conn", [e["tetra3"], e["tetra-uv"], e["tetra3-conn"]], False),
        ]
        damaged += [("rmod-tetra3-depthfirst", "tetra"), ("uv-tetrauv-modes-uv", "tetrauv"),
                    ("conk-tetra1-grid7conn-tetra1-intg", "grid")]
    made = {}
    for name, paths, allow in joins:
        made[name] = test_join(name, paths, allow)
    for name, label in damaged:
        test_damaged(made[name], label)
    # a file of one topology with `segmented` set and no SEGM decodes as before
    with open(rmod, "rb") as f:
        data = f.read()
    chunks = parse(data)
    p = bytearray(chunks[0][1])
    p[26:28] = b"\1\0"
    good, _, _, _ = decode(data)
    expect_same("segmented-flag-without-segm", build(data[:12], replace(chunks, 0, bytes(p))), good)
    print(f"{len(FAILURES)} failures" if FAILURES else "all passed")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
