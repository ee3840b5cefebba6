"""Scenario files: a YAML description of one simulation, parsed into frozen dataclasses.

    scenario = load_scenario("config/scenarios/model1_vbvfe_alpha0.1.yaml")
    scenario.method.elements        # (20, 20)

Every key is checked.  An unknown key, a missing required key, a wrong type or an
out-of-range value raises ``ScenarioError`` whose text starts with the full dotted key path,
e.g. ``tether.length: must be > 0 (got -1.0)``.  The keys are documented in docs/scenario.md.

Adding a section (as ``water``, ``air`` and ``winch`` were added): write a frozen ``XxxSpec`` with a
``to_dict``, a ``_parse_xxx(node, path, ...)`` built from the field readers below, add its name
to ``_TOP_LEVEL_KEYS`` and a field (with a default, after the existing ones) to ``Scenario``.
"""
from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Optional, Union

import numpy as np
import yaml

from .embedding import AXIS_NAMES, OUT_OF_PLANE

__all__ = [
    "AirSpec", "BottomSpec", "InitialSpec", "MethodSpec", "OutputSpec", "Scenario",
    "ScenarioError", "TetherSpec", "TopSpec", "WaterSpec", "WinchSpec", "first_off_plane",
    "load_scenario", "parse_scenario",
]

FORMULATIONS = ("vb-vfe", "ancf")
AXIAL_FORMS = ("mean-length", "paper")
BENDING_FORMS = ("linear", "curvature")
TIME_MAPS = ("reanchored", "global")
INTEGRATORS = ("rk4", "verlet", "generalized-alpha")
BOTTOM_TYPES = ("free", "pinned", "payload")
INITIAL_SHAPES = ("straight", "sine", "equilibrium")
#: method.dimension: the model's (auto: the scene's, see first_off_plane)
DIMENSIONS = ("auto", 2, 3)


#: the water-line tracker's defaults (method.alpha_max, m/s; method.alpha_slew, m/s²): they
#: follow a 5 m/s water crossing and 0.5 m waves at 0.5 Hz (1.6 m/s, 4.9 m/s²)
ALPHA_MAX = 8.0
ALPHA_SLEW = 50.0


class ScenarioError(ValueError):
    """A scenario is invalid.  ``key`` is the dotted key path (for a file that is not valid
    YAML, the file name), ``message`` says what is wrong, ``source`` names the file."""

    def __init__(self, key: str, message: str, source: Optional[str] = None):
        super().__init__(key, message)
        self.key = key
        self.message = message
        self.source = source

    def __str__(self) -> str:
        return f"{self.key}: {self.message}"

    def __reduce__(self):
        return (type(self), (self.key, self.message, self.source))


# --------------------------------------------------------------------------- dataclasses

def _comparable(value):
    """A hashable stand-in for a field value (numpy arrays compare by shape and content)."""
    if isinstance(value, np.ndarray):
        return ("ndarray", value.shape, tuple(value.ravel().tolist()))
    return value


class _ArrayFields:
    """Equality and hash for frozen dataclasses that hold numpy arrays (declare them eq=False)."""

    def _key(self):
        return tuple(_comparable(getattr(self, f.name)) for f in dataclasses.fields(self))

    def __eq__(self, other):
        if other.__class__ is not self.__class__:
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self):
        return hash(self._key())


def _drop_none(d: dict) -> dict:
    return {k: v for k, v in d.items() if v is not None}


def _sin_cos_deg(deg: float) -> tuple:
    """(sin, cos) of an angle in degrees, exact at the multiples of 90°."""
    quarter, rest = divmod(float(deg), 90.0)
    if rest == 0.0:
        return ((0.0, 1.0), (1.0, 0.0), (0.0, -1.0), (-1.0, 0.0))[int(quarter) % 4]
    rad = math.radians(deg)
    return (math.sin(rad), math.cos(rad))


@dataclass(frozen=True)
class TetherSpec:
    length: float           # m, unstretched
    diameter: float         # m
    density: float          # kg/m^3
    youngs_modulus: float   # Pa
    compression: bool = False                     # True: the paper's beam, which pushes
    damping_ratio: Optional[float] = None         # of the first axial mode; None: the default
    damping_coefficient: Optional[float] = None   # N s, instead of damping_ratio
    bending: str = "linear"                       # linear | curvature (TetherParams.bending)

    def to_dict(self) -> dict:
        return _drop_none(dataclasses.asdict(self))


@dataclass(frozen=True, eq=False)
class TopSpec(_ArrayFields):
    """Exactly one of ``fixed`` (x, y, z) and ``trajectory`` (rows t, x, y, z) is set."""
    fixed: Optional[tuple] = (0.0, 0.0, 0.0)
    trajectory: Optional[np.ndarray] = None

    @property
    def start(self) -> tuple:
        """Position of the top end at t = 0."""
        if self.fixed is not None:
            return self.fixed
        return tuple(float(c) for c in self.trajectory[0, 1:4])

    def to_dict(self) -> dict:
        if self.fixed is not None:
            return {"fixed": list(self.fixed)}
        return {"trajectory": self.trajectory.tolist()}


# Defaults of the payload-only keys of ``bottom`` (also filled in by BottomSpec itself).
PAYLOAD_DEFAULTS = {"volume": 0.0, "drag_area": 0.0, "drag_coefficient": 1.0}


@dataclass(frozen=True)
class BottomSpec:
    """The payload-only fields (mass, volume, drag_area, drag_coefficient) are None unless
    ``type`` is payload; there, volume, drag_area and drag_coefficient left as None are set to
    their defaults (PAYLOAD_DEFAULTS), so ``BottomSpec(type="payload", mass=m)`` equals what the
    parser gives for ``{type: payload, mass: m}``."""
    type: str = "free"
    point: Optional[tuple] = None               # pinned only
    mass: Optional[float] = None                # payload only, kg
    volume: Optional[float] = None              # payload only, m^3 (buoyancy while submerged)
    drag_area: Optional[float] = None           # payload only, m^2 (frontal area for drag)
    drag_coefficient: Optional[float] = None    # payload only

    def __post_init__(self):
        if self.type == "payload":
            for key, default in PAYLOAD_DEFAULTS.items():
                if getattr(self, key) is None:
                    object.__setattr__(self, key, default)

    def to_dict(self) -> dict:
        return _drop_none({"type": self.type,
                           "point": None if self.point is None else list(self.point),
                           "mass": self.mass,
                           "volume": self.volume,
                           "drag_area": self.drag_area,
                           "drag_coefficient": self.drag_coefficient})


