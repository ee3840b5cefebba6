"""The spatial model (dimension 3): a planar line in it moves as the planar model, and closed
forms of steady motions out of any plane (the conical pendulum, a payload in a current, a line
dragged sideways)."""
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from vbvfe_ros.model import Tether, TetherParams, axial_damping

G = 9.81
# a fluorocarbon line, 1 mm
LINE = dict(diameter=1e-3, density=1780.0, youngs_modulus=2e9)
AREA = math.pi * 1e-3 ** 2 / 4
EA = 2e9 * AREA


def _straight(t, angle, azimuth=0.0, stretch=0.0, spin=0.0):
    """The line straight from the top at `angle` from the downward vertical, toward
    `azimuth` about z (3D), stretched by `stretch`, in a rigid rotation at `spin` rad/s
    about the vertical through the origin (3D)."""
    s = t.node_arclength() * (1.0 + stretch)
    if t.dimension == 3:
        u = np.array([math.sin(angle) * math.cos(azimuth), math.sin(angle) * math.sin(azimuth),
                      -math.cos(angle)])
    else:
        u = np.array([math.sin(angle), -math.cos(angle)])
    top, _, _ = t.top_motion(t.t)
    r = top + s[:, None] * u
    dr = np.tile((1.0 + stretch) * u, (len(s), 1))
    v = np.zeros_like(t.v)
    if spin:
        v[0::2, 0], v[0::2, 1] = -spin * r[:, 1], spin * r[:, 0]
        v[1::2, 0], v[1::2, 1] = -spin * dr[:, 1], spin * dr[:, 0]
    t.set_shape(r, dr, v)


def _at_stable_step(params, start):
    """A tether of params at 0.8 × RK4's stability limit of its initial state (start(t) sets
    it)."""
    t = Tether(params)
    start(t)
    t = Tether(dataclasses.replace(params, dt=t.stable_step(0.8)))
    start(t)
    return t


def _lift(a):
    """Planar model arrays (..., 2) as spatial ones (x, 0, z)."""
    return np.stack([a[..., 0], np.zeros_like(a[..., 0]), a[..., 1]], axis=-1)


def _planar_and_spatial(case):
    """The same planar scene in the planar and the spatial model, 0.3 s at 100 Hz."""
    out = []
    for nd in (2, 3):
        p = dict(LINE, length=10.0, **{"dt": 1e-5, **case})
        p["dimension"] = nd
        p["top"] = [[0, 0, 0], [1, 1.0, 0.5]] if nd == 2 else [[0, 0, 0, 0], [1, 1.0, 0, 0.5]]
        if p.get("bottom_point") is not None and nd == 3:
            x, z = p["bottom_point"]
            p["bottom_point"] = (x, 0.0, z)
        t = Tether(TetherParams(**p))
        if p.get("bottom") == "pinned":
            top, _, _ = t.top_motion(0.0)
            end = np.asarray(p["bottom_point"])
            u = t.node_arclength() / 10.0
            t.set_shape(top + np.outer(u, end - top), np.tile((end - top) / 10.0, (len(u), 1)))
        else:
            _straight(t, math.radians(30.0))
        out.append((t, t.run(0.3, 100)))
    return out


PLANAR_CASES = {
    "ANCF, payload, damping, RK4": dict(elements=(20,), bottom="payload", payload_mass=0.5,
                                        damping=3.0),
    "VB-VFE in water, drag, Verlet": dict(
        elements=(10, 10), alpha=0.1, bottom="payload", payload_mass=0.5, water_level=-5.0,
        payload_volume=1e-4, payload_drag_area=1e-3, integrator="verlet", air_density=1.2),
    "ANCF split at the water line, RK4": dict(elements=(20,), bottom="payload",
                                              payload_mass=0.5, water_level=-5.0,
                                              payload_volume=1e-4),
    "VB-VFE in water, generalized-alpha": dict(
        elements=(10, 10), alpha=0.1, bottom="payload", payload_mass=0.5, water_level=-5.0,
        integrator="generalized-alpha", dt=2e-3),
    "pinned elastic beam, RK4": dict(
        elements=(12, 8), alpha=-0.1, bottom="pinned", bottom_point=(6.0, -8.0),
        compression=True),
    "paper's axial force and VFE terms, payload, RK4": dict(
        elements=(8, 12), alpha=0.2, bottom="payload", payload_mass=0.5, axial="paper",
        vfe="paper"),
}


