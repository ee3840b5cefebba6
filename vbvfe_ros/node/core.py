"""What the live node does, without ROS: inputs in, samples out, counters for /diagnostics.

``SimCore`` owns the Simulation, the top filter and the input gates.  The node hands it decoded
inputs and the time to step to; it calls ``emit(topic, type, cdr_bytes, t)`` for every output
message of every sample (the node publishes and records them).
"""
import math

import numpy as np

from ..outputs import sample_messages
from ..simulation import Simulation
from .inputs import POSE_REASONS, WATER_REASONS, PoseGate, TopFilter, WaterGate
from .messages import clock_cdr

#: the applied top motion (the filtered drone pose) is published under this name: /drone/pose
#: is the node's input
TOP_POSE = "/tether/top_pose"
CLOCK = ("/clock", "rosgraph_msgs/msg/Clock")


class SimCore:
    def __init__(self, config, emit, log=None):
        self.config = config
        self.emit = emit
        self.log = log or (lambda level, text: None)
        self.sim = Simulation(config.scenario)
        top = config["top.fixed"]
        self.filter = TopFilter((top[0], top[2]), config["input.smoothing_time"],
                                config["input.timeout"])
        self.pose_gate = PoseGate(config["input.max_speed"], config["input.max_future"],
                                  config["frame_id"])
        # the first pose must not jump away from the configured top faster than max_speed
        self.pose_gate.last_t, self.pose_gate.last_p = 0.0, np.array(top, dtype=float)
        self.water_gate = WaterGate(config["water.level"], config["water.max_rate"])
        self.period = 1.0 / config["publish_rate"]
        self.frame_id = config["frame_id"]
        self.k = 0                                   # samples stepped
        self.counts = {f"pose.{r}": 0 for r in POSE_REASONS}
        self.counts.update({f"water_level.{r}": 0 for r in WATER_REASONS})
        self.counts.update({"pose.silent": 0, "pose.accepted": 0, "water_level.accepted": 0})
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

    def on_pose(self, stamp, position, orientation, frame_id=""):
        """A received pose; stamp in s or None (a zero stamp), frame_id its header's.
        Returns the rejection reason or None."""
        reason = self.pose_gate.check(stamp, position, orientation, self.sim.t, frame_id)
        if reason is not None:
            detail = (f"frame '{frame_id}', not frame_id '{self.frame_id}' or empty"
                      if reason == "wrong_frame" else "")
            self.reject("pose", reason, detail)
            return reason
        t = self.sim.t if stamp is None else stamp
        self.filter.set_target((position[0], position[2]), t)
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

    # --- stepping -----------------------------------------------------------------------
    def next_time(self):
        return (self.k + 1) * self.period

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
        top, _, _ = self.sim.top_motion(t)
        for topic, type_name, data in sample_messages(samples, 0, top, self.frame_id):
            self.emit(TOP_POSE if topic == "/drone/pose" else topic, type_name, data, t)
        self.emit(*CLOCK, clock_cdr(t), t)

    # --- what /diagnostics says ---------------------------------------------------------
    def status_values(self):
        la, lb, alpha, sigma, dt, offset = (float(v) for v in self.last.boundary[0])
        force = self.last.top_force[0]
        values = {"t": f"{self.sim.t:.6f}", "dt": f"{dt:.4g}", "sigma_star": f"{sigma:.4g}",
                  "L_A": f"{la:.6g}", "L_B": f"{lb:.6g}", "alpha": f"{alpha:.4g}",
                  "junction_offset": f"{offset:.4g}",
                  "top_force_z": f"{force[1]:.6g}",
                  "water_level": "none" if self.sim.water_level is None
                  else f"{self.sim.water_level:.6g}",
                  "steps": str(self.sim.steps_taken), "model": self.stopped or "ok"}
        tether = self.sim.tether
        if tether.implicit:
            values["newton_iterations_per_step"] = \
                f"{tether.newton_stats()['iterations_per_step']:.3g}"
        values.update({f"input.{k}": str(v) for k, v in self.counts.items()})
        return values, sigma, self._silent

    def finite_outputs(self):
        s = self.last
        return all(np.isfinite(getattr(s, f)).all() for f in
                   ("positions", "tension", "top_force", "boundary")) and math.isfinite(self.sim.t)