@dataclass(frozen=True)
class InitialSpec:
    """``angle_deg`` and ``azimuth_deg`` (straight with a free or payload bottom) are None
    elsewhere; ``azimuth_deg`` left as None beside an angle is 0 (the x–z plane)."""
    shape: str = "straight"
    angle_deg: Optional[float] = 0.0    # straight with a free or payload bottom only
    amplitude: Optional[float] = None   # sine only, m
    azimuth_deg: Optional[float] = None  # straight with a free or payload bottom only

    def __post_init__(self):
        # the azimuth goes with the angle: 0 where an angle is given, None where it is not
        if self.azimuth_deg is None and self.angle_deg is not None:
            object.__setattr__(self, "azimuth_deg", 0.0)

    @property
    def direction(self) -> Optional[tuple]:
        """The world direction (x, y, z) of the straight shape with a free or payload bottom
        from its top, (sin θ cos φ, sin θ sin φ, −cos θ), or None for the other shapes; exact
        where θ or φ is a multiple of 90°."""
        if self.angle_deg is None:
            return None
        sin_t, cos_t = _sin_cos_deg(self.angle_deg)
        sin_p, cos_p = _sin_cos_deg(self.azimuth_deg or 0.0)
        return (sin_t * cos_p, sin_t * sin_p, -cos_t)

    def to_dict(self) -> dict:
        return _drop_none(dataclasses.asdict(self))


@dataclass(frozen=True, eq=False)
class MethodSpec(_ArrayFields):
    formulation: str
    elements: tuple                       # (N_A, N_B) for vb-vfe, (N,) for ancf
    initial_length_a: Optional[float]     # L_A0 in m, vb-vfe only
    alpha: Union[float, np.ndarray, str]  # dL_A/dt in m/s, rows (t, alpha), or "track"
    axial: str
    dimensionless: bool
    time_map: str
    integrator: str
    dt: Union[float, str]                 # initial dimensional step, s, or "auto"
    alpha_max: Optional[float] = None     # |alpha| limit of the tracker, m/s ("track" only)
    alpha_slew: Optional[float] = None    # |dalpha/dt| limit of the tracker, m/s² ("track" only)
    vfe: str = "ale"                      # ale | paper: the VFE kinetic energy
    track_time: Optional[float] = None    # time constant of the tracker, s ("track" only)
    rho_inf: Optional[float] = None       # spectral radius ρ∞ (generalized-alpha only)
    newton_tol: Optional[float] = None    # Newton's tolerance × L (generalized-alpha only)
    dimension: Union[str, int] = "auto"   # the model's: auto (the scene's), 2 or 3

    def alpha_schedule(self):
        """(t, L_A, alpha) at each breakpoint of the piecewise-constant alpha, as three float
        arrays; L_A(t) = L_A[j] + alpha[j] (t - t[j]) on [t[j], t[j+1]).  vb-vfe only."""
        if self.formulation != "vb-vfe":
            raise ValueError("alpha_schedule: only vb-vfe has a moving boundary")
        if isinstance(self.alpha, str):       # "track": α starts at 0 and follows the water
            return np.array([0.0]), np.array([self.initial_length_a]), np.array([0.0])
        table = np.array([[0.0, self.alpha]]) if np.isscalar(self.alpha) else self.alpha
        t, alpha = table[:, 0].copy(), table[:, 1].copy()
        gained = np.concatenate(([0.0], np.cumsum(np.diff(t) * alpha[:-1])))
        return t, self.initial_length_a + gained, alpha

    def to_dict(self) -> dict:
        vbvfe = self.formulation == "vb-vfe"
        tracking = vbvfe and isinstance(self.alpha, str)
        implicit = self.integrator == "generalized-alpha"
        alpha = self.alpha.tolist() if isinstance(self.alpha, np.ndarray) else self.alpha
        return _drop_none({
            "formulation": self.formulation,
            "elements": list(self.elements),
            "initial_length_a": self.initial_length_a,
            "alpha": alpha if vbvfe else None,
            "axial": self.axial,
            "dimensionless": self.dimensionless,
            "time_map": self.time_map,
            "integrator": self.integrator,
            "dt": self.dt,
            # the tracker's keys only where it tracks (a copy made ANCF keeps no stale one)
            "alpha_max": self.alpha_max if tracking else None,
            "alpha_slew": self.alpha_slew if tracking else None,
            "track_time": self.track_time if tracking else None,
            # generalized-α's keys only with it (a copy made explicit keeps no stale one)
            "rho_inf": self.rho_inf if implicit else None,
            "newton_tol": self.newton_tol if implicit else None,
            "vfe": self.vfe if vbvfe else None,
            "dimension": self.dimension,
        })


@dataclass(frozen=True)
class OutputSpec:
    rate: float = 1000.0    # samples per simulated second

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass(frozen=True, eq=False)
class WaterSpec(_ArrayFields):
    """Water below z = level.  With water, body A is the part of the tether in air and
    body B the part in water.  ``level`` is one number or a read-only table of rows (t, z),
    piecewise linear in t and held beyond its last row.  ``current``: None (still water), the
    water's velocity (u, v, w) in world axes, or a read-only depth table of rows (z, u, v),
    z strictly increasing, piecewise linear in z and held beyond its ends."""
    level: Union[float, np.ndarray]  # m, z of the still water surface, or rows (t, z)
    density: float = 1025.0         # kg/m^3
    drag_normal: float = 1.2        # Morison normal drag coefficient C_dn
    drag_tangential: float = 0.008  # tangential (skin) drag coefficient C_dt
    added_mass: float = 1.0         # added-mass coefficient C_a
    current: Union[None, tuple, np.ndarray] = None   # m/s: (u, v, w), or rows (z, u, v)

    def level_at(self, t: float) -> float:
        """The water level (m) at time t."""
        if isinstance(self.level, np.ndarray):
            return float(np.interp(t, self.level[:, 0], self.level[:, 1]))
        return float(self.level)

    def current_at(self, z: float) -> tuple:
        """The water's velocity (u, v, w) in m/s, world axes, at height z (0 without a
        current; a depth table has no vertical part)."""
        if self.current is None:
            return (0.0, 0.0, 0.0)
        if isinstance(self.current, np.ndarray):
            tab = self.current
            return (float(np.interp(z, tab[:, 0], tab[:, 1])),
                    float(np.interp(z, tab[:, 0], tab[:, 2])), 0.0)
        return tuple(self.current)

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        if isinstance(self.level, np.ndarray):
            d["level"] = self.level.tolist()
        if self.current is None:
            del d["current"]
        elif isinstance(self.current, np.ndarray):
            d["current"] = self.current.tolist()
        else:
            d["current"] = list(self.current)
        return d


