"""Reading .ltmc files: ltmc.open and its Reader, over the decoder library (ltmc.h).

A Reader decodes one frame at a time, as the C decoder does: iterating holds the decoder's state
and the frame being returned, never the whole sequence (read_all is the one call that does).
Safe on untrusted files: damaged or hostile bytes raise ltmc.Error, as the C API promises.
"""
import collections
import ctypes
import os

import numpy as np

from . import _native
from .errors import END, ERROR_MALFORMED, NEW_TOPOLOGY

_LIMITS = ("max_memory_bytes", "max_vertices", "max_faces", "max_frames", "threads")

Segment = collections.namedtuple("Segment", "first_frame frame_count vertex_count face_count")
Segment.__doc__ = """A segment of a file (format 1.8): a run of frames over one mesh, whose frames are
first_frame to first_frame + frame_count - 1, each of vertex_count vertices, with face_count
triangles. frame_count is 0 for the last segment of an open-ended file whose end is not written."""


class Reader:
    """An open .ltmc file. Made by ltmc.open; close it (or use it in a with-block).

    Attributes: `faces` ((M, 3) uint32, read-only), `vertex_count`, `face_count`, `frame_count`,
    `fps`, and `info` (a dict of the file's ltmc_info fields: vertex_count, face_count, frame_count,
    fps, gop_length, version_major, version_minor, face_order as "input" or "key_frame", uv_count,
    segment, segment_count, segmented).
    Texture coordinates (format 1.5): `uvs`, a (T, 2) float32 table of u v, and `uv_indices`, its
    (M, 3) uint32 entry per corner of `faces` (a vertex on a seam has corners on different
    entries); both None for a mesh without them.
    A file whose topology changes (format 1.8) holds `segments`, a list of Segment (first_frame,
    frame_count, vertex_count, face_count); a file of one topology is one. `faces`, `vertex_count`,
    `face_count`, `uvs`, `uv_indices`, `segment` (its index in `segments`) and `info` describe the
    mesh of the frame last read, or after open and seek that of the frame read next, and each frame
    is a (V, 3) array of its own segment's V.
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
        self.segment = None  # no mesh taken yet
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
            raw = self._take_mesh()
            self.frame_count = raw.frame_count
            self.fps = raw.fps
            self.segments = []
            for i in range(raw.segment_count):
                segment = _native.ltmc_segment()
                self._check(lib.ltmc_decoder_get_segment(self._handle, i, ctypes.byref(segment)))
                self.segments.append(Segment(segment.first_frame, segment.frame_count, segment.vertex_count,
                                             segment.face_count))
        except BaseException:
            self.close()
            raise
        self._position = 0  # the frame the next next_frame returns

    def _take_mesh(self):
        """Takes the mesh in force (get_info, and unless it is the segment already taken, its faces
        and texture coordinates). Returns the ltmc_info."""
        lib = self._lib
        raw = _native.ltmc_info()
        self._check(lib.ltmc_decoder_get_info(self._handle, ctypes.byref(raw)))
        info = {name: getattr(raw, name) for name, _ in _native.ltmc_info._fields_ if name != "reserved"}
        info["face_order"] = "input" if raw.face_order == _native.LTMC_FACE_ORDER_INPUT else "key_frame"
        self.info = info
        if raw.segment == self.segment:
            return raw
        faces = np.empty((raw.face_count, 3), dtype=np.uint32)
        self._check(lib.ltmc_decoder_get_faces(self._handle, faces.ctypes.data, faces.size))
        faces.flags.writeable = False
        uvs = corners = None
        if raw.uv_count > 0:
            uvs = np.empty((raw.uv_count, 2), dtype=np.float32)
            self._check(lib.ltmc_decoder_get_uvs(self._handle, uvs.ctypes.data, uvs.size))
            corners = np.empty((raw.face_count, 3), dtype=np.uint32)
            self._check(lib.ltmc_decoder_get_uv_indices(self._handle, corners.ctypes.data, corners.size))
            uvs.flags.writeable = corners.flags.writeable = False
        self.faces, self.uvs, self.uv_indices = faces, uvs, corners
        self.vertex_count, self.face_count, self.segment = raw.vertex_count, raw.face_count, raw.segment
        return raw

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

        Returns the frame as a (V, 3) float32 array, V its segment's vertex count: `out` if given
        (a C-contiguous, writable float32 array of V x 3 elements, filled in place), else a new one;
        None after the last frame. Where the frame starts a segment of another mesh, the reader's
        mesh attributes (faces, vertex_count, uvs...) become that segment's first. Raises
        ltmc.Error if the file is damaged (the decoder then stays failed), ValueError if `out`
        does not fit (also when the frame is of another mesh than the one before: the mesh
        attributes are then the new one's, and the position stays, so that a call with an `out`
        of the new size reads it) or the reader is closed.
        """
        self._require_open()
        while True:
            target = np.empty((self.vertex_count, 3), dtype=np.float32) if out is None else out
            if target is out and (not isinstance(out, np.ndarray) or out.dtype != np.float32
                                  or not out.flags.c_contiguous or not out.flags.writeable
                                  or out.size != 3 * self.vertex_count):
                raise ValueError("ltmc: out must be a writable C-contiguous float32 array of %d x 3 elements%s"
                                 % (self.vertex_count, "" if len(self.segments) < 2 else
                                    " (frame %d's segment's vertex count)" % self._position))
            status = self._check(self._lib.ltmc_decoder_next_frame(self._handle, target.ctypes.data,
                                                                   target.size))
            if status == NEW_TOPOLOGY:  # the frame is of another segment's mesh: take it, then the frame
                self._take_mesh()
                continue
            if status == END:
                return None
            self._position += 1
            return target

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
        self._take_mesh()  # the frame's segment's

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
        file is damaged, ValueError if its topology changes (read_segment reads each segment
        whole)."""
        if len(self.segments) > 1:
            raise ValueError("ltmc: the file's topology changes at frame %d (%d segments), so its frames are not one "
                             "(F, V, 3) array: read_segment(i) reads segment i" % (self.segments[1].first_frame,
                                                                                len(self.segments)))
        if self.frame_count:
            self.seek(0)
        return self._read_frames(self.frame_count)

    def read_segment(self, index):
        """The frames of segment `index` of `segments` (negative: from the end), as one
        (frame_count, vertex_count, 3) float32 array; the mesh attributes (faces, uvs...) are then
        that segment's, and the position the frame after it. Raises IndexError out of range,
        ltmc.Error if the file is damaged."""
        self._require_open()
        count = len(self.segments)
        i = int(index) + (count if int(index) < 0 else 0)
        if not 0 <= i < count:
            raise IndexError("ltmc: segment %d out of range (the file has %d)" % (index, count))
        self.seek(self.segments[i].first_frame)
        return self._read_frames(self.segments[i].frame_count)

    def _read_frames(self, count):
        """The next `count` frames, of one mesh, as one (count, V, 3) array."""
        frames = np.empty((count, self.vertex_count, 3), dtype=np.float32)
        first, segment = self._position, self.segment
        for i in range(count):
            if self.next_frame(frames[i]) is None:
                raise _native.error(ERROR_MALFORMED, b"the file ends after %d of its %d frames" % (first + i,
                                                                                                  self.frame_count))
            if self.segment != segment:  # a file whose segments were not known at open
                raise ValueError("ltmc: the file's topology changes at frame %d" % (first + i))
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
        if len(self.segments) > 1:
            mesh = "in %d segments, now %d vertices, %d faces" % (len(self.segments), self.vertex_count,
                                                                 self.face_count)
        else:
            mesh = "of %d vertices, %d faces" % (self.vertex_count, self.face_count)
        return "<ltmc.Reader %d frames %s, %g fps%s>" % (self.frame_count, mesh, self.fps,
                                                        ", closed" if self.closed else "")


def _index(frame, count):
    index = int(frame)
    if index < 0:
        index += count
    if not 0 <= index < count:
        raise IndexError("ltmc: frame %d out of range (the file has %d frames)" % (frame, count))
    return index


def _settings(lib, limits):
    limits = dict(limits)
    accept_topology_changes = limits.pop("accept_topology_changes", True)
    unknown = sorted(set(limits) - set(_LIMITS))
    if unknown:
        raise TypeError("ltmc.open: unknown argument%s %s (limits: %s; accept_topology_changes)"
                        % ("s" if len(unknown) > 1 else "", ", ".join(unknown), ", ".join(_LIMITS)))
    settings = _native.ltmc_settings()
    lib.ltmc_default_settings(ctypes.byref(settings))
    settings.accept_topology_changes = 1 if accept_topology_changes else 0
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
    prepared on a second thread while the current GOP plays, the same frames bit for bit.
    accept_topology_changes (default True) takes a file whose topology changes (format 1.8
    segments), each frame with its segment's mesh; False refuses such a file here, with
    ltmc.Error(ERROR_TOPOLOGY_CHANGES) naming the frame where it first changes, for a caller
    that holds one mesh. The header, the faces, (for a complete file) the frame count and the
    segments are read at once. Raises ltmc.Error if the file cannot be read or is not a valid
    .ltmc file, TypeError for an unknown limit, OSError if libltmc cannot be loaded.
    """
    return Reader(source, limits)
