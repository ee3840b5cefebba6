"""Body B in water (DESIGN §2.6): buoyancy, Morison drag, added mass, payload volume and drag,
against closed forms."""
import math

import numpy as np
import pytest

from model_cases import FLUOROCARBON, line_damping
from vbvfe_ros.model import Tether, TetherParams, initial, solve_equilibrium
from vbvfe_ros.model._kernels import submerged_fraction

WATER = dict(water_density=1025.0, water_drag_normal=1.2, water_drag_tangential=0.008,
             added_mass=1.0)
PAYLOAD = dict(bottom="payload", payload_mass=0.5, payload_volume=2.0e-4)


def _hanging(top_z, length_a, level, **kw):
    t = Tether(TetherParams(length=10.0, elements=(8, 24), length_a=length_a, dt=1e-5,
                            top=(0.0, top_z), water_level=level, **FLUOROCARBON, **WATER,
                            **PAYLOAD, **kw))
    initial.straight(t, 0.0)
    solve_equilibrium(t)
    return t


def _static_pull(t):
    """Weight of the whole line and payload, less the buoyancy of body B and the payload."""
    p = t.params
    _, lb, _ = t.body_lengths()
    size = (6 * p.payload_volume / math.pi) ** (1 / 3)
    phi = submerged_fraction(p.water_level - t.positions[-1, 1], size)
    rho_w = p.water_density
    return ((p.mass_per_length * p.length + p.payload_mass) * p.gravity
            - rho_w * p.area * lb * p.gravity - rho_w * p.payload_volume * p.gravity * phi), phi


def test_hanging_submerged_top_tension_is_weight_less_buoyancy():
    t = _hanging(top_z=4.0, length_a=4.0, level=0.0)
    expected, phi = _static_pull(t)
    assert phi == 1.0
    force = t.sample_now().top_force[0]
    assert abs(force[0]) < 1e-12
    assert abs(-force[1] - expected) < 5e-3 * expected
    # and buoyancy matters here: without it the pull would be 40 % larger
    assert expected < 0.7 * (t.params.mass_per_length * 10.0 + 0.5) * 9.81


def test_payload_half_way_through_the_surface_gets_the_blended_buoyancy():
    # the water line where the payload's centre hangs when dry: the blend is part-way
    dry_z = _hanging(top_z=10.0, length_a=9.8, level=-100.0).positions[-1, 1]
    t = _hanging(top_z=10.0, length_a=9.8, level=dry_z)
    expected, phi = _static_pull(t)
    assert 0.2 < phi < 0.8, phi
    force = t.sample_now().top_force[0]
    assert abs(-force[1] - expected) < 5e-3 * expected
    # the intermediate value lies strictly between the dry and the submerged pulls
    p = t.params
    dry = expected + p.water_density * p.payload_volume * p.gravity * phi
    wet = dry - p.water_density * p.payload_volume * p.gravity
    assert wet < -force[1] < dry


def test_smooth_blend_of_the_payload_buoyancy():
    assert submerged_fraction(-1.0, 0.1) == 0.0 and submerged_fraction(1.0, 0.1) == 1.0
    assert submerged_fraction(0.0, 0.1) == pytest.approx(0.5)
    d = np.linspace(-0.06, 0.06, 121)
    phi = np.array([submerged_fraction(x, 0.1) for x in d])
    assert np.all(np.diff(phi) >= 0) and np.max(np.abs(np.diff(phi))) < 0.02


def descent(elements=(6, 24), integrator="rk4", dt=2e-5, run=2.0, rate=500, la0=3.0, **kw):
    """Line and payload in water, the top driven straight down at v = 1 m/s after a start
    at g (the line goes slack and snaps taut), la0 m above the water at the start and on
    for run + 1 s, the line damped as the scenarios' default (ζ = 0.02); VB-VFE with α = −v
    keeps the junction at the water line, the conventional ANCF (one element count) splits
    its elements there."""
    v, tau = 1.0, 0.1
    times = np.arange(0.0, run + 1.0001, 0.02)
    z = la0 - v * (times - tau * (1 - np.exp(-times / tau)))       # smooth start, then v
    top = np.c_[times, np.zeros_like(times), z]
    vb = len(elements) == 2
    extra = dict(length_a=la0, alpha=-v) if vb else {}
    if vb and integrator == "rk4":
        extra["step"] = "reanchored"
    t = Tether(TetherParams(length=10.0, elements=elements, dt=dt, top=top, water_level=0.0,
                            payload_drag_area=1e-3, payload_drag_coefficient=1.0,
                            integrator=integrator, **FLUOROCARBON, **WATER, **PAYLOAD,
                            **line_damping(0.02), **extra, **kw))
    initial.straight(t, 0.0)
    solve_equilibrium(t)
    out = t.run(run, rate)
    assert t.status == "ok", t.failure
    return t, out