@dataclass(frozen=True)
class AirSpec:
    """Air: drag on the part of the tether (and the payload) above the water, relative to the
    wind (u, v, w) in world axes, m/s (None: still air)."""
    density: float = 1.2            # kg/m^3
    drag_normal: float = 1.2        # normal drag coefficient
    drag_tangential: float = 0.0    # tangential drag coefficient
    wind: Optional[tuple] = None    # m/s, (u, v, w), uniform

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        if self.wind is None:
            del d["wind"]
        else:
            d["wind"] = list(self.wind)
        return d


@dataclass(frozen=True, eq=False)
class WinchSpec(_ArrayFields):
    """The winch at the drone: a drum that pays the line out (or reels it in) at the top.
    ``speed`` is the payout speed command (m/s, > 0 pays out), one number or a read-only
    table of rows (t, v), linear between rows and held beyond its last; the drum follows it
    within its limits (model.winch.WinchDrive).  A limit left as None is the drive's default
    (scene.winch_drive), as ``tether.damping_ratio`` is.  ``tether.length`` is the length out
    at t = 0."""
    speed: Union[float, np.ndarray] = 0.0     # m/s, or rows (t, v)
    min_length: Optional[float] = None        # m
    max_length: Optional[float] = None        # m
    max_speed: Optional[float] = None         # m/s
    max_acceleration: Optional[float] = None  # m/s^2

    @property
    def moves(self) -> bool:
        """True if the command is nonzero anywhere (else the drum stays locked)."""
        speed = np.asarray(self.speed, dtype=float)
        return bool(np.any(speed[:, 1] != 0.0) if speed.ndim == 2 else speed != 0.0)

    def to_dict(self) -> dict:
        d = _drop_none(dataclasses.asdict(self))
        if isinstance(self.speed, np.ndarray):
            d["speed"] = self.speed.tolist()
        return d


@dataclass(frozen=True)
class Scenario:
    duration: float
    gravity: float
    tether: TetherSpec
    top: TopSpec
    bottom: BottomSpec
    initial: InitialSpec
    method: MethodSpec
    output: OutputSpec
    source: str = field(default="<string>", compare=False)
    water: Optional[WaterSpec] = None   # None: no water, the whole tether is in air
    air: Optional[AirSpec] = None       # None: no air drag
    winch: Optional[WinchSpec] = None   # None: no winch (the drum locked)

    def to_dict(self) -> dict:
        """Plain, JSON-serialisable dict with every value resolved (defaults filled in);
        ``parse_scenario`` accepts it back and gives an equal Scenario.  ``source`` is not
        included (it is not a scenario key); ``water``, ``air`` and ``winch`` are left out
        when None."""
        d = {
            "duration": self.duration,
            "gravity": self.gravity,
            "tether": self.tether.to_dict(),
            "top": self.top.to_dict(),
            "bottom": self.bottom.to_dict(),
            "initial": self.initial.to_dict(),
            "method": self.method.to_dict(),
            "output": self.output.to_dict(),
        }
        if self.water is not None:
            d["water"] = self.water.to_dict()
        if self.air is not None:
            d["air"] = self.air.to_dict()
        if self.winch is not None:
            d["winch"] = self.winch.to_dict()
        return d


# --------------------------------------------------------------------------- field readers

_REQUIRED = object()


def _join(path: str, key) -> str:
    return f"{path}.{key}" if path else str(key)


def _show(value) -> str:
    """A value as the user wrote it, for 'got ...' in messages."""
    if value is None:
        return "null"
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, Mapping):
        return "a mapping"
    if _is_sequence(value):
        return f"a list of {len(value)}"
    if isinstance(value, numbers.Real):
        return repr(value.item() if isinstance(value, np.generic) else value)
    return type(value).__name__


def _bound(x: float) -> str:
    return f"{x:g}"


def _is_sequence(value) -> bool:
    return isinstance(value, (list, tuple)) or (isinstance(value, np.ndarray) and value.ndim > 0)


