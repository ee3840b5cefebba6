"""Water-line tracking (DESIGN §2.7): where the tether crosses the water now, and the boundary
speed α that moves the junction there."""
import numpy as np

from ..embedding import vertical
from ._kernels import crossing


def crossing_arclength(tether, level, s=None):
    """Unstretched arc length s_c from the top of the first downward crossing of z = level on
    the current shape (linear between nodes), 0 if the whole tether is under water, L if it
    is all above.  s: the nodes' arc lengths, if known already."""
    s = tether.node_arclength() if s is None else s
    return float(crossing(vertical(tether.q[0::2]), s, level))


class WaterLineTracker:
    """α = clamp(ṡ_ff + (s_c − L_A)/τ, ±α_max), changed by at most `slew` (m/s²) per second:
    a first-order follower of the crossing with a feed-forward ṡ_ff = −ż_top/(∂z/∂s) at the
    crossing, the speed at which the crossing runs along the line if the line moves with its
    top (quasi-static).  That comes from the smooth top motion; the crossing's own speed,
    from differences of s_c or the velocity there, carries the line's axial vibration and
    rang it through the VFE inertia terms (1–3 cm), and so did a bang-bang α.  Without a
    feed-forward a steady descent at u lags by u τ.  With `integral_time` τ_i (s) an integral
    term ∫(s_c − L_A) dt / (τ τ_i) takes out the lag that the feed-forward leaves (the line
    does not move quite with its top: drag, stretch, drift); τ_i = 4 τ is critically damped.
    It integrates only while α is at no limit and the junction within `band` of the crossing.
    Each body keeps at least `min_length` (m; default `min_fraction` of L): the junction stops
    there.  With bodies that vanish
    (model.topology) the limit lies below the absorption length, so a body whose water line
    leaves the tether is absorbed before it gets there."""

    def __init__(self, alpha_max, time_constant=0.3, slew=1.0, min_fraction=0.02,
                 min_length=None, integral_time=None):
        self.integral_time = None if integral_time is None else float(integral_time)
        self.band = 0.005                # m: the integral acts within this of the crossing
        self._integral = 0.0
        self.alpha_max = float(alpha_max)
        self.time_constant = float(time_constant)
        self.slew = float(slew)
        self.min_fraction = float(min_fraction)
        self.min_length = min_length
        self._last = None

    def restart(self, t):
        """A new junction at time t: α slews from its value then, without the integral."""
        self._last = t
        self._integral = 0.0

    def update(self, tether, level, level_rate=0.0):
        """Set the tether's α from now on; returns (α, s_c).  level_rate: dh/dt of the water
        (m/s), fed forward with the top's motion."""
        la, lb, alpha_now = tether.body_lengths()
        length = la + lb                           # the length out now (a winch changes it)
        lo = self.min_fraction * length if self.min_length is None else float(self.min_length)
        hi = length - lo
        s = tether.node_arclength()
        sc = crossing_arclength(tether, level, s)
        # feed-forward: the line carried by the top (quasi-static), ṡ_c = −ż_top / (∂z/∂s)
        rate = 0.0
        if lo < sc < hi:
            _, top_velocity, _ = tether.top_motion(tether.t)
            k = int(np.searchsorted(s, sc))
            z = vertical(tether.positions)
            dzds = (z[k] - z[k - 1]) / (s[k] - s[k - 1])
            if dzds < 0.0:
                rate = (level_rate - vertical(top_velocity)) / dzds
        sc = min(max(sc, lo), hi)
        err = sc - la
        wanted = rate + err / self.time_constant
        if self.integral_time is not None:
            wanted += self._integral / (self.time_constant * self.integral_time)
        alpha = min(max(wanted, -self.alpha_max), self.alpha_max)     # (scalars: no np.clip)
        if self._last is not None:
            dt = max(tether.t - self._last, 0.0)
            step = self.slew * dt
            alpha = min(max(alpha, alpha_now - step), alpha_now + step)
            # integral action, only while α is not held by a limit and the junction is near
            # the crossing (no wind-up in a catch-up)
            if self.integral_time is not None and alpha == wanted and abs(err) < self.band:
                self._integral += err * dt
        self._last = tether.t
        tether.set_alpha(alpha)
        return alpha, sc
