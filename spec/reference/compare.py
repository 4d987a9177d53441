#!/usr/bin/python3
"""Checks the Python decoder against the reference decoder (spec/ltmc-format.md §4, Conformance).

    /usr/bin/python3 spec/reference/compare.py LTMC_DEC FILE.ltmc... [--vectors DIR] [--not-reference]

For each file: runs `LTMC_DEC --stream FILE` and `ltmc_decode.py FILE`, and checks that both
output the same number of frames and that every coordinate of every frame agrees to within
1e-5 * L, or one binary32 unit in the last place of the reference's coordinate where that is
larger; L is the mean length of the faces' edges (three per face, each face counted) over all
frames of the reference output. When the reference rejects a file, the Python decoder must
reject it too, after the same frames. One line per file; exit status 1 on any mismatch.

With --vectors DIR (default: tests/vectors next to this script's spec/ folder, when no file is
given), it also checks the conformance vectors: each one's MANIFEST line (frame count and
FNV-1a-64 of the decoded float32 stream) against the reference output, and the Python output
against the tolerance (its hash is printed, but a hash differing is not a failure: §4 asks for
agreement within the tolerance, not bit for bit). --not-reference: LTMC_DEC is not the reference
decoder (ltmc-dec on CHOLMOD) but another conforming one, such as ltmc-dec built with Eigen's
solver, so its own output need not match the MANIFEST hashes either.
"""

import os
import subprocess
import sys
import time

import numpy as np

NOT_REFERENCE = False
sys.dont_write_bytecode = True   # no __pycache__ in the repository
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ltmc_decode  # noqa: E402

TOL = 1e-5


