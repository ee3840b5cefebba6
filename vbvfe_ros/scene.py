"""Scenario -> the smallest model the scene needs: a Tether with its initial state.

The scene is in world coordinates (x, y, z, z up); the model in its own, planar (x, z) or
spatial (x, y, z) as model_dimension picks, converted through embedding.  TetherParams gets
``dimension``, ``current`` and ``wind`` only when they differ from the planar model in still
water and still air (so a model without those fields runs every planar scene as before), and
``winch`` only when the scenario's winch moves."""
import dataclasses

import numpy as np

from .embedding import model_point, to_model, vertical
from .model import Tether, TetherParams, axial_damping, initial, solve_equilibrium
from .model.tracking import WaterLineTracker, crossing_arclength
from .model.winch import WinchDrive
from .scenario import ScenarioError, first_off_plane

#: a tracking scenario starts with two bodies when both parts are this many elements long
BIRTH = 1.5


def _alpha(method):
    if isinstance(method.alpha, str):       # "track": the runner sets α as it goes
        return 0.0
    return np.asarray(method.alpha) if np.ndim(method.alpha) else float(method.alpha)


def _tracking(scenario):
    return isinstance(scenario.method.alpha, str) and getattr(scenario, "water", None) is not None


def water_tracker(scenario):
    """The WaterLineTracker of a scenario with method.alpha: track, else None."""
    if not _tracking(scenario):
        return None
    m = scenario.method
    return WaterLineTracker(alpha_max=m.alpha_max, time_constant=m.track_time,
                            slew=m.alpha_slew, integral_time=4.0 * m.track_time)


def winch_drive(scenario) -> WinchDrive:
    """The drum of a scenario, at tether.length out at t = 0: its winch's limits, the drive's
    defaults (model.winch) for those it leaves out and for a scenario without a winch."""
    winch = getattr(scenario, "winch", None)
    limits = {}
    if winch is not None:
        for name in ("min_length", "max_length", "max_speed", "max_acceleration"):
            if getattr(winch, name) is not None:
                limits[name] = getattr(winch, name)
    return WinchDrive(scenario.tether.length, **limits)


def winch_plan(scenario):
    """(rows, events) of the scenario's winch.speed followed by its drum from t = 0 (at rest,
    tether.length out): rows [t, v, L] for TetherParams.winch and the clamps it meets, or
    (None, []) when there is no winch or its command is 0 throughout (the drum locked).  The
    rows run until the drum is at rest for good, so they hold over [0, duration] and on."""
    winch = getattr(scenario, "winch", None)
    if winch is None or not winch.moves:
        return None, []
    return winch_drive(scenario).plan(0.0, scenario.tether.length, 0.0, winch.speed)


#: tether.damping_ratio when a payload hangs on the line and the scenario gives none: the
#: first axial mode's damping ratio of a polymer line, ζ = tan δ / 2 with the loss factor
#: tan δ ≈ 0.03–0.05 that dynamic mechanical analysis gives for PVDF (fluorocarbon) and
#: polyamide monofilaments at 1–10 Hz and room temperature.  The paper's models (no payload)
#: have none.
DEFAULT_DAMPING_RATIO = 0.02


def _damping(scenario):
    """The line's axial damping coefficient c (N s) of the scenario."""
    tether, bottom = scenario.tether, scenario.bottom
    if tether.damping_coefficient is not None:
        return tether.damping_coefficient
    ratio = tether.damping_ratio
    if ratio is None:
        ratio = DEFAULT_DAMPING_RATIO if bottom.type == "payload" else 0.0
    area = np.pi * tether.diameter ** 2 / 4.0
    return axial_damping(ratio, tether.youngs_modulus * area, tether.length,
                         tether.density * area, bottom.mass or 0.0, bottom.type)


def model_dimension(scenario) -> int:
    """The model's dimension for a scenario: method.dimension if 2 or 3; with auto (or
    without the key) 2 when the whole scene lies in the x–z plane (every point and trajectory
    row at y = 0, the straight initial shape's azimuth 0 or ±180 or its angle 0 or ±180, no y
    component in the current or the wind: scenario.first_off_plane), else 3."""
    dim = getattr(scenario.method, "dimension", "auto")
    if dim in (2, 3):
        return int(dim)
    return 2 if first_off_plane(scenario) is None else 3


def model_current(scenario, dim):
    """water.current in model coordinates for a model of dimension dim, or None without one
    (or an all-zero one): a uniform (u, v, w) as a tuple of dim floats ((u, w) or (u, v, w));
    a depth table [[z, u, v], ...] as a tuple of rows (z, u) (dim 2) or (z, u, v) (dim 3), z
    the height (m) and the rest the horizontal velocity (m/s)."""
    water = getattr(scenario, "water", None)
    current = None if water is None else water.current
    if current is None:
        return None
    if isinstance(current, np.ndarray) and current.ndim == 2:
        rows = np.asarray(current, dtype=float)
        if not np.any(rows[:, 1:]):
            return None
        cols = [0, 1] if dim == 2 else [0, 1, 2]             # z, u (, v): world x, y
        return tuple(tuple(float(c) for c in row) for row in rows[:, cols])
    if not np.any(np.asarray(current, dtype=float)):
        return None
    return model_point(current, dim)


