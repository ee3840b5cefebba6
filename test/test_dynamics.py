"""Dynamics of the model core: analytic frequencies, the identity of VB-VFE at α = 0 with ANCF,
convergence rates in Δt, energy, and the paper's equations as printed."""
import math

import numpy as np
import pytest

from analytical import bounce_beta
from model_cases import FLUOROCARBON, model_one
from vbvfe_ros.model import Tether, TetherParams, element, solve_equilibrium, straight


def test_axial_bounce_of_a_hanging_tether_with_a_tip_mass():
    """ω = β √(E/ρ) / L with β tan β = m_tether / m_payload, within 1 %."""
    p = TetherParams(length=10.0, elements=(40,), dt=2e-5, bottom="payload",
                     payload_mass=1780.0 * math.pi * 1e-6 / 4 * 10.0, **FLUOROCARBON)
    t = Tether(p)
    straight(t, 0.0)
    solve_equilibrium(t)
    z_rest = t.positions[-1, 1]
    beta = bounce_beta(p.mass_per_length * p.length, p.payload_mass)
    s = t.node_arclength()
    amp = 2e-4                               # well inside the static stretch: stays in tension
    t.set_shape(t.positions - np.c_[0 * s, amp * np.sin(beta * s / p.length)],
                t.gradients - np.c_[0 * s, amp * beta / p.length * np.cos(beta * s / p.length)])
    out = t.run(1.0, 4000)
    assert t.status == "ok" and out.tension.min() > 0
    z = out.positions[:, -1, 1] - z_rest
    i = np.nonzero(np.diff(np.sign(z)))[0]
    crossings = out.t[i] + (out.t[i + 1] - out.t[i]) * z[i] / (z[i] - z[i + 1])
    omega = math.pi * (len(crossings) - 1) / (crossings[-1] - crossings[0])
    exact = beta * p.wave_speed / p.length
    assert len(crossings) > 20
    assert abs(omega - exact) / exact < 0.01, (omega, exact)


def test_vbvfe_at_alpha_zero_is_the_ancf_system():
    """Equal element lengths and α = 0: the same discrete system, to 1e-7 over 0.5 s."""
    ancf = model_one((40,), dt=1e-5)
    vb = model_one((20, 20), dt=1e-5, alpha=0.0, step="reanchored")
    a = ancf.run(0.5, 200)
    b = vb.run(0.5, 200)
    assert ancf.steps_taken == vb.steps_taken
    assert np.abs(a.positions - b.positions).max() / 10.0 < 1e-7
    np.testing.assert_allclose(b.tension, a.tension, rtol=0, atol=1e-7 * np.abs(a.tension).max())


def test_dimensional_and_dimensionless_agree_as_dt_shrinks():
    """Same ODE, two step schedules (fixed Δt, and Δt ∝ L_s): the gap closes with Δt."""
    gaps = []
    for dt in (4e-5, 2e-5, 1e-5):
        fixed = model_one((20, 20), dt=dt, alpha=0.2, step="fixed").run(0.3, 10)
        scaled = model_one((20, 20), dt=dt, alpha=0.2, step="reanchored").run(0.3, 10)
        gaps.append(np.abs(fixed.positions - scaled.positions).max())
    assert gaps[0] > gaps[1] > gaps[2]
    assert gaps[2] < gaps[0] / 16                 # at least second order on average
    assert gaps[2] < 1e-9 * 10.0


def test_rk4_converges_at_fourth_order():
    ref = model_one((10,), dt=2.5e-6).run(0.1, 10).positions
    dts = np.array([1.6e-4, 8e-5, 4e-5])
    err = [np.abs(model_one((10,), dt=dt).run(0.1, 10).positions - ref).max() for dt in dts]
    order = np.polyfit(np.log(dts), np.log(err), 1)[0]
    assert 3.6 < order < 4.4, (err, order)


def test_energy_is_conserved_at_alpha_zero():
    """Model I, α = 0, mean-length form: drift < 1e-4 of the peak kinetic energy over 5 s."""
    t = model_one((20, 20), dt=1e-5, alpha=0.0, step="reanchored")
    e0 = t.energy().sum()
    drift = 0.0
    kinetic = 0.0
    for k in range(1, 51):
        t.advance(np.array([0.1 * k]))
        e = t.energy()
        kinetic = max(kinetic, e[0])
        drift = max(drift, abs(e.sum() - e0))
    assert t.status == "ok" and kinetic > 0.01
    assert drift < 1e-4 * kinetic, (drift, kinetic)