@pytest.mark.parametrize("case", PLANAR_CASES, ids=list(PLANAR_CASES))
def test_a_planar_line_in_the_spatial_model_moves_as_the_planar_model(case):
    """A line in the x-z plane, driven in it, is the planar model's line in the spatial one:
    the same positions and top force to 1e-9 of L (they are the same sums: round-off), and
    no out-of-plane motion at all."""
    (t2, s2), (t3, s3) = _planar_and_spatial(PLANAR_CASES[case])
    assert t2.status == t3.status == "ok", (t2.failure, t3.failure)
    assert len(s2) == len(s3) == 31
    assert np.all(s3.positions[..., 1] == 0.0) and np.all(s3.top_force[:, 1] == 0.0)
    assert np.abs(_lift(s2.positions) - s3.positions).max() <= 1e-9 * 10.0
    scale = np.abs(s2.top_force).max()
    assert np.abs(_lift(s2.top_force) - s3.top_force).max() <= 1e-9 * scale
    assert np.abs(s2.tension - s3.tension).max() <= 1e-9 * scale


def _circle(radius, omega, t_end):
    """Rows [t, x, y, z] of a top on a horizontal circle about the origin at omega, from
    t = -1 s (the clamped spline's rest at its ends falls outside the run)."""
    t = np.arange(-1.0, t_end + 1.0, 0.01)
    return np.column_stack((t, radius * np.cos(omega * t), radius * np.sin(omega * t),
                            np.zeros_like(t)))


def test_the_steady_conical_pendulum():
    """A heavy payload on a light line under a top driven in a horizontal circle (radius R₀,
    Ω) circles with it on a cone: the line's angle θ from the vertical has
    tan θ = Ω² R / g, R = R₀ + L' sin θ the payload's radius (L' the stretched length).
    Started on the cone (stretched by the pull, in the rigid rotation), it stays there: the
    angle of the bottom element within 0.5 % of the closed form over 10 s (3 turns), the
    radius likewise, and the payload moves at Ω R.  The line (5.6 g against 1 kg) shifts the
    cone by ~ its mass ratio: 0.3 %."""
    length, mp, r0, omega = 2.0, 1.0, 0.5, 2.0
    ea = EA

    def cone(theta):
        tension = mp * G / math.cos(theta)
        lp = length * (1.0 + tension / ea)
        return math.tan(theta) - omega ** 2 * (r0 + lp * math.sin(theta)) / G

    theta = brentq(cone, 1e-6, 1.5)
    strain = mp * G / math.cos(theta) / ea
    radius = r0 + length * (1.0 + strain) * math.sin(theta)
    p = TetherParams(length=length, elements=(10,), dt=1e-4, dimension=3, bottom="payload",
                     payload_mass=mp, top=_circle(r0, omega, 10.0),
                     damping=axial_damping(0.05, ea, length, LINE["density"] * AREA, mp),
                     **LINE)
    t = _at_stable_step(p, lambda t: _straight(t, theta, stretch=strain, spin=omega))
    s = t.run(10.0, 20)
    assert t.status == "ok", t.failure
    tip = s.positions[:, -1]
    slope = s.gradients[:, -1]
    angle = np.arctan2(np.hypot(slope[:, 0], slope[:, 1]), -slope[:, 2])
    assert np.abs(angle / theta - 1.0).max() < 5e-3
    assert np.abs(np.hypot(tip[:, 0], tip[:, 1]) / radius - 1.0).max() < 5e-3
    # the payload on its circle, in phase with the top (the same azimuth)
    azimuth = np.arctan2(tip[:, 1], tip[:, 0])
    assert np.abs(np.angle(np.exp(1j * (azimuth - omega * s.t)))).max() < 5e-3
    # the pull on the drone: the payload's weight and centripetal force along the line
    pull = np.linalg.norm(s.top_force, axis=1)
    closed = mp * math.hypot(G, omega ** 2 * radius)
    assert np.abs(pull / closed - 1.0).max() < 1e-2


