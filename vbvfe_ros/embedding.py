"""Where the model sits in the world: the one place that knows which world axes the model's
array columns are.

The model comes in two dimensions, told apart by the last axis of its arrays (positions,
gradients, forces, velocities):

- d = 2, the planar model: columns (x, z), the world's x–z plane, z up;
- d = 3, the spatial model: columns (x, y, z), the world itself (the identity).

The vertical is the last column in both.  The world (ROS, REP 103: x forward, y left, z up)
has three.  Everything outside the model (outputs, the node, io, analysis, the scene) goes
through here to turn model arrays into world coordinates and back, and to pick the vertical
or horizontal of either, so that none of it needs to know the model's dimension.  Numpy only
(no model, no numba): the scenario layer and mission_node use it too.
"""
import numpy as np

#: names of the world axes
AXIS_NAMES = "xyz"
WORLD_DIM = len(AXIS_NAMES)
#: the world's vertical axis (z up)
WORLD_UP = 2
#: the model's dimensions: d -> the world axis of each model column
MODEL_AXES = {2: (0, 2), 3: (0, 1, 2)}
DIMENSIONS = tuple(MODEL_AXES)
#: the planar model's columns (x, z) (model column c -> world axis WORLD_AXES[c])
WORLD_AXES = MODEL_AXES[2]
#: directions of the planar model (d = 2), the default dimension of every function here that
#: cannot read it off an array (model.tether's ND today)
MODEL_DIM = len(WORLD_AXES)
#: the model's vertical column (z up, the last in every dimension) and the planar model's
#: horizontal one (x; the spatial model's horizontal part is columns x, y: horizontal_part)
UP = -1
HORIZONTAL = 0
#: the world axis the planar model leaves out (y): 0 in every output of a planar model; an
#: input's is dropped (a drone pose) or must be 0 (a planar scenario's points)
OUT_OF_PLANE = next(a for a in range(WORLD_DIM) if a not in WORLD_AXES)

assert all(axes[UP] == WORLD_UP for axes in MODEL_AXES.values()), \
    "the model's vertical must be the world's"


def _last_axis(a, sizes, what):
    a = np.asarray(a, dtype=float)
    sizes = (sizes,) if isinstance(sizes, int) else tuple(sizes)
    if a.ndim == 0 or a.shape[-1] not in sizes:
        want = " or ".join(str(s) for s in sizes)
        raise ValueError(f"{what}: the last axis must have {want} entries (shape {a.shape})")
    return a


def _dimension(dim):
    if dim not in MODEL_AXES:
        raise ValueError(f"the model has dimension 2 or 3 (got {dim!r})")
    return dim


def dimension(a):
    """The model dimension (2 or 3) of model arrays (…, d): the size of their last axis."""
    return _last_axis(a, DIMENSIONS, "dimension").shape[-1]


def to_world(a):
    """Model arrays (…, d), d = 2 or 3 -> world (…, 3) (a new array); d = 2 puts 0 on the
    axis the planar model leaves out (y)."""
    a = _last_axis(a, DIMENSIONS, "to_world")
    if a.shape[-1] == WORLD_DIM:
        return a.copy()
    out = np.zeros(a.shape[:-1] + (WORLD_DIM,))
    for c, axis in enumerate(MODEL_AXES[a.shape[-1]]):
        out[..., axis] = a[..., c]
    return out


def to_model(p, dim=MODEL_DIM):
    """World arrays (…, 3) -> the model's (…, dim) (a copy).  dim = 2 drops the out-of-plane
    coordinate (y): check it with :func:`is_planar` where it must be 0; dim = 3 keeps all."""
    return _last_axis(p, WORLD_DIM, "to_model")[..., list(MODEL_AXES[_dimension(dim)])]


def model_point(p, dim=MODEL_DIM):
    """One world point (x, y, z) -> the model's point of dim entries, a tuple of floats."""
    return tuple(float(c) for c in to_model(p, dim))


