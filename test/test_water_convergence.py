"""VB-VFE and the conventional ANCF converge to one answer on an air–water scene: the first
10 s of drone_lowering (the payload enters the water at 4.4 s, body B is born at 5.0 s and
elements move between the bodies as it grows), both methods at N = 15, 30, 60 against the
conventional ANCF at 240.

The scene is run without the line's added mass (C_a = 0).  With it, the two methods are two
models: VB-VFE's body B carries the added mass in its kinetic energy over a domain that
grows as line enters the water, so its equations carry the added mass's momentum across the
moving water line (of the order of C_a ρ_w A u v_n, u the speed of line entering, v_n its
normal velocity: 1e-4 N here); the conventional ANCF has M(t) q̈ = F, without it.  That
moves the payload 0.15 mm sideways by t = 15 s at every N (60, 120, 240: 1.8e-3 % of L);
with C_a = 0 the tips agree to within 5e-8 m: the one term in which they differ (see
docs/accuracy.md)."""
import dataclasses

import numpy as np
import pytest

from vbvfe_ros.scenario import load_scenario
from vbvfe_ros.simulation import Simulation

from model_cases import DRONE_SCENE

DURATION = 10.0
SIZES = (15, 30, 60)


def _run(formulation, n, added_mass=0.0):
    scenario = load_scenario(DRONE_SCENE)
    water = dataclasses.replace(scenario.water, added_mass=added_mass)
    if formulation == "ancf":
        method = dataclasses.replace(scenario.method, formulation="ancf", elements=(n,),
                                     initial_length_a=None, alpha=0.0, alpha_max=None,
                                     track_time=None)
    else:                                   # the scene's split, 4:1
        method = dataclasses.replace(scenario.method, elements=(n * 4 // 5, n // 5))
    sim = Simulation(dataclasses.replace(scenario, water=water, method=method))
    rate = scenario.output.rate
    out = sim.advance(np.arange(1, int(DURATION * rate) + 1) / rate)
    assert sim.status == "ok", sim.status
    return out, sim


@pytest.fixture(scope="module")
def errors():
    ref, _ = _run("ancf", 240)
    rows = {}
    for formulation in ("vb-vfe", "ancf"):
        for n in SIZES:
            out, sim = _run(formulation, n)
            tip = np.linalg.norm(out.positions[:, -1] - ref.positions[:, -1], axis=1).max()
            force = (np.linalg.norm(out.top_force - ref.top_force, axis=1)
                     / np.linalg.norm(ref.top_force, axis=1))
            rows[formulation, n] = (tip, force.max(), np.sqrt(np.mean(force ** 2)),
                                    [e[1] for e in sim.events])
    return rows


@pytest.mark.slow
def test_vbvfe_and_the_conventional_ancf_converge_to_one_answer(errors, capsys):
    with capsys.disabled():
        print("\nN, method, tip error (m), top force error max, rms (%), changes")
        for (formulation, n), (tip, fmax, frms, events) in sorted(errors.items()):
            print(f"  {n:3d} {formulation:7s} {tip:.3e} {100 * fmax:.4f} {100 * frms:.4f} "
                  f"{len(events)}")
    # VB-VFE met the bodies' changes it exists for: a birth and moves
    assert "birth" in errors["vb-vfe", 60][3] and "move" in errors["vb-vfe", 60][3]
    tips = np.array([errors["vb-vfe", n][0] for n in SIZES])
    rate = -np.polyfit(np.log(SIZES), np.log(tips), 1)[0]
    assert rate > 2.0, (rate, tips)                  # measured 2.5
    for n in SIZES:
        tip, fmax, frms, _ = errors["vb-vfe", n]
        tip_c, fmax_c, frms_c, _ = errors["ancf", n]
        # at equal N as close to the converged answer as the conventional ANCF
        assert tip < 1.25 * tip_c, (n, tip, tip_c)
        assert fmax < 1.05 * fmax_c and frms < 1.15 * frms_c, (n, fmax, fmax_c, frms, frms_c)