def _is_real(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _check_keys(node: Mapping, path: str, allowed) -> None:
    for key in node:
        if key not in allowed:
            hint = difflib.get_close_matches(str(key), allowed, n=1)
            also = f"did you mean '{hint[0]}'? " if hint else ""
            raise ScenarioError(_join(path, key),
                                f"unknown key {key!r} ({also}allowed: {', '.join(allowed)})")


def _get(node: Mapping, key: str, path: str, default):
    if key in node:
        return node[key]
    if default is _REQUIRED:
        raise ScenarioError(_join(path, key), "required key is missing")
    return default


def _section(node: Mapping, key: str, path: str, allowed, required: bool = False) -> dict:
    """A nested mapping; {} when absent and optional.  Unknown keys are rejected."""
    where = _join(path, key)
    value = _get(node, key, path, _REQUIRED if required else {})
    if not isinstance(value, Mapping):
        raise ScenarioError(where, f"must be a mapping (got {_show(value)})")
    _check_keys(value, where, allowed)
    return dict(value)


def _number(value, where: str, *, gt=None, ge=None, lt=None, le=None) -> float:
    """A finite float; ints are accepted, bools and strings are not."""
    if isinstance(value, str):
        try:
            float(value)
            hint = "; write it without quotes"
        except ValueError:
            hint = ""
        raise ScenarioError(where, f"must be a number, not a string (got {value!r}){hint}")
    if not _is_real(value):
        raise ScenarioError(where, f"must be a number (got {_show(value)})")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise ScenarioError(where, f"must be a finite number (got {_show(value)})")
    for ok, rel, b in ((gt is None or x > gt, ">", gt), (ge is None or x >= ge, ">=", ge),
                       (lt is None or x < lt, "<", lt), (le is None or x <= le, "<=", le)):
        if not ok:
            raise ScenarioError(where, f"must be {rel} {_bound(b)} (got {x!r})")
    return x


def _float(node: Mapping, key: str, path: str, default=_REQUIRED, **bounds) -> float:
    if key not in node and default is not _REQUIRED:
        return default
    return _number(_get(node, key, path, default), _join(path, key), **bounds)


def _integer(value, where: str, ge: int) -> int:
    if (not isinstance(value, numbers.Integral) or isinstance(value, (bool, np.bool_))
            or value < ge):
        raise ScenarioError(where, f"must be an integer >= {ge} (got {_show(value)})")
    return int(value)


def _bool(node: Mapping, key: str, path: str, default) -> bool:
    value = _get(node, key, path, default)
    if not isinstance(value, (bool, np.bool_)):
        raise ScenarioError(_join(path, key), f"must be true or false (got {_show(value)})")
    return bool(value)


def _choice(node: Mapping, key: str, path: str, choices, default=_REQUIRED) -> str:
    value = _get(node, key, path, default)
    if not isinstance(value, str) or value not in choices:
        raise ScenarioError(_join(path, key),
                            f"must be one of: {', '.join(choices)} (got {_show(value)})")
    return value


def _point(node: Mapping, key: str, path: str, default=_REQUIRED) -> tuple:
    """[x, y, z] of finite numbers, as a tuple of floats."""
    where = _join(path, key)
    value = _get(node, key, path, default)
    if not _is_sequence(value) or len(value) != 3:
        raise ScenarioError(where, f"must be a list of 3 numbers [x, y, z] (got {_show(value)})")
    return tuple(_number(c, f"{where}[{i}]") for i, c in enumerate(value))


def _vector(value, where: str, names: str, max_norm: float, what: str) -> tuple:
    """A list of 3 finite numbers (named `names`, e.g. "u, v, w") of length at most
    max_norm, as a tuple of floats."""
    if not _is_sequence(value) or len(value) != 3:
        raise ScenarioError(where, f"must be a list of 3 numbers [{names}] (got {_show(value)})")
    vector = tuple(_number(c, f"{where}[{i}]") for i, c in enumerate(value))
    _check_speed(vector, where, max_norm, what)
    return vector


def _check_speed(vector, where: str, max_norm: float, what: str) -> None:
    speed = math.hypot(*vector)
    if speed > max_norm:
        raise ScenarioError(where, f"a speed of {speed:.4g} m/s: at most {max_norm:g} m/s, "
                                   f"{what} (got {_show_list(vector)})")


def _show_list(values) -> str:
    return "[" + ", ".join(f"{v!r}" for v in values) + "]"


def _time_table(value, where: str, columns: str, min_rows: int) -> np.ndarray:
    """Rows [t, ...] of finite numbers, t strictly increasing from 0, as a read-only
    float64 array.  ``columns`` names the columns for messages, e.g. "t, x, y, z"."""
    ncol = columns.count(",") + 1
    if not _is_sequence(value) or len(value) < min_rows:
        raise ScenarioError(where, f"must be a list of at least {min_rows} rows [{columns}] "
                                   f"(got {_show(value)})")
    rows = []
    for i, row in enumerate(value):
        if not _is_sequence(row) or len(row) != ncol:
            raise ScenarioError(f"{where}[{i}]",
                                f"must be a list of {ncol} numbers [{columns}] (got {_show(row)})")
        rows.append([_number(c, f"{where}[{i}][{j}]") for j, c in enumerate(row)])
    if rows[0][0] != 0.0:
        raise ScenarioError(f"{where}[0][0]", f"the first time must be 0 (got {rows[0][0]!r})")
    for i in range(1, len(rows)):
        if rows[i][0] <= rows[i - 1][0]:
            raise ScenarioError(f"{where}[{i}][0]", "times must be strictly increasing "
                                f"(got {rows[i][0]!r} after {rows[i - 1][0]!r})")
    table = np.array(rows, dtype=np.float64)
    table.setflags(write=False)
    return table


# --------------------------------------------------------------------------- sections

_TOP_LEVEL_KEYS = ("duration", "gravity", "tether", "top", "bottom", "initial", "method",
                   "output", "water", "air", "winch")


def _parse_tether(root: Mapping) -> TetherSpec:
    path = "tether"
    node = _section(root, path, "", ("length", "diameter", "density", "youngs_modulus",
                                     "compression", "damping_ratio", "damping_coefficient",
                                     "bending"),
                    required=True)
    material = (_float(node, k, path, gt=0.0)
                for k in ("length", "diameter", "density", "youngs_modulus"))
    if "damping_ratio" in node and "damping_coefficient" in node:
        raise ScenarioError(_join(path, "damping_coefficient"),
                            "give damping_ratio or damping_coefficient, not both")
    return TetherSpec(*material, compression=_bool(node, "compression", path, False),
                      damping_ratio=_float(node, "damping_ratio", path, None, ge=0.0, lt=1.0),
                      damping_coefficient=_float(node, "damping_coefficient", path, None,
                                                 ge=0.0),
                      bending=_choice(node, "bending", path, BENDING_FORMS, default="linear"))


def _parse_top(root: Mapping) -> TopSpec:
    path = "top"
    node = _section(root, path, "", ("fixed", "trajectory"))
    if "fixed" in node and "trajectory" in node:
        raise ScenarioError(path, "give exactly one of 'fixed' and 'trajectory', not both")
    if "trajectory" in node:
        where = _join(path, "trajectory")
        table = _time_table(node["trajectory"], where, "t, x, y, z", min_rows=2)
        return TopSpec(fixed=None, trajectory=table)
    return TopSpec(fixed=_point(node, "fixed", path, default=[0.0, 0.0, 0.0]), trajectory=None)


def _parse_bottom(root: Mapping, top: TopSpec) -> BottomSpec:
    path = "bottom"
    node = _section(root, path, "", ("type", "point", "mass", *PAYLOAD_DEFAULTS))
    kind = _choice(node, "type", path, BOTTOM_TYPES, default="free")
    owners = [("point", "pinned"), ("mass", "payload")]
    owners += [(key, "payload") for key in PAYLOAD_DEFAULTS]
    for key, owner in owners:
        if key in node and kind != owner:
            raise ScenarioError(_join(path, key),
                                f"only allowed with bottom.type: {owner} (type is {kind})")
    point = mass = None
    extra = {}
    if kind == "pinned":
        point = _point(node, "point", path)
        if point == top.start:
            raise ScenarioError(_join(path, "point"),
                                f"must differ from the top position {list(top.start)}")
    elif kind == "payload":
        mass = _float(node, "mass", path, gt=0.0)
        extra = {key: _float(node, key, path, default=default, ge=0.0)
                 for key, default in PAYLOAD_DEFAULTS.items()}
    return BottomSpec(type=kind, point=point, mass=mass, **extra)


def _parse_initial(root: Mapping, gravity: float, top: TopSpec,
                   bottom: BottomSpec) -> InitialSpec:
    path = "initial"
    node = _section(root, path, "", ("shape", "angle_deg", "azimuth_deg", "amplitude"))
    shape = _choice(node, "shape", path, INITIAL_SHAPES, default="straight")
    where = _join(path, "shape")
    straight_with_angle = shape == "straight" and bottom.type != "pinned"
    for key in ("angle_deg", "azimuth_deg"):
        if key in node and not straight_with_angle:
            why = ("the straight tether runs from the top to bottom.point"
                   if shape == "straight" else f"not used by shape {shape}")
            raise ScenarioError(_join(path, key), f"not allowed here: {why}")
    if "amplitude" in node and shape != "sine":
        raise ScenarioError(_join(path, "amplitude"), "only allowed with initial.shape: sine")
    angle = azimuth = amplitude = None
    if straight_with_angle:
        angle = _float(node, "angle_deg", path, default=0.0, ge=-180.0, le=180.0)
        azimuth = _float(node, "azimuth_deg", path, default=0.0, ge=-360.0, le=360.0)
    elif shape == "sine":
        if bottom.type != "pinned":
            raise ScenarioError(where, "sine needs bottom.type: pinned "
                                       f"(a beam between two pinned ends; got {bottom.type})")
        x0, y0, z0 = top.start
        x1, y1, z1 = bottom.point
        if z0 != z1:
            raise ScenarioError(where, "sine deflects along z, so the top and bottom.point must "
                                       f"be at the same height and apart horizontally (top "
                                       f"{[x0, y0, z0]}, bottom {[x1, y1, z1]})")
        amplitude = _float(node, "amplitude", path, default=0.1)
    elif shape == "equilibrium" and gravity == 0.0 and bottom.type != "pinned":
        raise ScenarioError(where, "equilibrium is a static solve: it needs gravity > 0 "
                                   "or bottom.type: pinned")
    return InitialSpec(shape=shape, angle_deg=angle, amplitude=amplitude, azimuth_deg=azimuth)


def _parse_method(root: Mapping, duration: float, tether: TetherSpec) -> MethodSpec:
    path = "method"
    node = _section(root, path, "", ("formulation", "elements", "initial_length_a", "alpha",
                                     "axial", "dimensionless", "time_map", "integrator", "dt",
                                     "alpha_max", "alpha_slew", "track_time", "vfe",
                                     "rho_inf", "newton_tol", "dimension"),
                    required=True)
    formulation = _choice(node, "formulation", path, FORMULATIONS, default="vb-vfe")
    vbvfe = formulation == "vb-vfe"

    where = _join(path, "elements")
    value = _get(node, "elements", path, _REQUIRED)
    count, names = (2, "[N_A, N_B]") if vbvfe else (1, "[N]")
    if not _is_sequence(value) or len(value) != count:
        raise ScenarioError(where, f"must be a list of {count} integer{'s' * (count > 1)} "
                                   f"{names} for {formulation} (got {_show(value)})")
    elements = tuple(_integer(n, f"{where}[{i}]", ge=1) for i, n in enumerate(value))

    if vbvfe:
        # with tracking the junction starts on the water line (scene): optional there
        tracked = node.get("alpha") == "track"
        length_a = _float(node, "initial_length_a", path, None if tracked else _REQUIRED,
                          gt=0.0)
        if length_a is not None and length_a >= tether.length:
            raise ScenarioError(_join(path, "initial_length_a"),
                                f"must be < tether.length ({tether.length!r}) (got {length_a!r})")
        alpha = _get(node, "alpha", path, 0.0)
        where = _join(path, "alpha")
        if _is_sequence(alpha):
            alpha = _time_table(alpha, where, "t, alpha", min_rows=1)
        elif isinstance(alpha, str):
            if alpha != "track":
                raise ScenarioError(where, f"must be a number, a table [[t, alpha], ...] or "
                                           f"'track' (got {_show(alpha)})")
        else:
            alpha = _number(alpha, where)
    else:
        if "initial_length_a" in node:
            raise ScenarioError(_join(path, "initial_length_a"),
                                "only allowed with method.formulation: vb-vfe")
        length_a = None
        alpha = node.get("alpha", 0.0)
        if not _is_real(alpha) or alpha != 0:
            raise ScenarioError(_join(path, "alpha"), "ancf has no moving boundary: "
                                f"alpha must be absent or 0 (got {_show(alpha)})")
        alpha = 0.0

    tracking = isinstance(alpha, str)
    for key in ("alpha_max", "alpha_slew", "track_time"):
        if key in node and not tracking:
            raise ScenarioError(_join(path, key), "only allowed with method.alpha: track")
    alpha_max = (_float(node, "alpha_max", path, default=ALPHA_MAX, gt=0.0) if tracking
                 else None)
    alpha_slew = (_float(node, "alpha_slew", path, default=ALPHA_SLEW, gt=0.0) if tracking
                  else None)
    track_time = _float(node, "track_time", path, default=0.3, gt=0.0) if tracking else None
    if tracking and node.get("time_map", "reanchored") == "global":
        raise ScenarioError(_join(path, "time_map"), "global assumes a constant alpha; "
                                                     "use reanchored with alpha: track")
    integrator = _choice(node, "integrator", path, INTEGRATORS, default="rk4")
    implicit = integrator == "generalized-alpha"
    if "rho_inf" in node and not implicit:
        raise ScenarioError(_join(path, "rho_inf"),
                            "only allowed with method.integrator: generalized-alpha")
    rho_inf = _float(node, "rho_inf", path, default=0.8, ge=0.0, le=1.0) if implicit else None
    if "newton_tol" in node and not implicit:
        raise ScenarioError(_join(path, "newton_tol"),
                            "only allowed with method.integrator: generalized-alpha")
    newton_tol = _float(node, "newton_tol", path, default=1e-10, gt=0.0, le=1e-3) \
        if implicit else None
    if node.get("dt") == "auto":
        dt = "auto"
    else:
        dt = _float(node, "dt", path, gt=0.0)
        if dt > duration:
            raise ScenarioError(_join(path, "dt"),
                                f"must be <= duration ({duration!r}) (got {dt!r})")
    return MethodSpec(
        formulation=formulation,
        elements=elements,
        initial_length_a=length_a,
        alpha=alpha,
        axial=_choice(node, "axial", path, AXIAL_FORMS, default="mean-length"),
        dimensionless=_bool(node, "dimensionless", path, default=True),
        time_map=_choice(node, "time_map", path, TIME_MAPS, default="reanchored"),
        integrator=integrator,
        dt=dt,
        rho_inf=rho_inf,
        newton_tol=newton_tol,
        alpha_max=alpha_max,
        alpha_slew=alpha_slew,
        track_time=track_time,
        vfe=_choice(node, "vfe", path, ("ale", "paper"), default="ale"),
        dimension=_dimension(node, path),
    )


def _dimension(node: Mapping, path: str) -> Union[str, int]:
    value = _get(node, "dimension", path, "auto")
    if isinstance(value, str) and value in DIMENSIONS:
        return value
    if (isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))
            and value in DIMENSIONS):
        return int(value)
    raise ScenarioError(_join(path, "dimension"), "must be one of: "
                        f"{', '.join(str(d) for d in DIMENSIONS)} (got {_show(value)})")


