"""What the live node does, without ROS: inputs in, samples out, counters for /diagnostics.

``SimCore`` owns the Simulation, the top filter and the input gates.  The node hands it decoded
inputs and the time to step to; it calls ``emit(topic, type, cdr_bytes, t)`` for every output
message of every sample (the node publishes and records them).  Between samples it takes the
live parameters (``set_publish_rate``, ``set_input_limits``, ``set_media``).

The winch's speed command (m/s, + pays out) is checked like the other inputs and handed to the
drive (``Simulation.set_winch_command``) at once; a commander silent for
``winch.command_timeout`` s has its command set to 0, so that the drum stops within its limits.
The drive's clamps go out on /winch/events, each once, before the first sample at or after
its time.

Inputs come in world coordinates (x, y, z); the model takes them in its own (embedding): the
planar model's (x, z) or the spatial one's (x, y, z).  With ``method.dimension: auto`` a planar
start goes on in the spatial model from the first input that leaves the x–z plane (``lift``);
with ``2`` the y of such an input is dropped and counted; with ``3`` the model is spatial from
the start.  The outputs are world arrays in both (outputs.sample_messages).
"""
import dataclasses
import math

import numpy as np

from ..embedding import OUT_OF_PLANE, model_point, to_model, vertical
from ..model import _kernels as K
from ..model.tether import _mass_structures
from ..model.winch import KINDS as WINCH_CLAMPS
from ..outputs import TOP_POSE, WinchEvents, sample_messages
from ..scenario import MAX_CURRENT, MAX_WIND
from ..simulation import Simulation
from .inputs import (ABSURD_WINCH_SPEED, CURRENT_REASONS, POSE_REASONS, WATER_REASONS,
                     WINCH_REASONS, WIND_REASONS, PoseGate, TopFilter, VectorGate, WaterGate,
                     WinchCommandGate)
from .messages import clock_cdr

CLOCK = ("/clock", "rosgraph_msgs/msg/Clock")

#: an input leaves the x–z plane when its y (the top's, m; a current's or the wind's v, m/s)
#: is further than this from 0, the planar start's: a flight stack's round-off stays in it
PLANE_TOL = 1e-9
#: the inputs whose y can leave the plane, and the words the log says their y in
_OFF_PLANE_WHAT = {"pose": ("the top's y", "m"), "water_current": ("v", "m/s"),
                   "wind": ("v", "m/s")}

#: the media parameters the model takes mid-run: node parameter -> TetherParams field
#: (air.drag_normal acts while air.density > 0)
MEDIA = {
    "water.density": "water_density",
    "water.drag_normal": "water_drag_normal",
    "water.drag_tangential": "water_drag_tangential",
    "water.added_mass": "added_mass",
    "air.density": "air_density",
    "air.drag_normal": "air_drag_normal",
}


def quaternion_rotate(q, v):
    """v (3,) rotated by the unit quaternion q = (x, y, z, w): v + 2w (u × v) + 2u × (u × v)."""
    u, w = np.asarray(q[:3], dtype=float), float(q[3])
    v = np.asarray(v, dtype=float)
    c = np.cross(u, v)
    return v + 2.0 * w * c + 2.0 * np.cross(u, c)


def _vector_text(v):
    """'none', or 'u v w' of a world vector, as /diagnostics shows it."""
    return "none" if v is None else " ".join(f"{c:.6g}" for c in v)


