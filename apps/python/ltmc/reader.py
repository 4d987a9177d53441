"""Reading .ltmc files: ltmc.open and its Reader, over the decoder library (ltmc.h).

A Reader decodes one frame at a time, as the C decoder does: iterating holds the decoder's state
and the frame being returned, never the whole sequence (read_all is the one call that does).
Safe on untrusted files: damaged or hostile bytes raise ltmc.Error, as the C API promises.
"""
import ctypes
import os

import numpy as np

from . import _native
from .errors import END, ERROR_MALFORMED

_LIMITS = ("max_memory_bytes", "max_vertices", "max_faces", "max_frames", "threads")


class Reader:
    """An open .ltmc file. Made by ltmc.open; close it (or use it in a with-block).

    Attributes: `faces` ((M, 3) uint32, read-only), `vertex_count`, `face_count`, `frame_count`,
    `fps`, and `info` (a dict of the file's ltmc_info fields: vertex_count, face_count, frame_count,
    fps, gop_length, version_major, version_minor, face_order as "input" or "key_frame", uv_count).
    Texture coordinates (format 1.5): `uvs`, a (T, 2) float32 table of u v, and `uv_indices`, its
    (M, 3) uint32 entry per corner of `faces` (a vertex on a seam has corners on different
    entries); both None for a file without them.
    Iterating gives the frames from the current position (frame 0 once opened, the frame after
    the last one read or sought to later) as new (V, 3) float32 arrays; frames() starts from the
    first (or any) frame whatever the position. len() is the frame count. Frame indices may be
    negative, counting from the end as Python's sequences do: read(-1) is the last frame.
    """

    def __init__(self, source, limits):
        lib = _native.decoder_library()
        self._lib = lib
        self._handle = ctypes.c_void_p()
        self._data = None  # a buffer the decoder reads from must outlive it
        settings = _settings(lib, limits)
        if isinstance(source, (bytes, bytearray, memoryview)):
            self._data = np.frombuffer(source, dtype=np.uint8)
            status = lib.ltmc_decoder_open_memory_with(
                self._data.ctypes.data, self._data.size, ctypes.byref(settings),
                ctypes.byref(self._handle))
        else:
            status = lib.ltmc_decoder_open_file_with(os.fsencode(source), ctypes.byref(settings),
                                                     ctypes.byref(self._handle))
        try:
            self._check(status)
            raw = _native.ltmc_info()
            self._check(lib.ltmc_decoder_get_info(self._handle, ctypes.byref(raw)))
            self.info = {name: getattr(raw, name) for name, _ in _native.ltmc_info._fields_ if name != "reserved"}
            self.info["face_order"] = "input" if raw.face_order == _native.LTMC_FACE_ORDER_INPUT else "key_frame"
            self.vertex_count = raw.vertex_count
            self.face_count = raw.face_count
            self.frame_count = raw.frame_count
            self.fps = raw.fps
            faces = np.empty((raw.face_count, 3), dtype=np.uint32)
            self._check(lib.ltmc_decoder_get_faces(self._handle, faces.ctypes.data, faces.size))
            faces.flags.writeable = False
            self.faces = faces
            self.uvs = self.uv_indices = None
            if raw.uv_count > 0:
                uvs = np.empty((raw.uv_count, 2), dtype=np.float32)
                self._check(lib.ltmc_decoder_get_uvs(self._handle, uvs.ctypes.data, uvs.size))
                corners = np.empty((raw.face_count, 3), dtype=np.uint32)
                self._check(lib.ltmc_decoder_get_uv_indices(self._handle, corners.ctypes.data, corners.size))
                uvs.flags.writeable = corners.flags.writeable = False
                self.uvs, self.uv_indices = uvs, corners
        except BaseException:
            self.close()
            raise
        self._position = 0  # the frame the next next_frame returns

    def _check(self, status):
        """Raises ltmc.Error for a negative status, with the decoder's message; returns the status."""
        if status < 0:
            message = self._lib.ltmc_decoder_error_message(self._handle) if self._handle else None
            raise _native.error(status, message)
        return status

    def _require_open(self):
        if not self._handle:
            raise ValueError("ltmc: I/O operation on a closed Reader")

    def next_frame(self, out=None):
        """Decodes the frame at the current position and moves past it.

        Returns the frame as a (V, 3) float32 array: `out` if given (a C-contiguous, writable
        float32 array of V x 3 elements, filled in place), else a new one; None after the last
        frame. Raises ltmc.Error if the file is damaged (the decoder then stays failed), ValueError
        if `out` does not fit or the reader is closed.
        """
        self._require_open()
        if out is None:
            out = np.empty((self.vertex_count, 3), dtype=np.float32)
        elif (not isinstance(out, np.ndarray) or out.dtype != np.float32 or not out.flags.c_contiguous
              or not out.flags.writeable or out.size != 3 * self.vertex_count):
            raise ValueError("ltmc: out must be a writable C-contiguous float32 array of %d x 3 elements"
                             % self.vertex_count)
        status = self._check(self._lib.ltmc_decoder_next_frame(self._handle, out.ctypes.data,
                                                               out.size))
        if status == END:
            return None
        self._position += 1
        return out

    def frames(self, start=0):
        """The frames from `start` (default the first; negative: from the end) to the last, as
        new (V, 3) float32 arrays, one decoded at a time. Unlike iterating the Reader itself,
        which goes on from the current position, this seeks to `start` first. Raises IndexError
        if `start` is out of range (an empty file gives nothing), ltmc.Error if the file is
        damaged."""
        self._require_open()
        if self.frame_count == 0 and start == 0:
            return iter(())
        self.seek(start)
        return iter(self)

    def __iter__(self):
        while True:
            frame = self.next_frame()
            if frame is None:
                return
            yield frame

    def __len__(self):
        return self.frame_count

    def tell(self):
        """The index of the frame that iteration or next_frame gives next."""
        return self._position

    def seek(self, frame):
        """Makes `frame` the next frame decoded (negative: from the end), bit-identical to a
        sequential decode. Raises IndexError out of range, ltmc.Error if the file is damaged."""
        self._require_open()
        index = _index(frame, self.frame_count)
        self._check(self._lib.ltmc_decoder_seek(self._handle, index))
        self._position = index

    def read(self, frame, out=None):
        """Frame `frame` (negative: from the end) as a (V, 3) float32 array (into `out` if given,
        as for next_frame); the position is then the frame after it. Raises IndexError out of
        range, ltmc.Error if the file is damaged."""
        self.seek(frame)
        result = self.next_frame(out)
        if result is None:  # frame_count said there was one
            raise _native.error(ERROR_MALFORMED, b"the file ends before frame %d" % frame)
        return result

    def read_all(self):
        """Every frame, from the first, as one (F, V, 3) float32 array (F = frame_count, which
        this holds in memory at once). The position is then the end. Raises ltmc.Error if the
        file is damaged."""
        frames = np.empty((self.frame_count, self.vertex_count, 3), dtype=np.float32)
        if self.frame_count:
            self.seek(0)
        for i in range(self.frame_count):
            if self.next_frame(frames[i]) is None:
                raise _native.error(ERROR_MALFORMED, b"the file ends after %d of its %d frames" % (i, self.frame_count))
        return frames

    def close(self):
        """Frees the decoder. Calling it again does nothing."""
        if self._handle:
            self._lib.ltmc_decoder_close(self._handle)
            self._handle = ctypes.c_void_p()
        self._data = None

    @property
    def closed(self):
        return not self._handle

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        if getattr(self, "_handle", None):
            self.close()

    def __repr__(self):
        return "<ltmc.Reader %d frames of %d vertices, %d faces, %g fps%s>" % (
            self.frame_count, self.vertex_count, self.face_count, self.fps, ", closed" if self.closed else "")


