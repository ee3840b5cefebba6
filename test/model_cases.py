"""The paper's numerical models as model parameters (shared by the tests)."""
from pathlib import Path

import math

from vbvfe_ros.model import Tether, TetherParams, axial_damping, straight

#: the shipped air–water scene
DRONE_SCENE = Path(__file__).resolve().parents[1] / "config" / "scenarios" / "drone_lowering.yaml"

FLUOROCARBON = dict(diameter=1e-3, density=1780.0, youngs_modulus=1.3e9)
#: the paper's models 0–II are an elastic beam, which pushes when compressed
PAPER_BEAM = dict(compression=True)


def line_damping(ratio, length=10.0, payload_mass=0.5, material=FLUOROCARBON):
    """TetherParams(damping=...) that gives a line with a payload the first-axial-mode damping
    ratio `ratio` (a real line: without it a payload rings on for minutes)."""
    area = math.pi * material["diameter"] ** 2 / 4
    return dict(damping=axial_damping(ratio, material["youngs_modulus"] * area, length,
                                      material["density"] * area, payload_mass))


def model_one(elements=(40,), dt=1e-5, alpha=0.0, length=10.0, length_a=None, step="fixed",
              axial="mean-length", angle=30.0, vfe="ale"):
    """Model I: fluorocarbon pendulum pinned at the origin, released at rest at 30°."""
    if len(elements) == 2 and length_a is None:
        length_a = length / 2
    t = Tether(TetherParams(length=length, elements=tuple(elements), dt=dt, alpha=alpha,
                            length_a=length_a, step=step, axial=axial, vfe=vfe,
                            **FLUOROCARBON, **PAPER_BEAM))
    straight(t, angle)
    return t
