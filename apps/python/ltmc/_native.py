"""The two C APIs through ctypes: their structs and functions, and where their libraries are found.

The decoder (libltmc, ltmc/ltmc.h) and the encoder (libltmc_enc, ltmc/ltmc_encoder.h) are each
loaded on first use, so that reading works where only the decoder library is installed. A library
is looked for, in this order:
  1. in this package's own folder (a Blender add-on or a wheel carries the .so files there);
  2. at the paths the CMake build wrote into _library_paths.py (BUILD/python/ltmc/);
  3. on the system, through ctypes.util.find_library.
The structs mirror the headers field by field, reserved bytes included: a layout that differs
from the C one would make the library read or write past them.
"""
import ctypes
import ctypes.util
import os
import sys
import threading

from .errors import Error

# --- ltmc.h ---------------------------------------------------------------------------------

LTMC_FACE_ORDER_INPUT = 0
LTMC_FACE_ORDER_KEY_FRAME = 1


class ltmc_info(ctypes.Structure):
    _fields_ = [
        ("vertex_count", ctypes.c_uint32),
        ("face_count", ctypes.c_uint32),
        ("frame_count", ctypes.c_uint32),
        ("fps", ctypes.c_float),
        ("gop_length", ctypes.c_uint32),
        ("version_major", ctypes.c_uint32),
        ("version_minor", ctypes.c_uint32),
        ("face_order", ctypes.c_uint32),
        ("uv_count", ctypes.c_uint32),
        ("segment", ctypes.c_uint32),
        ("segment_count", ctypes.c_uint32),
        ("segmented", ctypes.c_uint32),
        ("reserved", ctypes.c_uint8 * 16),
    ]


class ltmc_segment(ctypes.Structure):
    _fields_ = [
        ("first_frame", ctypes.c_uint32),
        ("frame_count", ctypes.c_uint32),
        ("vertex_count", ctypes.c_uint32),
        ("face_count", ctypes.c_uint32),
        ("reserved", ctypes.c_uint8 * 16),
    ]


class ltmc_settings(ctypes.Structure):
    _fields_ = [
        ("max_memory_bytes", ctypes.c_uint64),
        ("max_vertices", ctypes.c_uint32),
        ("max_faces", ctypes.c_uint32),
        ("max_frames", ctypes.c_uint32),
        ("threads", ctypes.c_uint32),
        ("accept_topology_changes", ctypes.c_uint32),
        ("reserved", ctypes.c_uint8 * 36),
    ]


# --- ltmc_encoder.h -------------------------------------------------------------------------

LTMC_TARGET_NONE = 0
LTMC_TARGET_KG = 1
LTMC_TARGET_NORMAL = 2
LTMC_TARGET_VERTEX = 3
LTMC_TARGET_BPVF = 4
LTMC_LABELS_GOP = 0
LTMC_LABELS_FRAME = 1
LTMC_ENCODE_NO_CUTS = 1
LTMC_ENCODE_KEEP_FACE_ORDER = 2
LTMC_NONE = -1


class ltmc_encoder_settings(ctypes.Structure):
    _fields_ = [
        ("target_value", ctypes.c_double),
        ("matrix_dead_zone", ctypes.c_double),
        ("mode_dead_zone", ctypes.c_double),
        ("mode_min_energy", ctypes.c_double),
        ("anchor_step", ctypes.c_double),
        ("fps", ctypes.c_float),
        ("target", ctypes.c_uint32),
        ("gop_length", ctypes.c_uint32),
        ("max_delay", ctypes.c_uint32),
        ("threads", ctypes.c_uint32),
        ("clusters", ctypes.c_uint32),
        ("residual_modes", ctypes.c_int32),
        ("mode_bits", ctypes.c_int32),
        ("key_frame_qp", ctypes.c_int32),
        ("extra_anchors", ctypes.c_int32),
        ("anchor_bits", ctypes.c_int32),
        ("matrix_bits", ctypes.c_int32),
        ("labels", ctypes.c_uint32),
        ("flags", ctypes.c_uint32),
        ("realtime_fps", ctypes.c_float),
        ("reserved", ctypes.c_uint8 * 60),
    ]


