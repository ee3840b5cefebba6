"""The node's parameters: names, defaults, descriptions, ranges, and the scenario they define.

Scene parameters carry the scenario file's keys with dots (``tether.length``, ``bottom.mass``,
``method.elements``, …), so a parameter file and a scenario file say the same thing in the same
words; the scenario layer validates them (an error names the key, which is the parameter's
name).  The node's own parameters (``real_time_factor``, ``publish_rate``, …) are checked here.
No ROS in this module: the node declares what :data:`PARAMETERS` lists.  The parameters marked
``live`` may change while the node runs (``ros2 param set``); the others are read-only, since
the model is built from them (its mass matrices, its mesh, its step) or they name the run.
"""
from dataclasses import dataclass
import math

from ..model.winch import MAX_ACCELERATION, MAX_SPEED
from ..scenario import MAX_WINCH_ACCELERATION, MAX_WINCH_SPEED, ScenarioError, parse_scenario

#: the node runs until it is stopped; the scenario layer wants a duration
OPEN_ENDED = 1.0e9


@dataclass(frozen=True)
class Param:
    name: str
    default: object
    description: str
    kind: str                       # float | str | bool | floats | ints | float_or_str | int_or_str
    low: float | None = None        # inclusive bounds of numbers (and of list entries)
    high: float | None = None
    choices: tuple = ()
    scene: bool = True              # a scenario key (validated by the scenario layer)
    live: bool = False              # may change while the node runs (ros2 param set)


