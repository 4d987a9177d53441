"""Writing .ltmc files: ltmc.Encoder and ltmc.encode, over the encoder library (ltmc_encoder.h).

Frames are pushed one by one and each group of frames (GOP) is coded and written while the next
ones come, so an encode holds at most max_delay frames (default: gop) whatever its length. The
bytes depend only on the frames and the options: the same as `ltmc-enc -` writes for the same
float32 frames and options.
"""
import ctypes
import os

import numpy as np

from . import _native
from .encoder_settings import make_settings
from .errors import ERROR_INVALID_ARGUMENT, Error

_PARTS = ("key_frame_bytes", "connectivity_bytes", "label_bytes", "matrix_bytes", "anchor_bytes", "mode_bytes",
          "container_bytes", "uv_bytes")


class EncoderStats:
    """What an encoder wrote: `bytes` (the file's size once closed), `frames` (frames written),
    `bpvf` (bits per vertex and frame), `gops` (a list of dicts: first_frame, frames, bytes,
    target_met, figure), `parts` (a dict of bytes by part: key_frame_bytes, connectivity_bytes,
    label_bytes, matrix_bytes, anchor_bytes, mode_bytes, container_bytes, uv_bytes), `frames_pushed`,
    `gops_missing_target` and `farthest_figure` (with a target: the GOPs that missed it even at
    their finest setting, and the figure the farthest of them reached)."""

    def __init__(self, raw, gops, vertex_count):
        self.bytes = raw.bytes_written
        self.frames = raw.frames_written
        self.frames_pushed = raw.frames_pushed
        self.bpvf = 8.0 * raw.bytes_written / (vertex_count * raw.frames_written) if raw.frames_written else 0.0
        self.parts = {name: getattr(raw, name) for name in _PARTS}
        self.gops = gops
        self.gops_missing_target = raw.gops_missing_target
        self.farthest_figure = raw.farthest_figure

    def __repr__(self):
        return "<ltmc.EncoderStats %d bytes, %d frames, %.3f bpvf, %d GOPs>" % (
            self.bytes, self.frames, self.bpvf, len(self.gops))


def _faces_array(faces, vertex_count):
    """`faces` as a C-contiguous (M, 3) uint32 array. Raises ValueError or TypeError if it is not
    (M, 3) integers from 0 to vertex_count - 1, or M is 0."""
    array = np.asarray(faces)
    if array.ndim != 2 or array.shape[1] != 3 or array.shape[0] == 0:
        raise ValueError("ltmc: faces must be an (M, 3) array of vertex indices with M > 0, not shape %s"
                         % (array.shape,))
    if not np.issubdtype(array.dtype, np.integer):
        raise TypeError("ltmc: faces must hold integers, not %s" % array.dtype)
    if array.min() < 0 or array.max() >= vertex_count:
        bad = int(np.argmax(((array < 0) | (array >= vertex_count)).any(axis=1)))
        raise ValueError("ltmc: face %d %s holds an index outside 0..%d (vertex_count - 1)"
                         % (bad, array[bad].tolist(), vertex_count - 1))
    return np.ascontiguousarray(array, dtype=np.uint32)


