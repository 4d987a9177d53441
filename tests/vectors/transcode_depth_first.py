"""Re-sends a 1.6 file's residual mode coefficients in 1.7's depth-first order (spec §3.3, KEYF
flag bit 5), and with --values-by-mode its mode values mode by mode (flag bit 6), losslessly: the
same quantised coefficients and values, predicted and laid out as 1.7 says, so the frames are bit
for bit those of the input. From pcow-5frames-gop3-k8-splitcoef-v1.6 (tests/vectors/MANIFEST) it
made pcow-5frames-gop3-k8-depthfirst-v1.7, and with --values-by-mode
pcow-5frames-gop3-k8-valuesbymode-v1.7:

    python3 tests/vectors/transcode_depth_first.py IN.ltmc OUT.ltmc [--values-by-mode]

Only for files whose GOPs carry their modes in an RMOD with split_mode_coefficients, as 1.6
encoders write them. Uses the second decoder (spec/reference) for everything it reads."""
import os
import struct
import sys

import numpy as np
import zstandard

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "spec", "reference"))
import ltmc_decode as L  # noqa: E402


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


def svarint(v):
    return varint((v << 1) if v >= 0 else ((-v) << 1) - 1)


def block(content):
    z = zstandard.ZstdCompressor(level=19).compress(bytes(content))
    return varint(len(z)) + z


def chunk(name, payload):
    head = name.encode("latin-1") + struct.pack("<I", len(payload))
    return head + payload + struct.pack("<I", L.crc32c(head + payload))


def main(src, dst, values_by_mode):
    data = open(src, "rb").read()
    decoder = L.Decoder(data, lambda frame: None)
    quantised = []   # per RMOD, the decoder's Q (r x V) as the 1.6 order gave it
    mode_values = []  # per RMOD, its B (L x r x 3), as integers
    original_init = L.ResidualModes.__init__

    def keep(self, rd, seq, *rest):
        e, s_b = struct.unpack_from("<bB", rd.data, rd.pos + 1)   # after r
        original_init(self, rd, seq, *rest)
        quantised.append(np.rint(self.C.T / (seq.h * 2.0 ** e)).astype(np.int64))
        mode_values.append(np.rint(self.B * 2.0 ** s_b).astype(np.int64))
    L.ResidualModes.__init__ = keep
    decoder.run()
    L.ResidualModes.__init__ = original_init
    decoder.next_frame = 0   # chunks() again, for the bytes
    indptr, indices, order = L.depth_first_order(decoder.faces, decoder.seq.V)

    out = bytearray(data[:10]) + struct.pack("<H", 7)
    gop = 0
    key_frames = []   # (frame index, byte offset) of each KEYF in the new file, for its sidx
    for name, payload, _ in decoder.chunks():
        if name == "sidx":   # the KEYFs moved: the index of their new offsets
            entries = varint(len(key_frames))
            last = (0, 0)
            for entry in key_frames:
                entries += varint(entry[0] - last[0]) + varint(entry[1] - last[1])
                last = entry
            payload = entries
        if name == "KEYF":
            key_frames.append((struct.unpack_from("<I", payload, 0)[0], len(out)))
            flags = payload[4]
            assert flags & 8, "the GOP's modes are not in the split layout"
            payload = payload[:4] + bytes([flags | 32 | (64 if values_by_mode else 0)]) + payload[5:]
        elif name == "RMOD":
            rd = L.Reader(payload, "RMOD", "R19")
            rd.u32(), rd.u8(), rd.i8(), rd.u8(), rd.varint()
            head = payload[:rd.pos]
            values_size = rd.varint()
            values = payload[rd.pos - len(varint(values_size)):rd.pos + values_size]
            if values_by_mode:   # mode by mode, x y z, frame by frame, against the frame before
                B = mode_values[gop].transpose(1, 2, 0)
                residuals = np.diff(B, axis=2, prepend=0)
                values = block(b"".join(svarint(int(t)) for t in residuals.ravel()))
            Q = quantised[gop][:, order]   # positions
            gop += 1
            r, V = Q.shape
            residuals = np.zeros((r, V), np.int64)
            for k in range(V):
                nb = indices[indptr[k]:indptr[k + 1]]
                if nb.size:
                    S = Q[:, nb].sum(axis=1)
                    c, half = nb.size, nb.size // 2
                    P = np.where(S >= 0, (S + half) // c, -((-S + half) // c))
                    residuals[:, k] = Q[:, k] - P
                else:
                    residuals[:, k] = Q[:, k]
            flat = residuals.ravel()
            mask = np.packbits(flat != 0, bitorder="little").tobytes()
            moved = b"".join(svarint(int(t - 1 if t > 0 else t)) for t in flat[flat != 0])
            payload = head + values + block(mask) + block(moved)
        out += chunk(name, payload)
    open(dst, "wb").write(bytes(out))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], "--values-by-mode" in sys.argv[3:])
