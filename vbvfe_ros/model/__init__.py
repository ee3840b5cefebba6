"""Model layer: pure numerics, arrays in and arrays out (no ROS, no files)."""
from .tether import Tether, TetherParams, Samples, axial_damping, first_axial_frequency  # noqa: F401
from .initial import straight, sine  # noqa: F401
from .statics import solve_equilibrium  # noqa: F401
