"""The winch at the drone: a drum whose payout speed follows a command within its limits.

Pure numpy, no ROS.  ``WinchDrive.plan`` turns a speed command into the drum's profile, the
rows [t, v, L] that ``TetherParams.winch`` takes: the payout speed v (m/s, > 0 pays line out)
piecewise linear in t, and L (m) the length out at each row, the exact integral of v
(L_{i+1} = L_i + (v_i + v_{i+1}) / 2 (t_{i+1} − t_i)); after the last row its speed holds.

The drum is a slew-rate limited follower of the command, clamped three ways:
- ``max_speed``: |v| ≤ max_speed (the command beyond it is cut to it);
- ``max_acceleration``: |dv/dt| ≤ max_acceleration (a step or a steep ramp of the command is
  followed at that rate);
- ``min_length`` / ``max_length``: the drum brakes at max_acceleration so that it stops exactly
  at the limit (it starts when v² = 2 a ΔL, ΔL the line left to the limit), holds there while
  the command pushes into the limit, and leaves as soon as the command turns back.
Every piece is linear in t, so the breakpoints come from linear and quadratic equations solved
in closed form (no time grid); rows on one straight line are merged.
"""
import math

import numpy as np

__all__ = ["KINDS", "MAX_ACCELERATION", "MAX_LENGTH_FACTOR", "MAX_SPEED", "MIN_LENGTH",
           "WinchDrive", "profile_at"]

#: m/s: the default payout speed limit.  A small drone's winch lowers a sampler at about
#: 0.5–1 m/s; 2 m/s leaves room above that and keeps the line entering at the drum slow
#: against the line's axial wave speed (about 850 m/s for fluorocarbon), so an element the
#: drum adds or removes grows or shrinks slowly against the step
MAX_SPEED = 2.0
#: m/s²: the default limit on the change of the payout speed.  It reaches MAX_SPEED in 2 s,
#: and a 0.5 kg sampler braked at it pulls 0.5 N more on the line and the drone, a tenth of
#: its weight: a step of the command does not jerk the line slack or snap it taut
MAX_ACCELERATION = 1.0
#: m: the default shortest line out (or the length out at t = 0 if that is shorter): the
#: payload reeled in stops this far below the drum, clear of the drone's rotors, and the line
#: keeps a few elements
MIN_LENGTH = 0.5
#: the default longest line out is this × the length out at t = 0: a drum holds a finite
#: line, and a command left paying out must stop somewhere rather than run on for ever
MAX_LENGTH_FACTOR = 3.0

#: the clamps, as named in the events
KINDS = ("max_speed", "max_acceleration", "min_length", "max_length")

# the drum's modes between breakpoints
_TRACK, _RAMP, _BRAKE, _HOLD = "track", "ramp", "brake", "hold"
#: relative tolerances of the breakpoints: round-off, not physics
_REL = 1e-12
_FEASIBLE = 1e-9            # a starting state this far outside the limits is round-off
_MAX_PIECES = 100000        # a plan with more is a bug, not a drum


def profile_at(rows, t):
    """(L, v, a) of a drum profile (rows [t, v, L]) at time t (a number or an array): v
    linear between rows, L its integral, a = dv/dt (at a row, that of the piece after it).
    After the last row and before the first the row's speed holds (a = 0)."""
    rows = np.asarray(rows, dtype=float)
    if rows.ndim != 2 or rows.shape[1] != 3 or len(rows) == 0:
        raise ValueError(f"rows: must be an array (m, 3) of [t, v, L] (got shape {rows.shape})")
    times, speed, length = rows[:, 0], rows[:, 1], rows[:, 2]
    slope = np.zeros(len(rows))
    if len(rows) > 1:
        slope[:-1] = np.diff(speed) / np.diff(times)
    t_arr = np.asarray(t, dtype=float)
    i = np.searchsorted(times, t_arr, side="right") - 1
    before = i < 0
    i = np.clip(i, 0, len(rows) - 1)
    tau = t_arr - times[i]
    a = np.where(before, 0.0, slope[i])
    v = speed[i] + a * tau
    L = length[i] + speed[i] * tau + 0.5 * a * tau * tau
    if np.ndim(t) == 0:
        return float(L), float(v), float(a)
    return L, v, a


