"""A scene in time: the tether, its top input, the water level and the boundary control.

The headless runner and the live node both drive the model through a ``Simulation``: they set
the inputs (top motion, water level) and ask for samples at given times.  Pure numerics, no ROS
and no files.  With ``method.alpha: track`` the model is a ``model.topology.AirWaterTether``:
one body or two as the water line asks, changed inside ``advance``.  Every simulation has a
drum at the top (``winch``, a ``model.winch.WinchDrive``): the scenario's `winch:` drives it, a
live caller commands it (``set_winch_command``); while it runs the element count follows the
length out (model.topology, 'resize')."""
import numpy as np

from .model import Samples
from .model.topology import AirWaterTether
from .scene import build_tether, water_tracker, winch_drive, winch_plan


class Simulation:
    """The scenario's tether from its initial state, with inputs that may change as it runs."""

    def __init__(self, scenario, topology=None):
        """topology: options of model.topology.AirWaterTether (birth, absorb, ratio,
        control_period) for a tracking scenario; None: its defaults."""
        self.scenario = scenario
        tether = build_tether(scenario)
        tracker = water_tracker(scenario)
        self._topology = dict(topology or {})
        self.model = None
        if tracker is not None or tether.winch_rows is not None:
            self.model = AirWaterTether(tether, tracker, **self._topology)
        self._tether = tether
        self.tracker = tracker
        self._has_water = getattr(scenario, "water", None) is not None
        #: the drum; its clamps so far: (t, kind, text), kind max_speed, max_acceleration,
        #: min_length or max_length
        self.winch = winch_drive(scenario)
        self.winch_events = list(winch_plan(scenario)[1])

    @property
    def tether(self):
        """The model's tether now (replaced at every change of topology)."""
        return self._tether if self.model is None else self.model.tether

    # --- state --------------------------------------------------------------------------
    @property
    def t(self):
        return self.tether.t

    @property
    def status(self):
        return self.tether.status

    @property
    def steps_taken(self):
        return self.tether.steps_taken

    @property
    def n_nodes(self):
        return self.tether.n_nodes

    @property
    def n_elements(self):
        return self.tether.n_elements

    @property
    def dt(self):
        """The step size in use now (s)."""
        return self.tether.nominal_step()

    @property
    def elements(self):
        """(N_A, N_B) now; (N, 0) for one body in air, (0, N) for one body under water.  The
        junction is node N_A when both are > 0."""
        if self.model is not None:
            return self.model.elements
        return (self.tether.n_a, self.tether.n_b)

    @property
    def events(self):
        """Changes of topology so far: (t, 'birth' | 'absorption' | 'move', (N_A, N_B) before,
        after)."""
        return [] if self.model is None else list(self.model.events)

    def body_lengths(self):
        """(L_A, L_B, alpha); L_B = 0 for one body in air, L_A = 0 for one body under water."""
        if self.model is not None:
            return self.model.body_lengths()
        return self.tether.body_lengths()

    def top_motion(self, t):
        """(position, velocity, acceleration) of the top at t, each (x, z)."""
        return self.tether.top_motion(t)

    @property
    def dimension(self):
        """2: the planar model (x–z plane); 3: the spatial one."""
        return self.tether.dimension

    def lift(self):
        """Go on in the spatial model from the planar model's state (no jump: Tether.lifted);
        the model's arrays have three columns from now on."""
        if self.dimension == 3:
            return
        if self.model is None:
            self._tether = self._tether.lifted()
        else:
            self.model.tether = self.model.tether.lifted()

    # --- inputs (they stay with the model through every change of topology) ------------
    def set_top(self, top):
        """A fixed point (x, z) or a trajectory [[t, x, z], ...] (see ``TetherParams.top``)."""
        self.tether.set_top(top)

    def set_top_pieces(self, breaks, coefficients):
        """The top motion as cubic pieces: breaks (m,), coefficients (m-1, 4, 2) in ascending
        powers of τ = t − breaks[j]; beyond the last break the top holds still."""
        self.tether.tr_t = np.ascontiguousarray(breaks, dtype=float)
        self.tether.tr_c = np.ascontiguousarray(coefficients, dtype=float)

    def set_current(self, current):
        """The water's velocity from now on (m/s, model coordinates): a vector of the model's
        dimension, a depth table (see ``TetherParams.current``) or None (still water)."""
        self.tether.set_current(current)

    def set_wind(self, wind):
        """The air's velocity from now on (m/s, model coordinates), or None (still air)."""
        self.tether.set_wind(wind)

    @property
    def water_level(self):
        """The z of the water surface now (m), or None without water."""
        return self.tether.water_level_at(self.t) if self._has_water else None

    def set_water_level(self, level):
        """The z of the still water surface from now on (m): a number, or a table
        [[t, z], ...] (piecewise linear in t, held beyond its ends)."""
        if not self._has_water:
            raise ValueError("this scene has no water")
        self.tether.set_water_level(level)

    @property
    def winch_refusal(self):
        """Why this scene's line cannot be paid out (one line), or None: a line pinned at the
        bottom, or the paper's VFE form (no material velocity to carry the line)."""
        p = self.tether.params
        if p.bottom == "pinned":
            return "the line is pinned at the bottom (bottom.type: pinned)"
        if p.vfe != "ale":
            return "the paper's VFE form has no material velocity (method.vfe: paper)"
        return None

    def set_winch_command(self, speed):
        """A constant payout speed command (m/s, > 0 pays out) from now on: the drum follows
        it within its limits (model.winch.WinchDrive.plan, from its length and speed now).
        Returns the clamps this command meets (also appended to winch_events).  A scene whose
        line cannot be paid out (winch_refusal) raises ValueError with the reason."""
        if self.winch_refusal is not None:
            raise ValueError(f"winch: {self.winch_refusal}")
        speed = float(speed)
        if not np.isfinite(speed):
            raise ValueError(f"winch speed command: a finite number (m/s), got {speed}")
        tether = self.tether
        length, rate = tether.length_out()
        rows, events = self.winch.plan(tether.t, length, rate, speed)
        if self.model is None:            # the element count follows the length from now on
            self.model = AirWaterTether(tether, None, **self._topology)
        self.tether.set_winch(rows)
        self.winch_events.extend(events)
        return list(events)

    def winch_state(self):
        """(length out m, payout speed m/s, the line's tension at the drum N: the axial force
        of the top element, of the last right-hand side)."""
        tether = self.tether
        length, rate = tether.length_out()
        return length, rate, float(tether.tension[0])

    # --- stepping -----------------------------------------------------------------------
    def sample_now(self) -> Samples:
        if self.model is not None:
            return self.model.sample_now()
        return self.tether.sample_now()

    def advance(self, sample_times) -> Samples:
        """Step through the given times (> now, increasing); the samples reached.  With
        water-line tracking, the level, the topology and α are updated at every sample and at
        least every 5 ms in between."""
        if self.model is None:
            return self.tether.advance(sample_times)
        return self.model.advance(sample_times)