def _in_current(current, top_velocity=None, dimension=3, duration=25.0, line_drag=0.0):
    """A 1 kg payload (0.2 l, drag area 0.01 m²) on 2 m of line, all under water, the line's
    own drag × line_drag (C_dn 1.2, C_dt 0.008: off by default), its axial mode damped
    (ζ = 0.05); the current (m/s, model coordinates) or the top moving at top_velocity."""
    t = _current_tether(current, top_velocity, dimension, duration, line_drag)
    s = t.run(duration, 10)
    assert t.status == "ok", t.failure
    return s


def _current_tether(current, top_velocity=None, dimension=3, duration=25.0, line_drag=0.0,
                    integrator="rk4", zeta=0.05):
    """The tether of _in_current (its axial damping ratio zeta), at rest hanging straight
    down, not yet run: at 0.8 × the explicit integrator's stability limit, or at 2 ms with
    generalized-α."""
    nd = dimension
    if top_velocity is None:
        top = (0.0,) * nd
    else:
        tt = np.arange(0.0, duration + 1.0, 0.01)        # on at speed past the run's end
        ramp = np.clip(tt / 2.0, 0.0, 1.0)
        dist = np.where(tt < 2.0, tt * ramp / 2.0, tt - 1.0)       # ∫ of the ramped speed
        top = np.column_stack([tt] + [dist * c for c in top_velocity])
    p = TetherParams(length=2.0, elements=(8,), dt=1e-4, dimension=nd, bottom="payload",
                     payload_mass=1.0, payload_volume=2e-4, payload_drag_area=0.01,
                     payload_drag_coefficient=1.0, water_level=1.0,
                     water_drag_normal=1.2 * line_drag, water_drag_tangential=0.008 * line_drag,
                     current=current, top=top, integrator=integrator,
                     damping=axial_damping(zeta, EA, 2.0, LINE["density"] * AREA, 1.0), **LINE)
    if integrator == "generalized-alpha":            # implicit: a step of the motion's scale
        t = Tether(dataclasses.replace(p, dt=2e-3))
        _straight(t, 0.0)
        return t
    return _at_stable_step(p, lambda t: _straight(t, 0.0))


def test_a_payload_in_a_uniform_current_leans_as_drag_over_net_weight():
    """The steady deflection of a payload in a current across the plane (along y), the line's
    drag off: at the payload the line pulls against its drag ½ ρ C_d A U² and its weight
    less buoyancy, so the line's end slope leans at tan θ = drag / net weight, downstream.
    Within 0.5 % after the swing has died out (the drag damps it)."""
    u = 0.5
    s = _in_current((0.0, u, 0.0))
    drag = 0.5 * 1025.0 * 1.0 * 0.01 * u ** 2
    net = (1.0 - 1025.0 * 2e-4) * G
    slope = s.gradients[-20:, -1]
    tan = np.hypot(slope[:, 0], slope[:, 1]) / -slope[:, 2]
    assert np.abs(tan / (drag / net) - 1.0).max() < 5e-3
    assert np.all(slope[:, 1] > 0.0) and np.abs(slope[:, 0]).max() < 1e-9   # downstream: +y


@pytest.mark.parametrize("integrator", ["rk4", "verlet", "generalized-alpha"])
@pytest.mark.parametrize("line_drag", [0.0, 1.0])
def test_in_a_current_the_line_s_energy_changes_by_the_work_the_drag_does(line_drag,
                                                                          integrator):
    """The energy guard watches in a current and counts the drag's work: the water's input
    f · u and the drag's losses f · (ṙ − u).  The line and payload start at rest hanging
    straight down in 0.5 m/s across the plane, without material damping: the current drags
    them out to their steady lean (their energy rises by 0.17–0.22 J) while it puts ½ ρ C_d
    A U³ of the payload in (16 J over the run) and the drag takes that out again.  The
    count closes the balance: E(t) − E(0) − W(t) within 1e-3 of E's change at every 0.5 s
    of 25 s (measured 1e-7 J with RK4 and Verlet, 4e-5 J with generalized-α).  Counting the
    input alone, the gap grew at the drag's losses (12 J in 20 s: the guard blind after
    seconds); counting nothing, it is E's whole change."""
    from vbvfe_ros.model import _kernels as K
    t = _current_tether((0.0, 0.5, 0.0), line_drag=line_drag, integrator=integrator,
                        zeta=0.0)
    gained = []
    for _ in range(50):
        t.run(0.5, 10)
        gained.append(t.energy().sum() - t.W[K.W_E_REF] - t.W[K.W_E_WORK])
    assert t.status == "ok", t.failure
    assert t.W[K.W_E_SET] == 1.0 and t.W[K.W_E_T0] == 0.0       # watched, counted from t = 0
    change = t.energy().sum() - t.W[K.W_E_REF]
    assert change > 0.1                                          # the payload leans and rises
    assert np.abs(gained).max() < 1e-3 * change, (np.abs(gained).max(), change)