def _eq21_residual(t, body_b_rows, vfe=3.0):
    """The printed Eq. (21) for body B, evaluated on the model's state and acceleration,
    re-anchored at the current time (μ_s = 1): rows of body B's interior nodes."""
    p = t.params
    la, lb, alpha = t.body_lengths()
    nb = t.n_b
    acc = t.accel()
    lbe = lb / nb
    trf = math.sqrt(p.density / p.youngs_modulus)
    ls, alpha_s = (la, alpha) if la <= lb else (lb, -alpha)
    tr0 = ls * trf                              # dt/dt* at the anchor
    alpha_i = -alpha                            # α_B
    # e, ė, ë of body B with slopes scaled by l_B (Eq. 4); l̈ = 0
    rows = slice(2 * t.n_a, 2 * t.n_nodes)
    q, v, a = t.q[rows].copy(), t.v[rows].copy(), acc[rows].copy()
    ld = alpha_i / nb
    e = q.copy()
    e[1::2] *= lbe
    ed = v.copy()
    ed[1::2] = ld * q[1::2] + lbe * v[1::2]
    edd = a.copy()
    edd[1::2] = 2 * ld * v[1::2] + lbe * a[1::2]
    # scaled: e* = e / L_B, t = T_R t*  (DESIGN §2.3; μ_s = 1, h = dt/dt* = T_R0, h' = 2 α_s* h)
    es = e / lb
    eds = tr0 * (ed / lb - alpha_i * e / lb**2)
    edds = 2 * alpha_s * trf * eds + tr0**2 * (edd - 2 * alpha_i * ed / lb
                                               + 2 * alpha_i**2 * e / lb**2) / lb
    lam = lb / ls
    ai, as_ = alpha_i * trf, alpha_s * trf
    le = 1.0 / nb
    dstar = p.diameter / lb
    gstar = p.density * lb * p.gravity / p.youngs_modulus
    res = np.zeros_like(es)
    scale = 0.0
    for k in range(nb):
        r = slice(2 * k, 2 * k + 4)
        ek = es[r]
        s = math.sqrt(np.sum(ek * (element.K_AXIAL @ ek)))
        eps = (s - le) / s                     # the mean-length form of ε_d (scale free)
        cg = np.zeros((4, 2))
        cg[:, 1] = element.LOAD
        terms = [element.MASS @ edds[r], (vfe * ai / lam - 2 * as_) * element.MASS @ eds[r],
                 ai**2 / lam**2 * element.MASS @ ek,
                 eps / (lam**2 * le**2) * element.K_AXIAL @ ek,
                 dstar**2 / (16 * lam**2 * le**4) * element.K_BEND @ ek, gstar / lam**2 * cg]
        res[r] += sum(terms)
        scale = max(scale, max(np.abs(x).max() for x in terms))
    return np.abs(res[body_b_rows]).max(), scale


@pytest.mark.parametrize("alpha", [0.2, -0.2])
def test_the_model_satisfies_eq21_as_printed(alpha):
    """Eq. (21), with its time-map and VFE coefficients, holds on the state the model steps
    (rows away from the junction, where no constraint force acts)."""
    t = model_one((20, 20), dt=1e-5, alpha=alpha, step="reanchored", vfe="paper")
    t.advance(np.array([0.2]))
    res, scale = _eq21_residual(t, slice(2, None))
    assert res < 1e-9 * scale, (res, scale)
    # the check has teeth: the VFE coefficient 3 μ α_i*/λ replaced by 2 μ α_i*/λ fails it
    wrong, _ = _eq21_residual(t, slice(2, None), vfe=2.0)
    assert wrong > 1e3 * res


