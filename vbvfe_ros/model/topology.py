"""Bodies that vanish and return (DESIGN §2.7): the tether in the air–water scene as one
object whose topology follows the water line, changed inside ``advance``.

Forms, with the total element count N and the node count fixed for the whole run:

* one body (conventional ANCF, nodes fixed in the material, elements of length L/N): the
  crossing lies within ``birth`` element lengths of an end, or off the tether.  The element
  that reaches the water gets its buoyancy, drag and added mass by quadrature split at the
  crossing (DESIGN §2.5).  "Dry" while most of it is in air (reported L_B = 0), "wet"
  otherwise (reported L_A = 0).
* two bodies (VB-VFE): A in air from the top, B in water to the bottom, the junction on the
  water line (``tracking.WaterLineTracker``), the step at a constant Courant number of the
  shortest element (step 'courant').

Changes, each checked at every control point (every ``control_period`` s and every sample):

* birth (one -> two): when both the dry and the wet part are at least ``birth`` × L/N long,
  the body is split at its node nearest the crossing, at α = 0.  The nodes and the element
  lengths stay as they are, so the state is carried over exactly (an identity map); the
  tracker then moves the junction the rest of the way (under half an element) onto the water.
* absorption (two -> one): when a body is shorter than ``absorb`` × L/N, the two bodies become
  the one uniform body again; its nodes are new material points, and the state is mapped onto
  them from the material field (``remesh.map_state``: positions, gradients and the material
  velocities, not the node velocities).  birth > absorb + 1 gives a hysteresis of one element
  length of crossing motion, so a water line that wavers does not make it chatter.
* moving elements (two -> two): when l_A / l_B leaves [1/ratio, ratio], N_A becomes
  round(N L_A / L), at the same junction and α, mapped the same way.  So no element is ever
  shorter than about L/(ratio N) except the single element of a body about to be absorbed
  (down to absorb × L/N), and the Courant step is bounded below by that.
* the element count by length (a winch: the length out L changes): when L/N leaves
  ``element_range`` × the nominal element length l_0 (the scene's L/N at the start), N
  becomes round(L/l_0) (at least one a body), the bodies' shares in proportion to their
  lengths, at the same junction and α, mapped the same way (kind 'resize').  Without a winch
  N stays what it is; with one, l_0 sets every length rule above (birth, absorption).
"""
import dataclasses

import numpy as np

from . import _kernels as K
from .remesh import balanced_elements, map_state
from .tether import Samples, Tether
from .tracking import crossing_arclength

#: the element lengths a winch keeps, × the nominal element length (the scene's L/N at t = 0)
ELEMENT_RANGE = (0.5, 2.0)


def rebuilt(old, elements, length_a=None, alpha=0.0):
    """A tether like old (parameters, inputs (top, water level, wind, current, the winch),
    time, step per element) with another topology: elements (N,) or (N_A, N_B) (N of any
    count), L_A = length_a, the length out as now (its `length` is the length out now: the
    winch's rows carry L(t) on); the state is NOT set."""
    length, _ = old.length_out()
    two = len(elements) == 2
    lmin = min(length_a / elements[0], (length - length_a) / elements[1]) if two \
        else length / elements[0]
    courant = old.I[K.I_STEP] == K.STEP_COURANT or old.params.step in ("courant", "reanchored")
    # the step per shortest element of the run's first step (a fixed step stays fixed)
    dt = old.courant_dt * lmin / old.courant_length if courant else old.params.dt
    p = dataclasses.replace(old.params, elements=tuple(int(e) for e in elements),
                            length=length, length_a=float(length_a) if two else None,
                            alpha=float(alpha) if two else 0.0, dt=dt,
                            step="courant" if courant else old.params.step,
                            winch=old.winch_rows)
    new = Tether(p)
    new.t = old.t
    new._load_winch()                     # the window of the winch's rows now
    if new.has_winch:
        # the winch's rows carry L(t); P_L stays the run's first length (σ*'s L_B(0))
        new.P[K.P_L] = old.P[K.P_L]
    new.tr_t, new.tr_c = old.tr_t, old.tr_c
    new.lv_t, new.lv_z = old.lv_t, old.lv_z
    new.P[K.P_HW] = old.P[K.P_HW]
    new.P[K.P_WIND:K.NP_FLOAT] = old.P[K.P_WIND:K.NP_FLOAT]      # the wind and the current
    new.P[K.P_SLACK_SEEN] = old.P[K.P_SLACK_SEEN]
    new.courant_dt, new.courant_length = old.courant_dt, old.courant_length
    new.steps_taken = old.steps_taken
    if two:
        new.set_alpha(alpha, length_a=length_a)
    return new