def _parse_output(root: Mapping) -> OutputSpec:
    node = _section(root, "output", "", ("rate",))
    return OutputSpec(rate=_float(node, "rate", "output", default=1000.0, gt=0.0))


def _parse_water(root: Mapping, method: MethodSpec) -> Optional[WaterSpec]:
    path = "water"
    if path not in root:
        return None
    node = _section(root, path, "", ("level", "density", "drag_normal", "drag_tangential",
                                     "added_mass", "current"))
    level = _get(node, "level", path, _REQUIRED)
    where = _join(path, "level")
    if _is_sequence(level):
        level = _time_table(level, where, "t, z", min_rows=1)
    else:
        level = _number(level, where)
    return WaterSpec(
        level=level,
        density=_float(node, "density", path, default=1025.0, gt=0.0),
        drag_normal=_float(node, "drag_normal", path, default=1.2, ge=0.0),
        drag_tangential=_float(node, "drag_tangential", path, default=0.008, ge=0.0),
        added_mass=_float(node, "added_mass", path, default=1.0, ge=0.0),
        current=_current(node, path),
    )


#: the largest speed of a water current and of the wind (m/s), docs/scenario.md "Limits"
MAX_CURRENT = 15.0
MAX_WIND = 100.0
_CURRENT_SPAN = "above the fastest tidal currents (about 10 m/s)"
#: the rows of a current's depth table the model holds (model._kernels.CUR_ROWS_MAX)
MAX_CURRENT_ROWS = 16
_WIND_SPAN = "above the sustained wind of the strongest tropical cyclones (about 90 m/s)"