def model_wind(scenario, dim):
    """air.wind in model coordinates, a tuple of dim floats, or None without one (or an
    all-zero one)."""
    air = getattr(scenario, "air", None)
    wind = None if air is None else air.wind
    if wind is None or not np.any(np.asarray(wind, dtype=float)):
        return None
    return model_point(wind, dim)


_MODEL_FIELDS = frozenset(f.name for f in dataclasses.fields(TetherParams))


def _spatial(scenario, dim):
    """The TetherParams keywords of a scene beyond the planar one in still water and air:
    dimension (3 only), current, wind.  A model without the field gets a ScenarioError at
    the key that asks for it."""
    out = {}
    if dim == 3:
        out["dimension"] = 3
    current, wind = model_current(scenario, dim), model_wind(scenario, dim)
    if current is not None:
        out["current"] = current
    if wind is not None:
        out["wind"] = wind
    for name in out:
        if name in _MODEL_FIELDS:
            continue
        if name == "dimension":
            off = first_off_plane(scenario)
            lacking = ("the spatial model (dimension 3), which this build of the model does "
                       "not have")
            if off is None:                      # method.dimension: 3 on a planar scene
                raise ScenarioError("method.dimension", f"3 needs {lacking}; use auto or 2")
            raise ScenarioError(off[0], f"the scene leaves the x–z plane here and needs "
                                f"{lacking}; keep the scene in the x–z plane")
        key = {"current": "water.current", "wind": "air.wind"}[name]
        raise ScenarioError(key, f"this build of the model takes no {name}; leave it out")
    return out


def tether_params(scenario) -> TetherParams:
    m = scenario.method
    tether = scenario.tether
    dim = model_dimension(scenario)
    if scenario.top.trajectory is not None:
        tr = np.asarray(scenario.top.trajectory, dtype=float)
        top = np.column_stack((tr[:, 0], to_model(tr[:, 1:], dim)))   # [t, *point] rows
    else:
        top = model_point(scenario.top.fixed, dim)
    vbvfe = m.formulation == "vb-vfe"
    if getattr(scenario, "winch", None) is not None:
        # the drum adds and removes elements and their lengths change: the step follows the
        # shortest element (a constant Courant number), whatever the method's step rule
        step = "courant"
    elif vbvfe and m.dimensionless:
        # with tracking, elements move between the bodies: the step keeps its Courant number
        step = "courant" if _tracking(scenario) else m.time_map
    else:
        step = "fixed"
    winch, _ = winch_plan(scenario)
    dt = m.dt
    if dt == "auto":       # explicit: the stable step of the state, set by build_tether
        dt = min(1.0 / scenario.output.rate, IMPLICIT_AUTO_DT) if m.integrator == \
            "generalized-alpha" else 1e-5
    return TetherParams(
        length=tether.length, diameter=tether.diameter, density=tether.density,
        youngs_modulus=tether.youngs_modulus, gravity=scenario.gravity,
        elements=tuple(m.elements), dt=dt,
        integrator=m.integrator, vfe=m.vfe,
        **({} if m.rho_inf is None else {"rho_inf": m.rho_inf}),
        **({} if m.newton_tol is None else {"newton_tol": m.newton_tol}),
        length_a=m.initial_length_a if vbvfe else None,
        alpha=_alpha(m) if vbvfe else 0.0,
        axial=m.axial, top=top, bottom=scenario.bottom.type,
        bottom_point=(model_point(scenario.bottom.point, dim)
                      if scenario.bottom.point is not None else None),
        payload_mass=scenario.bottom.mass or 0.0, step=step,
        compression=tether.compression, bending=tether.bending, damping=_damping(scenario),
        **({} if winch is None else {"winch": winch}),
        **_media(scenario), **_spatial(scenario, dim))


def _media(scenario):
    """Water (body B), air drag and the payload's volume and drag, as model parameters."""
    out = {}
    water = getattr(scenario, "water", None)
    if water is not None:
        level = water.level.tolist() if isinstance(water.level, np.ndarray) else water.level
        out.update(water_level=level, water_density=water.density,
                   water_drag_normal=water.drag_normal,
                   water_drag_tangential=water.drag_tangential, added_mass=water.added_mass)
    air = getattr(scenario, "air", None)
    if air is not None:
        out.update(air_density=air.density, air_drag_normal=air.drag_normal,
                   air_drag_tangential=air.drag_tangential)
    bottom = scenario.bottom
    if bottom.type == "payload":
        out.update(payload_volume=bottom.volume or 0.0,
                   payload_drag_area=bottom.drag_area or 0.0,
                   payload_drag_coefficient=(1.0 if bottom.drag_coefficient is None
                                             else bottom.drag_coefficient))
    return out


