"""Live inputs -> model inputs, with the checks that keep bad data out.  No ROS here.

* :class:`TopFilter` turns a stream of drone poses into a smooth top motion: a third-order,
  critically damped follower (triple pole at -1/τ) of the latest pose extrapolated with the
  drone's velocity.  Its jerk is held constant over short pieces, so the motion handed to the
  model is a chain of cubics with continuous position, velocity and acceleration.
* :class:`PoseGate`, :class:`WaterGate` and :class:`VectorGate` (the water's current, the
  wind) accept or reject each message and say why; :class:`WinchCommandGate` does for the
  winch's speed commands, and says when their commander has fallen silent.
"""
import math

import numpy as np

from ..scenario import MAX_WINCH_SPEED

#: reasons an input is rejected (the keys of the counters in /diagnostics)
POSE_REASONS = ("wrong_frame", "non_finite", "absurd", "out_of_order", "from_future",
                "too_fast", "bad_orientation")
WATER_REASONS = ("non_finite", "absurd", "jump")   # a jump is slewed, not dropped
#: reasons a water current or a wind (geometry_msgs/Vector3Stamped) is rejected; no_water:
#: a current for a scene without water
CURRENT_REASONS = ("wrong_frame", "non_finite", "absurd", "no_water")
WIND_REASONS = ("wrong_frame", "non_finite", "absurd")
#: reasons a winch speed command (std_msgs/Float64, m/s) is rejected; no_winch: a scene whose
#: line cannot be paid out (Simulation.winch_refusal)
WINCH_REASONS = ("non_finite", "absurd", "no_winch")
#: coordinates beyond this (m) are absurd for a tethered drone
ABSURD = 1.0e5
#: a payout speed command beyond this (m/s, either way) is absurd for a drone's winch (the
#: scenario's limit of a winch's speed)
ABSURD_WINCH_SPEED = MAX_WINCH_SPEED


class TopFilter:
    """Smooth top motion following a target given by poses, in the model's coordinates
    (embedding.to_model of the poses; as many directions as the position given)."""

    def __init__(self, position, smoothing_time, hold_after):
        self.tau = float(smoothing_time)
        self.hold_after = float(hold_after)
        self.x = np.array(position, dtype=float)        # state: position, velocity, acceleration
        self.v = np.zeros_like(self.x)
        self.a = np.zeros_like(self.x)
        self.target = self.x.copy()                      # last accepted pose, its time, velocity
        self.target_t = None
        self.target_v = np.zeros_like(self.x)

    def lift(self):
        """From the planar model's coordinates (x, z) to the spatial one's (x, y, z): y = 0
        inserted between x and z in the whole state, which goes on as it was."""
        if self.x.shape[-1] != 2:
            return
        for name in ("x", "v", "a", "target", "target_v"):
            value = getattr(self, name)
            setattr(self, name, np.insert(value, value.shape[-1] - 1, 0.0, axis=-1))

    def set_target(self, position, t):
        """An accepted pose at time t (s): the target from now on; its velocity is estimated
        from the differences of the poses."""
        p = np.asarray(position, dtype=float)
        if self.target_t is not None and t - self.target_t > 1e-4:
            dt = t - self.target_t
            # a first-order low-pass (time constant τ) of the differences: a jittery stream
            # (unstamped poses taken at their arrival) would otherwise jerk the top
            self.target_v += (dt / (dt + self.tau)) * ((p - self.target) / dt - self.target_v)
        self.target = p.copy()
        self.target_t = float(t)

    def silent(self, t):
        """True when no pose came for longer than hold_after (s) before t."""
        return self.target_t is not None and t - self.target_t > self.hold_after

    def _aim(self, t):
        """Target position and velocity at t: the last pose carried on at its velocity, or held
        still once the input is silent."""
        if self.target_t is None or self.silent(t):
            return self.target, np.zeros_like(self.target)
        return self.target + self.target_v * (t - self.target_t), self.target_v

    def pieces(self, t0, t1):
        """Advance the filter from t0 to t1; return (breaks, coefficients (m-1, 4, d)) of the
        motion, ascending powers of τ = t − break.  The last piece runs on past t1 by one
        piece so that evaluations a rounding error beyond t1 stay on the curve."""
        w = 1.0 / self.tau
        n = max(1, int(math.ceil((t1 - t0) / (0.2 * self.tau))))   # ω h ≤ 0.2: a stable hold
        h = (t1 - t0) / n
        breaks = t0 + h * np.arange(n + 2)
        coef = np.zeros((n + 1, 4) + self.x.shape)
        for i in range(n + 1):
            pos, vel = self._aim(breaks[i])
            jerk = w ** 3 * (pos - self.x) + 3 * w ** 2 * (vel - self.v) - 3 * w * self.a
            coef[i, 0], coef[i, 1], coef[i, 2], coef[i, 3] = self.x, self.v, self.a / 2, jerk / 6
            if i == n:
                break                                    # the run-on piece: state stays at t1
            self.x = self.x + h * (self.v + h * (self.a / 2 + h * jerk / 6))
            self.v = self.v + h * (self.a + h * jerk / 2)
            self.a = self.a + h * jerk
        breaks[-1] = t1 + h
        return breaks, coef