def _current(node: Mapping, path: str):
    """water.current: None, [u, v, w] (a tuple), or a depth table [[z, u, v], ...] (a
    read-only float64 array, z strictly increasing)."""
    if "current" not in node:
        return None
    where = _join(path, "current")
    value = node["current"]
    if not _is_sequence(value) or len(value) == 0:
        raise ScenarioError(where, "must be a list of 3 numbers [u, v, w] or a depth table "
                                   f"[[z, u, v], ...] (got {_show(value)})")
    if not any(_is_sequence(row) for row in value):
        return _vector(value, where, "u, v, w", MAX_CURRENT, _CURRENT_SPAN)
    if len(value) > MAX_CURRENT_ROWS:
        raise ScenarioError(where, f"a depth table of at most {MAX_CURRENT_ROWS} rows (got "
                                   f"{len(value)}): the model holds it in its parameters")
    rows = []
    for i, row in enumerate(value):
        at = f"{where}[{i}]"
        if not _is_sequence(row) or len(row) != 3:
            raise ScenarioError(at, f"must be a list of 3 numbers [z, u, v] (a row of the "
                                    f"depth table) (got {_show(row)})")
        rows.append([_number(c, f"{at}[{j}]") for j, c in enumerate(row)])
        _check_speed(rows[-1][1:], at, MAX_CURRENT, _CURRENT_SPAN)
        if i and rows[i][0] <= rows[i - 1][0]:
            raise ScenarioError(f"{at}[0]", "depths z must be strictly increasing "
                                f"(got {rows[i][0]!r} after {rows[i - 1][0]!r})")
    table = np.array(rows, dtype=np.float64)
    table.setflags(write=False)
    return table


def _parse_air(root: Mapping) -> Optional[AirSpec]:
    path = "air"
    if path not in root:
        return None
    node = _section(root, path, "", ("density", "drag_normal", "drag_tangential", "wind"))
    wind = None
    if "wind" in node:
        wind = _vector(node["wind"], _join(path, "wind"), "u, v, w", MAX_WIND, _WIND_SPAN)
    return AirSpec(
        density=_float(node, "density", path, default=1.2, ge=0.0),
        drag_normal=_float(node, "drag_normal", path, default=1.2, ge=0.0),
        drag_tangential=_float(node, "drag_tangential", path, default=0.0, ge=0.0),
        wind=wind,
    )


#: the largest payout speed (a command's, and max_speed) and acceleration of a winch,
#: docs/scenario.md "Limits"
MAX_WINCH_SPEED = 20.0
MAX_WINCH_ACCELERATION = 50.0
_WINCH_SPEED_SPAN = "beyond any winch on a drone (the drive's default max_speed is 2 m/s)"
_WINCH_ACCELERATION_SPAN = ("about 5 g, beyond any winch on a drone (the drive's default is "
                            "1 m/s^2)")


