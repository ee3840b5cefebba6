"""Initial shapes of a tether (positions and gradients at the nodes, at rest)."""
import math

import numpy as np

from ..embedding import horizontal, in_plane, vertical


def straight(tether, angle_deg=0.0):
    """Unstretched and straight from the top end along (sin θ, −cos θ) (horizontal, vertical);
    θ from the downward vertical, 90° is horizontal along +x (model 0)."""
    th = math.radians(angle_deg)
    direction = in_plane(math.sin(th), -math.cos(th))
    top, _, _ = tether.top_motion(tether.t)
    s = tether.node_arclength()
    tether.set_shape(top + s[:, None] * direction, np.tile(direction, (len(s), 1)))


def sine(tether, amplitude):
    """Model II: the beam between its two pinned ends with a sine deflection of the given
    amplitude along z (stretched: the reference runs straight between the ends)."""
    top, _, _ = tether.top_motion(tether.t)
    end = np.asarray(tether.params.bottom_point, dtype=float)
    span = end - top
    chord = np.linalg.norm(span)
    ex = span / chord
    ez = in_plane(-vertical(ex), horizontal(ex))          # ex turned up by 90° in the plane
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
    arc lengths: the starting guess of a static solve (straight if the line is taut)."""
    top, _, _ = tether.top_motion(tether.t)
    end = np.asarray(tether.params.bottom_point, dtype=float)
    span = end - top
    dx, dz = horizontal(span), vertical(span)
    length = tether.params.length
    flip = dx < 0
    dx = abs(dx)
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
    if flip:
        x, tx = -x, -tx
    tether.set_shape(top + in_plane(x, z), stretch * in_plane(tx, tz))
