"""Decoded frames kept for scrubbing: one cache for every imported object, bounded by a budget in
bytes (the add-on preference Frame Cache), the least recently shown frame evicted first.

A frame between two key frames decodes only from the frame before it, so without a cache each step
backwards decodes again from the group's key frame. The importer fills the cache as it decodes:
playing forward caches each frame, and a jump back decodes from the group's start up to the frame
asked for, caching every frame on the way, so the steps back that follow are hits.
"""
from collections import OrderedDict

MIB = 1 << 20  # the preference's "MB", as Blender's own memory cache limits count them


class FrameCache:
    """(V, 3) float32 frames by (file path, frame index), read-only once cached."""

    def __init__(self, budget_bytes=0):
        self._frames = OrderedDict()  # least recently used first
        self.bytes = 0
        self.budget_bytes = max(0, int(budget_bytes))

    def __len__(self):
        return len(self._frames)

    def get(self, path, index):
        """The cached frame, now the most recently used; None if it is not cached."""
        frame = self._frames.get((path, index))
        if frame is not None:
            self._frames.move_to_end((path, index))
        return frame

    def put(self, path, index, frame):
        """Caches `frame` (kept as it is, so the caller gives up writing to it), evicting the least
        recently used frames while over the budget. A frame larger than the whole budget is not
        cached."""
        key = (path, index)
        old = self._frames.pop(key, None)
        if old is not None:
            self.bytes -= old.nbytes
        if frame.nbytes > self.budget_bytes:
            return
        frame.flags.writeable = False
        self._frames[key] = frame
        self.bytes += frame.nbytes
        self._evict()

    def frames_that_fit(self, frame_bytes):
        """How many frames of `frame_bytes` the budget holds."""
        return self.budget_bytes // max(1, frame_bytes)

    def set_budget(self, budget_bytes):
        self.budget_bytes = max(0, int(budget_bytes))
        self._evict()

    def forget(self, path):
        """Drops the frames of `path` (a file written again, or imported again)."""
        for key in [k for k in self._frames if k[0] == path]:
            self.bytes -= self._frames.pop(key).nbytes

    def clear(self):
        self._frames.clear()
        self.bytes = 0

    def _evict(self):
        while self.bytes > self.budget_bytes and self._frames:
            _, frame = self._frames.popitem(last=False)
            self.bytes -= frame.nbytes


def group_start_hint(frame_count, gop_length, index):
    """The first frame of the group that most likely holds frame `index`: a key frame every
    gop_length frames from 0, a last group shorter than half of gop_length joined to the one before
    (as codec/encoder/gop_placement.cpp places them in a file without cuts). ltmc_info's gop_length
    is informative and a file may have cuts, so this is only a guess: seeking is exact from any
    frame, and a wrong guess costs decoding time, never a wrong frame."""
    if gop_length <= 0 or gop_length >= frame_count:
        return 0
    groups = (frame_count + gop_length - 1) // gop_length
    if groups > 1 and 2 * (frame_count - (groups - 1) * gop_length) < gop_length:
        groups -= 1
    return min(index // gop_length, groups - 1) * gop_length
