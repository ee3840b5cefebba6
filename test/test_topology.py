"""The air–water scene in time: a water level that moves (a time table), bodies that vanish
and return (birth, absorption), elements that move between the bodies, and the state mapping
at every change of topology."""
import math

import numpy as np
import pytest

from vbvfe_ros.model._kernels import submerged_fraction
from vbvfe_ros.scenario import parse_scenario
from vbvfe_ros.simulation import Simulation

LINE = {"length": 10.0, "diameter": 0.001, "density": 1780.0, "youngs_modulus": 1.3e9}
PAYLOAD = {"type": "payload", "mass": 0.5, "volume": 2e-4, "drag_area": 0.005}


def test_water_level_table_moves_the_surface_and_the_pull_follows():
    """Conventional ANCF, payload hanging 10 m below a fixed top: the water rises from
    z = -1 to +1 over 20 s (water.level as a table), past the payload.  The pull on the top
    follows the static value of the level at each moment: weight − buoyancy of the wet line
    and of the payload (blended over its size); it drops by 40 % as the payload goes under."""
    sim = Simulation(parse_scenario({
        "duration": 30.0, "tether": LINE, "top": {"fixed": [0, 0, 10.0]}, "bottom": PAYLOAD,
        "initial": {"shape": "equilibrium"}, "water": {"level": [[0, -1.0], [20.0, 1.0]]},
        "method": {"formulation": "ancf", "elements": [20], "dt": "auto"}}))
    ts = np.arange(1, 301) * 0.1
    out = sim.advance(ts)
    assert sim.status == "ok" and sim.water_level == 1.0
    p = sim.tether.params
    level = np.interp(ts, [0.0, 20.0], [-1.0, 1.0])
    z_payload = out.positions[:, -1, 1]
    size = (6 * p.payload_volume / math.pi) ** (1 / 3)
    phi = np.array([submerged_fraction(h - z, size) for h, z in zip(level, z_payload)])
    wet = np.clip(level - z_payload, 0.0, None)             # the line hangs straight down
    rho_w, g = p.water_density, p.gravity
    static = ((p.mass_per_length * p.length + p.payload_mass) * g
              - rho_w * p.area * g * wet - rho_w * p.payload_volume * g * phi)
    pull = -out.top_force[:, 1]
    err = (pull - static) / static
    assert static[-1] < 0.62 * static[0]
    dry = ts < 9.0                                           # before the payload meets the water
    assert np.abs(err[dry]).max() < 1e-9
    # the payload bounces on the line after it goes under (little damping): ±0.7 %, but the
    # mean over every 5 s window is the static value of the moving level
    assert np.abs(err[ts > 11.0]).max() < 0.01, np.abs(err[ts > 11.0]).max()
    for a in (10.0, 15.0, 20.0, 25.0):
        window = (ts > a) & (ts <= a + 5.0)
        assert abs(err[window].mean()) < 1e-3, (a, err[window].mean())
