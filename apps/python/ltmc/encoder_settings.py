"""ltmc-enc's options, by their names in snake_case, onto ltmc_encoder_settings (ltmc_encoder.h).

Each option means what ltmc-enc's option of the same name means, with the same ranges; the
library checks them again at open. Where 0 is a setting of its own (modes=0: no residual modes,
anchors=0, matrix_bits=0, a dead zone of 0) it is sent as the header's LTMC_NONE or a negative
dead zone, since a 0 field means the default there.
"""
import ctypes
import math
import numbers

from . import _native

_TARGETS = {"kg": _native.LTMC_TARGET_KG, "normal": _native.LTMC_TARGET_NORMAL,
            "vertex": _native.LTMC_TARGET_VERTEX, "bpvf": _native.LTMC_TARGET_BPVF}

# option: (settings field, smallest, largest, the field's value for 0 or None if 0 is refused)
_INTEGERS = {
    "gop": ("gop_length", 1, 1 << 20, None),
    "clusters": ("clusters", 1, 65536, None),
    "key_qp": ("key_frame_qp", 1, 24, None),
    "anchors": ("extra_anchors", 0, 4096, _native.LTMC_NONE),
    "anchor_bits": ("anchor_bits", 4, 30, None),
    "matrix_bits": ("matrix_bits", 0, 24, _native.LTMC_NONE),
    "modes": ("residual_modes", 0, 64, _native.LTMC_NONE),
    "mode_bits": ("mode_bits", 1, 30, None),
    "threads": ("threads", 0, 256, 0),
    "max_delay": ("max_delay", 1, 1 << 20, None),
}
# option: (settings field, smallest, largest, the field's value for 0)
_REALS = {
    "matrix_dead_zone": ("matrix_dead_zone", 0.0, 0.5, -1.0),
    "mode_dead_zone": ("mode_dead_zone", 0.0, 0.5, -1.0),
    "mode_min_energy": ("mode_min_energy", 0.0, 1e9, 0.0),
}
_FLAGS = {"no_cuts": _native.LTMC_ENCODE_NO_CUTS, "keep_face_order": _native.LTMC_ENCODE_KEEP_FACE_ORDER}
_OTHERS = ("labels", "mode", "anchor_step")
OPTIONS = tuple(_INTEGERS) + tuple(_REALS) + tuple(_FLAGS) + _OTHERS
# What a target chooses by itself (ltmc-enc refuses them beside --target).
_CHOSEN_BY_TARGET = ("clusters", "modes", "mode_bits", "mode")


def parse_target(text):
    """"kg=0.5", "normal=3", "vertex=0.5" or "bpvf=2" (as ltmc-enc --target) as (LTMC_TARGET_*,
    value). Raises ValueError for anything else."""
    name, equals, digits = str(text).partition("=")
    if not equals or name not in _TARGETS:
        raise ValueError("ltmc: target %r: expected kg=P, normal=D, vertex=E or bpvf=B" % (text,))
    try:
        value = float(digits)
    except ValueError:
        value = math.nan
    if not (value > 0 and math.isfinite(value)):
        raise ValueError("ltmc: target %r: the value must be a positive number" % (text,))
    return _TARGETS[name], value


def _integer(name, value):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError("ltmc: %s must be an integer, not %r" % (name, value))
    field, low, high, for_zero = _INTEGERS[name]
    if not low <= value <= high:
        raise ValueError("ltmc: %s=%d is out of range (%d to %d)" % (name, value, low, high))
    return field, (for_zero if value == 0 else int(value))


def _real(name, value):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError("ltmc: %s must be a number, not %r" % (name, value))
    field, low, high, for_zero = _REALS[name]
    if not low <= value <= high:
        raise ValueError("ltmc: %s=%r is out of range (%g to %g)" % (name, value, low, high))
    return field, (for_zero if value == 0 else float(value))


def make_settings(fps, target, options):
    """ltmc_encoder_settings for a frame rate, a target string (or None) and ltmc-enc's options.

    Raises TypeError naming unknown options or a value of the wrong type, ValueError for a value
    out of range, a bad target, or a target together with clusters, modes, mode_bits or mode.
    """
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise TypeError("ltmc: unknown option%s %s (known: %s)"
                        % ("s" if len(unknown) > 1 else "", ", ".join(unknown), ", ".join(OPTIONS)))
    options = {k: v for k, v in options.items() if v is not None}
    settings = _native.ltmc_encoder_settings()
    _native.encoder_library().ltmc_encoder_default_settings(ctypes.byref(settings))
    if isinstance(fps, bool) or not isinstance(fps, numbers.Real) or not 0.001 <= fps <= 1e6:
        raise ValueError("ltmc: fps=%r must be a number from 0.001 to 1e6" % (fps,))
    settings.fps = fps
    if target is not None:
        settings.target, settings.target_value = parse_target(target)
        given = [name for name in _CHOSEN_BY_TARGET if name in options]
        if given:
            raise ValueError("ltmc: the target chooses what %s set%s: give one or the other"
                             % (", ".join(given), "s" if len(given) == 1 else ""))
    for name, value in options.items():
        if name in _INTEGERS:
            field, raw = _integer(name, value)
            setattr(settings, field, raw)
        elif name in _REALS:
            field, raw = _real(name, value)
            setattr(settings, field, raw)
        elif name in _FLAGS:
            if not isinstance(value, bool):
                raise TypeError("ltmc: %s must be True or False, not %r" % (name, value))
            if value:
                settings.flags |= _FLAGS[name]
    labels = options.get("labels", "gop")
    if labels not in ("gop", "frame"):
        raise ValueError("ltmc: labels=%r must be 'gop' or 'frame'" % (labels,))
    settings.labels = _native.LTMC_LABELS_FRAME if labels == "frame" else _native.LTMC_LABELS_GOP
    mode = options.get("mode")
    if mode is not None:
        if mode != "paper":
            raise ValueError("ltmc: mode=%r: the only mode is 'paper'" % (mode,))
        # The paper's setting: a new clustering every frame, K = 256, no residual modes; options
        # given explicitly still win, as with ltmc-enc --mode paper.
        if "labels" not in options:
            settings.labels = _native.LTMC_LABELS_FRAME
        if "modes" not in options:
            settings.residual_modes = _native.LTMC_NONE
        if "clusters" not in options:
            settings.clusters = 256
    if "anchor_step" in options:
        step = options["anchor_step"]
        if isinstance(step, bool) or not isinstance(step, numbers.Real) or not (step > 0 and math.isfinite(step)):
            raise ValueError("ltmc: anchor_step=%r must be a positive number" % (step,))
        settings.anchor_step = float(step)
    return settings