def _parse_winch(root: Mapping, tether: TetherSpec, bottom: BottomSpec,
                 method: MethodSpec) -> Optional[WinchSpec]:
    path = "winch"
    if path not in root:
        return None
    node = _section(root, path, "", ("speed", "min_length", "max_length", "max_speed",
                                     "max_acceleration"))
    if bottom.type == "pinned":
        raise ScenarioError(path, "not allowed with bottom.type: pinned: a line pinned at both "
                                  "ends cannot be paid out or reeled in")
    if method.vfe == "paper":
        raise ScenarioError(path, "not allowed with method.vfe: paper: its kinetic energy has "
                                  "no material velocity, so it cannot carry the line that "
                                  "enters at the drum; use method.vfe: ale")
    where = _join(path, "speed")
    speed = _get(node, "speed", path, 0.0)
    if _is_sequence(speed):
        speed = _time_table(speed, where, "t, v", min_rows=1)
        for i, row in enumerate(speed):
            _check_winch_speed(float(row[1]), f"{where}[{i}][1]")
    else:
        speed = _number(speed, where)
        _check_winch_speed(speed, where)
    length = tether.length
    min_length = _float(node, "min_length", path, None, gt=0.0)
    if min_length is not None and min_length > length:
        raise ScenarioError(_join(path, "min_length"), f"must be <= tether.length ({length!r}), "
                            f"the length out at t = 0 (got {min_length!r})")
    max_length = _float(node, "max_length", path, None, gt=0.0)
    if max_length is not None:
        low, high = length, RANGES["tether.length"][1]
        if not low <= max_length <= high:
            raise ScenarioError(_join(path, "max_length"), f"must be in [tether.length, "
                                f"{_short(high)}] m = [{low!r}, {_short(high)}] m: at least the "
                                f"length out at t = 0, at most the longest tether (got "
                                f"{max_length!r})")
    max_speed = _float(node, "max_speed", path, None, gt=0.0)
    if max_speed is not None and max_speed > MAX_WINCH_SPEED:
        raise ScenarioError(_join(path, "max_speed"), f"must be <= {MAX_WINCH_SPEED:g} m/s, "
                            f"{_WINCH_SPEED_SPAN} (got {max_speed!r})")
    max_acceleration = _float(node, "max_acceleration", path, None, gt=0.0)
    if max_acceleration is not None and max_acceleration > MAX_WINCH_ACCELERATION:
        raise ScenarioError(_join(path, "max_acceleration"), f"must be <= "
                            f"{MAX_WINCH_ACCELERATION:g} m/s^2, {_WINCH_ACCELERATION_SPAN} (got "
                            f"{max_acceleration!r})")
    return WinchSpec(speed=speed, min_length=min_length, max_length=max_length,
                     max_speed=max_speed, max_acceleration=max_acceleration)


def _check_winch_speed(v: float, where: str) -> None:
    if abs(v) > MAX_WINCH_SPEED:
        raise ScenarioError(where, f"a payout speed of at most {MAX_WINCH_SPEED:g} m/s either "
                                   f"way, {_WINCH_SPEED_SPAN} (got {v!r})")


# --------------------------------------------------------------------------- the x–z plane

def first_off_plane(scenario) -> Optional[tuple]:
    """The first entry of a scenario that leaves the planar model's x–z plane, as
    (dotted key with indices, what it is, its value), or None if the scene is planar: a
    point's or a trajectory row's y, the straight initial shape's direction (an azimuth off
    0 and ±180 with an angle off 0 and ±180), a current's or the wind's y component.  What
    method.dimension: auto decides by (scene.model_dimension) and dimension: 2 refuses."""
    y, name = OUT_OF_PLANE, AXIS_NAMES[OUT_OF_PLANE]
    component = f"the {name} component"
    top = scenario.top
    if top.fixed is not None and top.fixed[y] != 0.0:
        return (f"top.fixed[{y}]", name, top.fixed[y])
    if top.trajectory is not None:
        for i, row in enumerate(top.trajectory):
            if row[1 + y] != 0.0:
                return (f"top.trajectory[{i}][{1 + y}]", name, float(row[1 + y]))
    bottom = scenario.bottom
    if bottom.point is not None and bottom.point[y] != 0.0:
        return (f"bottom.point[{y}]", name, bottom.point[y])
    initial = scenario.initial
    direction = initial.direction
    if direction is not None and direction[y] != 0.0:
        return ("initial.azimuth_deg", "the azimuth", initial.azimuth_deg)
    water = getattr(scenario, "water", None)
    current = None if water is None else water.current
    if isinstance(current, np.ndarray):
        for i, row in enumerate(current):
            if row[1 + y] != 0.0:
                return (f"water.current[{i}][{1 + y}]", component, float(row[1 + y]))
    elif current is not None and current[y] != 0.0:
        return (f"water.current[{y}]", component, current[y])
    air = getattr(scenario, "air", None)
    if air is not None and air.wind is not None and air.wind[y] != 0.0:
        return (f"air.wind[{y}]", component, air.wind[y])
    return None


def _check_planar(scenario: "Scenario") -> None:
    """method.dimension: 2: every entry in the x–z plane, else the error at the first one
    that is not."""
    off = first_off_plane(scenario)
    if off is None:
        return
    key, what, value = off
    if what == "the azimuth":
        message = (f"planar model (method.dimension: 2): must be 0 or ±180 (got {value!r}): "
                   f"at initial.angle_deg {scenario.initial.angle_deg:g} the straight line "
                   "would start out of the x–z plane")
    else:
        message = f"planar model (method.dimension: 2): {what} must be 0 (got {value!r})"
    raise ScenarioError(key, message)


# --------------------------------------------------------------------------- physical limits

# Bounds that every real tether lies well inside and beyond which the model cannot run (a step
# too small to finish, arrays too large to hold) or means nothing; docs/scenario.md, "Limits",
# says why each is where it is.  (key: low, high, unit, what the range spans)
RANGES = {
    "gravity": (0.0, 100.0, "m/s^2", "up to 10 g"),
    "tether.length": (0.1, 1.0e5, "m", "from a 10 cm test line to a 100 km umbilical"),
    "tether.diameter": (1.0e-5, 1.0, "m", "from a single 10 µm fibre to a 1 m cable"),
    "tether.density": (100.0, 25000.0, "kg/m^3",
                       "from foamed polymers to the densest metals"),
    "tether.youngs_modulus": (1.0e5, 1.0e12, "Pa",
                              "from soft rubber to beyond steel and the stiffest carbon fibres"),
    "bottom.mass": (0.0, 1.0e5, "kg", "up to 100 t"),
}
MAX_ELEMENTS = 2000         # N_A + N_B (or N): the mass matrix setup and the step's cost
MIN_SLENDERNESS = 10.0      # L / D: a beam model of a line needs it long against its thickness
MAX_WEIGHT_STRAIN = 1.0     # a static weight must not stretch the line to more than twice its length


def _short(x: float) -> str:
    """A bound for a message: 1e5, 2.5e4, 0.1."""
    return re.sub(r"e\+?(-?)0*(\d)", r"e\1\2", f"{x:.3g}")


def _check_range(key: str, x: float) -> None:
    low, high, unit, span = RANGES[key]
    if not low <= x <= high:
        bounds = f"in [{_short(low)}, {_short(high)}]" if low > 0.0 else f"<= {_short(high)}"
        raise ScenarioError(key, f"must be {bounds} {unit}, {span} (got {x!r})")


