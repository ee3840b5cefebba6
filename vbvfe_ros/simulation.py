"""A scene in time: the tether, its top input, the water level and the boundary control.

The headless runner and the live node both drive the model through a ``Simulation``: they set
the inputs (top motion, water level) and ask for samples at given times.  Pure numerics, no ROS
and no files."""
import numpy as np

from .model import Samples
from .model import _kernels as K
from .scene import build_tether, water_tracker


class Simulation:
    """The scenario's tether from its initial state, with inputs that may change as it runs."""

    def __init__(self, scenario):
        self.scenario = scenario
        self.tether = build_tether(scenario)
        self.tracker = water_tracker(scenario)
        water = getattr(scenario, "water", None)
        self._has_water = water is not None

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
        return float(self.tether.sample_now().boundary[0, 4])

    def body_lengths(self):
        return self.tether.body_lengths()

    def top_motion(self, t):
        """(position, velocity, acceleration) of the top at t, each (x, z)."""
        return self.tether.top_motion(t)

    # --- inputs -------------------------------------------------------------------------
    def set_top(self, top):
        """A fixed point (x, z) or a trajectory [[t, x, z], ...] (see ``TetherParams.top``)."""
        self.tether.set_top(top)

    def set_top_pieces(self, breaks, coefficients):
        """The top motion as cubic pieces: breaks (m,), coefficients (m-1, 4, 2) in ascending
        powers of τ = t − breaks[j]; beyond the last break the top holds still."""
        self.tether.tr_t = np.ascontiguousarray(breaks, dtype=float)
        self.tether.tr_c = np.ascontiguousarray(coefficients, dtype=float)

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

    # --- stepping -----------------------------------------------------------------------
    def sample_now(self) -> Samples:
        return self.tether.sample_now()

    def advance(self, sample_times) -> Samples:
        """Step through the given times (> now, increasing); the samples reached.  With
        water-line tracking, α is set again before every sample interval."""
        if self.tracker is None:
            return self.tether.advance(sample_times)
        parts = []
        for t in np.atleast_1d(np.asarray(sample_times, dtype=float)):
            self.tracker.update(self.tether, self.tether.P[K.P_HW])
            parts.append(self.tether.advance(np.array([t])))
            if self.tether.status != "ok":
                break
        return Samples.concat(parts)