class _Target:
    """One piece of the speed the drum follows: u(t) = u0 + mu (t − t0) on [t0, t1), the
    command c(t) = c0 + mc (t − t0) cut to ±max_speed (clamp: +1, −1 where it is cut, else 0)."""
    __slots__ = ("t0", "t1", "u0", "mu", "c0", "mc", "clamp")

    def __init__(self, t0, t1, u0, mu, c0, mc, clamp):
        self.t0, self.t1, self.u0, self.mu = t0, t1, u0, mu
        self.c0, self.mc, self.clamp = c0, mc, clamp

    def u(self, t):
        return self.u0 + self.mu * (t - self.t0)

    def c(self, t):
        return self.c0 + self.mc * (t - self.t0)


def _command_pieces(command, t0):
    """The command from t0 as linear pieces [(t_start, c_start, slope)], the last held for
    ever (slope 0): a number is constant from t0; a table [[t, v], ...] is linear between its
    rows and held beyond its ends."""
    if np.ndim(command) == 0:
        c = float(command)
        if not math.isfinite(c):
            raise ValueError(f"command: must be a finite speed (got {command!r})")
        return [(t0, c, 0.0)]
    table = np.asarray(command, dtype=float)
    if table.ndim != 2 or table.shape[1] != 2 or len(table) == 0:
        raise ValueError(f"command: must be a number or a table [[t, v], ...] (got shape "
                         f"{table.shape})")
    if not np.all(np.isfinite(table)):
        raise ValueError("command: every entry of the table must be finite")
    times, speeds = table[:, 0], table[:, 1]
    if np.any(np.diff(times) <= 0.0):
        raise ValueError("command: the table's times must be strictly increasing")
    slopes = np.zeros(len(table))
    slopes[:-1] = np.diff(speeds) / np.diff(times)
    pieces = []
    j = int(np.searchsorted(times, t0, side="right")) - 1      # the row at or before t0
    if j < 0:
        pieces.append((t0, float(speeds[0]), 0.0))
    else:
        pieces.append((t0, float(speeds[j] + slopes[j] * (t0 - times[j])), float(slopes[j])))
    for k in range(j + 1, len(table)):
        if times[k] > t0:
            pieces.append((float(times[k]), float(speeds[k]), float(slopes[k])))
    return pieces


def _targets(pieces, vmax):
    """The command's pieces cut to ±vmax, split where the command crosses ±vmax."""
    out = []
    for n, (ta, ca, m) in enumerate(pieces):
        tb = pieces[n + 1][0] if n + 1 < len(pieces) else math.inf
        cuts = [ta]
        if m != 0.0:
            for level in (vmax, -vmax):
                tx = ta + (level - ca) / m
                if ta < tx < tb:
                    cuts.append(tx)
        cuts = sorted(cuts) + [tb]
        for s, e in zip(cuts[:-1], cuts[1:]):
            c_s = ca + m * (s - ta)
            # which side of the cut the piece is on, from its middle (the last one is level)
            mid = c_s + m * (0.5 * (e - s)) if math.isfinite(e) else c_s
            if mid > vmax:
                out.append(_Target(s, e, vmax, 0.0, c_s, m, +1))
            elif mid < -vmax:
                out.append(_Target(s, e, -vmax, 0.0, c_s, m, -1))
            else:
                out.append(_Target(s, e, min(max(c_s, -vmax), vmax), m, c_s, m, 0))
    return out