_P = Param
PARAMETERS = (
    # the scene: same keys as a scenario file
    _P("gravity", 9.81, "gravitational acceleration along -z (m/s^2)", "float", 0.0, 100.0),
    _P("tether.length", 10.0, "unstretched tether length L (m)", "float", 1e-6, 1e5),
    _P("tether.diameter", 0.001, "tether diameter D (m)", "float", 1e-6, 10.0),
    _P("tether.density", 1780.0, "tether material density (kg/m^3)", "float", 1e-3, 1e5),
    _P("tether.youngs_modulus", 1.3e9, "Young's modulus E (Pa)", "float", 1.0, 1e13),
    _P("tether.compression", False, "false: a line (no axial force when shorter than its rest "
       "length, it never pushes); true: the paper's elastic beam", "bool"),
    _P("tether.damping_ratio", 0.02, "material damping: the damping ratio of the line's first "
       "axial mode (the payload bouncing on it)", "float", 0.0, 0.99),
    _P("tether.bending", "linear", "linear (in r'') | curvature (the material curvature, for "
       "large strain and curvature)", "str", choices=("linear", "curvature")),
    _P("top.fixed", [0.0, 0.0, 12.0],
       "top end (the attachment point) [x, y, z] in frame_id (m), held until /drone/pose "
       "arrives; y != 0 starts the spatial model (method.dimension auto or 3; 2 refuses it)",
       "floats", -1e5, 1e5),
    _P("bottom.type", "payload", "bottom end: free | payload", "str", choices=("free", "payload")),
    _P("bottom.mass", 0.5, "payload mass (kg)", "float", 1e-9, 1e6),
    _P("bottom.volume", 2.0e-4, "payload displaced volume (m^3)", "float", 0.0, 1e3),
    _P("bottom.drag_area", 0.005, "payload frontal area for drag (m^2)", "float", 0.0, 1e3),
    _P("bottom.drag_coefficient", 1.0, "payload drag coefficient", "float", 0.0, 100.0),
    _P("water.level", 0.0, "initial z of the still water surface (m); /water_level moves it",
       "float", -1e5, 1e5),
    _P("water.density", 1025.0, "water density (kg/m^3)", "float", 1e-3, 1e5, live=True),
    _P("water.drag_normal", 1.2, "Morison normal drag coefficient of the line",
       "float", 0.0, 100.0, live=True),
    _P("water.drag_tangential", 0.008, "tangential drag coefficient of the line",
       "float", 0.0, 100.0, live=True),
    _P("water.added_mass", 1.0, "added-mass coefficient of the line in water",
       "float", 0.0, 100.0, live=True),
    _P("air.density", 0.0, "air density for air drag (kg/m^3); 0: no air drag",
       "float", 0.0, 100.0, live=True),
    _P("air.drag_normal", 1.2, "normal drag coefficient of the line in air",
       "float", 0.0, 100.0, live=True),
    _P("method.formulation", "vb-vfe", "vb-vfe | ancf", "str", choices=("vb-vfe", "ancf")),
    _P("method.elements", [20, 20], "[N_A, N_B] for vb-vfe, [N] for ancf", "ints", 1, 10000),
    _P("method.initial_length_a", 0.0,
       "initial length of body A (m); 0: where the initial shape crosses the water", "float",
       0.0, 1e5),
    _P("method.alpha", "track", "boundary speed (m/s), or 'track' to follow the water line",
       "float_or_str"),
    _P("method.alpha_max", 8.0, "largest |alpha| of the tracker (m/s)", "float", 1e-9, 1e3),
    _P("method.alpha_slew", 50.0, "largest |d alpha/dt| of the tracker (m/s^2)", "float",
       1e-9, 1e6),
    _P("method.track_time", 0.3, "time constant of the tracker (s)", "float", 1e-6, 1e3),
    _P("method.vfe", "ale", "ale | paper", "str", choices=("ale", "paper")),
    _P("method.axial", "mean-length", "mean-length | paper", "str",
       choices=("mean-length", "paper")),
    _P("method.integrator", "rk4", "rk4 | verlet | generalized-alpha", "str",
       choices=("rk4", "verlet", "generalized-alpha")),
    _P("method.dt", "auto", "initial step (s), or 'auto' (explicit: 0.8 x the stability "
       "limit; generalized-alpha: one step a sample, at most 0.01 s)", "float_or_str"),
    _P("method.rho_inf", 0.8, "generalized-alpha: spectral radius at infinite frequency "
       "(0: the most numerical damping, 1: none)", "float", 0.0, 1.0),
    _P("method.newton_tol", 1e-10, "generalized-alpha: Newton's tolerance x L on the positions "
       "(smaller: less drift over many small steps)", "float", 1e-15, 1e-3),
    _P("method.dimensionless", True, "integrate the dimensionless equations", "bool"),
    _P("method.dimension", "auto", "the model: auto (planar while every input stays in the "
       "x-z plane, spatial from the first one that leaves it) | 2 (planar: a y is dropped and "
       "counted) | 3 (spatial from the start)", "int_or_str", choices=("auto", "2", "3")),
    # the winch at the drone: the drive's limits (the drum follows winch/speed_cmd within them)
    _P("winch.max_speed", MAX_SPEED, "largest payout speed of the drum, either way (m/s)",
       "float", 1e-6, MAX_WINCH_SPEED),
    _P("winch.max_acceleration", MAX_ACCELERATION, "largest change of the payout speed "
       "(m/s^2): a step of the command is followed at this rate", "float", 1e-6,
       MAX_WINCH_ACCELERATION),
    _P("winch.min_length", "auto", "shortest line out (m, at most tether.length): the drum "
       "brakes to stop there; auto: 0.5 m, or tether.length if shorter", "float_or_str",
       1e-6, 1e5, choices=("auto",)),
    _P("winch.max_length", "auto", "longest line out (m, at least tether.length): the drum "
       "brakes to stop there; auto: 3 x tether.length", "float_or_str", 1e-6, 1e5,
       choices=("auto",)),
    # the node itself
    _P("real_time_factor", 1.0, "simulated seconds per wall second; 0: as fast as possible",
       "float", 0.0, 1e4, scene=False, live=True),
    _P("publish_rate", 100.0, "output samples per simulated second (Hz)", "float", 0.1, 10000.0,
       scene=False, live=True),
    _P("markers_rate", 10.0, "/tether/markers per simulated second (Hz); 0: none", "float",
       0.0, 10000.0, scene=False, live=True),
    _P("diagnostics_rate", 2.0, "/diagnostics per wall second (Hz)", "float", 0.01, 1000.0,
       scene=False, live=True),
    _P("record", "", "rosbag2 directory to record every stream into (must not exist); "
       "empty: no recording", "str", scene=False),
    _P("frame_id", "world", "frame of every output and of the inputs", "str", scene=False),
    _P("sigma_warn", 0.38, "sigma* above which /diagnostics warns", "float", 0.0, 1e3,
       scene=False, live=True),
    _P("attach_offset", [0.0, 0.0, 0.0], "where the tether is attached in the drone's body "
       "frame [x, y, z] (m): rotated by the pose's orientation and added to its position, it "
       "gives the top end", "floats", -100.0, 100.0, scene=False),
    _P("lockstep", False, "advance only as /drone/pose arrives, to its stamp (deterministic "
       "replay)", "bool", scene=False),
    _P("input.max_speed", 20.0, "a drone pose implying a faster jump than this is rejected (m/s)",
       "float", 1e-6, 1e6, scene=False, live=True),
    _P("input.timeout", 1.0, "no pose for this long (simulated s): hold the last one and warn",
       "float", 1e-3, 1e6, scene=False, live=True),
    _P("input.max_future", 0.5, "a pose stamped later than now + this is rejected (s)", "float",
       0.0, 1e6, scene=False, live=True),
    _P("input.smoothing_time", 0.1, "time constant of the filter that turns poses into a smooth "
       "top motion (s)", "float", 1e-3, 100.0, scene=False, live=True),
    _P("winch.command_timeout", 0.5, "no winch/speed_cmd for this long (simulated s): the "
       "command is set to 0 (the drum stops within its limits) and a warning logged", "float",
       1e-3, 1e6, scene=False, live=True),
    _P("water.max_rate", 2.0, "a water level that jumps faster than this is moved there at "
       "this rate (m/s)", "float", 1e-9, 1e6, scene=False, live=True),
)
BY_NAME = {p.name: p for p in PARAMETERS}
#: the drive's limits among the parameters
WINCH_LIMITS = ("winch.max_speed", "winch.max_acceleration", "winch.min_length",
                "winch.max_length")


