"""LTMC from Python: read and write .ltmc files (animated triangle meshes) as NumPy arrays.

    import ltmc
    with ltmc.open("crane.ltmc") as reader:       # reader.faces: (M, 3) uint32
        for frame in reader:                      # (V, 3) float32, one frame at a time
            ...                                   # reader.faces: the frame's (its segment's)
    ltmc.encode("out.ltmc", frames, faces, target="kg=0.5")   # frames: (F, V, 3) or an iterable

The module is ctypes over the two C APIs: the decoder library libltmc (ltmc/ltmc.h) and the
encoder library libltmc_enc (ltmc/ltmc_encoder.h). Errors from them raise ltmc.Error, with the
status code and the library's message.
"""
from .encoder import Encoder, EncoderStats, encode
from .errors import (END, ERROR_DAMAGED, ERROR_ENCODING, ERROR_INVALID_ARGUMENT, ERROR_IO, ERROR_LIMIT,
                     ERROR_MALFORMED, ERROR_NOT_LTMC, ERROR_OUT_OF_MEMORY, ERROR_STATE, ERROR_TOPOLOGY_CHANGES,
                     ERROR_TRUNCATED, ERROR_VERSION, NEED_DATA, NEW_TOPOLOGY, OK, Error)
from .reader import Reader, Segment, open
from ._native import encoder_available


def library_version():
    """The decoder library's version as (major, minor, patch). Raises OSError if it cannot be loaded."""
    from ._native import decoder_library
    v = decoder_library().ltmc_version()
    return (v >> 16, (v >> 8) & 255, v & 255)


__all__ = ["open", "Reader", "Segment", "encode", "Encoder", "EncoderStats", "Error", "encoder_available",
           "library_version", "OK", "END", "NEED_DATA", "NEW_TOPOLOGY", "ERROR_INVALID_ARGUMENT", "ERROR_IO",
           "ERROR_NOT_LTMC", "ERROR_VERSION", "ERROR_TRUNCATED", "ERROR_DAMAGED", "ERROR_LIMIT", "ERROR_MALFORMED",
           "ERROR_OUT_OF_MEMORY", "ERROR_STATE", "ERROR_ENCODING", "ERROR_TOPOLOGY_CHANGES"]