class SimCore:
    def __init__(self, config, emit, log=None):
        self.config = config
        self.emit = emit
        self.log = log or (lambda level, text: None)
        # "auto", 2 or 3; with auto the scene picks the start (scene.model_dimension): planar
        # when top.fixed has y = 0
        self.mode = config["method.dimension"]
        self.sim = Simulation(config.scenario)
        top = config["top.fixed"]
        self.filter = TopFilter(to_model(top, self.sim.dimension), config["input.smoothing_time"],
                                config["input.timeout"])
        self.pose_gate = PoseGate(config["input.max_speed"], config["input.max_future"],
                                  config["frame_id"])
        # the first pose must not jump away from the configured top faster than max_speed
        self.pose_gate.last_t, self.pose_gate.last_p = 0.0, np.array(top, dtype=float)
        self.water_gate = WaterGate(config["water.level"], config["water.max_rate"])
        self.current_gate = VectorGate(MAX_CURRENT, config["frame_id"])
        self.wind_gate = VectorGate(MAX_WIND, config["frame_id"])
        self.current = self.wind = None              # the world vectors applied (None: still)
        self.winch_gate = WinchCommandGate(config["winch.command_timeout"])
        #: the payout speed command in effect (m/s); None: none came yet (the drum at rest)
        self.winch_command = None
        self._winch_silent = False
        self._winch_events = WinchEvents(self.sim.winch_events)
        #: the drive's clamps that went out on /winch/events, by kind
        self.clamps = {}
        self.lifted_at = None                        # when a planar start went spatial
        self.attach_offset = np.array(config["attach_offset"], dtype=float)
        self.period = 1.0 / config["publish_rate"]
        self.frame_id = config["frame_id"]
        self.k = 0                                   # samples stepped
        # sample k is at t_base + (k - k_base) * period: a new publish_rate starts a new base
        self._t_base, self._k_base = 0.0, 0
        self.counts = {f"pose.{r}": 0 for r in POSE_REASONS}
        self.counts.update({f"water_level.{r}": 0 for r in WATER_REASONS})
        self.counts.update({f"water_current.{r}": 0 for r in CURRENT_REASONS})
        self.counts.update({f"wind.{r}": 0 for r in WIND_REASONS})
        self.counts.update({f"winch_command.{r}": 0 for r in WINCH_REASONS})
        self.counts.update({"winch_command.silent": 0, "winch_command.accepted": 0})
        self.counts.update({"pose.silent": 0, "pose.accepted": 0, "water_level.accepted": 0,
                            "water_current.accepted": 0, "wind.accepted": 0})
        # taken, but with their y dropped (method.dimension: 2): not rejections
        self.counts.update({f"{kind}.y_dropped": 0 for kind in _OFF_PLANE_WHAT})
        self._silent = False
        self.last = None                             # the latest Samples (one row)
        self.stopped = None                          # why the model stopped, if it did
        self._emit_sample(self.sim.sample_now())

    # --- inputs -------------------------------------------------------------------------
    def reject(self, kind, reason, detail=""):
        """Count (and the first time log, with `detail`) a rejected input of a kind."""
        key = f"{kind}.{reason}"
        self.counts[key] += 1
        if self.counts[key] == 1:           # once per kind; /diagnostics counts the rest
            self.log("warn", f"{kind}: {reason.replace('_', ' ')} input rejected"
                             f"{' (' + detail + ')' if detail else ''} "
                             "(further ones are counted in /diagnostics, not logged)")

    def attach_world(self, position, orientation):
        """The tether's top in the world (x, y, z) for a drone pose: attach_offset (in the
        drone's body frame) rotated by the orientation (x, y, z, w; normalised) and added to
        the position.  None for an orientation of norm 0 while the offset is not zero."""
        p = np.asarray(position, dtype=float)
        if not self.attach_offset.any():
            return p
        q = np.asarray(orientation, dtype=float)
        norm = float(np.linalg.norm(q))
        if not norm > 1e-9:
            return None
        return p + quaternion_rotate(q / norm, self.attach_offset)

    def attach_point(self, position, orientation):
        """attach_world as the model's point now (embedding.model_point; the planar model
        drops the y), without lifting it; None as attach_world."""
        world = self.attach_world(position, orientation)
        return None if world is None else model_point(world, self.sim.dimension)

    # --- the model's dimension ------------------------------------------------------------
    def lift(self, why=""):
        """Go on in the spatial model from the planar one's state now (Simulation.lift, no
        jump), the top filter's state with it (y = 0 between x and z), the current and the
        wind applied again from the node's world vectors; logged once with the time."""
        if self.sim.dimension == 3:
            return
        t = self.sim.t
        self.sim.lift()
        self.filter.lift()
        # (Tether.lifted carries the wind and the current over; they are set again from the
        # world vectors the node holds, the one record of what came in)
        self._apply_environment()
        self.lifted_at = t
        self.log("info", f"{why + ' leaves the x-z plane' if why else 'lifted'} at t = {t:.6g} "
                         "s: the simulation goes on in the spatial model (3D) from its state now")

    def _in_model(self, kind, world):
        """The model's coordinates of an input's world vector (3,): off the x–z plane (|y| >
        PLANE_TOL) while the model is planar, method.dimension auto lifts the simulation to
        the spatial model first, 2 drops the y (counted as <kind>.y_dropped, logged once)."""
        y = float(world[OUT_OF_PLANE])
        if self.sim.dimension == 2 and abs(y) > PLANE_TOL:
            what, unit = _OFF_PLANE_WHAT[kind]
            if self.mode == 2:
                key = f"{kind}.y_dropped"
                self.counts[key] += 1
                if self.counts[key] == 1:
                    self.log("warn", f"{kind}: {what} = {y:.6g} {unit} dropped: the model is "
                                     "planar (method.dimension: 2); the rest is taken (further "
                                     "ones are counted in /diagnostics, not logged)")
            else:
                self.lift(f"{kind}: {what} = {y:.6g} {unit}")
        return to_model(world, self.sim.dimension)

    def _apply_environment(self):
        """The water's current and the wind as last accepted, in the model's coordinates."""
        dim = self.sim.dimension
        if self.sim.water_level is not None:
            self.sim.set_current(None if self.current is None else to_model(self.current, dim))
        self.sim.set_wind(None if self.wind is None else to_model(self.wind, dim))

    def on_pose(self, stamp, position, orientation, frame_id=""):
        """A received pose; stamp in s or None (a zero stamp), frame_id its header's.
        Returns the rejection reason or None."""
        if (self.attach_offset.any() and all(math.isfinite(v) for v in orientation)
                and not np.linalg.norm(orientation) > 1e-9):
            reason = "bad_orientation"           # no rotation to take the offset with
        else:
            reason = self.pose_gate.check(stamp, position, orientation, self.sim.t, frame_id)
        if reason is not None:
            detail = (self._frame_detail(frame_id) if reason == "wrong_frame" else
                      f"orientation of norm 0 with attach_offset {list(self.attach_offset)}"
                      if reason == "bad_orientation" else "")
            self.reject("pose", reason, detail)
            return reason
        top = self._in_model("pose", self.attach_world(position, orientation))
        t = self.sim.t if stamp is None else stamp
        self.filter.set_target(top, t)
        self.counts["pose.accepted"] += 1
        if self._silent:
            self._silent = False
            self.log("info", "pose: input is back")
        return None

    def on_water_level(self, level):
        reason = self.water_gate.check(level, self.sim.t)
        if reason in ("non_finite", "absurd"):
            self.reject("water_level", reason)
            return reason
        if reason == "jump":                # taken, but moved there at water.max_rate
            self.reject("water_level", reason)
        self.counts["water_level.accepted"] += 1
        return reason

    def _frame_detail(self, frame_id):
        return f"frame '{frame_id}', not frame_id '{self.frame_id}' or empty"

    def on_current(self, vector, frame_id=""):
        """The water's velocity (u, v, w) in the world (m/s) from the next step on, from
        /water/current; frame_id its header's.  Returns the rejection reason or None."""
        reason = self.current_gate.check(vector, frame_id)
        if reason is None and self.sim.water_level is None:
            reason = "no_water"
        if reason is not None:
            detail = {"wrong_frame": self._frame_detail(frame_id),
                      "absurd": f"faster than {MAX_CURRENT:g} m/s",
                      "no_water": "this scene has no water"}.get(reason, "")
            self.reject("water_current", reason, detail)
            return reason
        world = np.array(vector, dtype=float)
        self._in_model("water_current", world)
        self.current = world
        self._apply_environment()
        self.counts["water_current.accepted"] += 1
        return None

    def on_wind(self, vector, frame_id=""):
        """The air's velocity (u, v, w) in the world (m/s) from the next step on, from /wind
        (it acts while air.density > 0).  Returns the rejection reason or None."""
        reason = self.wind_gate.check(vector, frame_id)
        if reason is not None:
            detail = {"wrong_frame": self._frame_detail(frame_id),
                      "absurd": f"faster than {MAX_WIND:g} m/s"}.get(reason, "")
            self.reject("wind", reason, detail)
            return reason
        world = np.array(vector, dtype=float)
        self._in_model("wind", world)
        self.wind = world
        self._apply_environment()
        self.counts["wind.accepted"] += 1
        return None

    def on_winch_command(self, speed):
        """A payout speed command (m/s, + pays out) from winch/speed_cmd, for the drum from
        now on (the drive ramps to it within its limits).  Returns the rejection reason or
        None."""
        reason = self.winch_gate.check(speed)
        if reason is None and self.sim.winch_refusal is not None:
            reason = "no_winch"
        if reason is not None:
            detail = {"absurd": f"|{speed:g}| m/s is beyond {ABSURD_WINCH_SPEED:g} m/s",
                      "no_winch": f"this line cannot be paid out: {self.sim.winch_refusal}"
                      }.get(reason, "")
            self.reject("winch_command", reason, detail)
            return reason
        self.winch_gate.heard(self.sim.t)
        self._command_winch(float(speed))
        self.counts["winch_command.accepted"] += 1
        if self._winch_silent:
            self._winch_silent = False
            self.log("info", "winch_command: input is back")
        return None

    def _command_winch(self, speed):
        """The drive follows `speed` from now on; the same command again changes nothing (the
        drive already follows it), so a commander that repeats itself costs no new plan."""
        if speed != self.winch_command:
            self._winch_events.replan(self.sim.set_winch_command(speed), self.sim.t)
            self.winch_command = speed

    # --- live parameters (taken between samples) -----------------------------------------
    def set_publish_rate(self, rate):
        """Samples every 1/rate s from the last sample on."""
        self._t_base = float(self.last.t[0])
        self._k_base = self.k
        self.period = 1.0 / float(rate)

    def set_input_limits(self, max_speed, max_future, timeout, smoothing_time, water_max_rate):
        """The gates' and the top filter's settings from now on (the filter's state stays: the
        top motion stays smooth)."""
        self.pose_gate.max_speed = float(max_speed)
        self.pose_gate.max_future = float(max_future)
        self.filter.hold_after = float(timeout)
        self.filter.tau = float(smoothing_time)
        self.water_gate.max_rate = float(water_max_rate)

    def set_winch_timeout(self, timeout):
        """winch.command_timeout from now on (s): the silence is measured from the last
        command accepted."""
        self.winch_gate.timeout = float(timeout)

    def set_media(self, values):
        """The water and air properties of MEDIA (node parameter -> value) from the next step on,
        in the tether now and in the parameters every later tether is built from (a change of
        topology builds a new one).  The added mass per length C_a rho_w A is in the mass
        factors of two bodies: they are rebuilt, as a new tether with these values would have
        them, and the explicit step is checked against the new stability limit at once."""
        tether = self.sim.tether
        tether.params = dataclasses.replace(
            tether.params, **{field: float(values[name]) for name, field in MEDIA.items()})
        p, P = tether.params, tether.P
        water = tether.I[K.I_WATER] != K.WATER_NONE
        P[K.P_RHOW] = p.water_density if water else 0.0
        P[K.P_WCDN], P[K.P_WCDT] = p.water_drag_normal, p.water_drag_tangential
        P[K.P_AIR_RHO] = p.air_density
        P[K.P_ACDN] = p.air_drag_normal
        rhoa_b = p.mass_per_length + (p.added_mass * p.water_density * p.area if water else 0.0)
        if rhoa_b != P[K.P_RHOA_B]:
            P[K.P_RHOA_B] = rhoa_b
            tether.mass = _mass_structures(tether)
            tether._next_check = tether.t        # the explicit step against the new limit
            tether._ga_t = None                  # generalized-alpha: q'' afresh from the new mass

    # --- stepping -----------------------------------------------------------------------
    def next_time(self):
        return self._t_base + (self.k + 1 - self._k_base) * self.period

    def step_sample(self):
        """Step to the next sample time and emit its messages.  False if the model stopped."""
        if self.stopped:
            return False
        t0, t1 = self.sim.t, self.next_time()
        if self.filter.silent(t0) and not self._silent:
            self._silent = True
            self.counts["pose.silent"] += 1
            self.log("warn", f"pose: nothing for {self.config['input.timeout']:g} s; holding "
                             "the last pose")
        if self.winch_gate.silent(t0) and not self._winch_silent:
            self._winch_silent = True
            self.counts["winch_command.silent"] += 1
            self._command_winch(0.0)
            self.log("warn", f"winch_command: nothing for {self.winch_gate.timeout:g} s; "
                             "holding the drum (command 0 m/s: it stops within its limits)")
        if self.sim.water_level is not None:      # the level over this sample, as a ramp
            w0 = self.water_gate.level_at(t0)
            w1 = self.water_gate.predict(t1)
            self.sim.set_water_level(w0 if w1 == w0 else [[t0, w0], [t1, w1]])
        breaks, coef = self.filter.pieces(t0, t1)
        self.sim.set_top_pieces(breaks, coef)
        samples = self.sim.advance(np.array([t1]))
        if self.sim.status != "ok" or len(samples) == 0:
            self.stopped = (f"{self.sim.status}: {self.sim.tether.failure}"
                            if self.sim.tether.failure else
                            f"{self.sim.status} at t = {self.sim.t:.6g} s")
            self.log("error", f"the model stopped: {self.stopped}; inputs are ignored from now on")
            return False
        self.k += 1
        self._emit_sample(samples)
        return True

    def run_until(self, t, deadline=None, clock=None):
        """Step every sample up to time t (s); stop early at wall time `deadline` of `clock`.
        Returns the number of samples stepped."""
        n = 0
        while self.next_time() <= t + 1e-9 * max(1.0, abs(t)):
            if not self.step_sample():
                break
            n += 1
            if deadline is not None and clock() >= deadline:
                break
        return n

    def _emit_sample(self, samples):
        self.last = samples
        t = float(samples.t[0])
        # the clamps that began since the last sample go first: a recording in time order
        for t_event, kind, (topic, type_name, data) in self._winch_events.due(t):
            self.clamps[kind] = self.clamps.get(kind, 0) + 1
            if self.clamps[kind] == 1:
                self.log("info", f"winch: the {kind} clamp acts from t = {t_event:.6g} s "
                                 "(every clamp goes out on /winch/events)")
            self.emit(topic, type_name, data, t_event)
        top, _, _ = self.sim.top_motion(t)
        for topic, type_name, data in sample_messages(samples, 0, top, self.frame_id):
            self.emit(topic, type_name, data, t)
        self.emit(*CLOCK, clock_cdr(t), t)

    # --- what /diagnostics says ---------------------------------------------------------
    def status_values(self):
        la, lb, alpha, sigma, dt, offset = (float(v) for v in self.last.boundary[0, :6])
        force = self.last.top_force[0]
        length_out, payout_speed, at_drum = self.sim.winch_state()
        values = {"t": f"{self.sim.t:.6f}", "dt": f"{dt:.4g}", "sigma_star": f"{sigma:.4g}",
                  "L_A": f"{la:.6g}", "L_B": f"{lb:.6g}", "alpha": f"{alpha:.4g}",
                  "junction_offset": f"{offset:.4g}",
                  "top_force_z": f"{vertical(force):.6g}",
                  "water_level": "none" if self.sim.water_level is None
                  else f"{self.sim.water_level:.6g}",
                  "steps": str(self.sim.steps_taken), "model": self.stopped or "ok",
                  "dimension": str(self.sim.dimension),
                  "lifted_at": "none" if self.lifted_at is None else f"{self.lifted_at:.6f}",
                  "water_current": _vector_text(self.current), "wind": _vector_text(self.wind),
                  "winch_length_out": f"{length_out:.6g}",
                  "winch_payout_speed": f"{payout_speed:.4g}",
                  "winch_tension": f"{at_drum:.6g}",
                  "winch_command": "none" if self.winch_command is None
                  else f"{self.winch_command:.4g}"}
        values.update({f"winch.clamps.{kind}": str(self.clamps.get(kind, 0))
                       for kind in WINCH_CLAMPS})
        tether = self.sim.tether
        if tether.implicit:
            values["newton_iterations_per_step"] = \
                f"{tether.newton_stats()['iterations_per_step']:.3g}"
        values.update({f"input.{k}": str(v) for k, v in self.counts.items()})
        return values, sigma, self._silent

    def finite_outputs(self):
        s = self.last
        n = s.n_nodes_of(0)
        return (np.isfinite(s.positions[0, :n]).all() and np.isfinite(s.tension[0, :n - 1]).all()
                and np.isfinite(s.top_force).all() and np.isfinite(s.boundary).all()
                and math.isfinite(self.sim.t))