class ltmc_encoder_stats(ctypes.Structure):
    _fields_ = [
        ("bytes_written", ctypes.c_uint64),
        ("key_frame_bytes", ctypes.c_uint64),
        ("connectivity_bytes", ctypes.c_uint64),
        ("label_bytes", ctypes.c_uint64),
        ("matrix_bytes", ctypes.c_uint64),
        ("anchor_bytes", ctypes.c_uint64),
        ("mode_bytes", ctypes.c_uint64),
        ("container_bytes", ctypes.c_uint64),
        ("frames_pushed", ctypes.c_uint32),
        ("frames_written", ctypes.c_uint32),
        ("gops_written", ctypes.c_uint32),
        ("gops_missing_target", ctypes.c_uint32),
        ("farthest_figure", ctypes.c_double),
        ("uv_bytes", ctypes.c_uint64),
        ("gops_late", ctypes.c_uint32),
        ("lowest_effort", ctypes.c_uint32),
        ("largest_lag_seconds", ctypes.c_double),
        ("reserved", ctypes.c_uint8 * 8),
    ]


class ltmc_encoder_gop(ctypes.Structure):
    _fields_ = [
        ("first_frame", ctypes.c_uint32),
        ("frames", ctypes.c_uint32),
        ("bytes", ctypes.c_uint64),
        ("target_met", ctypes.c_uint32),
        ("figure", ctypes.c_double),
        ("search_effort", ctypes.c_uint32),
        ("lag_seconds", ctypes.c_float),
        ("reserved", ctypes.c_uint8 * 8),
    ]


# int (*ltmc_write_fn)(void *user, const void *data, size_t size)
ltmc_write_fn = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t)

_handle_out = ctypes.POINTER(ctypes.c_void_p)
# Buffers (uint32_t *, float *) are passed as addresses, a NumPy array's .ctypes.data: data_as()
# would make a reference cycle per call, holding each frame until the garbage collector runs.
_u32_p = ctypes.c_void_p
_float_p = ctypes.c_void_p

# name: (return type, argument types); handles are void pointers.
_DECODER_FUNCTIONS = {
    "ltmc_version": (ctypes.c_uint32, []),
    "ltmc_default_settings": (None, [ctypes.POINTER(ltmc_settings)]),
    "ltmc_decoder_open_file_with": (ctypes.c_int, [ctypes.c_char_p, ctypes.POINTER(ltmc_settings), _handle_out]),
    "ltmc_decoder_open_memory_with": (
        ctypes.c_int, [ctypes.c_void_p, ctypes.c_size_t, ctypes.POINTER(ltmc_settings), _handle_out]),
    "ltmc_decoder_get_info": (ctypes.c_int, [ctypes.c_void_p, ctypes.POINTER(ltmc_info)]),
    "ltmc_decoder_get_segment": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_uint32, ctypes.POINTER(ltmc_segment)]),
    "ltmc_decoder_get_faces": (ctypes.c_int, [ctypes.c_void_p, _u32_p, ctypes.c_size_t]),
    "ltmc_decoder_get_uvs": (ctypes.c_int, [ctypes.c_void_p, _float_p, ctypes.c_size_t]),
    "ltmc_decoder_get_uv_indices": (ctypes.c_int, [ctypes.c_void_p, _u32_p, ctypes.c_size_t]),
    "ltmc_decoder_next_frame": (ctypes.c_int, [ctypes.c_void_p, _float_p, ctypes.c_size_t]),
    "ltmc_decoder_seek": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_uint32]),
    "ltmc_decoder_error_message": (ctypes.c_char_p, [ctypes.c_void_p]),
    "ltmc_decoder_close": (None, [ctypes.c_void_p]),
    "ltmc_status_string": (ctypes.c_char_p, [ctypes.c_int]),
}