def _index(frame, count):
    index = int(frame)
    if index < 0:
        index += count
    if not 0 <= index < count:
        raise IndexError("ltmc: frame %d out of range (the file has %d frames)" % (frame, count))
    return index


def _settings(lib, limits):
    unknown = sorted(set(limits) - set(_LIMITS))
    if unknown:
        raise TypeError("ltmc.open: unknown argument%s %s (limits: %s)"
                        % ("s" if len(unknown) > 1 else "", ", ".join(unknown), ", ".join(_LIMITS)))
    settings = _native.ltmc_settings()
    lib.ltmc_default_settings(ctypes.byref(settings))
    for name, value in limits.items():
        if value is None:
            continue
        bits = 64 if name == "max_memory_bytes" else 32
        if not 0 <= int(value) < 1 << bits:
            raise ValueError("ltmc.open: %s=%r is out of range" % (name, value))
        setattr(settings, name, int(value))
    return settings


def open(source, **limits):  # noqa: A001 (ltmc.open, as the issue names it)
    """Opens an .ltmc file for reading and returns its Reader.

    `source` is a path (str, bytes or os.PathLike) or the file's bytes (bytes, bytearray or
    memoryview, kept until the reader is closed). `limits` may be any of max_memory_bytes,
    max_vertices, max_faces, max_frames (ltmc_settings; the library's defaults otherwise): files
    needing more are refused; and threads (ltmc_settings.threads): with 2, the next GOP's start is
    prepared on a second thread while the current GOP plays, the same frames bit for bit. The header, the faces and (for a complete file) the frame count
    are read at once. Raises ltmc.Error if the file cannot be read or is not a valid .ltmc file,
    TypeError for an unknown limit, OSError if libltmc cannot be loaded.
    """
    return Reader(source, limits)