@pytest.mark.slow
def test_paper_axial_form_blows_up_and_mean_length_does_not():
    """Eq. (17) as printed on model I (N = 40, Δt = 1e-5): the line blows up by itself (here
    at t ≈ 4.3 s, where the physics guard stops it: a node faster than the axial wave); the
    mean-length form, same run, stays within 0.1 % of its length."""
    runs = {}
    for axial in ("paper", "mean-length"):
        t = model_one((40,), dt=1e-5, axial=axial)
        out = t.run(5.0, 100)
        strain = np.abs(out.tension).max(axis=1) / t.params.axial_stiffness
        reach = np.linalg.norm(out.positions, axis=2).max(axis=1) / t.params.length
        runs[axial] = (t, strain, reach)
    paper, strain, reach = runs["paper"]
    assert paper.status == "diverged" and 3.0 < paper.t < 5.0, (paper.status, paper.t)
    assert "m/s" in paper.failure or "strain" in paper.failure, paper.failure
    mean, strain, reach = runs["mean-length"]
    assert mean.status == "ok"
    assert strain.max() < 1e-3 and reach.max() < 1.001


@pytest.mark.slow
def test_fig5_dimensionless_stays_accurate_where_dimensional_fails():
    """Fig. 5: L_A0 = L_B0 = 0.5 m, α = −0.02, 10 + 10, Δt = 1e-5 (dimensional: fixed; the
    dimensionless Δt shrinks with L_A).  A fine reference: fixed Δt = 4e-6."""
    kw = dict(length=1.0, alpha=-0.02)
    dim = model_one((10, 10), dt=1e-5, step="fixed", **kw)
    d = dim.run(22.0, 20)
    ref = model_one((10, 10), dt=4e-6, step="fixed", **kw).run(22.0, 20)
    scaled = model_one((10, 10), dt=1e-5, step="reanchored", **kw)
    s = scaled.run(22.0, 20)
    assert len(ref) == len(s) == 441
    eps = 100 * np.linalg.norm(s.positions[:, -1] - ref.positions[:, -1], axis=1) / 1.0
    assert scaled.status == "ok" and eps.max() < 1.0, eps.max()
    eps_dim = 100 * np.linalg.norm(d.positions[:, -1] - ref.positions[:len(d), -1], axis=1)
    failed = dim.status != "ok" and dim.t < 21.0
    assert failed or np.any(eps_dim[d.t < 21.0] > 5.0)


def test_ale_vfe_removes_the_first_order_error_of_the_paper_form():
    """Model I, α = 0.2, 2 s, against ANCF N = 80.  Eq. (16) as printed treats the nodes,
    which slide along the material, as material points: ε* grows to > 1 % of L (first order
    in α, see the sweep).  With the material's kinetic energy (vfe: ale) VB-VFE 20+20 is as
    close to the reference as ANCF 40 itself."""
    ref = model_one((80,), dt=5e-6).run(2.0, 10).positions[:, -1]

    def eps(t):
        return 100 * np.linalg.norm(t.run(2.0, 10).positions[:, -1] - ref, axis=1).max() / 10

    paper = model_one((20, 20), alpha=0.2, step="reanchored", vfe="paper")
    ale = model_one((20, 20), alpha=0.2, step="reanchored", vfe="ale")
    ale.set_material_rest()
    e_paper, e_ale, e_ancf = eps(paper), eps(ale), eps(model_one((40,)))
    assert e_paper > 1.0, e_paper
    assert e_ale < 0.1 * e_paper and e_ale < 1.5 * e_ancf, (e_ale, e_paper, e_ancf)


def test_a_material_at_rest_stays_at_rest_under_a_moving_boundary():
    """No gravity, a straight unstretched line at rest, the boundary sliding at α = 0.5 m/s:
    nothing physical happens.  With the material's kinetic energy (ale) the line stays at
    rest to round-off; Eq. (16) as printed (paper) makes spurious tension and moves the tip
    (2.7e-4 N and 0.9 µm in 1 s from these sliding velocities; 0.28 N and 6 mm from nodes
    started at rest)."""
    def run(vfe):
        t = Tether(TetherParams(length=10.0, elements=(20, 20), length_a=5.0, alpha=0.5,
                                dt=1e-5, step="reanchored", gravity=0.0, vfe=vfe,
                                **FLUOROCARBON))
        straight(t, 30.0)
        t.set_material_rest()
        out = t.run(1.0, 10)
        return (np.abs(out.tension).max(),
                np.linalg.norm(out.positions[-1, -1] - out.positions[0, -1]))

    tension, moved = run("ale")
    assert tension < 1e-6 and moved < 1e-9, (tension, moved)
    tension, moved = run("paper")                 # far above the round-off floor of ale
    assert tension > 1e-5 and moved > 1e-7, (tension, moved)
