"""Velocity Verlet and the automatic step (ω_max by power iteration)."""
import numpy as np
import pytest

from model_cases import FLUOROCARBON, PAPER_BEAM, model_one
from vbvfe_ros.model import Tether, TetherParams, straight
from vbvfe_ros.scenario import load_scenario
from vbvfe_ros.scene import build_tether


def _verlet(elements=(10,), dt=1e-5, alpha=0.0):
    kw = dict(length_a=5.0, alpha=alpha, step="reanchored") if len(elements) == 2 else {}
    t = Tether(TetherParams(length=10.0, elements=elements, dt=dt, integrator="verlet",
                            **FLUOROCARBON, **PAPER_BEAM, **kw))
    straight(t, 30.0)
    return t


@pytest.mark.parametrize("elements, alpha", [((10,), 0.0), ((5, 5), 0.2)])
def test_verlet_converges_at_second_order(elements, alpha):
    """Second order also with the velocity-dependent VFE terms (α ≠ 0)."""
    ref = (model_one(elements, dt=2.5e-6, alpha=alpha, step="reanchored") if alpha
           else model_one(elements, dt=2.5e-6)).run(0.1, 10).positions
    dts = np.array([4e-5, 2e-5, 1e-5])
    err = [np.abs(_verlet(elements, dt, alpha).run(0.1, 10).positions - ref).max() for dt in dts]
    order = np.polyfit(np.log(dts), np.log(err), 1)[0]
    assert 1.8 < order < 2.3, (err, order)


def test_verlet_energy_error_stays_bounded():
    """Symplectic at α = 0: the energy error oscillates, without drift, at Δt = 1e-4."""
    t = _verlet((40,), dt=1e-4)
    e0 = t.energy().sum()
    errors, kinetic = [], 0.0
    for k in range(1, 101):
        t.advance(np.array([0.05 * k]))
        e = t.energy()
        kinetic = max(kinetic, e[0])
        errors.append(e.sum() - e0)
    errors = np.abs(errors)
    assert t.status == "ok" and errors.max() < 1e-6 * kinetic
    assert errors[50:].mean() < 3 * errors[:50].mean()          # no secular growth


@pytest.mark.parametrize("integrator", ["rk4", "verlet"])
def test_power_iteration_predicts_the_stability_limit(integrator):
    t = Tether(TetherParams(length=10.0, elements=(40,), dt=1e-5, integrator=integrator,
                            **FLUOROCARBON, **PAPER_BEAM))
    straight(t, 30.0)
    limit = t.stable_step(safety=1.0)
    assert 1.5e-4 < limit < 2.5e-4                               # RK4 2.29e-4 by bisection
    for factor, ok in ((0.9, True), (1.2, False)):
        run = Tether(TetherParams(length=10.0, elements=(40,), dt=factor * limit,
                                  integrator=integrator, **FLUOROCARBON, **PAPER_BEAM))
        straight(run, 30.0)
        run._next_check = np.inf            # the integrator itself, without the step check
        out = run.run(0.5, 20)
        reach = np.linalg.norm(out.positions[:, -1], axis=1).max() / 10.0
        assert (run.status == "ok" and reach < 1.01) == ok, (factor, run.status, reach)


@pytest.mark.parametrize("compression", [True, False])
def test_a_given_step_above_the_stability_limit_stops_the_run(compression):
    """A slack line does not blow up above the limit (compression has no stiffness to go
    unstable in): it chatters, bounded and wrong (RK4 at 1.5 × the limit: 0.25 m off at the
    tip, the tension 6× too high).  So the step is checked against the state's limit, and a
    given step above it stops the run, saying so; a step below it runs."""
    t = Tether(TetherParams(length=10.0, elements=(40,), dt=1e-5, compression=compression,
                            **FLUOROCARBON))
    straight(t, 30.0)
    limit = t.stable_step(safety=1.0)
    for factor, ok in ((0.9, True), (1.5, False)):
        run = Tether(TetherParams(length=10.0, elements=(40,), dt=factor * limit,
                                  compression=compression, **FLUOROCARBON))
        straight(run, 30.0)
        run.run(0.2, 20)
        assert (run.status == "ok") == ok, (factor, run.status)
        assert ok or ("stability limit" in run.failure and "method.dt" in run.failure)


def test_dt_auto_in_a_scenario():
    d = load_scenario("config/scenarios/model1_vbvfe_alpha0.1.yaml").to_dict()
    d["method"]["dt"] = "auto"
    d["method"]["integrator"] = "verlet"
    from vbvfe_ros.scenario import parse_scenario
    s = parse_scenario(d)
    assert s.method.dt == "auto" and parse_scenario(s.to_dict()) == s
    t = build_tether(s)
    assert t.params.integrator == "verlet"
    assert 0.7 * 2 / t.highest_frequency() < t.params.dt <= 0.8 * 2 / t.highest_frequency() * 1.01
    out = t.run(0.5, 20)
    assert t.status == "ok" and np.linalg.norm(out.positions[:, -1], axis=1).max() < 10.01