def _brake_onset(v0, s, gap, a):
    """The first τ > 0 at which a speed v0 + s τ toward a limit `gap` ahead (speed > 0 toward
    it) meets the braking curve v² = 2 a gap(τ), gap(τ) = gap − v0 τ − s τ²/2; inf if never.
    v² − 2 a gap(τ) = (s + a)(s τ² + 2 v0 τ) + v0² − 2 a gap: it rises where the speed is
    toward the limit, unless the drum already slows at a (s = −a)."""
    k = s + a
    if k <= 0.0:
        return math.inf
    c = (v0 * v0 - 2.0 * a * gap) / k
    if s == 0.0:
        roots = [-c / (2.0 * v0)] if v0 > 0.0 else []
    else:
        disc = v0 * v0 - s * c
        if disc < 0.0:
            return math.inf
        q = -(v0 + math.copysign(math.sqrt(disc), v0))
        roots = [q / s, c / q] if q != 0.0 else []
    valid = [tau for tau in roots if tau > 0.0 and v0 + s * tau > 0.0]
    return min(valid) if valid else math.inf


class WinchDrive:
    """A drum whose speed follows a command within limits.

    length: the length out at t = 0 (m); min_length, max_length: the shortest and longest
    line out (m; defaults MIN_LENGTH, or `length` if shorter, and MAX_LENGTH_FACTOR × length);
    max_speed (m/s) and max_acceleration (m/s²) limit the payout speed and its change."""

    def __init__(self, length, min_length=None, max_length=None, max_speed=MAX_SPEED,
                 max_acceleration=MAX_ACCELERATION):
        length = float(length)
        if not (math.isfinite(length) and length > 0.0):
            raise ValueError(f"length: must be a finite length > 0 m (got {length!r})")
        self.length = length
        self.min_length = min(MIN_LENGTH, length) if min_length is None else float(min_length)
        self.max_length = (MAX_LENGTH_FACTOR * length if max_length is None
                           else float(max_length))
        self.max_speed = float(max_speed)
        self.max_acceleration = float(max_acceleration)
        if not (math.isfinite(self.min_length) and 0.0 < self.min_length <= length):
            raise ValueError(f"min_length: must be in (0, length = {length:g}] m (got "
                             f"{self.min_length!r})")
        if not (math.isfinite(self.max_length) and self.max_length >= length):
            raise ValueError(f"max_length: must be >= length = {length:g} m (got "
                             f"{self.max_length!r})")
        for name in ("max_speed", "max_acceleration"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name}: must be a finite number > 0 (got {value!r})")

    def __repr__(self):
        return (f"WinchDrive(length={self.length!r}, min_length={self.min_length!r}, "
                f"max_length={self.max_length!r}, max_speed={self.max_speed!r}, "
                f"max_acceleration={self.max_acceleration!r})")

    state_at = staticmethod(profile_at)

    # ------------------------------------------------------------------------- the plan

    def plan(self, t0, length0, speed0, command, t_end=None):
        """rows (m, 3) [t, v, L] from t0 (the drum at length0, speed0) following `command`
        (a number: constant from t0; or a table [[t, v], ...] linear between rows, held
        beyond its ends), with |v| <= max_speed, |dv/dt| <= max_acceleration, and
        min_length <= L <= max_length (the drum decelerates at max_acceleration so that it
        stops exactly at a length limit, and stays there until the command turns back);
        the last row's speed holds after it.  Returns (rows, events), events a list of
        (t, kind, text) when a clamp begins to act.

        Without t_end the rows run until the drum is at rest for good (the command held at
        0, or pushing into a limit it holds at), so they hold for every later t; with it
        they stop at t_end (or earlier, at rest for good)."""
        t, L, v = float(t0), float(length0), float(speed0)
        if t_end is not None and not float(t_end) >= t:
            raise ValueError(f"t_end: must be >= t0 = {t:g} s (got {t_end!r})")
        t_stop = math.inf if t_end is None else float(t_end)
        L, v = self._feasible(L, v)
        targets = _targets(_command_pieces(command, t), self.max_speed)
        a, vmax = self.max_acceleration, self.max_speed
        lo, hi = self.min_length, self.max_length
        vtol = _REL * vmax
        ltol = _REL * hi
        gtol = _REL * (vmax * vmax + 2.0 * a * hi)

        rows = [(t, v, L)]
        events = []
        acting = None
        j = 0
        for _ in range(_MAX_PIECES):
            if t >= t_stop and len(rows) > 1:
                break
            while targets[j].t1 <= t:
                j += 1
            seg = targets[j]
            u, mu = seg.u(t), seg.mu
            mode, slope, kind, limit = self._mode(L, v, u, mu, vtol, ltol, gtol)
            if mode == _TRACK:
                v = u                       # on the command: its own numbers, not round-off
                if seg.clamp:
                    kind = "max_speed"
            elif mode == _HOLD:
                v, L = 0.0, limit
            if rows[-1][0] == t:
                rows[-1] = (t, v, L)
            if kind is not None and kind != acting:
                events.append((t, kind, self._text(kind, mode, t, L, v, u, slope, seg)))
            acting = kind
            if t >= t_stop:
                break
            if not math.isfinite(seg.t1) and (
                    mode == _HOLD or (mode == _TRACK and mu == 0.0 and abs(u) <= vtol)):
                break                       # at rest for good
            # the next breakpoint: the end of this piece of the command, or an event before
            end = min(seg.t1, t_stop)
            dt, snap = end - t, "end"
            if mode == _BRAKE:
                stop = abs(v) / a
                if stop < dt:
                    dt, snap = stop, "stop"
            elif mode == _HOLD:
                leaving = mu < 0.0 if limit == hi else mu > 0.0
                if leaving and -u / mu < dt:
                    dt, snap = -u / mu, "leave"
            else:
                if mode == _RAMP and abs(u - v) > vtol:
                    meet = (u - v) / (slope - mu) if slope != mu else math.inf
                    if 0.0 < meet < dt:
                        dt, snap = meet, "meet"
                onset = min(_brake_onset(v, slope, hi - L, a),
                            _brake_onset(-v, -slope, L - lo, a))
                if onset < dt:
                    dt, snap = onset, "brake"
            if not dt < math.inf:
                raise RuntimeError("WinchDrive.plan: the drum would run for ever (a bug)")
            t_next = end if snap == "end" else t + dt
            if mode == _HOLD:
                v_next, L_next = 0.0, limit
            else:
                v_next = v + slope * dt
                L_next = L + 0.5 * (v + v_next) * dt
                if snap == "stop":
                    v_next, L_next = 0.0, limit
                elif snap == "meet" or mode == _TRACK:
                    v_next = seg.u(t_next)
                L_next = min(max(L_next, lo), hi)
            if t_next > t:
                rows.append((t_next, v_next, L_next))
            t, v, L = t_next, v_next, L_next
        else:
            raise RuntimeError("WinchDrive.plan: too many pieces (a bug)")
        return _merged(rows), events

    def _feasible(self, L, v):
        """The starting state, within the limits up to round-off; ValueError beyond that."""
        lo, hi, vmax, a = self.min_length, self.max_length, self.max_speed, self.max_acceleration
        if not (math.isfinite(L) and math.isfinite(v)):
            raise ValueError(f"length0, speed0: must be finite (got {L!r}, {v!r})")
        if not lo - _FEASIBLE * hi <= L <= hi + _FEASIBLE * hi:
            raise ValueError(f"length0: must be in [min_length, max_length] = [{lo:g}, {hi:g}] "
                             f"m (got {L!r})")
        if abs(v) > vmax * (1.0 + _FEASIBLE):
            raise ValueError(f"speed0: must be within ±max_speed = {vmax:g} m/s (got {v!r})")
        L = min(max(L, lo), hi)
        v = min(max(v, -vmax), vmax)
        gap = (hi - L) if v > 0.0 else (L - lo)
        if v * v > 2.0 * a * gap + _FEASIBLE * (vmax * vmax + 2.0 * a * hi):
            raise ValueError(f"speed0: {v:g} m/s at {L:g} m cannot stop at the length limit "
                             f"{hi if v > 0.0 else lo:g} m braking at max_acceleration {a:g} "
                             "m/s²")
        return L, v

    def _mode(self, L, v, u, mu, vtol, ltol, gtol):
        """How the drum moves from a state: (mode, dv/dt, the clamp acting or None, the
        length limit for a hold)."""
        a, lo, hi = self.max_acceleration, self.min_length, self.max_length
        if abs(v) <= vtol:
            if L >= hi - ltol and (u > vtol or (abs(u) <= vtol and mu > 0.0)):
                return _HOLD, 0.0, "max_length", hi
            if L <= lo + ltol and (u < -vtol or (abs(u) <= vtol and mu < 0.0)):
                return _HOLD, 0.0, "min_length", lo
        if v > vtol and v * v - 2.0 * a * (hi - L) >= -gtol:
            return _BRAKE, -a, "max_length", hi
        if v < -vtol and v * v - 2.0 * a * (L - lo) >= -gtol:
            return _BRAKE, a, "min_length", lo
        if abs(v - u) <= vtol:
            if abs(mu) <= a * (1.0 + _REL):
                return _TRACK, mu, None, None
            return _RAMP, math.copysign(a, mu), "max_acceleration", None
        return _RAMP, math.copysign(a, u - v), "max_acceleration", None

    def _text(self, kind, mode, t, L, v, u, slope, seg):
        a = self.max_acceleration
        c = seg.c(t)
        if kind == "max_speed":
            # the command's farthest beyond the limit in this piece (it is linear: an end)
            far = seg.c(seg.t1) if math.isfinite(seg.t1) else c
            far = far if abs(far) >= abs(c) else c
            return (f"the command goes beyond max_speed {self.max_speed:g} m/s (to {far:.4g} "
                    f"m/s): the drum runs at {u:.4g} m/s")
        if kind == "max_acceleration":
            if abs(v - u) <= _REL * self.max_speed:
                return (f"the command ramps at {seg.mc:.4g} m/s², beyond max_acceleration "
                        f"{a:g} m/s²: the drum follows at {slope:+g} m/s² from {v:.4g} m/s")
            return (f"the command {c:.4g} m/s differs from the drum's {v:.4g} m/s: it changes "
                    f"at max_acceleration, {slope:+g} m/s²")
        limit = self.max_length if kind == "max_length" else self.min_length
        if mode == _HOLD:
            return (f"at {kind} {limit:g} m the command {c:.4g} m/s pushes into the limit: the "
                    "drum holds at 0 m/s until it turns back")
        stop = t + abs(v) / a
        return (f"braking at {a:g} m/s² from {v:.4g} m/s at L = {L:.6g} m to stop at {kind} "
                f"{limit:g} m at t = {stop:.6g} s")


def _merged(rows):
    """The rows without those inside a straight piece of v (L is the integral of a linear v,
    so nothing is lost), and without a last row that only repeats a held speed."""
    kept = [rows[0]]
    for row in rows[1:]:
        if len(kept) >= 2:
            (t0, v0, _), (t1, v1, _) = kept[-2], kept[-1]
            t2, v2 = row[0], row[1]
            left = (v1 - v0) / (t1 - t0)
            right = (v2 - v1) / (t2 - t1)
            scale = max(abs(left), abs(right), 1.0)
            if abs(left - right) <= _REL * scale:
                kept[-1] = row
                continue
        kept.append(row)
    if len(kept) >= 2 and kept[-1][1] == kept[-2][1]:
        kept.pop()          # the speed before it holds on after the row before
    return np.array(kept, dtype=float)