#: method.dt: auto, explicit: this × the stability limit of the integrator at the initial
#: state (ω_max by power iteration)
AUTO_SAFETY = 0.8
#: method.dt: auto, generalized-α (no stability limit): one step a sample, at most this (s):
#: on model I at N = 40 its tip is within 9.6e-3 % of L of N = 160 over 0.5 s, RK4's within
#: 6.2e-3 % (N sets most of it; bench/results_speed_vs_error.md)
IMPLICIT_AUTO_DT = 0.01


def build_tether(scenario) -> Tether:
    """The tether of a scenario in its initial state (t = 0).  With method.dt: auto the first
    step is AUTO_SAFETY × the explicit integrator's limit there (so the tether is built
    again with it), or generalized-α's (tether_params); the dimensionless step then follows
    the short body from there."""
    params = _initial_topology(tether_params(scenario), scenario)
    tether = _on_water_line(_initial_state(Tether(params), scenario), scenario)
    if scenario.method.dt == "auto" and not tether.implicit:
        params = dataclasses.replace(tether.params, dt=tether.stable_step(AUTO_SAFETY),
                                     auto_step=AUTO_SAFETY)
        tether = _initial_state(Tether(params), scenario)
    return tether


def _on_water_line(tether, scenario, tries=4):
    """With tracking and two bodies: the junction where the initial state crosses the water
    (its stretch and the water's loads move the crossing off a first guess; a tracker that
    slides the boundary there later rings the line).  The state is made again with L_A at
    the crossing until it moves by less than 1e-9 L."""
    if not _tracking(scenario) or tether.n_b == 0:
        return tether
    length = tether.params.length
    for _ in range(tries):
        sc = crossing_arclength(tether, tether.water_level_at(0.0))
        la = tether.body_lengths()[0]
        if abs(sc - la) <= 1e-9 * length:
            break
        if not BIRTH * length / tether.n_elements <= sc <= length - BIRTH * length / tether.n_elements:
            break                       # the crossing is too near an end for two bodies
        tether = _initial_state(Tether(dataclasses.replace(tether.params, length_a=sc)),
                                scenario)
    return tether


def _initial_topology(params, scenario):
    """With tracking: the scenario's two bodies if the tether starts across the water with
    both parts at least BIRTH element lengths long (on the straight hanging guess), else one
    body of N_A + N_B elements (initial_length_a is then not used)."""
    if not _tracking(scenario) or scenario.initial.shape == "sine":
        return params
    n = sum(params.elements)
    one = dataclasses.replace(params, elements=(n,), length_a=None, alpha=0.0)
    guess = Tether(one)
    initial.straight(guess, scenario.initial.angle_deg or 0.0,
                     scenario.initial.azimuth_deg or 0.0)
    sc = crossing_arclength(guess, guess.water_level_at(0.0))
    if min(sc, params.length - sc) >= BIRTH * params.length / n:
        return params if params.length_a is not None else dataclasses.replace(params, length_a=sc)
    return one


def _refuse_a_floating_payload(tether, scenario):
    """A payload lighter than the water it displaces floats: hanging from the top it would
    push the line into a column (the paper's beam: the drone pushed up) or, a line, leave it
    slack, with no static shape to find.  Refused before Newton is run on it."""
    p = tether.params
    if p.bottom != "payload" or p.water_level is None:
        return
    level = tether.water_level_at(0.0)
    if vertical(tether.positions[-1]) >= level:
        return                                   # hanging straight down it stays dry
    wet = min(level - vertical(tether.positions).min(), p.length)
    line = (p.mass_per_length - (p.water_density * p.area)) * p.gravity * wet
    lift = p.water_density * p.payload_volume * p.gravity - p.payload_mass * p.gravity - line
    if lift > 0.0:
        raise ScenarioError("initial.shape", f"equilibrium: the payload floats (its buoyancy "
                            f"lifts {lift:.4g} N more than it and the wet line weigh), so "
                            "hanging from the top it leaves the line slack with no static "
                            "shape; use initial.shape: straight, or a heavier bottom.mass or "
                            "smaller bottom.volume")


def _initial_state(tether, scenario):
    shape = scenario.initial.shape
    pinned = scenario.bottom.type == "pinned"
    if shape == "sine":
        initial.sine(tether, scenario.initial.amplitude)
    elif shape == "straight":
        if pinned:
            initial.between_ends(tether)
        else:
            initial.straight(tether, scenario.initial.angle_deg or 0.0,
                             scenario.initial.azimuth_deg or 0.0)
    elif shape == "equilibrium":
        if pinned:
            initial.catenary(tether)
        else:
            initial.straight(tether, 0.0)
            _refuse_a_floating_payload(tether, scenario)
        try:
            solve_equilibrium(tether)
        except RuntimeError as err:
            raise ScenarioError("initial.shape", f"equilibrium: {err}") from None
        if not tether.params.compression and tether.tension.min() <= 0.0:
            raise ScenarioError("initial.shape", "equilibrium: the line is slack in it "
                                "(an element at or below its rest length), so it has no "
                                "unique static shape; use initial.shape: straight")
    else:  # the scenario layer rejects anything else
        raise ValueError(f"unknown initial shape {shape!r}")
    if tether.params.vfe == "ale":
        tether.set_material_rest()          # at rest means the material is at rest
    return tether