def fnv1a64(b):
    h = 0xCBF29CE484222325
    for x in b:
        h = ((h ^ x) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


class _Stop(Exception):
    pass


def segment_layout(path):
    """[(first frame, V, faces)] per segment, from the Python decoder: for a file of one topology
    (SEQH's `segmented` clear) decoding only up to the first frame (CONK's faces need the first
    key frame); for a segmented file (1.8, §3.2c) the whole file, each segment's faces being known
    at its first KEYF. None when the decoder rejects the file before any frame's faces."""
    with open(path, "rb") as f:
        data = f.read()

    def stop(_):
        raise _Stop()
    d = ltmc_decode.Decoder(data, stop)
    try:
        d.run()
    except (_Stop, ltmc_decode.LtmcError):
        pass
    if d.seq is None:
        return None
    if d.seq.segmented:
        d = ltmc_decode.Decoder(data, lambda b: None)
        try:
            d.run()
        except ltmc_decode.LtmcError:
            pass
    return [(s["frame"], s["V"], s["faces"]) for s in d.segments]


def split_frames(stream, layout):
    """The float32 stream as one (n, V, 3) array per segment (the last one takes every frame
    left), and whether bytes are left that are not a whole frame."""
    out, pos = [], 0
    for i, (first, V, _) in enumerate(layout):
        fb = 12 * V
        n = (len(stream) - pos) // fb
        if i + 1 < len(layout):
            n = min(n, layout[i + 1][0] - first)
        out.append(np.frombuffer(stream[pos:pos + n * fb], "<f4").reshape(n, V, 3))
        pos += n * fb
        if i + 1 < len(layout) and n < layout[i + 1][0] - first:
            break
    return out, pos != len(stream)


def edge_sum(frames, faces):
    """§4: the lengths of the faces' edges, three per face, summed over the frames, and their count."""
    total, n = 0.0, 0
    for X in frames:
        X = X.astype(np.float64)
        for a, b in ((0, 1), (1, 2), (2, 0)):
            total += np.linalg.norm(X[faces[:, a]] - X[faces[:, b]], axis=1).sum()
            n += faces.shape[0]
    return total, n


def mean_edge(frames, faces):
    """§4: mean length of the faces' edges, three per face, over all frames."""
    total, n = edge_sum(frames, faces)
    return total / n


def run(cmd):
    t = time.perf_counter()
    try:
        r = subprocess.run(cmd, capture_output=True)
    except OSError as e:
        sys.stderr.write(f"compare.py: error: cannot run {cmd[0]}: {e}\n")
        sys.exit(2)
    return r.returncode, r.stdout, r.stderr.decode(errors="replace").strip(), time.perf_counter() - t


def compare(dec, path, expect=None):
    """Returns (ok, line)."""
    name = os.path.basename(path)
    rc_ref, ref, err_ref, t_ref = run([dec, "--stream", "--segments", path])
    rc_py, py, err_py, t_py = run([sys.executable, os.path.join(HERE, "ltmc_decode.py"), path])
    layout = segment_layout(path)
    if layout is None:
        ok = rc_ref != 0 and rc_py != 0 and not ref and not py
        return ok, f"{name}: both reject before any frame" if ok else \
            f"{name}: MISMATCH ref rc={rc_ref} py rc={rc_py} ({err_py})"
    # Since 1.8 a segmented file's frames have their segment's V (§3.2c): split by the layout.
    R_segs, ref_partial = split_frames(ref, layout)
    P_segs, py_partial = split_frames(py, layout)
    nref, npy = sum(x.shape[0] for x in R_segs), sum(x.shape[0] for x in P_segs)
    problems = []
    if ref_partial or py_partial:
        problems.append("a partial frame")
    if (rc_ref == 0) != (rc_py == 0):
        problems.append(f"ref rc={rc_ref} py rc={rc_py}" + (f" ({err_py})" if rc_py else
                                                             f" (ref: {err_ref})"))
    if nref != npy:
        problems.append(f"frames ref {nref} py {npy}")
    n = min(nref, npy)
    pairs, left = [], n        # per segment: reference and Python frames of the first n, faces
    for (first, V, faces), R, P in zip(layout, R_segs, P_segs):
        k = min(left, R.shape[0], P.shape[0])
        if k:
            pairs.append((first, R[:k], P[:k], faces))
        left -= k
    have_faces = all(f is not None for _, _, _, f in pairs)
    ulps, diff, beyond, where = 0.0, 0.0, False, None
    if n and have_faces:
        total = count = 0
        for _, R, _, faces in pairs:
            t, c = edge_sum(R, faces)
            total, count = total + t, count + c
        L = total / count
        for first, R, P, _ in pairs:
            absdiff = np.abs(R.astype(np.float64) - P.astype(np.float64))
            d = absdiff.max() / L
            if not np.isfinite(d) or d > diff or where is None:
                w = np.unravel_index(np.argmax(absdiff), R.shape)
                diff, where = d, (first + w[0], w[1], w[2])
            ulps = max(ulps, (absdiff / np.spacing(np.abs(R))).max())
            # §4: each coordinate within 1e-5 mean edges, or one binary32 ulp where that is larger
            bound = np.maximum(TOL * L, np.spacing(np.abs(R)).astype(np.float64))
            beyond |= bool((absdiff > bound).any())
    else:
        L = float("nan")
    if not np.isfinite(diff) or beyond:
        problems.append(f"largest difference {diff:.3g} mean edges at frame {where[0]} "
                        f"vertex {where[1]} coordinate {where[2]}")
    extra = ""
    if expect is not None and not NOT_REFERENCE:
        frames, h = expect
        href, hpy = fnv1a64(ref), fnv1a64(py)
        if nref != frames or f"{href:016x}" != h:
            problems.append(f"reference output does not match MANIFEST ({nref} frames, {href:016x})")
        extra = f", MANIFEST {'ok' if f'{href:016x}' == h else 'DIFFERS'} (python hash " \
                f"{'identical' if hpy == href else 'differs'})"
    status = "ok" if not problems else "MISMATCH: " + "; ".join(problems)
    rej = f", both reject after {n} frames ({err_py})" if rc_ref and rc_py else ""
    bits = " bit-identical" if ref == py else ""
    Vs = [V for _, V, _ in layout]
    vdesc = f"V={Vs[0]}" if len(Vs) == 1 else f"{len(Vs)} segments, V={','.join(map(str, Vs))}"
    return not problems, (f"{name}: {n} frames, {vdesc}, mean edge {L:.6g}, largest difference "
                          f"{diff:.3g} mean edges ({ulps:.3g} binary32 ulp){bits}{rej}{extra}; ref {t_ref:.2f} s, "
                          f"python {t_py:.2f} s: {status}")


def main(argv):
    global NOT_REFERENCE
    args = argv[1:]
    if "--not-reference" in args:
        NOT_REFERENCE = True
        args.remove("--not-reference")
    vectors = None
    if "--vectors" in args:
        i = args.index("--vectors")
        vectors = args[i + 1]
        del args[i:i + 2]
    if not args:
        sys.stderr.write(__doc__)
        return 2
    dec, files = args[0], args[1:]
    if vectors is None and not files:
        vectors = os.path.join(HERE, "..", "..", "tests", "vectors")
    ok = True
    if vectors:
        with open(os.path.join(vectors, "MANIFEST")) as f:
            for line in f:
                w = line.split()
                if not w or w[0].startswith("#"):
                    continue
                good, msg = compare(dec, os.path.join(vectors, w[0]), (int(w[1]), w[2]))
                ok &= good
                print(msg, flush=True)
    for path in files:
        good, msg = compare(dec, path)
        ok &= good
        print(msg, flush=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
