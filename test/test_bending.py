"""Bending on the material curvature (tether.bending: curvature) against Exudyn and closed forms;
the energy of the material (Tether.energy) under a moving boundary; a soft hanging line against
its closed-form stretch."""
import dataclasses
import math

import numpy as np
import pytest

from model_cases import FLUOROCARBON, model_one
from test_implicit import _dense
from vbvfe_ros.model import Tether, TetherParams, initial, solve_equilibrium
from vbvfe_ros.model import _kernels as K
from vbvfe_ros.model.statics import static_residual
from vbvfe_ros.scenario import ScenarioError, parse_scenario

#: model 0 (L = 1.2 m, D = 0.05 m, ρ = 5540 kg/m³, E = 0.7 MPa, pivoted at the origin, released
#: horizontal at rest): the tip (x, z) in m at t = 0.1, 0.2, …, 1.0 s from Exudyn 1.13.6,
#: ObjectANCFCable2D (material curvature, pointwise axial strain), N = 160, its generalized-α
#: at Δt = 5e-5 (rebuilt by bench/exudyn_model0.py: N = 80 -> 160 moves it by 1.0e-4 % of L,
#: halving the step by 1.1e-4 % of L)
EXUDYN_MODEL0 = np.array(
    [[1.2000000, -0.0490408],
     [1.1864672, -0.1967920],
     [1.0858665, -0.4433287],
     [0.8555684, -0.7593846],
     [0.3789006, -1.3022456],
     [-0.3045663, -1.3075081],
     [-0.6807452, -1.0980551],
     [-0.8972532, -0.8281064],
     [-1.0661138, -0.5914956],
     [-1.2203371, -0.2415190]])
EXUDYN_TIMES = 0.1 * np.arange(1, 11)
MODEL0 = dict(length=1.2, diameter=0.05, density=5540.0, youngs_modulus=0.7e6, compression=True)


def _model0_tip_error(elements, bending, dt, **kw):
    """Max over EXUDYN_TIMES of |tip − Exudyn's| in % of L."""
    t = Tether(TetherParams(elements=elements, dt=dt, bending=bending, **MODEL0, **kw))
    initial.straight(t, 90.0)
    out = t.advance(EXUDYN_TIMES)
    assert t.status == "ok", t.failure
    return 100.0 * np.linalg.norm(out.positions[:, -1] - EXUDYN_MODEL0, axis=1).max() / 1.2


def test_model0_with_the_material_curvature_is_exudyns_answer():
    """35 % strain meets large curvature: with the material curvature the conventional ANCF
    (N = 20) is within 0.3 % of L of Exudyn's converged ObjectANCFCable2D over the whole
    second; the linear bending, stiffer by the stretch squared, is not."""
    assert _model0_tip_error((20,), "curvature", 2e-5) < 0.3
    assert _model0_tip_error((20,), "linear", 2e-5) > 0.3


def test_model0_curvature_vbvfe_unequal_bodies_is_exudyns_answer():
    """VB-VFE with two bodies of different element lengths (α = 0: no VFE error), N = 40."""
    assert _model0_tip_error((16, 24), "curvature", 1e-5, length_a=0.4) < 0.3


def _clamped_statics(t, load, steps=8):
    """Newton on static_residual + load(q, λ) with the top position and slope held, λ from
    1/steps to 1 (continuation); returns q."""
    q = t.q.copy()
    free = np.ones(q.shape, dtype=bool)
    free[0:2] = False                                   # clamped: top position and slope
    x = q[free]

    def resid(x, lam):
        qq = q.copy()
        qq[free] = x
        return (static_residual(t, qq) + load(qq, lam))[free]

    scale = 1.0
    for lam in np.arange(1, steps + 1) / steps:
        for _ in range(40):
            r = resid(x, lam)
            jac = np.empty((x.size, x.size))
            for j in range(x.size):
                h = 1e-7 * max(1.0, abs(x[j]))
                xp, xm = x.copy(), x.copy()
                xp[j] += h
                xm[j] -= h
                jac[:, j] = (resid(xp, lam) - resid(xm, lam)) / (2 * h)
            dx = np.linalg.solve(jac, -r)
            x = x + dx
            if np.abs(dx).max() < 1e-13 * scale:
                break
        else:
            raise AssertionError("clamped statics: no convergence")
    q[free] = x
    return q