@pytest.mark.slow
def test_descending_at_constant_speed_the_pull_is_the_closed_form():
    """The descent from 6 m: VB-VFE 12+18, its boundary moving at −v through the material,
    and the conventional ANCF 40 (fixed mesh, the water line split by quadrature), over the
    last second of 5.5 s: the mean pull within 0.5 % of the closed form weight − buoyancy
    − ½ρπD C_dt v² L_B − ½ρ C_d A v², L_B the unstretched wet length, and of each other
    within 0.5 %.  The line's own drag on the material's velocity is 5 % of the pull.
    The start at g makes the line go slack and snap taut, and the payload then rings on it
    (ζ = 0.02 decays in 1/(ζω₁) = 3.5 s): over 1.5–2 s the ringing is ±0.36 N, and a mean
    over that half second stood 2.6 % below the closed form in both methods."""
    p_run = 5.5
    t, out = descent(elements=(12, 18), run=p_run, la0=6.0)
    ref_t, ref = descent(elements=(40,), run=p_run, la0=6.0)
    window = out.t >= p_run - 1.0
    p = t.params
    v = 1.0
    pull = -out.top_force[window, 1].mean()
    ref_pull = -ref.top_force[window, 1].mean()
    # the unstretched wet length, from the conventional mesh's nodes (material points) where
    # the line crosses z = 0 (the junction of VB-VFE lags the water by v × the start's 0.1 s:
    # the loads follow the water line, not the junction)
    s_nodes = np.linspace(0.0, p.length, 41)
    wet = np.mean([p.length - np.interp(0.0, z[::-1], s_nodes[::-1])
                   for z in ref.positions[window, :, 1]])
    weight = (p.mass_per_length * p.length + p.payload_mass) * p.gravity
    buoyancy = p.water_density * p.gravity * (p.area * wet + p.payload_volume)
    line_drag = 0.5 * p.water_density * math.pi * p.diameter * p.water_drag_tangential * v**2 * wet
    payload_drag = 0.5 * p.water_density * p.payload_drag_coefficient * p.payload_drag_area * v**2
    closed = weight - buoyancy - line_drag - payload_drag
    assert line_drag > 0.04 * closed
    assert abs(pull / closed - 1) < 5e-3, (pull, closed)
    assert abs(ref_pull / closed - 1) < 5e-3, (ref_pull, closed)
    assert abs(pull / ref_pull - 1) < 5e-3, (pull, ref_pull)
    # and the whole line moves down at v
    vz = np.gradient(out.positions[window, -1, 1], out.t[window])
    assert abs(vz.mean() + v) < 0.002


def test_conventional_reference_splits_the_straddling_element_at_the_crossing():
    """Fixed-mesh ANCF (DESIGN §2.5): the element across the water line gets buoyancy by
    quadrature split at ξ_c; the static pull equals weight − ρ_w A g L_wet − payload buoyancy,
    and the VB-VFE tether with its junction on the same water line pulls the same."""
    from vbvfe_ros.model.tracking import crossing_arclength
    ancf = Tether(TetherParams(length=10.0, elements=(40,), dt=1e-5, top=(0.0, 4.1),
                               water_level=0.0, **FLUOROCARBON, **WATER, **PAYLOAD))
    initial.straight(ancf, 0.0)
    solve_equilibrium(ancf)
    sc = crossing_arclength(ancf, 0.0)
    assert abs(sc / 0.25 - round(sc / 0.25)) > 0.2          # the crossing is inside an element
    p = ancf.params
    expected = ((p.mass_per_length * p.length + p.payload_mass) * p.gravity
                - p.water_density * p.area * (p.length - sc) * p.gravity
                - p.water_density * p.payload_volume * p.gravity)
    pull = -ancf.sample_now().top_force[0, 1]
    assert abs(pull - expected) < 5e-3 * expected
    vb = Tether(TetherParams(length=10.0, elements=(16, 24), length_a=sc, dt=1e-5,
                             top=(0.0, 4.1), water_level=0.0, **FLUOROCARBON, **WATER,
                             **PAYLOAD))
    initial.straight(vb, 0.0)
    solve_equilibrium(vb)
    assert abs(-vb.sample_now().top_force[0, 1] - pull) < 1e-5 * pull


