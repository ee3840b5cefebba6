"""The drone lowering scene (config/scenarios/drone_lowering.yaml): VB-VFE with water-line
tracking and bodies that vanish and return, against the conventional ANCF with a fine mesh."""
import dataclasses

import numpy as np
import pytest

from vbvfe_ros.model.remesh import field_at
from vbvfe_ros.scenario import load_scenario
from vbvfe_ros.simulation import Simulation

from model_cases import DRONE_SCENE as SCENE

REFERENCE_ELEMENTS = 2      # × the scene's N, conventional ANCF, its own dt: auto
ENTRY = 2.0                 # s, the entry transient from the payload's touching the water


def _conventional(scenario, n):
    method = dataclasses.replace(scenario.method, formulation="ancf", elements=(n,),
                                 initial_length_a=None, alpha=0.0, alpha_max=None,
                                 track_time=None)
    return Simulation(dataclasses.replace(scenario, method=method))


@pytest.fixture(scope="module")
def runs(drone_scene):
    scenario, vb, out, _ = drone_scene
    n = sum(scenario.method.elements)
    ref = _conventional(scenario, REFERENCE_ELEMENTS * n)
    # the reference sampled at the VB-VFE's material points (its nodes at each sample)
    eps_worst = np.zeros(len(out))
    ref_out = []
    for i, t in enumerate(out.t):
        r = ref.advance(np.array([t]))
        ref_out.append(r)
        na, nb = out.bodies[i]
        la, lb = out.boundary[i, :2]
        length = scenario.tether.length
        if na and nb:
            s = np.r_[np.linspace(0, la, na + 1), la + np.linspace(0, lb, nb + 1)[1:]]
        else:
            s = np.linspace(0, length, n + 1)
        d = np.linalg.norm(out.positions[i] - field_at(ref.tether, s)[0], axis=1)
        eps_worst[i] = 100 * d.max() / length
    assert ref.status == "ok"
    from vbvfe_ros.model import Samples
    return scenario, vb, out, Samples.concat(ref_out), eps_worst


def _windows(scenario, out):
    """Entry and exit transients: from the payload touching the water to 2 s later (the
    buoyancy comes on within 0.15 s, the line nearly goes slack and snaps back), and 1 s
    either side of its leaving."""
    z = out.positions[:, -1, 1]
    wet = z < scenario.water.level_at(0.0)
    touch = out.t[np.argmax(wet)]
    leave = out.t[len(wet) - np.argmax(wet[::-1])]
    entry = (out.t >= touch) & (out.t <= touch + ENTRY)
    exit_ = (out.t >= leave - 1.0) & (out.t <= leave + 1.0)
    return touch, leave, entry, exit_


@pytest.mark.slow
def test_drone_lowering_against_the_fine_conventional_reference(runs, capsys):
    scenario, vb, out, ref, eps_worst = runs
    length = scenario.tether.length
    eps_tip = 100 * np.linalg.norm(out.positions[:, -1] - ref.positions[:, -1], axis=1) / length
    assert eps_tip.max() < 2.0 and eps_worst.max() < 2.0, (eps_tip.max(), eps_worst.max())
    touch, leave, entry, exit_ = _windows(scenario, out)
    err = (np.linalg.norm(out.top_force - ref.top_force, axis=1)
           / np.linalg.norm(ref.top_force, axis=1))
    steady = ~(entry | exit_)
    with capsys.disabled():
        print(f"\ndrone_lowering: eps* max {eps_tip.max():.3g} % (tip), {eps_worst.max():.3g} % "
              f"(worst node); top force error max {100 * err[steady].max():.3g} % outside the "
              f"transients, {100 * err[entry].max():.3g} % in the entry transient "
              f"[{touch:.2f}, {touch + ENTRY:.2f}] s, {100 * err[exit_].max():.3g} % in the exit "
              f"transient [{leave - 1:.2f}, {leave + 1:.2f}] s; events {vb.events}")
    assert err[steady].max() < 0.05, err[steady].max()
    # the transients are real: the slack at the touch (the pull nearly vanishes)
    assert np.linalg.norm(ref.top_force[entry], axis=1).min() < 0.2 * np.linalg.norm(
        ref.top_force[0])


@pytest.mark.slow
def test_bodies_vanish_and_return_and_the_junction_follows_the_water(runs):
    scenario, vb, out, _, _ = runs
    kinds = [e[1] for e in vb.events]
    assert kinds.count("birth") == 1 and kinds.count("absorption") == 1
    assert kinds.index("birth") < kinds.index("absorption")
    n = sum(scenario.method.elements)
    assert out.positions.shape[1] == n + 1 and out.tension.shape[1] == n
    two = (out.bodies[:, 0] > 0) & (out.bodies[:, 1] > 0)
    one = ~two
    assert two.any() and one[0] and one[-1]
    # one body in air: (L, 0); two bodies: L_A + L_B = L
    np.testing.assert_allclose(out.boundary[one, :2], [[10.0, 0.0]] * one.sum(), atol=0)
    np.testing.assert_allclose(out.boundary[two, 0] + out.boundary[two, 1], 10.0, atol=1e-12)
    np.testing.assert_array_equal(out.bodies.sum(axis=1), n)
    # the junction on the water line once caught up (1.5 s after the birth): within 0.1 % of
    # L throughout; within 1 mm while the drone's speed holds (3 s after each change of it,
    # 5 s after the birth: the integral action takes that long to take out the lag)
    k = out.bodies[:, 0]
    gap = np.abs(out.positions[np.arange(len(out)), k, 1] - scenario.water.level_at(0.0))
    born = out.t[np.argmax(two)]
    caught = two & (out.t > born + 1.5)
    speed_changes = np.array([0.5, 16.5, 22.5, 38.5])      # the ramp centres (scene file)
    steady = (caught & (out.t > born + 5.0)
              & np.all(np.abs(out.t[:, None] - speed_changes) > 3.0, axis=1))
    print(f"\njunction: max |z_J - h_w| {1e3 * gap[caught].max():.2f} mm after catching up, "
          f"{1e3 * gap[steady].max():.2f} mm at steady drone speed")
    assert gap[caught].max() < 1e-3 * scenario.tether.length, gap[caught].max()
    assert gap[steady].max() < 1e-3, gap[steady].max()
    # the bodies follow the water: B is longest (~6 m) while the drone hovers at 4 m
    assert 5.5 < out.boundary[two, 1].max() < 6.5


def test_drone_lowering_runs_faster_than_real_time():
    """The shipped scene through the Simulation past its first birth (~5 s), at dt: auto: the
    best of three fresh runs after one untimed run (which compiles), in the CPU time of this
    process (what another process on a loaded machine takes is not counted)."""
    import time
    scenario = load_scenario(SCENE)
    times = np.arange(1, 601) / 100
    Simulation(scenario).advance(times)
    ratios = []
    for _ in range(3):
        sim = Simulation(scenario)
        c0 = time.process_time()
        sim.advance(times)
        cpu = time.process_time() - c0
        assert sim.status == "ok" and [e[1] for e in sim.events][0] == "birth"
        ratios.append(sim.t / cpu)
    assert max(ratios) > 2.0, ratios