_ENCODER_FUNCTIONS = {
    "ltmc_encoder_default_settings": (None, [ctypes.POINTER(ltmc_encoder_settings)]),
    "ltmc_encoder_open": (
        ctypes.c_int,
        [ctypes.c_uint32, _u32_p, ctypes.c_size_t, ctypes.POINTER(ltmc_encoder_settings), ltmc_write_fn,
         ctypes.c_void_p, _handle_out]),
    "ltmc_encoder_open_file": (
        ctypes.c_int,
        [ctypes.c_char_p, ctypes.c_uint32, _u32_p, ctypes.c_size_t, ctypes.POINTER(ltmc_encoder_settings),
         _handle_out]),
    "ltmc_encoder_push_frame": (ctypes.c_int, [ctypes.c_void_p, _float_p, ctypes.c_size_t]),
    "ltmc_encoder_set_uvs": (ctypes.c_int, [ctypes.c_void_p, _float_p, ctypes.c_size_t, ctypes.c_uint32]),
    "ltmc_encoder_finish": (ctypes.c_int, [ctypes.c_void_p]),
    "ltmc_encoder_get_stats": (ctypes.c_int, [ctypes.c_void_p, ctypes.POINTER(ltmc_encoder_stats)]),
    "ltmc_encoder_get_gop": (ctypes.c_int, [ctypes.c_void_p, ctypes.c_uint32, ctypes.POINTER(ltmc_encoder_gop)]),
    "ltmc_encoder_error_message": (ctypes.c_char_p, [ctypes.c_void_p]),
    "ltmc_encoder_close": (None, [ctypes.c_void_p]),
}

# The decoder API version 2 (buffers passed with their capacities) came with library 0.2.0.
_MIN_DECODER_VERSION = (0 << 16) | (2 << 8) | 0


def _file_names(name):
    """The file names a shared library `name` ("ltmc") has on this platform, most specific first."""
    if sys.platform == "darwin":
        return ["lib%s.0.dylib" % name, "lib%s.dylib" % name]
    if sys.platform in ("win32", "cygwin"):
        return ["%s.dll" % name, "lib%s.dll" % name]
    return ["lib%s.so.0" % name, "lib%s.so" % name]


def _candidates(name, built_path):
    """Where to look for library `name`, in order (see the module's docstring)."""
    here = os.path.dirname(os.path.abspath(__file__))
    found = [os.path.join(here, f) for f in _file_names(name)]
    found = [p for p in found if os.path.exists(p)]
    if built_path:
        found.append(built_path)
    system = ctypes.util.find_library(name)
    if system:
        found.append(system)
    return found


def _built_paths():
    try:
        from . import _library_paths
    except ImportError:  # the sources themselves, not the build's copy
        return {}
    return {"ltmc": getattr(_library_paths, "DECODER", None), "ltmc_enc": getattr(_library_paths, "ENCODER", None)}


def _load(name, functions):
    """Loads library `name` and declares `functions` on it. Raises OSError if it is not found."""
    tried = []
    for path in _candidates(name, _built_paths().get(name)):
        try:
            library = ctypes.CDLL(path)
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
            continue
        missing = [function for function in functions if not hasattr(library, function)]
        if missing:  # an older library
            tried.append("%s (has no %s)" % (path, ", ".join(missing)))
            continue
        for function, (restype, argtypes) in functions.items():
            f = getattr(library, function)
            f.restype = restype
            f.argtypes = argtypes
        return library
    raise OSError("ltmc: cannot load lib%s: %s" % (name, "; ".join(tried) if tried else "not found (looked in the "
                  "package's folder, the build's paths and the system's)"))


_lock = threading.Lock()
_libraries = {}


def decoder_library():
    """The decoder library (libltmc), loaded on first use. Raises OSError if it cannot be loaded or
    is older than the API these bindings use."""
    with _lock:
        if "ltmc" not in _libraries:
            library = _load("ltmc", _DECODER_FUNCTIONS)
            version = library.ltmc_version()
            if version < _MIN_DECODER_VERSION:
                raise OSError("ltmc: libltmc %d.%d.%d is older than 0.2.0, whose API these bindings use"
                              % (version >> 16, (version >> 8) & 255, version & 255))
            _libraries["ltmc"] = library
        return _libraries["ltmc"]


def encoder_library():
    """The encoder library (libltmc_enc), loaded on first use (after the decoder library, which it
    may link). Raises OSError if it cannot be loaded."""
    decoder_library()
    with _lock:
        if "ltmc_enc" not in _libraries:
            _libraries["ltmc_enc"] = _load("ltmc_enc", _ENCODER_FUNCTIONS)
        return _libraries["ltmc_enc"]


def encoder_available():
    """True if the encoder library can be loaded."""
    try:
        encoder_library()
        return True
    except OSError:
        return False


def status_string(status):
    """The decoder library's fixed English name for a status code."""
    return decoder_library().ltmc_status_string(status).decode("utf-8", "replace")


def error(status, message_bytes):
    """An Error for `status`, with the library's message (bytes, or None) or else the status's name."""
    message = (message_bytes or b"").decode("utf-8", "replace")
    return Error(status, message or status_string(status))