@pytest.mark.slow
def test_vbvfe_tracking_follows_the_conventional_reference_while_the_drone_descends():
    """The drone drifts sideways and descends 1 m at 0.2 m/s with the payload under water:
    VB-VFE 12 + 24 with water-line tracking against the conventional ANCF N = 60."""
    from vbvfe_ros.model import Samples
    from vbvfe_ros.model.tracking import WaterLineTracker, crossing_arclength
    times = np.arange(0.0, 9.01, 0.5)
    z = np.where(times < 1, 4.0, np.where(times < 6, 4.0 - 0.2 * (times - 1), 3.0))
    top = np.c_[times, 0.05 * times, z]
    kw = dict(length=10.0, dt=1e-5, top=top, water_level=0.0, payload_drag_area=5e-3,
              **FLUOROCARBON, **WATER, **PAYLOAD)
    ref = Tether(TetherParams(elements=(60,), **kw))
    initial.straight(ref, 0.0)
    solve_equilibrium(ref)
    vb = Tether(TetherParams(elements=(12, 24), length_a=crossing_arclength(ref, 0.0),
                             step="reanchored", **kw))
    initial.straight(vb, 0.0)
    solve_equilibrium(vb)
    rate, duration = 50, 8.0
    a = ref.run(duration, rate)
    tracker = WaterLineTracker(alpha_max=0.5)
    parts = [vb.sample_now()]
    for k in range(1, int(duration * rate) + 1):
        tracker.update(vb, 0.0)
        parts.append(vb.advance(np.array([k / rate])))
    b = Samples.concat(parts)
    assert ref.status == vb.status == "ok"
    eps = 100 * np.linalg.norm(a.positions[:, -1] - b.positions[:, -1], axis=1) / 10.0
    assert eps.max() < 2.0, eps.max()                          # % of L, tip (Eq. 25)
    force = np.abs(b.top_force[:, 1] - a.top_force[:, 1]) / np.abs(a.top_force[:, 1])
    assert force.max() < 0.05, force.max()
    # with the top's speed fed forward the junction stays on the water while the drone
    # descends: within 1 mm in the steady descent, 2 mm through its start and stop
    lag = np.abs(b.positions[:, vb.n_a, 1])
    assert lag[(b.t > 1.5) & (b.t < 6.0)].max() < 1e-3
    assert lag[b.t > 1.5].max() < 2e-3 and lag[-1] < 1e-3
    assert b.boundary[:, 0].min() < b.boundary[0, 0] - 0.9     # L_A followed 1 m of descent


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("whole", [True, False], ids=["vectorised", "element_by_element"])
def test_a_straight_line_in_a_uniform_flow_takes_the_morison_drag_of_its_length(d, whole):
    """A straight, unstretched line at rest in its mesh, moving at a uniform velocity V through
    a uniform current U: per unit length −½ρ D C_dn |u_n| u_n − ½ρπ D C_dt |u_t| u_t on
    u = V − U split along the tangent, so the position rows of the generalised force sum to
    L times that (the position shape functions sum to 1; Gauss is exact on a straight line),
    and the power the energy guard counts is its f · U + f · (V − U) over the length.  Both
    quadratures of the drag: the vectorised one over whole elements (_drag) and the
    element-by-element one (_drag_segment)."""
    from vbvfe_ros.model import _kernels as K
    rho, diam, cdn, cdt, length, ne = 1025.0, 2e-3, 1.2, 0.3, 6.0, 12
    if d == 3:
        tangent = np.array([0.3, -0.4, -0.866])
        vel, cur = np.array([0.7, 0.2, -0.3]), np.array([-0.2, 0.5, 0.1])
    else:
        tangent = np.array([0.5, -0.866])
        vel, cur = np.array([0.7, -0.3]), np.array([-0.2, 0.1])
    tangent /= np.linalg.norm(tangent)
    t = Tether(TetherParams(length=length, elements=(ne,), diameter=diam, density=1780.0,
                            youngs_modulus=1.3e9, dt=1e-5, dimension=d, top=(0.0,) * d,
                            current=tuple(cur), water_density=rho, water_drag_normal=cdn,
                            water_drag_tangential=cdt))
    s = np.linspace(0.0, length, ne + 1)
    t.q[0::2] = s[:, None] * tangent
    t.q[1::2] = tangent
    t.v[0::2] = vel
    t.v[1::2] = 0.0
    f = np.zeros_like(t.q)
    l = length / ne
    if whole:
        w = np.full((K.NW_ROWS, t.work.shape[1]), np.nan)
        K._node_arrays(t.q, w, 0, ne + 1, d)
        K._node_arrays(t.v, w, K.row_v(d), ne + 1, d)
        power = K._drag(t.q, t.v, t.P, w, 0, ne, l, 0.0, 0, 0.0, rho, cdn, cdt,
                        K.FLUID_WATER, f, True)
    else:
        power = sum(K._drag_segment(t.q, t.v, t.P, k, l, 0.0, 0, 0.0, 0.0, 1.0, rho, cdn, cdt,
                                    K.FLUID_WATER, f, True) for k in range(ne))
    u = vel - cur
    ut = (u @ tangent) * tangent
    un = u - ut
    per_length = (-0.5 * rho * diam * cdn * np.linalg.norm(un) * un
                  - 0.5 * rho * math.pi * diam * cdt * np.linalg.norm(ut) * ut)
    total = per_length * length
    assert np.linalg.norm(un) > 0.3 and np.linalg.norm(ut) > 0.3     # both parts matter
    np.testing.assert_allclose(f[0::2].sum(axis=0), total, rtol=1e-12,
                               atol=1e-12 * np.abs(total).max())
    assert power == pytest.approx(total @ cur + total @ u, rel=1e-12)