def out_of_plane(p):
    """The coordinate of world arrays (…, 3) that the planar model leaves out (a view)."""
    return np.asarray(p)[..., OUT_OF_PLANE]


def is_planar(p, tol=0.0):
    """True if every world point of p (…, 3) lies in the planar model's plane, within tol."""
    return bool(np.all(np.abs(out_of_plane(_last_axis(p, WORLD_DIM, "is_planar"))) <= tol))


def _column(a, c):
    """Column c of model arrays (…, d): a view, or a scalar for one vector."""
    a = np.asarray(a)
    return a[c] if a.ndim == 1 else a[..., c]


def vertical(a):
    """The vertical (z, up) of model arrays (…, d): their last column."""
    return _column(a, UP)


def horizontal(a):
    """The x of model arrays (…, d): the planar model's horizontal (see horizontal_part)."""
    return _column(a, HORIZONTAL)


def horizontal_part(a):
    """The horizontal vector of model arrays (…, d): (…, d − 1), every column but the
    vertical: (x) of the planar model, (x, y) of the spatial one (a view)."""
    return _last_axis(a, DIMENSIONS, "horizontal_part")[..., :UP]


def horizontal_norm(a):
    """The length of the horizontal part of model arrays (…, d): |x| (d = 2; exactly),
    √(x² + y²) (d = 3), as an array of shape (…)."""
    h = horizontal_part(a)
    return np.abs(h[..., 0]) if h.shape[-1] == 1 else np.hypot(h[..., 0], h[..., 1])


def join(h, v):
    """Model vectors (…, d) of horizontal parts h (…, d − 1) and vertical components v (…):
    the inverse of (horizontal_part, vertical).  d = 2 takes h as (…, 1)."""
    h = np.asarray(h, dtype=float)
    if h.ndim == 0 or h.shape[-1] not in (1, 2):
        raise ValueError(f"join: the horizontal part has 1 or 2 entries (shape {h.shape})")
    d = h.shape[-1] + 1
    out = np.empty(np.broadcast_shapes(h.shape[:-1], np.shape(v)) + (d,))
    out[..., :UP] = h
    out[..., UP] = v
    return out


def height(p):
    """The vertical (z, up) of world arrays (…, 3) (a view)."""
    return np.asarray(p)[..., WORLD_UP]


def in_plane(h, v):
    """Planar model vectors (…, 2) of horizontal components h (x) and vertical v (z)."""
    out = np.empty(np.broadcast_shapes(np.shape(h), np.shape(v)) + (MODEL_DIM,))
    out[..., HORIZONTAL] = h
    out[..., UP] = v
    return out


def tangent_quaternions(gradients):
    """World orientations of model tangents (…, d), d = 2 or 3: quaternions (x, y, z, w)
    turning the x axis onto each tangent t by the shortest arc, a rotation about x̂ × t by the
    angle between them.  A planar tangent (t_x, 0, t_z) is a rotation about y by
    φ = atan2(−t_z, t_x), which takes x̂ to (cos φ, 0, −sin φ); a tangent along −x, a half
    turn about y (these are the planar model's quaternions to the bit).  A zero tangent gives
    the identity."""
    t = to_world(gradients)
    tx, ty, tz = t[..., 0], t[..., 1], t[..., 2]
    s = np.hypot(ty, tz)                       # |x̂ × t|; = |t_z| exactly for a planar one
    angle = np.arctan2(s, tx)                  # from x̂ to t, in [0, π]
    half = np.sin(angle / 2)
    quat = np.zeros(t.shape[:-1] + (4,))
    with np.errstate(invalid="ignore", divide="ignore"):
        # the axis (0, ay, az); along ±x, y with the sign of −t_z's zero (as atan2 takes it)
        ay = np.where(s > 0, -tz / np.where(s > 0, s, 1.0), -np.copysign(1.0, tz))
        az = np.where(s > 0, ty / np.where(s > 0, s, 1.0), 0.0)
    quat[..., 1] = ay * half
    quat[..., 2] = az * half
    quat[..., 3] = np.cos(angle / 2)
    return quat
