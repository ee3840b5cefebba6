"""Generalized-α (method.integrator: generalized-alpha): the banded Newton algebra, its
analytic Jacobian, second-order convergence, the numerical damping set by ρ∞, and the
air–water physics at steps far beyond the explicit stability limit."""
import dataclasses
import math

import numpy as np
import pytest

from model_cases import FLUOROCARBON, model_one
from test_media import PAYLOAD, WATER, _static_pull, descent
from vbvfe_ros.model import Tether, TetherParams, initial, solve_equilibrium
from vbvfe_ros.model import _kernels as K


def _implicit(tether, **kw):
    """The same tether and state, stepped by generalized-α."""
    t = Tether(dataclasses.replace(tether.params, integrator="generalized-alpha", **kw))
    t.q[:] = tether.q
    t.v[:] = tether.v
    return t


def _dense(band):
    nd = band.shape[0]
    a = np.zeros((nd, nd))
    for i in range(nd):
        for j in range(K.GA_BW + 1):
            if i - j >= 0:
                a[i, i - j] = a[i - j, i] = band[i, j]
    return a


def test_the_band_ldl_solves_what_numpy_solves():
    rng = np.random.default_rng(1)
    nd = 44
    band = np.zeros((nd, K.GA_BW + 1))
    for i in range(nd):
        for j in range(1, K.GA_BW + 1):
            if i - j >= 0:
                band[i, j] = rng.uniform(-1.0, 1.0)
        band[i, 0] = 2.0 * K.GA_BW + rng.uniform(0.0, 1.0)     # diagonally dominant: SPD
    fac = np.zeros((nd + 2 * K.GA_BW, K.GA_BW + 1))
    assert K._band_ldl(band, fac)
    b = rng.standard_normal((nd // 2, 2))
    x = b.copy()
    K._band_solve(fac, x)
    assert np.allclose(x.reshape(nd), np.linalg.solve(_dense(band), b.reshape(nd)),
                       rtol=1e-12, atol=1e-13)
    band[5, 0] = -1.0                                           # not positive definite
    assert not K._band_ldl(band, fac)


def _swinging_payload(elements=(8, 24), water=True):
    length_a = 4.0 if len(elements) == 2 else None
    media = dict(water_level=0.0, **WATER) if water else {}
    t = Tether(TetherParams(length=10.0, elements=elements, length_a=length_a, dt=1e-3,
                            top=(0.0, 4.0), integrator="generalized-alpha",
                            **FLUOROCARBON, **media, **PAYLOAD))
    initial.straight(t, 20.0)
    t.advance(np.array([0.3]))                    # swinging, stretched, in both media
    return t


@pytest.mark.parametrize("elements, water", [((40,), False), ((40,), True), ((8, 24), True)])
def test_newtons_matrix_is_the_mass_and_the_tangent_stiffness(elements, water):
    """A payload swinging on a line in air, or across the water (conventional: the split
    mass of the straddling element; VB-VFE: bodies A and B), every element in tension.
    Without the drag (γ' = 0): β' = 0 gives the mass matrix of the right-hand side
    (M̃ q̈ = f on the free rows), and the β' part is −∂f/∂q by central differences.  Left
    out of the matrix, so not compared: the negative geometric stiffness of a compressed
    element, and the buoyancy moving with the crossing (the conventional reference's, and
    VB-VFE's where the junction is off the water line: the nodes either side of it)."""
    t = _swinging_payload(elements, water)
    assert t.tension.min() > 0.0
    n = t.q.shape[0]
    P, I, W = t.P, t.I, t.W
    a = t.accel()                                 # also leaves the body lengths in W
    band = np.zeros((2 * n, K.GA_BW + 1))
    K._ga_matrix(t.q, t.v, P, I, W, t.work, t.mass, 0.0, 0.0, band)
    mass = _dense(band)

    def force(q, v=t.v):
        f = np.zeros_like(q)
        K._element_forces(q, v, P, I, W, f, np.zeros(t.n_elements), t.work, False)
        return f.reshape(2 * n)

    free = np.arange(2, 2 * n)                    # the top position is prescribed
    crossing = np.arange(0)
    if water and len(elements) == 2:              # interleaved unknowns 4j..4j+3 of node j
        crossing = np.arange(4 * (t.n_a - 1), 4 * (t.n_a + 2))
    f0 = force(t.q)
    assert np.allclose((mass @ a.reshape(2 * n))[free], f0[free],
                       atol=1e-9 * np.abs(f0).max())
    if water and len(elements) == 1:
        return
    K._ga_matrix(t.q, t.v, P, I, W, t.work, t.mass, 1.0, 0.0, band)
    stiffness = _dense(band) - mass
    fd = np.zeros((2 * n, 2 * n))
    for j in free:
        dq = np.zeros(2 * n)
        dq[j] = 1e-7
        dq = dq.reshape(n, 2)                     # at rest: the drag, of v, drops out
        fd[:, j] = -(force(t.q + dq, 0 * t.v) - force(t.q - dq, 0 * t.v)) / 2e-7
    compared = np.setdiff1d(free, crossing)
    sub = np.ix_(compared, compared)
    assert np.abs(stiffness[sub] - fd[sub]).max() < 1e-6 * np.abs(fd[sub]).max()


def test_generalized_alpha_converges_at_second_order():
    """A soft (1.3 MPa) pendulum of 4 elements, whose axial waves the steps resolve: the tip
    error against RK4 at 1e-5 s falls 4× a halving of the step, for ρ∞ = 1 and 0.5."""
    soft = dict(FLUOROCARBON, youngs_modulus=1.3e6)

    def pendulum(dt, integrator, **kw):
        t = Tether(TetherParams(length=10.0, elements=(4,), dt=dt, integrator=integrator,
                                **soft, **kw))
        initial.straight(t, 30.0)
        return t

    ref = pendulum(1e-5, "rk4").run(2.0, 50).positions[:, -1]
    for rho in (1.0, 0.5):
        err = [np.abs(pendulum(h, "generalized-alpha", rho_inf=rho).run(2.0, 50)
                      .positions[:, -1] - ref).max() for h in (5e-3, 2.5e-3, 1.25e-3)]
        ratios = np.array(err[:-1]) / np.array(err[1:])
        assert np.all((3.6 < ratios) & (ratios < 4.4)), (rho, err, ratios)


def test_rho_inf_sets_the_numerical_damping():
    """Model I, N = 40, Δt = 5 ms (27× the RK4 limit): ρ∞ = 1 keeps the energy to 1e-5 over
    5 s; smaller ρ∞ take more out of it (the unresolved axial and bending chatter)."""
    drift = {}
    for rho in (1.0, 0.8, 0.0):
        t = _implicit(model_one((40,), dt=5e-3), rho_inf=rho)
        e0 = t.energy().sum()
        t.run(5.0, 20)
        assert t.status == "ok"
        drift[rho] = (t.energy().sum() - e0) / abs(e0)
    assert abs(drift[1.0]) < 1e-5, drift
    assert drift[0.0] < drift[0.8] < 0.0, drift
    assert drift[0.0] < -3e-5, drift


def test_a_step_beyond_newton_is_halved_and_the_run_goes_on():
    """Δt = 0.2 s: Newton does not converge from the predictor on some steps; those are
    rolled back and halved, and the pendulum still keeps its length."""
    t = _implicit(model_one((40,), dt=0.2))
    out = t.run(5.0, 5)
    assert t.status == "ok"
    assert t.steps_taken > 5.0 / 0.2                       # some steps were halved
    reach = np.linalg.norm(out.positions[:, -1], axis=1)
    # the tip's distance from the pivot against RK4 at Δt = 1e-4 (its swing bends the line:
    # 9.895 m at t = 5 s), within 1 % at every sample
    ref = model_one((40,), dt=1e-4).run(5.0, 5)
    ref_reach = np.linalg.norm(ref.positions[:, -1], axis=1)
    assert np.all(reach < 10.0 * 1.001)
    assert np.abs(reach / ref_reach - 1).max() < 0.01, np.abs(reach / ref_reach - 1).max()


def test_hanging_at_rest_in_water_stays_at_the_static_pull_with_large_steps():
    t = Tether(TetherParams(length=10.0, elements=(8, 24), length_a=4.0, dt=0.05,
                            top=(0.0, 4.0), water_level=0.0, integrator="generalized-alpha",
                            **FLUOROCARBON, **WATER, **PAYLOAD))
    initial.straight(t, 0.0)
    solve_equilibrium(t)
    expected, _ = _static_pull(t)
    out = t.run(2.0, 10)
    assert t.status == "ok"
    assert np.abs(-out.top_force[:, 1] / expected - 1).max() < 5e-3
    assert np.abs(out.positions - out.positions[0]).max() < 1e-6


def test_descending_in_water_with_a_moving_boundary_at_250_times_the_explicit_step():
    """test_media's descent (the top driven down at 1 m/s, α = −1 m/s) at Δt = 5 ms instead
    of RK4's 20 µs: the VFE and ALE terms, the drag and the added mass are on the right-hand
    side, not in Newton's matrix.  Once steady the pull is within 1 % of RK4's on the mean
    and the payload follows the RK4 run within 1 mm (the start, where the top accelerates at
    g and the line goes slack, differs by a few mm)."""
    t, out = descent(integrator="generalized-alpha", dt=5e-3, rate=100)
    ref_t, ref = descent(rate=100)
    window = out.t >= 1.5
    pull = -out.top_force[window, 1]
    ref_pull = -ref.top_force[window, 1]
    assert abs(pull.mean() / ref_pull.mean() - 1) < 0.01, (pull.mean(), ref_pull.mean())
    tip = np.abs(out.positions[window, -1] - ref.positions[window, -1]).max()
    assert tip < 1e-3, tip


def test_an_outside_change_of_the_state_restarts_the_algorithmic_acceleration():
    t = _implicit(model_one((10,), dt=5e-3))
    t.run(0.5, 20)
    assert t._ga_current()
    t.v[5] += 0.1
    assert not t._ga_current()
    t.advance(np.array([t.t + 0.05]))
    assert t.status == "ok" and t._ga_current()


def test_explicit_only_questions_are_refused_for_the_implicit_integrator():
    t = _implicit(model_one((10,), dt=5e-3))
    with pytest.raises(ValueError, match="implicit"):
        t.stable_step()
    with pytest.raises(ValueError, match="rho_inf"):
        _implicit(model_one((10,), dt=5e-3), rho_inf=1.5)


def test_an_implicit_recording_is_analysed_against_an_explicit_reference(tmp_path):
    """The runner records model I stepped by generalized-α at 5 ms; vbvfe-analyze's reference
    (RK4, ANCF 80) cannot take that step, so it steps at 0.4 × its own limit.  The tip is
    within 0.05 % of L of it over 1 s (the N = 40 model's own error at 0.5 s is 6e-3 %)."""
    from vbvfe_ros import runner
    from vbvfe_ros.analysis import analyse_recording
    from vbvfe_ros.scenario import load_scenario, parse_scenario
    d = load_scenario("config/scenarios/model1_ancf.yaml").to_dict()
    d["duration"], d["output"]["rate"] = 1.0, 50
    d["method"].update(integrator="generalized-alpha", dt=5e-3, rho_inf=0.8)
    rec = tmp_path / "ga.mcap"
    assert runner.run_scenario(parse_scenario(d), rec)["status"] == "ok"
    r = analyse_recording(rec)
    assert r["reference"]["elements"] == 80
    assert r["reference"]["dt"] < 1e-4                       # RK4's limit at N = 80: 1.1e-4
    assert 0.0 < r["summary"]["eps_star_max"] < 0.05, r["summary"]


def test_newtons_tolerance_bounds_the_drift_of_many_small_steps():
    """The drone lowering scene in air (the first 4 s: one body, descending and drifting, the
    conventional ANCF 60) at 1 ms steps against RK4 at dt: auto: Newton's leftover each step
    (method.newton_tol × L) adds up over the steps.  At 1e-8 the pull drifts 1.04 % off; at
    the default 1e-10, 0.066 %, in the same two iterations a step (measured).  The scenario
    key reaches the kernel, and only generalized-α takes it."""
    from vbvfe_ros.scenario import ScenarioError, load_scenario, parse_scenario
    from vbvfe_ros.simulation import Simulation

    from model_cases import DRONE_SCENE
    base = load_scenario(DRONE_SCENE).to_dict()
    base["duration"] = 4.0
    base["method"] = {"formulation": "ancf", "elements": [60]}

    def run(**method):
        d = dict(base, method=dict(base["method"], **method))
        sim = Simulation(parse_scenario(d))
        out = sim.advance(np.arange(1, 401) / 100)
        assert sim.status == "ok", sim.tether.failure
        return sim, np.linalg.norm(out.top_force, axis=1)

    _, ref = run(integrator="rk4", dt="auto")
    sim, loose = run(integrator="generalized-alpha", dt=1e-3, newton_tol=1e-8)
    assert sim.tether.P[K.P_GA_TOL] == 1e-8
    sim, tight = run(integrator="generalized-alpha", dt=1e-3)
    assert sim.tether.P[K.P_GA_TOL] == 1e-10
    assert sim.tether.newton_stats()["iterations_per_step"] < 2.5
    assert np.max(np.abs(tight / ref - 1)) < 2e-3
    assert np.max(np.abs(loose / ref - 1)) > 5e-3          # the drift the tolerance bounds
    for bad, words in (({"integrator": "rk4", "newton_tol": 1e-10}, "generalized-alpha"),
                       ({"integrator": "generalized-alpha", "newton_tol": 0.0}, "> 0")):
        with pytest.raises(ScenarioError, match="method.newton_tol") as err:
            parse_scenario(dict(base, method=dict(base["method"], **bad)))
        assert words in str(err.value)
