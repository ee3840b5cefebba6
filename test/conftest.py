import os
import sys

# analytical.py and the shared helpers sit beside the tests
sys.path.insert(0, os.path.dirname(__file__))

import copy  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from model_cases import DRONE_SCENE  # noqa: E402


@pytest.fixture(scope="session")
def drone_scene():
    """The shipped drone lowering scene run once through a Simulation at its output rate:
    (scenario, simulation, samples, changes), changes the (kind, old, new) tethers of every
    change of topology as it met them."""
    from vbvfe_ros.model import topology
    from vbvfe_ros.scenario import load_scenario
    from vbvfe_ros.simulation import Simulation
    changes = []
    original = topology.AirWaterTether._change

    def keep(self, kind, new):
        changes.append((kind, copy.deepcopy(self.tether), copy.deepcopy(new)))
        original(self, kind, new)

    topology.AirWaterTether._change = keep
    try:
        scenario = load_scenario(DRONE_SCENE)
        sim = Simulation(scenario)
        rate = scenario.output.rate
        out = sim.advance(np.arange(1, int(round(scenario.duration * rate)) + 1) / rate)
    finally:
        topology.AirWaterTether._change = original
    assert sim.status == "ok", sim.status
    return scenario, sim, out, changes