def test_the_static_equilibrium_in_a_current_is_the_closed_form_and_the_steady_tow():
    """solve_equilibrium in a current across the plane (0.5 m/s along y): with the line's
    drag off, the end slope leans at tan θ = drag / net weight (1e-4 of it: the static
    solve's tolerance and the line's bending); with it on (a line swept by 0.5 m/s, which
    Newton meets by continuation in the current), the shape is the dynamic run's steady
    state (the end slope over its last 5 s within 0.2 %)."""
    from vbvfe_ros.model import solve_equilibrium
    u = 0.5
    for line_drag in (0.0, 1.0):
        p = TetherParams(length=2.0, elements=(8,), dt=1e-4, dimension=3, bottom="payload",
                         payload_mass=1.0, payload_volume=2e-4, payload_drag_area=0.01,
                         payload_drag_coefficient=1.0, water_level=1.0,
                         water_drag_normal=1.2 * line_drag,
                         water_drag_tangential=0.008 * line_drag, current=(0.0, u, 0.0),
                         top=(0.0, 0.0, 0.0), **LINE)
        t = Tether(p)
        _straight(t, 0.0)
        solve_equilibrium(t)
        slope = t.gradients[-1]
        if line_drag == 0.0:
            tan = math.hypot(slope[0], slope[1]) / -slope[2]
            drag = 0.5 * 1025.0 * 1.0 * 0.01 * u ** 2
            assert abs(tan / (drag / ((1.0 - 1025.0 * 2e-4) * G)) - 1.0) < 1e-4
        else:
            steady = _in_current((0.0, u, 0.0), line_drag=1.0).gradients[-50:, -1].mean(0)
            np.testing.assert_allclose(slope, steady, rtol=0, atol=2e-3 * np.linalg.norm(slope))


def test_a_current_drags_as_the_top_moving_against_it():
    """Drag acts on the velocity relative to the water: a line and payload under a top
    moving at −U through still water take the shape of those under a fixed top in the
    current U (every node's offset from the top the same to 1e-4 of L, over the last 5 s;
    the line's own drag on: it sweeps the line's middle, which the end slope does not
    see, as the payload's drag alone sets that), and a line dragged along +y and along −y
    takes mirror shapes, as one dragged along x in the planar model (the drag has no
    preferred direction)."""
    u = 0.4

    def shape(s):                      # each node's offset from the top, the last 5 s
        return (s.positions[-50:] - s.positions[-50:, :1]).mean(axis=0)

    fixed = shape(_in_current((0.0, u, 0.0), line_drag=1.0))
    moving = shape(_in_current(None, top_velocity=(0.0, -u, 0.0), line_drag=1.0))
    back = shape(_in_current(None, top_velocity=(0.0, u, 0.0), line_drag=1.0))
    planar = shape(_in_current(None, top_velocity=(u, 0.0), dimension=2, line_drag=1.0))
    assert np.abs(fixed[:, 1]).max() > 0.05                 # the current sweeps the line
    np.testing.assert_allclose(moving, fixed, rtol=0, atol=1e-4 * 2.0)
    np.testing.assert_allclose(back * [1, -1, 1], moving, rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.column_stack((planar[:, 0], 0 * planar[:, 0], planar[:, 1])),
                               back[:, [1, 0, 2]], rtol=0, atol=1e-9)


