"""Where the model sits in the world: the one place that knows which world axes the model's
array columns are.

The model is planar: its arrays have one column per direction, (x, z), in the world's x–z
plane, z up; the world (ROS, REP 103: x forward, y left, z up) has three.  Everything outside
the model (outputs, the node, io, analysis) goes through here to turn model arrays into world
coordinates and back, and to pick the vertical or horizontal of either, so that none of it
needs to know the model's dimension.  Numpy only (no model, no numba): the scenario layer and
mission_node use it too.
"""
import numpy as np

#: names of the world axes
AXIS_NAMES = "xyz"
WORLD_DIM = len(AXIS_NAMES)
#: the world's vertical axis (z up)
WORLD_UP = 2
#: model column c -> world axis WORLD_AXES[c]: the planar model's (x, z)
WORLD_AXES = (0, 2)
#: directions of the model (columns of its position, gradient and force arrays)
MODEL_DIM = len(WORLD_AXES)
#: the model's vertical column (z up) and its horizontal one
UP = -1
HORIZONTAL = 0
#: the world axis the planar model leaves out (y): 0 in every output; an input's is dropped
#: (a drone pose) or must be 0 (a scenario's points)
OUT_OF_PLANE = next(a for a in range(WORLD_DIM) if a not in WORLD_AXES)

assert WORLD_AXES[UP] == WORLD_UP, "the model's vertical must be the world's"


def _last_axis(a, size, what):
    a = np.asarray(a, dtype=float)
    if a.shape[-1:] != (size,):
        raise ValueError(f"{what}: the last axis must have {size} entries (shape {a.shape})")
    return a


def to_world(a):
    """Model arrays (…, MODEL_DIM) -> world (…, 3), 0 on the axis the model leaves out."""
    a = _last_axis(a, MODEL_DIM, "to_world")
    out = np.zeros(a.shape[:-1] + (WORLD_DIM,))
    for c, axis in enumerate(WORLD_AXES):
        out[..., axis] = a[..., c]
    return out


def to_model(p):
    """World arrays (…, 3) -> the model's (…, MODEL_DIM) (a copy); the out-of-plane
    coordinate is dropped: check it with :func:`is_planar` where it must be 0."""
    return _last_axis(p, WORLD_DIM, "to_model")[..., list(WORLD_AXES)]


def model_point(p):
    """One world point (x, y, z) -> the model's point as a tuple of floats."""
    return tuple(float(c) for c in to_model(p))


def out_of_plane(p):
    """The coordinate of world arrays (…, 3) that the planar model leaves out (a view)."""
    return np.asarray(p)[..., OUT_OF_PLANE]


def is_planar(p, tol=0.0):
    """True if every world point of p (…, 3) lies in the model's plane, within tol."""
    return bool(np.all(np.abs(out_of_plane(_last_axis(p, WORLD_DIM, "is_planar"))) <= tol))


def _column(a, c):
    """Column c of model arrays (…, MODEL_DIM): a view, or a scalar for one vector."""
    a = np.asarray(a)
    return a[c] if a.ndim == 1 else a[..., c]


def vertical(a):
    """The vertical (z, up) of model arrays (…, MODEL_DIM)."""
    return _column(a, UP)


def horizontal(a):
    """The horizontal (x) of model arrays (…, MODEL_DIM)."""
    return _column(a, HORIZONTAL)


def height(p):
    """The vertical (z, up) of world arrays (…, 3) (a view)."""
    return np.asarray(p)[..., WORLD_UP]


def in_plane(h, v):
    """Model vectors (…, MODEL_DIM) of horizontal components h and vertical components v."""
    out = np.empty(np.broadcast_shapes(np.shape(h), np.shape(v)) + (MODEL_DIM,))
    out[..., HORIZONTAL] = h
    out[..., UP] = v
    return out


def tangent_quaternions(gradients):
    """World orientations of model tangents (…, MODEL_DIM): quaternions (x, y, z, w) turning
    the x axis onto each tangent, a rotation about the out-of-plane axis y by φ, which takes
    x̂ to (cos φ, 0, −sin φ)."""
    g = np.asarray(gradients, dtype=float)
    phi = np.arctan2(-vertical(g), horizontal(g))
    quat = np.zeros(g.shape[:-1] + (4,))
    quat[..., OUT_OF_PLANE] = np.sin(phi / 2)
    quat[..., 3] = np.cos(phi / 2)
    return quat