@pytest.mark.parametrize("bending", ["linear", "curvature"])
def test_cantilever_tip_load_small_deflection(bending):
    """δ = P L³ / 3EI (a clamped cantilever, tip load P, its weight negligible), δ/L = 1e-3."""
    p = TetherParams(length=1.0, diameter=0.01, density=1e-6, youngs_modulus=1e9,
                     elements=(8,), dt=1e-5, gravity=0.0, bending=bending, compression=True)
    t = Tether(p)
    initial.straight(t, 90.0)
    ei = p.bending_stiffness
    force = 1e-3 * 3.0 * ei / p.length**3
    ib = 2 * t.n_elements

    def load(q, lam):
        f = np.zeros_like(q)
        f[ib, 1] = -lam * force
        return f

    q = _clamped_statics(t, load, steps=1)
    delta = -q[ib, 1]
    exact = force * p.length**3 / (3.0 * ei)
    assert abs(delta - exact) < 1e-3 * exact, (delta, exact)


def _tip_moment(moment, ib):
    """The generalised force of a moment M at the tip: −∂(−M θ)/∂r', θ = atan2(r'_z, r'_x)."""
    def load(q, lam):
        f = np.zeros_like(q)
        gx, gz = q[ib + 1]
        f[ib + 1] = lam * moment * np.array([-gz, gx]) / (gx * gx + gz * gz)
        return f
    return load


@pytest.mark.parametrize("bending", ["linear", "curvature"])
def test_a_tip_moment_bends_a_cantilever_into_the_arc_of_radius_ei_over_m(bending):
    """Pure bending: a tip moment M bends a straight clamped cantilever into a half circle of
    radius EI/M, its length unstretched (there is no axial force).  A thick soft beam
    (EI κ²/EA = 6e-3): the linear bending, whose energy ½ EI ∫|r''|² = ½ EI ∫ κ² |r'|² (+ the
    stretch gradient) falls as the line shortens, pulls it shorter; the material curvature
    does not."""
    p = TetherParams(length=1.0, diameter=0.1, density=1000.0, youngs_modulus=1e6,
                     elements=(16,), dt=1e-5, gravity=0.0, bending=bending, compression=True)
    t = Tether(p)
    initial.straight(t, 90.0)
    radius = p.length / math.pi
    ib = 2 * t.n_elements
    q = _clamped_statics(t, _tip_moment(p.bending_stiffness / radius, ib), steps=8)
    exact = np.array([0.0, 2.0 * radius])               # the half circle's tip, top at 0
    miss = np.linalg.norm(q[ib] - exact) / p.length
    if bending == "curvature":
        assert miss < 1e-4, miss
    else:
        assert miss > 1e-3, miss


@pytest.mark.parametrize("elements", [(20,), (8, 12)])
def test_generalized_alphas_curvature_tangent_is_the_derivative_of_the_force(elements):
    """Model 0 at 0.5 s (large curvature, 35 % strain), EA set to 0 so that the bending alone
    is compared: the β' part of Newton's matrix is −∂f/∂q by central differences."""
    t = Tether(TetherParams(elements=elements, length_a=0.5 if len(elements) == 2 else None,
                            dt=2e-5, bending="curvature", **MODEL0))
    initial.straight(t, 90.0)
    t.advance(np.array([0.5]))
    assert t.status == "ok"
    t.P[K.P_EA] = 0.0
    n = t.q.shape[0]
    t.accel()                                           # the body lengths into W
    band = np.zeros((2 * n, K.GA_BW + 1))
    K._ga_matrix(t.q, t.v, t.P, t.I, t.W, t.work, t.mass, 0.0, 0.0, band)
    mass = _dense(band)
    K._ga_matrix(t.q, t.v, t.P, t.I, t.W, t.work, t.mass, 1.0, 0.0, band)
    stiffness = _dense(band) - mass

    def force(q):
        f = np.zeros_like(q)
        K._element_forces(q, 0 * t.v, t.P, t.I, t.W, f, np.zeros(t.n_elements), t.work, False)
        return f.reshape(2 * n)

    free = np.arange(2, 2 * n)
    fd = np.zeros((2 * n, 2 * n))
    for j in free:
        dq = np.zeros(2 * n)
        dq[j] = 1e-7
        dq = dq.reshape(n, 2)
        fd[:, j] = -(force(t.q + dq) - force(t.q - dq)) / 2e-7
    sub = np.ix_(free, free)
    assert np.abs(stiffness[sub] - fd[sub]).max() < 1e-6 * np.abs(fd[sub]).max()


def test_curvature_force_is_the_gradient_of_its_energy():
    """One bent, stretched element: −∂U/∂q of Tether.energy() (central differences) is the
    force of the right-hand side."""
    t = Tether(TetherParams(length=2.0, diameter=0.05, density=1000.0, youngs_modulus=1e6,
                            elements=(1,), dt=1e-5, gravity=0.0, bending="curvature",
                            compression=True))
    rng = np.random.default_rng(7)
    q0 = np.array([[0.0, 0.0], [0.9, -0.8], [1.3, -1.9], [0.2, -1.3]]) + 0.1 * rng.standard_normal((4, 2))
    lens = np.zeros(K.NW)
    lens[0] = 2.0
    f = np.zeros((4, 2))
    K._element_forces(q0, np.zeros_like(q0), t.P, t.I, lens, f, np.zeros(1), np.zeros((36, 4)), False)
    grad = np.zeros_like(q0)
    t.v[:] = 0.0
    for i in range(4):
        for c in range(2):
            for sign in (1, -1):
                t.q[:] = q0
                t.q[i, c] += sign * 1e-6
                grad[i, c] += sign * t.energy()[1:].sum() / 2e-6
    np.testing.assert_allclose(f, -grad, rtol=1e-5, atol=1e-6 * np.abs(f).max())