def _check_limits(duration: float, gravity: float, tether: TetherSpec, bottom: BottomSpec,
                  method: MethodSpec) -> None:
    """Refuse values that parse but no tether has, or that cannot run (docs/scenario.md,
    "Limits").  Runs after every section has parsed, so each key is known to be well formed."""
    _check_range("gravity", gravity)
    for key in ("length", "diameter", "density", "youngs_modulus"):
        _check_range(f"tether.{key}", getattr(tether, key))
    length, diameter = tether.length, tether.diameter
    if length / diameter < MIN_SLENDERNESS:
        raise ScenarioError("tether.diameter", f"must be at most tether.length / "
                            f"{MIN_SLENDERNESS:g} = {length / MIN_SLENDERNESS:g} m: a line is "
                            f"long against its thickness (got {diameter!r})")
    own = tether.density * gravity * length / tether.youngs_modulus
    if own > MAX_WEIGHT_STRAIN:
        raise ScenarioError("tether.youngs_modulus", f"too soft for a line this long: its own "
                            f"weight would stretch its top by {100 * own:.3g} % "
                            f"(density g length / E); at most {100 * MAX_WEIGHT_STRAIN:g} % "
                            f"(got {tether.youngs_modulus!r})")
    total = sum(method.elements)
    if total > MAX_ELEMENTS:
        raise ScenarioError("method.elements", f"at most {MAX_ELEMENTS} elements in all "
                            f"(got {total}): more cannot be set up and stepped in useful time")
    if bottom.type == "payload":
        _check_range("bottom.mass", bottom.mass)
        pull = tether.youngs_modulus * math.pi * diameter ** 2 / 4.0
        strain = bottom.mass * gravity / pull
        if strain > MAX_WEIGHT_STRAIN:
            raise ScenarioError("bottom.mass", f"its weight would stretch the tether by "
                                f"{100 * strain:.3g} % (mass g / (E A), E A = {pull:.3g} N); at "
                                f"most {100 * MAX_WEIGHT_STRAIN:g} % (got {bottom.mass!r})")
    if method.formulation == "vb-vfe" and not isinstance(method.alpha, str):
        _check_alpha_on_tether(method, length, duration)


def _check_alpha_on_tether(method: MethodSpec, length: float, duration: float) -> None:
    """The internal boundary must stay on the tether, 0 < L_A(t) < L, for 0 <= t <= duration:
    at L_A = 0 or L a body vanishes (only ``track`` can merge and split the bodies)."""
    t, la, alpha = method.alpha_schedule()
    for j in range(len(t)):
        if t[j] > duration:
            break
        end = min(t[j + 1], duration) if j + 1 < len(t) else duration
        la_end = la[j] + alpha[j] * (end - t[j])
        if 0.0 < la_end < length:
            continue
        below = la_end <= 0.0
        t_off = (t[j] if alpha[j] == 0.0         # off already, by round-off at t[j]
                 else t[j] + ((0.0 if below else length) - la[j]) / alpha[j])
        rate = f"alpha {float(alpha[j]):g} m/s"
        where = (f"row {j}: {rate} from t = {t[j]:g} s, where L_A is {la[j]:.6g} m"
                 if isinstance(method.alpha, np.ndarray) else f"L_A0 {la[j]:g} m, {rate}")
        side = "below 0 (body A vanishes)" if below else "above tether.length (body B vanishes)"
        raise ScenarioError("method.alpha", f"would take L_A {side} at t = {t_off:.6g} s, "
                            f"within the duration {duration:g} s ({where}); L_A must stay inside "
                            f"(0, {length:g}) m")


# --------------------------------------------------------------------------- entry points

def parse_scenario(mapping: Mapping, source: str = "<string>") -> Scenario:
    """Validate a mapping (as loaded from YAML, or from ``Scenario.to_dict``)."""
    try:
        return _parse(mapping, source)
    except ScenarioError as err:
        err.source = source
        raise


def _parse(root: Mapping, source: str) -> Scenario:
    if not isinstance(root, Mapping):
        raise ScenarioError(source, f"a scenario must be a mapping of keys (got {_show(root)})")
    _check_keys(root, "", _TOP_LEVEL_KEYS)
    duration = _float(root, "duration", "", gt=0.0)
    gravity = _float(root, "gravity", "", default=9.81, ge=0.0)
    tether = _parse_tether(root)
    top = _parse_top(root)
    bottom = _parse_bottom(root, top)
    initial = _parse_initial(root, gravity, top, bottom)
    method = _parse_method(root, duration, tether)
    output = _parse_output(root)
    water = _parse_water(root, method)
    if isinstance(method.alpha, str) and water is None:
        raise ScenarioError("method.alpha", "track follows the water line: it needs a water "
                                            "section")
    air = _parse_air(root)
    _check_limits(duration, gravity, tether, bottom, method)
    winch = _parse_winch(root, tether, bottom, method)
    scenario = Scenario(duration=duration, gravity=gravity, tether=tether, top=top,
                        bottom=bottom, initial=initial, method=method, output=output,
                        source=source, water=water, air=air, winch=winch)
    if method.dimension == 2:
        _check_planar(scenario)
    return scenario


class _Loader(yaml.SafeLoader):
    """SafeLoader that reads 1e-5 and 1.3e9 as numbers (YAML 1.2; PyYAML's YAML 1.1 resolver
    makes them strings) and rejects duplicate keys."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            self.flatten_mapping(node)
            seen = set()
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=True)
                if not isinstance(key, (str, int, float)):
                    continue    # unhashable keys: the base class reports them
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        "while constructing a mapping", node.start_mark,
                        f"found duplicate key {key!r}", key_node.start_mark)
                seen.add(key)
        return super().construct_mapping(node, deep=deep)


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^(?:[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?|[-+]?\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+.0123456789"))


def load_scenario(path: Union[str, os.PathLike]) -> Scenario:
    """Read and validate a scenario file.  A file that is not valid YAML raises a
    ScenarioError naming the file and the line; OSError (missing file) passes through."""
    source = os.fspath(path)
    with open(source, "rb") as f:
        raw = f.read()
    try:
        data = yaml.load(raw.decode("utf-8"), Loader=_Loader)
    except UnicodeDecodeError as err:
        raise ScenarioError(source, f"not UTF-8 text ({err.reason} at byte {err.start})",
                            source) from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(err, "problem", None) or str(err)
        raise ScenarioError(source, f"invalid YAML{where}: {problem}", source) from None
    return parse_scenario(data, source=source)