@pytest.mark.parametrize("integrator", ["rk4", "verlet", "generalized-alpha"])
def test_a_planar_run_lifted_to_the_spatial_model_goes_on_without_a_jump(integrator):
    """What the live node does on its first input out of the plane: the planar tether's
    state, step rules, guards and generalized-α's state carried into the spatial model
    (Tether.lifted) run on as the planar run, to 1e-9 of L, and the force on the top goes on
    likewise; the lifted tether then takes a top motion out of the plane."""
    case = dict(PLANAR_CASES["VB-VFE in water, drag, Verlet"], integrator=integrator)
    if integrator == "generalized-alpha":
        case["dt"] = 2e-3
    p = TetherParams(**dict(LINE, length=10.0, **{"dt": 1e-5, **case}),
                     top=[[0, 0, 0], [1, 1.0, 0.5]])
    whole = Tether(p)
    _straight(whole, math.radians(30.0))
    ref = whole.run(0.3, 100)
    part = Tether(p)
    _straight(part, math.radians(30.0))
    first = part.run(0.15, 100)
    lifted = part.lifted()
    assert lifted.dimension == 3 and part.dimension == 2
    rest = lifted.advance(0.15 + np.arange(1, 16) / 100.0)
    assert lifted.status == "ok", lifted.failure
    # generalized-α factors Newton's matrix afresh at the lift (the planar run reuses its
    # own): its iterates then differ within Newton's tolerance, 1e-10 L a step (1.2e-9 L
    # after 15 steps), not by round-off, and the pull by EA/l × that (4.5e-8 of it)
    ga = integrator == "generalized-alpha"
    got = np.concatenate((_lift(first.positions), rest.positions))
    assert np.abs(got - _lift(ref.positions)).max() <= (1e-8 if ga else 1e-9) * 10.0
    force = np.concatenate((_lift(first.top_force), rest.top_force))
    assert (np.abs(force - _lift(ref.top_force)).max()
            <= (1e-6 if ga else 1e-9) * np.abs(ref.top_force).max())
    lifted.set_top([[0.3, 1.0, 0.0, 0.5], [0.8, 1.0, 0.4, 0.5]])
    out = lifted.advance(0.3 + np.arange(1, 51) / 100.0)
    assert lifted.status == "ok", lifted.failure
    # the line follows the top out of the plane and pulls on it along y.  Over the whole move,
    # not at its last sample: the sudden turn bounces the line slack and taut (its least
    # tension 0), a motion in which 1e-13 m on the state at the turn grows to 0.1 m in 0.5 s
    # (the pull's y at the end -1.45 N or 4e-4 N; its largest 3.3 N or 3.8 N)
    assert out.positions[-1, 1, 1] > 0.01 and np.abs(out.top_force[:, 1]).max() > 1e-3


SCENARIOS = sorted(p.name for p in (Path(__file__).parent.parent / "config" / "scenarios")
                   .glob("*.yaml"))
#: the shipped scenes that leave the x–z plane (the main job's wind has a y part)
SPATIAL_SCENARIOS = ["winch_sampling.yaml"]


def test_the_shipped_scenes_off_the_plane_are_the_named_ones():
    """Every shipped scene but SPATIAL_SCENARIOS lies in the x–z plane (so the test below
    runs each planar one in both models, and a new spatial scene is named here, not
    dropped)."""
    from vbvfe_ros.scenario import first_off_plane, load_scenario
    root = Path(__file__).parent.parent / "config" / "scenarios"
    off = [n for n in SCENARIOS if first_off_plane(load_scenario(root / n)) is not None]
    assert off == SPATIAL_SCENARIOS