class Encoder:
    """An encoder writing `path`, for a mesh of `vertex_count` vertices and the triangles `faces`
    ((M, 3) integers, 0-based); `fps` is recorded in the file; `target` ("kg=0.5", "normal=3",
    "vertex=0.5", "bpvf=2") and `options` (gop, clusters, key_qp, anchors, anchor_bits,
    matrix_bits, matrix_dead_zone, modes, mode_bits, mode_dead_zone, mode_min_energy, no_cuts,
    keep_face_order, labels ('gop' or 'frame'), mode ('paper'), threads, max_delay, anchor_step)
    mean what ltmc-enc's options of those names mean. `uvs`, if given, are texture coordinates sent
    once (format 1.5): u v per corner of `faces`, an (M, 3, 2) or (3M, 2) array, quantised to
    2^uv_bits - 1 steps over their range (0: 12 bits); ltmc.Reader gives them back as uvs and
    uv_indices.

    push(frame) each frame, then close() to finish the file. `path` only takes the file once it
    is finished (the library writes a temporary file beside it): an encoder closed unfinished, by
    abandon() or by an exception leaving its with-block, leaves `path` as it was.

    Raises (here) TypeError for an unknown option or a value of the wrong type, ValueError for a
    bad value, bad faces or a target together with an option it chooses, ltmc.Error if the
    library refuses the settings or cannot open the file, OSError if libltmc_enc cannot be loaded.
    """

    def __init__(self, path, faces, vertex_count, fps=30, target=None, uvs=None, uv_bits=0, **options):
        self._lib = None
        self._handle = ctypes.c_void_p()
        vertex_count = int(vertex_count)
        if not 0 < vertex_count < 1 << 32:
            raise ValueError("ltmc: vertex_count=%d must be positive" % vertex_count)
        settings = make_settings(fps, target, options)
        faces = _faces_array(faces, vertex_count)
        if uvs is not None:
            uvs = np.ascontiguousarray(uvs, dtype=np.float32)
            if uvs.size != 6 * faces.shape[0] or uvs.shape[-1] != 2:
                raise ValueError("ltmc: uvs must hold u v per corner of the faces, (%d, 3, 2), not shape %s"
                                 % (faces.shape[0], uvs.shape))
        lib = _native.encoder_library()
        self._lib = lib
        self.vertex_count = vertex_count
        self.path = path
        self.stats = None
        self._refused = None  # the status of a frame the library refused
        status = lib.ltmc_encoder_open_file(os.fsencode(path), vertex_count, faces.ctypes.data,
                                            faces.shape[0], ctypes.byref(settings), ctypes.byref(self._handle))
        try:
            self._check(status)
            if uvs is not None:
                self._check(lib.ltmc_encoder_set_uvs(self._handle, uvs.ctypes.data, uvs.size, int(uv_bits)))
        except BaseException:
            self.abandon()
            raise

    def _check(self, status):
        if status < 0:
            message = self._lib.ltmc_encoder_error_message(self._handle) if self._handle else None
            raise _native.error(status, message)
        return status

    def _require_open(self):
        if not self._handle:
            raise ValueError("ltmc: the Encoder is closed")

    def push(self, frame):
        """Pushes the next frame, a (V, 3) array of positions (converted to float32). The GOPs it
        completes may be coded before this returns.

        Raises ValueError for an array of another shape (nothing pushed; the encoder takes the
        next frame). Raises ltmc.Error if the library refuses the frame (a value that is not
        finite or beyond ±1e18: the message names the frame), after which it takes no more
        frames and close() ends the file after the frames before; or if coding a GOP or writing
        failed.
        """
        self._require_open()
        xyz = np.ascontiguousarray(frame, dtype=np.float32)
        if xyz.shape != (self.vertex_count, 3):
            raise ValueError("ltmc: a frame must be a (%d, 3) array, not shape %s" % (self.vertex_count, xyz.shape))
        status = self._lib.ltmc_encoder_push_frame(self._handle, xyz.ctypes.data, xyz.size)
        if status == ERROR_INVALID_ARGUMENT:
            self._refused = status
        self._check(status)

    def close(self):
        """Finishes the file: codes the frames still held, writes the end of the file, and gives
        `path` its name. Returns the EncoderStats (also kept as `stats`).

        After a refused frame (push raised ltmc.Error), the file ends properly after the frames
        before and this returns as usual. Raises ltmc.Error if a GOP could not be coded or the file
        could not be written (with frames written, the file still ends after them), or if no frame
        was pushed (nothing is written then). Calling it again returns the same stats.
        """
        if not self._handle:
            if self.stats is None:
                raise ValueError("ltmc: the Encoder is closed (abandoned, or its close failed)")
            return self.stats
        try:
            status = self._lib.ltmc_encoder_finish(self._handle)
            stats = self._read_stats()
            if status < 0 and not (status == self._refused and stats.frames > 0):
                self._check(status)
            self.stats = stats
            return stats
        finally:
            self._lib.ltmc_encoder_close(self._handle)
            self._handle = ctypes.c_void_p()

    def _read_stats(self):
        raw = _native.ltmc_encoder_stats()
        self._check(self._lib.ltmc_encoder_get_stats(self._handle, ctypes.byref(raw)))
        gops = []
        for i in range(raw.gops_written):
            gop = _native.ltmc_encoder_gop()
            self._check(self._lib.ltmc_encoder_get_gop(self._handle, i, ctypes.byref(gop)))
            gops.append({"first_frame": gop.first_frame, "frames": gop.frames, "bytes": gop.bytes,
                         "target_met": bool(gop.target_met), "figure": gop.figure})
        return EncoderStats(raw, gops, self.vertex_count)

    def abandon(self):
        """Stops without finishing: the GOPs being coded are dropped and `path` is left as it was.
        Calling it on a closed encoder does nothing."""
        if self._handle:
            self._lib.ltmc_encoder_close(self._handle)
            self._handle = ctypes.c_void_p()

    @property
    def closed(self):
        return not self._handle

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, traceback):
        if exc_type is None:
            self.close()
        else:
            self.abandon()
        return False

    def __del__(self):
        if getattr(self, "_handle", None):
            self.abandon()


def encode(path, frames, faces, fps=30, target=None, uvs=None, uv_bits=0, **options):
    """Encodes `frames` into the file `path` and returns the EncoderStats.

    `frames` is an (F, V, 3) array or any iterable of (V, 3) arrays (taken one at a time, so a
    generator is never held whole); `faces` an (M, 3) array of 0-based vertex indices; `fps`,
    `target`, `uvs`, `uv_bits` and `options` as for Encoder. The bytes are those `ltmc-enc -` writes for the same
    float32 frames and options.

    If a frame is bad (a shape other than the first frame's (V, 3), a value that is not finite or
    beyond ±1e18),
    the file ends properly after the frames before it and the error is raised (ValueError, or
    ltmc.Error naming the frame). If anything else goes wrong (the iterable itself raises, no
    frame at all), `path` is left as it was. Raises as Encoder does for bad options or faces.
    """
    iterator = iter(frames)
    first = next(iterator, None)
    if first is None:
        raise ValueError("ltmc.encode: no frames")
    first = np.asarray(first)
    if first.ndim != 2 or first.shape[1] != 3:
        raise ValueError("ltmc.encode: a frame must be a (V, 3) array, not shape %s "
                         "(frames: an (F, V, 3) array or an iterable of (V, 3) arrays)" % (first.shape,))
    encoder = Encoder(path, faces, first.shape[0], fps=fps, target=target, uvs=uvs, uv_bits=uv_bits, **options)
    try:
        frame = first
        while frame is not None:
            try:
                encoder.push(frame)
            except (ValueError, Error) as bad_frame:
                if encoder.closed:
                    raise
                try:
                    encoder.close()
                except Error:
                    pass  # the frame's own error says more
                raise bad_frame
            frame = next(iterator, None)
    except BaseException:
        encoder.abandon()
        raise
    return encoder.close()