def split(one, k):
    """The single body split at its node k: bodies A (elements 0..k-1) and B (k..N-1), α = 0,
    in the same state (nodes, element lengths and velocities unchanged: exact).  With the
    winch running the nodes of the two bodies slide along the material otherwise than the
    one body's did (A's top end and B's bottom end are its ends, each body's nodes in
    proportion): the same nodes, the same material velocities (remesh.map_state)."""
    if one.n_b != 0 or not 1 <= k <= one.n_elements - 1:
        raise ValueError(f"need one body and 1 <= k <= {one.n_elements - 1}, got {k}")
    l0 = one.length_out()[0] / one.n_elements
    new = rebuilt(one, (k, one.n_elements - k), length_a=k * l0, alpha=0.0)
    new.q[:] = one.q
    new.v[:] = one.v
    if one.length_out()[1] != 0.0:
        map_state(one, new, positions=False)
    return new


def merged(two):
    """The two bodies as one uniform body (N elements), in the mapped state."""
    new = rebuilt(two, (two.n_elements,))
    map_state(two, new)
    return new


def moved(two, elements_a, elements_b=None):
    """The two bodies with N_A = elements_a (and N_B = elements_b, default N − N_A), at the
    same junction and α, in the mapped state."""
    la, _, alpha = two.body_lengths()
    nb = two.n_elements - elements_a if elements_b is None else elements_b
    new = rebuilt(two, (elements_a, nb), length_a=la, alpha=alpha)
    new.P[K.P_LA0] = two.P[K.P_LA0]
    map_state(two, new)
    return new


def resized(one, elements):
    """The single body with N = elements, in the mapped state."""
    new = rebuilt(one, (int(elements),))
    map_state(one, new)
    return new


def counts_for_length(tether, element_length, element_range):
    """The element count(s) of the tether for its length out now: None while L/N lies within
    element_range × element_length, else N = round(L / element_length) (at least one a
    body) as (N,) or, with two bodies, (N_A, N_B) in proportion to their lengths."""
    length, _ = tether.length_out()
    n = tether.n_elements
    lo, hi = element_range
    if lo * element_length <= length / n <= hi * element_length:
        return None
    two = tether.n_b > 0
    n_new = max(int(round(length / element_length)), 2 if two else 1)
    if n_new == n:
        return None
    if not two:
        return (n_new,)
    la, _, _ = tether.body_lengths()
    na = int(min(max(round(n_new * la / length), 1), n_new - 1))
    return (na, n_new - na)