@pytest.mark.parametrize("name", [n for n in SCENARIOS if n not in SPATIAL_SCENARIOS])
def test_every_shipped_scenario_with_dimension_3_is_its_planar_run(name):
    """Each shipped planar scenario run with method.dimension: 3 for its first 0.25 s
    reproduces the planar run to 1e-9 of L in the world's positions, with no out-of-plane
    motion, and the top force to 1e-9 of its largest or 1e-12 EA (it is the sum of element
    forces of that size less the inertia of the top row: the paper's light lines pull with
    0.017 N, and their sums' round-off is 9e-11 N); through the scene layer, the topology
    (tracking's births and moves) and every integrator the scenarios use."""
    from vbvfe_ros.embedding import to_world
    from vbvfe_ros.scenario import load_scenario, parse_scenario
    from vbvfe_ros.simulation import Simulation
    d = load_scenario(Path(__file__).parent.parent / "config" / "scenarios" / name).to_dict()
    d["duration"] = 0.25
    rate = d["output"]["rate"]
    times = np.arange(1, int(round(0.25 * rate)) + 1) / rate
    runs = {}
    for dim in (2, 3):
        d["method"]["dimension"] = dim
        sim = Simulation(parse_scenario(d))
        assert sim.dimension == dim
        out = sim.advance(times)
        assert sim.status == "ok", (name, dim, sim.tether.failure)
        runs[dim] = out
    s2, s3 = runs[2], runs[3]
    length = d["tether"]["length"]
    assert np.all(s3.positions[..., 1] == 0.0) and np.all(s3.top_force[:, 1] == 0.0)
    assert np.abs(to_world(s2.positions) - s3.positions).max() <= 1e-9 * length
    ea = d["tether"]["youngs_modulus"] * math.pi * d["tether"]["diameter"] ** 2 / 4.0
    tol = max(1e-9 * np.abs(s2.top_force).max(), 1e-12 * ea)
    assert np.abs(to_world(s2.top_force) - s3.top_force).max() <= tol


# --- hard flights in 3D (dt: auto; a user's line: fluorocarbon 10 m, 1 mm, payload 0.5 kg) --
def _flight(rows, duration, water=None, current=None, air=False, drag_area=0.005):
    """The rows flown for `duration` (VB-VFE 20+20 tracking the water line; the conventional
    ANCF 40 without water), samples at 20 Hz: (simulation, samples), checked finite, ok, in
    the spatial model and never pushing."""
    d = {"duration": duration, "gravity": G,
         "tether": {"length": 10.0, "diameter": 0.001, "density": 1780.0,
                    "youngs_modulus": 1.3e9},
         "top": {"trajectory": rows},
         "bottom": {"type": "payload", "mass": 0.5, "volume": 2.0e-4, "drag_area": drag_area,
                    "drag_coefficient": 1.0},
         "initial": {"shape": "equilibrium"}, "output": {"rate": 20},
         "method": {"formulation": "vb-vfe", "elements": [20, 20], "alpha": "track",
                    "dt": "auto"}}
    if water is None:
        d["method"] = {"formulation": "ancf", "elements": [40], "dt": "auto"}
    else:
        d["water"] = {"level": water}
        if current is not None:
            d["water"]["current"] = list(current)
    if air:
        d["air"] = {"density": 1.225}
    from vbvfe_ros.scenario import parse_scenario
    from vbvfe_ros.simulation import Simulation
    sim = Simulation(parse_scenario(d))
    out = sim.advance(np.arange(1, int(round(duration * 20)) + 1) / 20.0)
    assert sim.status == "ok", sim.tether.failure
    assert sim.dimension == 3
    assert len(out) == int(round(duration * 20)) and np.isfinite(out.positions).all()
    assert out.tension.min() >= 0.0
    return sim, out


def _ramped(path, duration, speed, step=0.1, ramp=2.0):
    """Rows [t, x, y, z] along path(s) (s: the arc length flown) at `speed`, ramped up over
    `ramp` s by a smoothstep (the spline starts at rest)."""
    t = np.arange(0.0, duration + 1.0 + step / 2, step)
    u = np.clip(t / ramp, 0.0, 1.0)
    # ∫ of the smoothstep 3u² − 2u³ over [0, t] (times the ramp), then full speed
    s = speed * np.where(t < ramp, ramp * (u ** 3 - 0.5 * u ** 4), t - 0.5 * ramp)
    return [[float(ti)] + [float(c) for c in path(si)] for ti, si in zip(t, s)]