def test_energy_is_conserved_in_an_undamped_fall_with_the_material_curvature():
    """Model 0 (N = 10), RK4 at Δt = 1e-5, 0.5 s: the energy drifts < 1e-5 of the peak kinetic
    energy."""
    t = Tether(TetherParams(elements=(10,), dt=1e-5, bending="curvature", **MODEL0))
    initial.straight(t, 90.0)
    e0 = t.energy().sum()
    drift = kinetic = 0.0
    for k in range(1, 11):
        t.advance(np.array([0.05 * k]))
        e = t.energy()
        kinetic = max(kinetic, e[0])
        drift = max(drift, abs(e.sum() - e0))
    assert t.status == "ok" and e[2] > 0.0
    assert drift < 1e-5 * kinetic, (drift, kinetic)


# --- the energy of the material -----------------------------------------------------------

def test_a_material_at_rest_under_a_moving_boundary_has_no_kinetic_energy():
    """α = 0.2: the VFE nodes slide along a straight line at rest; the material does not move,
    so its kinetic energy is 0 (the nodes' own velocities would give ½ m |l̇ j r'|²)."""
    t = model_one((20, 20), dt=1e-5, alpha=0.2)
    t.set_material_rest()
    assert np.abs(t.v).max() > 0.01
    assert t.energy()[0] < 1e-12 * t.params.mass_per_length * t.params.length * 9.81


@pytest.mark.slow
def test_the_material_energy_is_conserved_under_a_moving_boundary():
    """Model I in vacuum, undamped, VB-VFE (20, 20) at α = 0.2 m/s, 2 s: the material's energy
    drifts < 2e-4 of the peak kinetic energy (measured 3.5e-5); the energy with the mesh
    points' velocities drifts 0.3 %."""
    t = model_one((20, 20), dt=1e-5, alpha=0.2, step="reanchored")
    e0 = t.energy().sum()
    drift = kinetic = 0.0
    for k in range(1, 21):
        t.advance(np.array([0.1 * k]))
        e = t.energy()
        kinetic = max(kinetic, e[0])
        drift = max(drift, abs(e.sum() - e0))
    assert t.status == "ok" and kinetic > 0.01
    assert drift < 2e-4 * kinetic, (drift / kinetic)


# --- a soft hanging line --------------------------------------------------------------------

@pytest.mark.parametrize("elements", [(20,), (8, 12)])
def test_a_soft_line_with_a_payload_hangs_at_its_closed_form_stretch(elements):
    """A line hanging at rest with a payload: T(s) = m_p g + ρA g (L − s), so its stretched
    length is ∫₀ᴸ (1 + T/EA) ds = L + (m_p g L + ρA g L²/2)/EA.  E = 1e8 Pa: the stretch
    (6 % of L) is 1e9 × the solver's tolerance; the payload within 1e-6 of the stretch."""
    p = TetherParams(length=10.0, diameter=1e-3, density=1780.0, youngs_modulus=1e8,
                     elements=elements, length_a=4.0 if len(elements) == 2 else None,
                     dt=1e-5, bottom="payload", payload_mass=0.5)
    t = Tether(p)
    initial.straight(t, 0.0)
    solve_equilibrium(t)
    g = p.gravity
    stretch = (p.payload_mass * g * p.length + p.mass_per_length * g * p.length**2 / 2) \
        / p.axial_stiffness
    depth = -t.positions[-1, 1]
    assert stretch > 0.05 * p.length
    assert abs(depth - p.length - stretch) < 1e-6 * stretch, (depth - p.length, stretch)


def test_bending_key_is_validated_by_name():
    base = {"duration": 1.0, "tether": {"length": 1.2, "diameter": 0.05, "density": 5540.0,
                                        "youngs_modulus": 0.7e6, "bending": "curved"},
            "method": {"formulation": "ancf", "elements": [10], "dt": 1e-5}}
    with pytest.raises(ScenarioError, match=r"tether\.bending"):
        parse_scenario(base)
    base["tether"]["bending"] = "curvature"
    assert parse_scenario(base).tether.bending == "curvature"
    with pytest.raises(ValueError, match="bending"):
        Tether(TetherParams(elements=(4,), dt=1e-5, bending="cubic", **MODEL0))