def _finite(values):
    return all(math.isfinite(v) for v in values)


class PoseGate:
    """Accepts a pose (stamp, position, orientation, frame) or names what is wrong with it.
    A pose must be in `frame_id` (the node's frame) or say no frame at all (empty): the node
    does not transform, so a pose in any other frame is rejected, not read as if it were in
    frame_id."""

    def __init__(self, max_speed, max_future, frame_id="world"):
        self.max_speed = float(max_speed)
        self.max_future = float(max_future)
        self.frame_id = str(frame_id)
        self.last_t = None
        self.last_p = None

    def check(self, stamp, position, orientation, now, frame_id=""):
        """None if accepted (and remembered), else a reason from POSE_REASONS.  stamp is the
        header stamp in s (None: unstamped, taken as now); frame_id the header's."""
        if frame_id and frame_id != self.frame_id:
            return "wrong_frame"
        if not _finite(list(position) + list(orientation)) or (
                stamp is not None and not math.isfinite(stamp)):
            return "non_finite"
        if max(abs(v) for v in position) > ABSURD:
            return "absurd"
        t = now if stamp is None else stamp
        if stamp is not None and self.last_t is not None and t <= self.last_t:
            return "out_of_order"
        if t > now + self.max_future:
            return "from_future"
        p = np.asarray(position, dtype=float)
        if self.last_p is not None:
            dt = max(t - self.last_t, 1e-3)
            if np.linalg.norm(p - self.last_p) / dt > self.max_speed:
                return "too_fast"
        self.last_t, self.last_p = t, p
        return None


class WaterGate:
    """Checks water levels and moves the applied level toward the latest one at no more than
    max_rate (m/s): a jump is counted and spread out, never applied at once."""

    def __init__(self, level, max_rate):
        self.target = self.applied = float(level)
        self.max_rate = float(max_rate)
        self.t = None
        self.msg_t = 0.0                  # the configured level holds from t = 0

    def check(self, level, now):
        """None if taken as it is, "jump" if taken but faster than max_rate (it is slewed),
        else a reason from WATER_REASONS for a rejected level."""
        if not math.isfinite(level):
            return "non_finite"
        if abs(level) > ABSURD:
            return "absurd"
        self.level_at(now)
        change = abs(float(level) - self.target)
        fast = self.msg_t is not None and change > self.max_rate * max(now - self.msg_t, 1e-3)
        self.target, self.msg_t = float(level), now
        return "jump" if fast else None

    def predict(self, t):
        """The level level_at(t) will give, without moving there yet."""
        if self.t is None:
            return self.applied
        step = self.max_rate * max(t - self.t, 0.0)
        return self.applied + float(np.clip(self.target - self.applied, -step, step))

    def level_at(self, now):
        """The level to apply at `now` (s)."""
        self.applied, self.t = self.predict(now), now
        return self.applied


class VectorGate:
    """Checks a velocity of the environment (the water's current, the wind; world frame, m/s):
    rejected when it is in another frame than `frame_id` (an empty frame is taken as it, as a
    pose's), not finite, or faster than max_norm (m/s, the scenario's limit)."""

    def __init__(self, max_norm, frame_id="world"):
        self.max_norm = float(max_norm)
        self.frame_id = str(frame_id)

    def check(self, vector, frame_id=""):
        """None if accepted, else "wrong_frame", "non_finite" or "absurd"."""
        if frame_id and frame_id != self.frame_id:
            return "wrong_frame"
        if not _finite(vector):
            return "non_finite"
        if math.hypot(*vector) > self.max_norm:
            return "absurd"
        return None


class WinchCommandGate:
    """Checks payout speed commands (m/s, + pays out) and keeps the time of the last one
    taken (heard): a commander is silent when none came for longer than `timeout` (simulated
    s).  Rejected commands do not count as heard: a commander that sends only NaN is silent."""

    def __init__(self, timeout):
        self.timeout = float(timeout)
        self.last_t = None

    def check(self, speed):
        """None if the speed is fine, else "non_finite" or "absurd"."""
        if not math.isfinite(speed):
            return "non_finite"
        if abs(speed) > ABSURD_WINCH_SPEED:
            return "absurd"
        return None

    def heard(self, now):
        """A command was taken at `now` (s)."""
        self.last_t = float(now)

    def silent(self, t):
        """True when a command was accepted once and none since for longer than timeout."""
        return self.last_t is not None and t - self.last_t > self.timeout