@pytest.mark.slow
def test_a_drone_circling_over_the_water_tows_its_payload_on_a_steady_circle():
    """The drone circles (radius 3 m at 1.5 m/s, 4 m above the water) for 120 s with the
    payload in the water: finite to the end at dt: auto, the line never pushes, and the tow
    settles into the steady rotation the scene's symmetry makes of it: over the last turn
    (12.6 s) the payload circles the same centre (within 2 % of the drone's radius), its
    radius and the pull on the drone steady within 2 %."""
    radius, speed = 3.0, 1.5
    omega = speed / radius

    def path(s):
        a = s / radius
        return radius * math.cos(a), radius * math.sin(a), 4.0

    sim, out = _flight(_ramped(path, 120.0, speed), 120.0, water=0.0)
    last = out.t > 120.0 - 2 * math.pi / omega
    tip = out.positions[last, -1]
    centre = tip[:, :2].mean(axis=0)
    assert np.linalg.norm(centre) < 0.02 * radius, centre
    r = np.hypot(tip[:, 0], tip[:, 1])
    assert np.ptp(r) < 0.02 * r.mean(), (r.min(), r.max())
    pull = np.linalg.norm(out.top_force[last], axis=1)
    assert np.ptp(pull) < 0.02 * pull.mean(), (pull.min(), pull.max())
    assert tip[:, 2].max() < 0.0                       # the payload is in the water


@pytest.mark.slow
def test_a_drone_flying_across_a_current_trails_its_line_down_the_flow_it_sees():
    """The drone flies along +y at 2 m/s, 4 m above water that flows along +x at 0.5 m/s,
    for 60 s: finite at dt: auto, and in the steady tow every part of the line meets the
    same flow relative to it, (0.5, −2) m/s, so the line lies in the vertical plane of that
    flow: the payload's offset from below the drone points along it (within 1°) for the
    last 20 s."""
    sim, out = _flight(_ramped(lambda s: (0.0, s, 4.0), 60.0, 2.0), 60.0, water=0.0,
                       current=(0.5, 0.0, 0.0))
    last = out.t > 40.0
    off = out.positions[last, -1, :2] - out.positions[last, 0, :2]
    azimuth = np.degrees(np.arctan2(off[:, 1], off[:, 0]))
    flow = math.degrees(math.atan2(-2.0, 0.5))
    assert np.abs(azimuth - flow).max() < 1.0, (azimuth.min(), azimuth.max(), flow)


@pytest.mark.slow
def test_a_sudden_right_angle_turn_is_followed_and_the_payload_settles_on_the_new_course():
    """The drone flies along +x at 2 m/s and turns onto +y within 0.1 s (3 g at the corner),
    in air, 40 s, with a payload of drag area 0.05 m² (a sampler: its swing decays in ~4 s
    along the course, ~13 s across it): finite at dt: auto, the line never pushes, and the
    payload is towed on the new course: over the last 10 s its mean velocity is the
    drone's (2 m/s along y) within 2 %, and its swing across the course is under a quarter
    of what the turn set off (the first 10 s after it)."""
    turn = 8.0                                       # the corner, at 8 m along x

    def path(s):
        return (s, 0.0, 12.0) if s <= turn else (turn, s - turn, 12.0)

    sim, out = _flight(_ramped(path, 40.0, 2.0, step=0.05), 40.0, air=True, drag_area=0.05)
    v = np.gradient(out.positions[:, -1], out.t, axis=0)
    first = (out.t > 5.0) & (out.t <= 15.0)
    last = out.t > 30.0
    np.testing.assert_allclose(v[last, :2].mean(axis=0), [0.0, 2.0], rtol=0, atol=0.02 * 2.0)
    assert np.abs(v[last, 0]).max() < 0.25 * np.abs(v[first, 0]).max()


def test_the_lift_carries_a_wind_and_a_current_set_live_onto_the_same_world_axes():
    """A planar tether's wind and current, set while it runs, are world (u, w) vectors of
    the plane; lifted, they are (u, 0, w) (not the planar slots read as (u, v, w))."""
    p = TetherParams(length=2.0, elements=(4,), dt=1e-4, bottom="payload", payload_mass=1.0,
                     water_level=-1.0, **LINE)
    t = Tether(p)
    _straight(t, 0.0)
    t.set_wind((1.0, 2.0))
    t.set_current((0.5, -0.25))
    lifted = t.lifted()
    import vbvfe_ros.model._kernels as K
    assert list(lifted.P[K.P_WIND:K.P_WIND + 3]) == [1.0, 0.0, 2.0]
    assert list(lifted.P[K.P_CUR:K.P_CUR + 3]) == [0.5, 0.0, -0.25]