class ParameterError(ValueError):
    """A parameter value the node refuses; ``name`` is the parameter."""

    def __init__(self, name, message):
        super().__init__(f"parameter '{name}': {message}")
        self.name = name


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check(name, value):
    """The value of parameter `name` in its canonical Python type, or ParameterError."""
    p = BY_NAME[name]
    kind = p.kind
    if kind == "float":
        if not _is_number(value):
            raise ParameterError(name, f"must be a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise ParameterError(name, f"must be finite, got {value!r}")
    elif kind == "bool":
        if not isinstance(value, bool):
            raise ParameterError(name, f"must be true or false, got {value!r}")
    elif kind == "str":
        if not isinstance(value, str):
            raise ParameterError(name, f"must be a string, got {value!r}")
        if p.choices and value not in p.choices:
            raise ParameterError(name, f"must be one of {', '.join(p.choices)}, got {value!r}")
    elif kind in ("floats", "ints"):
        if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
            raise ParameterError(name, f"must be a list of numbers, got {value!r}")
        items = list(value)
        want = int if kind == "ints" else (int, float)
        if not items or not all(isinstance(v, want) and not isinstance(v, bool) for v in items):
            raise ParameterError(name, f"must be a non-empty list of "
                                       f"{'integers' if kind == 'ints' else 'numbers'}, got {value!r}")
        value = [int(v) for v in items] if kind == "ints" else [float(v) for v in items]
        if not all(math.isfinite(v) for v in value):
            raise ParameterError(name, f"entries must be finite, got {value!r}")
    elif kind == "int_or_str":                   # a word or an integer of p.choices
        words = ", ".join(p.choices)
        if isinstance(value, str) and value in p.choices:
            value = int(value) if value.isdigit() else value
        elif (isinstance(value, int) and not isinstance(value, bool)
              and str(value) in p.choices):
            value = int(value)
        else:
            raise ParameterError(name, f"must be one of {words}, got {value!r}")
    elif kind == "float_or_str":
        if _is_number(value):
            value = float(value)
        elif not isinstance(value, str):
            raise ParameterError(name, f"must be a number or a word, got {value!r}")
        elif p.choices and value not in p.choices:
            raise ParameterError(name, f"must be a number or one of {', '.join(p.choices)}, "
                                       f"got {value!r}")
    vals = value if isinstance(value, list) else [value]
    for v in vals:
        if _is_number(v) and p.low is not None and not p.low <= v <= p.high:
            raise ParameterError(name, f"must lie in [{p.low:g}, {p.high:g}], got {v!r}")
    return value


@dataclass(frozen=True)
class NodeConfig:
    """The validated parameters: the scenario of the scene and the node's own settings."""
    scenario: object
    values: dict

    def __getitem__(self, name):
        return self.values[name]


def _nest(flat):
    out = {}
    for key, value in flat.items():
        node = out
        parts = key.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
    return out


def scenario_mapping(values):
    """The scenario (as a mapping, the layout of a scenario file) that the parameters say."""
    v = values
    flat = {"duration": OPEN_ENDED, "gravity": v["gravity"],
            "tether.length": v["tether.length"], "tether.diameter": v["tether.diameter"],
            "tether.density": v["tether.density"],
            "tether.youngs_modulus": v["tether.youngs_modulus"],
            "tether.compression": v["tether.compression"],
            "tether.damping_ratio": v["tether.damping_ratio"],
            "tether.bending": v["tether.bending"],
            "top.fixed": v["top.fixed"], "bottom.type": v["bottom.type"],
            "initial.shape": "equilibrium",
            "water.level": v["water.level"], "water.density": v["water.density"],
            "water.drag_normal": v["water.drag_normal"],
            "water.drag_tangential": v["water.drag_tangential"],
            "water.added_mass": v["water.added_mass"],
            "method.formulation": v["method.formulation"],
            "method.elements": v["method.elements"],
            "method.axial": v["method.axial"], "method.integrator": v["method.integrator"],
            "method.dt": v["method.dt"], "output.rate": v["publish_rate"],
            # auto: planar when top.fixed has y = 0 (scene.model_dimension), else spatial;
            # 2 refuses a y != 0 there, naming the key
            "method.dimension": v["method.dimension"]}
    # every simulation has a drum (winch/speed_cmd turns it; at rest until then, and the step
    # rule the scene's own until the first command: Tether.set_winch); a `winch:` section only
    # for the limits that are not the drive's defaults (auto: the drive's own lengths)
    for key in WINCH_LIMITS:
        if v[key] != BY_NAME[key].default:
            flat[key] = v[key]
    if v["method.integrator"] == "generalized-alpha":
        flat["method.rho_inf"] = v["method.rho_inf"]
        flat["method.newton_tol"] = v["method.newton_tol"]
    if v["bottom.type"] == "payload":
        for key in ("mass", "volume", "drag_area", "drag_coefficient"):
            flat[f"bottom.{key}"] = v[f"bottom.{key}"]
    if v["air.density"] > 0.0:
        flat["air.density"] = v["air.density"]
        flat["air.drag_normal"] = v["air.drag_normal"]
    if v["method.formulation"] == "vb-vfe":
        flat["method.vfe"] = v["method.vfe"]
        flat["method.alpha"] = v["method.alpha"]
        flat["method.dimensionless"] = v["method.dimensionless"]
        if v["method.alpha"] == "track":
            flat["method.alpha_max"] = v["method.alpha_max"]
            flat["method.alpha_slew"] = v["method.alpha_slew"]
            flat["method.track_time"] = v["method.track_time"]
        la = v["method.initial_length_a"]
        if la <= 0.0:       # where a straight hanging line crosses the water, kept inside
            length = v["tether.length"]
            la = min(max(v["top.fixed"][2] - v["water.level"], 0.1 * length), 0.9 * length)
        flat["method.initial_length_a"] = la
    else:
        flat["method.dimensionless"] = False
    return _nest(flat)


def _flat(mapping, prefix=""):
    out = {}
    for key, value in mapping.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def scene_parameters(scenario):
    """{parameter: value} of the scene of a scenario (a Scenario): every scene key that is a
    node parameter, except ``method.*`` (how to simulate stays the node's), with the top's
    start as ``top.fixed`` and a water level table's first level as ``water.level`` (the
    mission sends the rest).  What vbvfe-fly gives sim_node over its parameter file, so that
    the node simulates the scene the mission flies."""
    flat = _flat(scenario.to_dict())
    values = {"top.fixed": [float(c) for c in scenario.top.start]}
    if scenario.water is not None:
        values["water.level"] = float(scenario.water.level_at(0.0))
    for name, value in flat.items():
        p = BY_NAME.get(name)
        if p is None or not p.scene or name.startswith("method.") or name in values:
            continue
        values[name] = check(name, value)
    return values


def configure(raw):
    """Validate a {name: value} mapping of every parameter: a NodeConfig, or ParameterError
    naming the first bad parameter (the scenario layer's errors name the key, which is the
    parameter)."""
    values = {}
    for p in PARAMETERS:
        values[p.name] = check(p.name, raw.get(p.name, p.default))
    for name in ("top.fixed", "attach_offset"):
        if len(values[name]) != 3:
            raise ParameterError(name, f"must be [x, y, z], got {values[name]!r}")
    try:
        scenario = parse_scenario(scenario_mapping(values), source="parameters")
    except ScenarioError as err:
        name = err.key.split("[")[0]                 # top.fixed[1] is parameter top.fixed
        if name not in BY_NAME:                      # a section ("winch"): its first key set
            name = next((k for k in BY_NAME if k.startswith(name + ".")
                         and values[k] != BY_NAME[k].default), name)
        detail = err.message if name == err.key else f"{err.key}: {err.message}"
        raise ParameterError(name, detail) from None
    return NodeConfig(scenario=scenario, values=values)