class AirWaterTether:
    """The tether of the air–water scene: one or two bodies as the water line asks, the
    junction on the water line while there are two; with a winch, the element count that
    follows the length out.  Its ``tether`` is the current form (it is replaced at every
    change); ``advance`` steps through sample times and makes the changes.  tracker: the
    water line's (model.tracking.WaterLineTracker), or None (no water topology: only the
    element count by length).

    events: (t, kind, (N_A, N_B) before, (N_A, N_B) after) of every change, kind 'birth',
    'absorption', 'move' or 'resize'."""

    def __init__(self, tether, tracker, birth=1.5, absorb=0.5, ratio=1.5,
                 control_period=0.005, element_range=ELEMENT_RANGE):
        if not birth >= absorb + 1.0 > 1.0:
            raise ValueError("need birth >= absorb + 1 and absorb > 0 (hysteresis)")
        lo, hi = (float(x) for x in element_range)
        if not 0.0 < lo < 1.0 < hi or hi < 2.0 * lo:
            raise ValueError(f"element_range: need 0 < lo < 1 < hi and hi >= 2 lo (room for "
                             f"one element more or less), got {element_range}")
        self.tether = tether
        self.tracker = tracker
        self.birth, self.absorb, self.ratio = float(birth), float(absorb), float(ratio)
        self.control_period = float(control_period)
        self.element_range = (lo, hi)
        #: the nominal element length l_0: the scene's L/N at the start
        self.element_length = tether.length_out()[0] / tether.n_elements
        if tracker is not None:
            # the tracker never drives a body below half the absorption length: absorbed first
            tracker.min_length = 0.5 * self.absorb * self.element_length
        self.events = []
        self._wet = False
        if tether.n_b == 0 and tracker is not None:
            sc = crossing_arclength(tether, tether.P[K.P_HW])
            self._wet = sc < 0.5 * tether.length_out()[0]

    @property
    def n_elements(self):
        return self.tether.n_elements

    @property
    def n_nodes(self):
        return self.tether.n_nodes

    def body_lengths(self):
        """(L_A, L_B, α): L_B = 0 for one body in air, L_A = 0 for one body in water."""
        la, lb, alpha = self.tether.body_lengths()
        if self.tether.n_b == 0:
            length = self.tether.length_out()[0]
            return (0.0, length, 0.0) if self._wet else (length, 0.0, 0.0)
        return la, lb, alpha

    @property
    def elements(self):
        """(N_A, N_B) now: (N, 0) for one body in air, (0, N) for one body in water."""
        t = self.tether
        if t.n_b == 0:
            return (0, t.n_elements) if self._wet else (t.n_elements, 0)
        return (t.n_a, t.n_b)

    # --- the changes --------------------------------------------------------------------
    def _change(self, kind, new):
        before = self.elements
        self.tether = new
        self.events.append((new.t, kind, before, self.elements))

    def update_topology(self):
        """Make the change the current state asks for (at most one); returns its kind or None."""
        t = self.tether
        if t.has_winch:                   # every control point: no copy of the rows
            counts = counts_for_length(t, self.element_length, self.element_range)
            if counts is not None:
                new = resized(t, counts[0]) if len(counts) == 1 else moved(t, *counts)
                self._change("resize", new)
                return "resize"
        if self.tracker is None:
            return None
        length = t.length_out()[0]
        l0 = self.element_length
        level = t.water_level_at(t.t)
        t.P[K.P_HW] = level
        if t.n_b == 0:
            sc = crossing_arclength(t, level)
            if min(sc, length - sc) >= self.birth * l0:
                k = int(np.clip(round(sc * t.n_elements / length), 1, t.n_elements - 1))
                self._change("birth", split(t, k))
                self.tracker.restart(t.t)         # α ramps from 0 at the slew rate
                return "birth"
            self._wet = sc < 0.5 * length
            return None
        la, lb, _ = t.body_lengths()
        if min(la, lb) < self.absorb * l0:
            self._wet = la < lb
            self._change("absorption", merged(t))
            return "absorption"
        na = balanced_elements(t, self.ratio, la, lb)
        if na is not None:
            self._change("move", moved(t, na))
            return "move"
        return None

    def control(self):
        """One control point: the water level now, the topology, then α (two bodies)."""
        self.update_topology()
        if self.tether.n_b and self.tracker is not None:
            t = self.tether
            self.tracker.update(t, t.P[K.P_HW], t.water_level_rate(t.t))

    # --- stepping -----------------------------------------------------------------------
    def _post(self, out):
        """Samples of the current form in the scene's convention (see body_lengths)."""
        la, lb, alpha = self.body_lengths()
        if self.tether.n_b == 0:
            out.boundary[:, 0] = la
            out.boundary[:, 1] = lb
        out.bodies[:] = self.elements
        return out

    def sample_now(self):
        return self._post(self.tether.sample_now())

    def _to_sample(self, ts):
        """The control points up to ts (no sample kept at them), then the sample at ts; None
        when the tether fails on the way."""
        while True:
            self.control()
            now = self.tether.t
            if ts - now <= self.control_period * (1.0 + 1e-9):
                out = self.tether.advance(np.array([ts]))
                return self._post(out) if self.tether.status == "ok" else None
            if not self.tether.step_to(now + self.control_period):
                return None

    def advance(self, sample_times):
        """Step through the given times (> now, increasing): at every sample and at least every
        control_period in between, the control (level, topology, α).  On divergence stops and
        returns the samples reached."""
        parts = []
        for ts in np.atleast_1d(np.asarray(sample_times, dtype=float)):
            out = self._to_sample(ts)
            if out is None:
                break
            parts.append(out)
        if not parts:
            return self._post(self.tether.empty_samples())
        return parts[0] if len(parts) == 1 else Samples.concat(parts)
