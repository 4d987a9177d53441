"""The file's axes against Blender's, as the axis_forward and axis_up options of Blender's own OBJ
importer and exporter give them (bpy_extras.io_utils): by default a file's forward is -Z and its up
Y, the usual convention of OBJ files and of captured sequences, while Blender's world is Z up."""
from bpy_extras.io_utils import axis_conversion

DEFAULT_FORWARD = "-Z"
DEFAULT_UP = "Y"
_AXES = ("X", "Y", "Z", "-X", "-Y", "-Z")


def file_to_blender(axis_forward=DEFAULT_FORWARD, axis_up=DEFAULT_UP):
    """The 4x4 matrix from the file's coordinates to Blender's, for a file whose forward and up axes
    are the ones named ("X", "-Z", ...). Its inverse is blender_to_file's. Raises ValueError for an
    axis that is not one of those or for forward and up on the same axis."""
    _check(axis_forward, axis_up)
    return axis_conversion(from_forward=axis_forward, from_up=axis_up).to_4x4()


def blender_to_file(axis_forward=DEFAULT_FORWARD, axis_up=DEFAULT_UP):
    """The 4x4 matrix from Blender's coordinates to a file's with these forward and up axes."""
    _check(axis_forward, axis_up)
    return axis_conversion(to_forward=axis_forward, to_up=axis_up).to_4x4()


def _check(axis_forward, axis_up):
    for name, value in (("axis_forward", axis_forward), ("axis_up", axis_up)):
        if value not in _AXES:
            raise ValueError("%s is %r, not one of %s" % (name, value, ", ".join(_AXES)))
    if axis_forward[-1] == axis_up[-1]:
        raise ValueError("axis_forward %s and axis_up %s are on the same axis" % (axis_forward, axis_up))
