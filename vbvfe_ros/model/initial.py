"""Initial shapes of a tether (positions and gradients at the nodes, at rest), in the model's
coordinates: planar (x, z) or spatial (x, y, z), as many as the tether's arrays have columns
(d = tether.q.shape[1]); the vertical is the last column in both (embedding)."""
import math

import numpy as np

from ..embedding import horizontal, horizontal_norm, horizontal_part, in_plane, join, vertical


def _dimension(tether):
    """The model's dimension: the columns of its state (2: x, z; 3: x, y, z)."""
    return np.shape(tether.q)[1]


def _sin_cos_deg(deg):
    """(sin, cos) of an angle in degrees, exact at the multiples of 90°."""
    quarter, rest = divmod(float(deg), 90.0)
    if rest == 0.0:
        return ((0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0))[int(quarter) % 4]
    rad = math.radians(deg)
    return math.sin(rad), math.cos(rad)


def straight(tether, angle_deg=0.0, azimuth_deg=0.0):
    """Unstretched and straight from the top end along (sin θ cos φ, sin θ sin φ, −cos θ) in
    world axes (x, y, z): θ from the downward vertical, φ the azimuth from +x toward +y
    (θ = 90°, φ = 0 is horizontal along +x (model 0); φ = 90° along +y).  A planar tether
    (x, z) takes the directions in its plane: φ = 0 or ±180° ((±sin θ, −cos θ)), or any φ
    with θ = 0 or ±180° (straight down or up); any other is a ValueError."""
    th = math.radians(angle_deg)
    sin_t, cos_t = math.sin(th), math.cos(th)
    sin_p, cos_p = _sin_cos_deg(azimuth_deg)
    if _dimension(tether) == 2:
        if sin_p != 0.0 and _sin_cos_deg(angle_deg)[0] != 0.0:
            raise ValueError(f"straight: a planar tether lies in the x-z plane: the azimuth "
                             f"must be 0 or ±180 (got {azimuth_deg!r} at angle {angle_deg!r})")
        direction = in_plane(sin_t * cos_p, -cos_t)
    else:
        direction = join((sin_t * cos_p, sin_t * sin_p), -cos_t)
    top, _, _ = tether.top_motion(tether.t)
    s = tether.node_arclength()
    tether.set_shape(top + s[:, None] * direction, np.tile(direction, (len(s), 1)))


def _turned_up(ex):
    """The unit normal of a unit direction ex (d entries) in the vertical plane through it,
    for the sine's deflection: ex turned by 90° in that plane, x̂ to ẑ, so up for a span
    toward +x and down toward −x as in the planar model (its numbers there, to the bit); a
    span with no x part: up."""
    if ex.shape[-1] == 2:
        return in_plane(-vertical(ex), horizontal(ex))       # ex turned up by 90° in the plane
    if ex[1] == 0.0:
        return np.array([-ex[2], 0.0, ex[0]])                # in the x-z plane: as planar
    n = np.array([0.0, 0.0, 1.0]) - ex[2] * ex               # the vertical, less its part on ex
    n /= np.linalg.norm(n)
    return -n if ex[0] < 0.0 else n


def sine(tether, amplitude):
    """Model II: the beam between its two pinned ends with a sine deflection of the given
    amplitude in the vertical plane through them (along z for ends at the same height; see
    _turned_up for the sign) (stretched: the reference runs straight between the ends)."""
    top, _, _ = tether.top_motion(tether.t)
    end = np.asarray(tether.params.bottom_point, dtype=float)
    span = end - top
    chord = np.linalg.norm(span)
    ex = span / chord
    ez = _turned_up(ex)
    u = tether.node_arclength() / tether.params.length          # 0..1 along the span
    w = amplitude * np.sin(np.pi * u)
    dw = amplitude * np.pi / tether.params.length * np.cos(np.pi * u)
    r = top + np.outer(u * chord, ex) + np.outer(w, ez)
    dr = np.outer(np.full_like(u, chord / tether.params.length), ex) + np.outer(dw, ez)
    tether.set_shape(r, dr)


def between_ends(tether):
    """Straight from the top to the pinned bottom point (stretched or compressed to fit)."""
    top, _, _ = tether.top_motion(tether.t)
    end = np.asarray(tether.params.bottom_point, dtype=float)
    u = tether.node_arclength() / tether.params.length
    tether.set_shape(top + np.outer(u, end - top),
                     np.tile((end - top) / tether.params.length, (len(u), 1)))


def catenary(tether):
    """Inextensible catenary between the top and the pinned bottom point, nodes at their
    arc lengths, in the vertical plane through them: the starting guess of a static solve
    (straight if the line is taut or the points are above one another)."""
    top, _, _ = tether.top_motion(tether.t)
    end = np.asarray(tether.params.bottom_point, dtype=float)
    span = end - top
    dx, dz = float(horizontal_norm(span)), vertical(span)
    length = tether.params.length
    if length <= math.hypot(dx, dz) * (1 + 1e-9) or dx < 1e-9 * length:
        between_ends(tether)
        return
    from scipy.optimize import brentq

    def parameter(arc):
        target = math.sqrt(arc ** 2 - dz ** 2)
        return brentq(lambda a: 2 * a * math.sinh(dx / (2 * a)) - target, dx / 1400.0, 1e6 * arc)

    # stretched by the horizontal tension H = w a of the inextensible shape: a guess in
    # tension, where the Newton of the static solve converges fast
    p = tether.params
    strain = (p.mass_per_length * max(p.gravity, 1e-9) * parameter(length)) / p.axial_stiffness
    stretch = 1.0 + min(strain, 0.1)
    length = length * stretch
    a = parameter(length)
    x0 = dx / 2 - a * math.atanh(dz / length)          # the lowest point of z = a cosh((x-x0)/a)
    s = tether.node_arclength() * stretch
    x = x0 + a * np.arcsinh(s / a + math.sinh(-x0 / a))
    z = a * (np.cosh((x - x0) / a) - math.cosh(x0 / a))
    slope = np.sinh((x - x0) / a)
    tx, tz = 1 / np.sqrt(1 + slope ** 2), slope / np.sqrt(1 + slope ** 2)
    toward = horizontal_part(span) / dx           # the horizontal unit vector to the bottom
    tether.set_shape(top + join(x[:, None] * toward, z),
                     stretch * join(tx[:, None] * toward, tz))
