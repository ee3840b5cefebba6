"""Hard flights (DESIGN §5): a line that goes slack and snaps, a 5 m/s water exit, waves, a
payload ringing on its line, and runs that go wrong.  Each asserts a physical fact against a
closed form, a conventional reference or a fine-step run of the same model, over the whole
run; the scenes are what a user writes (fluorocarbon line 10 m, 1 mm, payload 0.5 kg)."""
import math
from pathlib import Path

import numpy as np
import pytest

from vbvfe_ros.model import Tether, TetherParams, initial
from vbvfe_ros.model import _kernels as K
from vbvfe_ros.scenario import parse_scenario
from vbvfe_ros.simulation import Simulation

G = 9.81
LINE = {"length": 10.0, "diameter": 0.001, "density": 1780.0, "youngs_modulus": 1.3e9}
AREA = math.pi * LINE["diameter"] ** 2 / 4
PAYLOAD = {"type": "payload", "mass": 0.5, "volume": 2.0e-4, "drag_area": 0.005,
           "drag_coefficient": 1.0}
RHO_W = 1025.0


def _scene(top, duration, integrator="rk4", dt="auto", water=None, rate=1000, ancf=False,
           tether=None, bottom=None, initial_shape="equilibrium"):
    """A scenario dict: the line and payload above, hanging at rest from the top's first row;
    VB-VFE 20+20 tracking the water line (the default method), or the conventional ANCF 40
    (always without water: the line in air)."""
    d = {"duration": duration, "gravity": G, "tether": dict(LINE, **(tether or {})),
         "top": {"trajectory": top}, "bottom": dict(PAYLOAD, **(bottom or {})),
         "initial": {"shape": initial_shape}, "output": {"rate": rate}}
    if ancf:
        d["method"] = {"formulation": "ancf", "elements": [40], "integrator": integrator,
                       "dt": dt}
    else:
        d["method"] = {"formulation": "vb-vfe", "elements": [20, 20], "alpha": "track",
                       "integrator": integrator, "dt": dt}
    if water is not None:
        d["water"] = {"level": water}
    return d


def _run(d):
    sim = Simulation(parse_scenario(d))
    rate = d["output"]["rate"]
    out = sim.advance(np.arange(1, int(round(d["duration"] * rate)) + 1) / rate)
    return sim, out


def _pull(out):
    return np.linalg.norm(out.top_force, axis=1)


# --- slack and snap ------------------------------------------------------------------------
def _snap_top(drift=0.3, z0=12.0, hold=0.5, fall=1.0, brake=0.3, factor=1.5, end=3.0):
    """The drone hovers, drops at 1.5 g for a second (the payload falls at g: the line goes
    slack, the top runs 2.5 m into it), brakes to rest in 0.3 s and holds; the payload falls
    on and snaps the line taut about 0.4 s later.  Drifting sideways at `drift` m/s."""
    a = factor * G
    vf = a * fall
    rows = []
    for t in np.arange(0.0, end + 1e-9, 0.02):
        if t <= hold:
            z = z0
        elif t <= hold + fall:
            z = z0 - 0.5 * a * (t - hold) ** 2
        elif t <= hold + fall + brake:
            tau = t - hold - fall
            z = z0 - 0.5 * a * fall ** 2 - vf * tau + 0.5 * (vf / brake) * tau ** 2
        else:
            z = z0 - 0.5 * a * fall ** 2 - 0.5 * vf * brake
        rows.append([round(t, 6), drift * t, 0.0, z])
    return rows


SNAP = _snap_top()


def _momentum(tether):
    """The momentum (x, z) of the line and payload: ρA ∫ ṙ ds + m_p v_p (one body, the
    conventional ANCF: nodes are material points)."""
    from vbvfe_ros.model import element
    p = tether.params
    l = p.length / tether.n_elements
    out = []
    for c in (0, 1):
        v = tether.v[:, c]
        e_dot = np.stack([v[0:-2:2], l * v[1:-2:2], v[2::2], l * v[3::2]], axis=1)
        out.append(p.mass_per_length * l * float(np.sum(e_dot @ element.LOAD))
                   + p.payload_mass * v[-2])
    return np.array(out)


#: s: the window of the snap's impulse, and the times the payload's velocity is compared at
#: (on every sample grid)
SNAP_WINDOW = (1.7, 2.5)
SNAP_TIMES = (1.8, 1.9, 2.0, 2.1, 2.2, 2.3)
#: s: the pull a flight controller feels is the pull's mean over this window
PEAK_WINDOW = 0.05


def _snap_run(integrator, dt, rate, perturb=0.0):
    """The snap (conventional ANCF 40), stepped sample by sample at `rate`: (simulation,
    samples, the peak pull's PEAK_WINDOW mean, the impulse over SNAP_WINDOW, the payload's
    vertical velocity at SNAP_TIMES).  The pull's mean over any window comes from the
    momentum balance of line and payload, ΔP/Δt + W ẑ from the states at the window's ends
    (W their weight): the exact mean, not a quadrature of sampled pulls.  Sampled pulls carry
    the line's axial waves above any sample rate: the 50 ms mean of 1 kHz samples put the
    fine RK4 runs at Δt = 5e-6 and 1e-5 2.2 % apart, generalized-α's 2 ms run 4.6 % off
    them, where the momentum puts them 0.1 % apart and within 0.6 %.  perturb: the initial
    positions below the top × (1 + perturb) (a round-off's change, see snap_reference)."""
    sim = Simulation(parse_scenario(_scene(SNAP, 3.0, integrator=integrator, dt=dt,
                                           rate=rate, ancf=True)))
    sim.tether.q[2:] *= 1.0 + perturb
    n = int(round(3.0 * rate))
    times = np.arange(n + 1) / rate
    momentum = np.zeros((n + 1, 2))
    payload = np.zeros(n + 1)
    momentum[0] = _momentum(sim.tether)
    payload[0] = sim.tether.v[-2, 1]
    parts = []
    for k in range(1, n + 1):
        parts.append(sim.advance(times[k:k + 1]))
        if sim.status != "ok":
            break
        momentum[k] = _momentum(sim.tether)
        payload[k] = sim.tether.v[-2, 1]
    p = sim.tether.params
    weight = (p.mass_per_length * p.length + p.payload_mass) * p.gravity
    w = int(round(PEAK_WINDOW * rate))
    mean = (momentum[w:] - momentum[:-w]) / PEAK_WINDOW + np.array([0.0, weight])
    at = [int(round(t * rate)) for t in SNAP_TIMES]
    a, b = (int(round(t * rate)) for t in SNAP_WINDOW)
    impulse = momentum[b, 1] - momentum[a, 1] + weight * (b - a) / rate
    from vbvfe_ros.model import Samples
    return (sim, Samples.concat(parts), np.linalg.norm(mean, axis=1).max(), impulse,
            payload[at])


#: relative changes of the initial state at round-off (snap_reference)
ROUND_OFF = (-1e-15, 0.0, 1e-15)


@pytest.fixture(scope="module")
def snap_reference():
    """The snap with RK4 at Δt = 5e-6 (1/46 of its automatic step), 1 kHz samples: (peak
    pull, impulse, payload velocities), each the mean of three runs whose initial states
    differ at round-off (ROUND_OFF).  The peak pull is that sensitive: elements flip between
    slack and taut on round-off as the line snaps, and the same run at Δt = 1e-5 gives
    96.31–96.74 N for changes of 1e-15–1e-14 (the kernels' sums in another order moved it
    from 96.58 to 96.06 N).  Refined until it stops moving: at 1e-5 the three runs' mean
    peak pull is within 0.5 % of it, and each run's within 1 % of its mean."""
    refs = {}
    for dt in (5e-6, 1e-5):
        runs = []
        for eps in ROUND_OFF:
            sim, _, peak, impulse, velocity = _snap_run("rk4", dt, 1000, perturb=eps)
            assert sim.status == "ok", sim.tether.failure
            runs.append((peak, impulse, velocity))
        peaks = np.array([r[0] for r in runs])
        assert np.abs(peaks / peaks.mean() - 1).max() < 1e-2, peaks
        refs[dt] = (peaks.mean(), np.mean([r[1] for r in runs]),
                    np.mean([r[2] for r in runs], axis=0))
    assert abs(refs[1e-5][0] / refs[5e-6][0] - 1) < 5e-3, (refs[1e-5][0], refs[5e-6][0])
    return refs[5e-6]


@pytest.mark.slow
@pytest.mark.parametrize("integrator", ["rk4", "verlet", "generalized-alpha"])
def test_the_snap_peak_pull_is_within_5_percent_of_the_fine_step_run(snap_reference,
                                                                       integrator):
    """The peak pull (its 50 ms mean, _snap_run) after slack and snap, each integrator at
    dt: auto, against RK4 at Δt = 5e-6; a slack line never pushes (tension ≥ 0 at every
    sample).  Verlet diverged at the snap's onset (t = 1.87 s) before the automatic step
    took the snap margin (Tether._slack_margin): its highest frequency is 1.23 × the
    hanging line's; and again, stepped a sample at a time, when the kernel looked for a
    slack element only every 64 steps of a call.  Measured: RK4 −0.44 %, Verlet −0.06 %,
    generalized-α −0.32 %."""
    sim, out, peak, _, _ = _snap_run(integrator, "auto", 1000)
    assert sim.status == "ok", sim.tether.failure
    ref = snap_reference[0]
    assert ref > 80.0                       # the snap happened: ~20 × the hanging pull
    assert abs(peak / ref - 1) < 0.05, (peak, ref)
    assert out.tension.min() >= 0.0


@pytest.mark.slow
@pytest.mark.parametrize("step", [0.025, 0.01, 0.005, 0.002])
def test_generalized_alpha_at_any_step_is_within_5_percent_or_stops(snap_reference, step):
    """Sampled at one step a sample (so the samples do not cut the step), generalized-α's
    error control halves the steps that do not resolve the snap, or the run stops saying
    why.  Against the fine RK4 run: the impulse within 5 % (measured 0.05–0.4 %); the
    payload's velocity through the snap within 2 % of its swing (measured 0.3–0.5 %; without
    the error control 3.6–4.1 % at 10 and 25 ms); the peak pull within 5 % (measured
    0.1–1.5 %, the most at 25 ms, where the window starts only every step)."""
    rate = 1.0 / step
    sim, _, peak, impulse, velocity = _snap_run("generalized-alpha", step, rate)
    if sim.status != "ok":
        assert sim.tether.failure
        return
    ref_peak, ref_impulse, ref_velocity = snap_reference
    assert ref_impulse > 10.0               # the snap happened: 2 × the hanging line's W Δt
    assert abs(impulse / ref_impulse - 1) < 0.05, (impulse, ref_impulse)
    swing = np.ptp(ref_velocity)
    assert swing > 20.0                     # the payload falls at 13 m/s and rebounds at 12
    assert np.abs(velocity - ref_velocity).max() < 0.02 * swing, (velocity, ref_velocity)
    assert abs(peak / ref_peak - 1) < 0.05, (peak, ref_peak)


def test_generalized_alpha_halves_the_steps_its_error_estimate_refuses():
    """The error control at work, and only it: model I at 20 ms steps takes as many steps
    with the control off (ga_error 0) as with a tolerance the swing meets (1.0 of an
    element: only Newton halves); with one it does not meet (1e-6 of an element) the
    estimate refuses steps and they are halved.  (Without the
    control, the snap at 5 ms steps is 3 % to 12 % off in peak pull depending on round-off,
    a sign it is not resolved; with it, within 1 %.)"""
    import dataclasses
    from model_cases import FLUOROCARBON, PAPER_BEAM
    steps = {}
    for err in (0.0, 1.0, 1e-6):
        t = Tether(TetherParams(length=10.0, elements=(40,), dt=0.02, ga_error=err,
                                integrator="generalized-alpha", **FLUOROCARBON, **PAPER_BEAM))
        initial.straight(t, 30.0)
        t.run(1.0, 50)
        assert t.status == "ok"
        steps[err] = t.steps_taken
    assert steps[0.0] == steps[1.0] >= 50, steps
    assert steps[1e-6] > 2 * steps[0.0], steps


def test_a_slack_line_does_not_push_and_the_paper_beam_does():
    """Slack phase of the snap (the top falling at 1.5 g into its line), fine step: the line
    carries no compression and pulls nothing; the paper's beam (compression: true) pushes."""
    short = [r for r in SNAP if r[0] <= 1.0]
    sim, out = _run(_scene(short, 1.0, dt=2e-5, ancf=True, rate=200))
    assert sim.status == "ok", sim.tether.failure
    slack = out.t > 0.62                     # the payload lags the top by then
    assert out.tension.min() >= 0.0
    assert np.abs(out.top_force[slack]).max() < 0.05
    sim, out = _run(_scene(short, 1.0, dt=2e-5, ancf=True, rate=200,
                           tether={"compression": True}))
    assert out.tension.min() < -0.5, out.tension.min()


# --- water crossings and waves ---------------------------------------------------------------
def _climb(z0=4.0, z1=14.0, speed=5.0, start=0.5, ramp=0.1, end=3.0):
    """The drone climbs from z0 to z1 at `speed` (reached in `ramp` s), pulling its payload
    out of the water."""
    rows = []
    for t in np.arange(0.0, end + 1e-9, 0.01):
        tau = max(t - start, 0.0)
        z = z0 + (speed * (tau - ramp / 2) if tau > ramp else speed * tau ** 2 / (2 * ramp))
        rows.append([round(t, 6), 0.0, 0.0, min(z, z1)])
    return rows


@pytest.mark.slow
def test_a_5_m_s_water_exit_follows_the_conventional_reference():
    """The payload pulled out of the water at 5 m/s (its drag pulls 67 N), then the drone
    stops and the line goes slack: VB-VFE with the tracker (default method) against the
    conventional ANCF, which splits every element at the water line, over the whole run: the
    top force within 2 % of the peak, the junction tracking the water line."""
    runs = {}
    for ancf in (False, True):
        d = _scene(_climb(), 3.0, water=0.0, rate=200)
        if ancf:
            d["method"] = {"formulation": "ancf", "elements": [40], "dt": "auto"}
        sim, out = _run(d)
        assert sim.status == "ok", sim.tether.failure
        assert out.tension.min() >= 0.0
        runs[ancf] = out
    vb, ref = runs[False], runs[True]
    force, ref_force = _pull(vb), _pull(ref)
    assert ref_force.max() > 60.0
    assert np.abs(force - ref_force).max() < 0.02 * ref_force.max()
    two = (vb.bodies[:, 0] > 0) & (vb.bodies[:, 1] > 0)
    junction = vb.positions[two, vb.bodies[two, 0], 1]
    assert two.sum() > 100 and np.abs(junction).max() < 0.15      # m from the water line


def test_the_loads_follow_the_water_line_not_the_bodies():
    """A VB-VFE line whose junction is off the water line (body B reaching 0.6 m above it, or
    body A 0.6 m below it) gets the loads of the conventional ANCF, whose elements are split
    at the crossing: buoyancy and drag on what is under water, air drag on the rest, on
    every row (the added mass stays with body B)."""
    water = dict(water_level=0.0, water_density=RHO_W, water_drag_normal=1.2,
                 water_drag_tangential=0.008, air_density=1.2, air_drag_normal=1.0,
                 air_drag_tangential=0.01)
    common = dict(length=10.0, diameter=1e-3, density=1780.0, youngs_modulus=1.3e9, dt=1e-5,
                  top=(0.0, 4.0), **water)
    rng = np.random.default_rng(7)
    for offset in (0.6, -0.6):
        ancf = Tether(TetherParams(elements=(40,), **common))
        vb = Tether(TetherParams(elements=(16, 24), length_a=4.0, **common))
        for t in (ancf, vb):
            initial.straight(t, 25.0)
            t.q[0::2, 1] += offset * math.cos(math.radians(25.0))   # move it up or down
        v = 0.3 * rng.standard_normal(ancf.v.shape)
        forces = []
        for t in (ancf, vb):
            t.v[:] = v
            lens = np.zeros(K.NW)
            K._body_lengths(0.0, t.P, t.I, t.sch_t, t.sch_la, t.sch_alpha, lens)
            f = np.zeros_like(t.q)
            K._element_forces(t.q, t.v, t.P, t.I, lens, f, t.tension, t.work, False)
            forces.append(f)
        np.testing.assert_allclose(forces[1], forces[0], rtol=0,
                                   atol=1e-9 * np.abs(forces[0]).max())


@pytest.mark.parametrize("integrator", ["rk4", "generalized-alpha"])
def test_under_waves_the_hover_pull_holds_the_quasi_static_closed_form(integrator):
    """Waves 0.5 m high at 0.5 Hz over a hovering drone, the payload 6 m under: the pull
    follows weight − buoyancy of the payload and of the wet line, m_p g − ρ_w V g + ρA g L −
    ρ_w A g L_wet(t), within 0.5 % over the whole run (the wet length changes it by
    0.13 %); the junction stays on the water line.  Generalized-α at its automatic 10 ms
    step: 0.027 % at the default method.newton_tol 1e-10 (0.89 % at 1e-8: Newton's
    leftover adds up over the steps)."""
    times = np.arange(0.0, 10.0 + 1e-9, 0.02)
    heights = 0.5 * np.sin(2 * np.pi * 0.5 * times)
    level = np.c_[times, heights].tolist()
    sim, out = _run(_scene([[0.0, 0.0, 0.0, 4.0], [1.0, 0.0, 0.0, 4.0]], 10.0, integrator,
                           water=level, rate=100))
    assert sim.status == "ok", sim.tether.failure
    h = np.interp(out.t, times, heights)
    wet = h - out.positions[:, -1, 1]
    closed = (PAYLOAD["mass"] * G - RHO_W * PAYLOAD["volume"] * G
              + LINE["density"] * AREA * G * LINE["length"] - RHO_W * AREA * G * wet)
    pull = -out.top_force[:, 1]
    assert np.abs(pull / closed - 1).max() < 5e-3, np.abs(pull / closed - 1).max()
    junction = out.positions[np.arange(len(out.t)), out.bodies[:, 0], 1]
    assert np.abs(junction - h).max() < 0.01
    # the junction's height above the water line, as published (/tether/boundary[5])
    assert np.abs(out.boundary[:, 5] - (junction - h)).max() < 1e-9


# --- damping ---------------------------------------------------------------------------------
def _ringing(ratio):
    """The payload (no drag of its own) lowered at 0.5 m/s into the water, the drone stopping
    within 50 ms at t = 2 s with the payload 2 m under: the line rings axially.  Returns the
    pull after the stop, the times, and the first axial mode's ω₁."""
    rows = [[0.0, 0.0, 0.0, 9.0]]
    for t in np.arange(0.5, 2.0 + 1e-9, 0.05):
        rows.append([round(t, 6), 0.0, 0.0, 9.0 - 0.5 * (t - 0.25)])
    rows.append([2.05, 0.0, 0.0, rows[-1][3] - 0.0125])
    rows.append([6.0, 0.0, 0.0, rows[-1][3]])
    sim, out = _run(_scene(rows, 6.0, water=0.0, rate=500, bottom={"drag_area": 0.0},
                           tether={"damping_ratio": ratio}))
    assert sim.status == "ok", sim.tether.failure
    from vbvfe_ros.model import first_axial_frequency
    omega = first_axial_frequency(LINE["youngs_modulus"] * AREA, LINE["length"],
                                  LINE["density"] * AREA, PAYLOAD["mass"])
    after = out.t > 2.2
    return out.t[after], _pull(out)[after], omega


def _fitted_ratio(t, force, omega):
    """ζ from the decay of the peaks of the ringing about its mean: ln(peak) falls at ζ ω."""
    x = force - force[-200:].mean()
    peaks = [k for k in range(1, len(x) - 1) if x[k] > x[k - 1] and x[k] >= x[k + 1]
             and x[k] > 0]
    slope = np.polyfit(t[peaks], np.log(x[peaks]), 1)[0]
    return -slope / omega, len(peaks)


@pytest.mark.slow
def test_the_ringing_after_the_payload_enters_the_water_decays_at_the_set_ratio():
    """tether.damping_ratio is the first axial mode's damping ratio: fitted from the decay of
    the ringing after the stop, within 15 % (the line's own drag and its mass along the mode
    add the rest); without damping it rings on (fitted ratio below 0.005)."""
    t, force, omega = _ringing(0.05)
    fitted, peaks = _fitted_ratio(t, force, omega)
    assert peaks >= 5
    assert abs(fitted / 0.05 - 1) < 0.15, fitted
    t, force, omega = _ringing(0.0)
    fitted, _ = _fitted_ratio(t, force, omega)
    assert fitted < 0.005, fitted


# --- runs that go wrong ----------------------------------------------------------------------
def test_a_run_past_the_strain_a_line_survives_stops_saying_what_where_and_when():
    """A 50 kg payload hanging on a line soft enough to stretch past 100 % (the scenario
    layer refuses it; the model is asked directly): the run stops at its last good sample,
    the status says diverged and the failure names the strain, the element and the time;
    nothing after it is returned."""
    ea = 5e8 * AREA
    t = Tether(TetherParams(length=10.0, diameter=1e-3, density=1780.0, youngs_modulus=5e8,
                            elements=(40,), dt=2e-5, top=(0.0, 12.0), bottom="payload",
                            payload_mass=50.0))
    initial.straight(t, 0.0)
    out = t.run(2.0, 100)
    assert t.status == "diverged"
    assert "strain" in t.failure and "element" in t.failure and "t = " in t.failure, t.failure
    assert 50 < len(out.t) < 200 and np.isfinite(out.positions).all()
    assert (out.tension / ea).max() <= 1.0
    assert 50.0 * G > ea                          # it cannot hold the payload


def _flight(integrator, bottom):
    """The payload on its line in air (no material damping), the drone flying sideways at
    2 m/s for 2 s and bobbing ±0.5 m: 10 s at 100 Hz."""
    rows = [[round(t, 3), 2.0 * min(max(t - 0.5, 0.0), 2.0), 0.0, 12.0 + 0.5 * math.sin(t)]
            for t in np.arange(0.0, 10.0 + 1e-9, 0.05)]
    d = _scene(rows, 10.0, integrator=integrator, ancf=True, rate=100,
               tether={"damping_ratio": 0.0}, bottom=bottom)
    return Simulation(parse_scenario(d))


def test_the_energy_guard_counts_the_work_at_the_top():
    """Without drag or damping the line's energy (Tether.energy: kinetic, strain, bending,
    gravity) changes by the work the drone does at the top, counted by the kernel step by
    step (−pull · top velocity): within 1 % of that work over the flight (measured 0.08 %
    with RK4, 0.04 % with Verlet; generalized-α takes out 1.7 % of it, as its ρ∞ does)."""
    for integrator in ("rk4", "verlet"):
        sim = _flight(integrator, {"drag_area": 0.0})
        e0 = sim.tether.energy().sum()
        sim.advance(np.arange(1, 1001) / 100)
        assert sim.status == "ok", sim.tether.failure
        work = sim.tether.W[K.W_E_WORK]
        assert work > 1.0                       # the drone lifts and swings its payload
        gained = sim.tether.energy().sum() - e0 - work
        assert abs(gained) < 1e-2 * work, (integrator, gained, work)


def _wet_flight(integrator, formulation, waves, payload_drag=0.0):
    """The payload 5 m under still water or 0.3 m waves at 0.5 Hz (the level from a table), the
    drone flying sideways at 2 m/s for 2 s and bobbing ±0.5 m; no drag on the line in either
    medium, none on the payload unless given, no material damping: 10 s at 100 Hz.  VB-VFE
    20+20 tracking the water line, or the conventional ANCF 40 split at it."""
    rows = [[round(t, 3), 2.0 * min(max(t - 0.5, 0.0), 2.0), 0.0, 9.0 + 0.5 * math.sin(t)]
            for t in np.arange(0.0, 10.0 + 1e-9, 0.05)]
    level = 4.0
    if waves:
        level = [[round(t, 3), 4.0 + 0.3 * math.sin(math.pi * t)]
                 for t in np.arange(0.0, 10.0 + 1e-9, 0.02)]
    d = _scene(rows, 10.0, integrator=integrator, rate=100, water=level,
               tether={"damping_ratio": 0.0}, bottom={"drag_area": payload_drag})
    d["water"].update({"drag_normal": 0.0, "drag_tangential": 0.0})
    d["air"] = {"density": 0.0}
    if formulation == "ancf":
        d["method"] = {"formulation": "ancf", "elements": [40], "integrator": integrator,
                       "dt": "auto"}
    return Simulation(parse_scenario(d))


@pytest.mark.parametrize("case", ["vb-vfe still", "vb-vfe waves", "ancf waves"])
def test_in_water_the_line_s_energy_changes_by_the_work_of_the_top_and_of_the_level(case):
    """In water the line's energy (Tether.energy: the kinetic energy with the added mass, the
    potential of weight and buoyancy by position, the payload's buoyancy Φ(depth) of its
    smooth submerged fraction) changes by the work of the drone at the top and, in waves, by
    the level's (its move changes the buoyancy's potential), both counted by the kernel step
    by step: within 1 % of the largest work at every 0.1 s of the flight (measured 0.12–0.17 %
    with RK4; without the level's work 19 %, without the payload's buoyancy 48 %)."""
    formulation, water = case.split()
    sim = _wet_flight("rk4", formulation, water == "waves")
    tether = sim.tether
    e0 = tether.energy().sum()
    gained, work = [], []
    for s in range(100):
        sim.advance(np.arange(10 * s + 1, 10 * s + 11) / 100)
        assert sim.status == "ok", sim.tether.failure
        work.append(tether.W[K.W_E_WORK])
        gained.append(tether.energy().sum() - e0 - work[-1])
    assert sim.tether is tether                 # one model throughout: one count
    scale = np.abs(work).max()
    assert scale > 1.0                          # the drone lifts and swings the payload
    assert np.abs(gained).max() < 1e-2 * scale, (case, np.abs(gained).max(), scale)


@pytest.mark.parametrize("integrator", ["rk4", "generalized-alpha"])
def test_in_water_energy_gained_without_work_stops_the_run_saying_so(integrator):
    """The payload's drag turned around in water (a sign error: it pushes along the velocity),
    in still water and in waves alike: the run stops with status diverged and says energy was
    gained without work at the top, while its strain stays far from what the other guards
    watch (the guard watched only in air before: it ran on, status ok)."""
    for waves in (False, True):
        sim = _wet_flight(integrator, "vb-vfe", waves, payload_drag=5e-5)
        sim.tether.P[K.P_PCD] *= -1.0
        out = sim.advance(np.arange(1, 1001) / 100)
        assert sim.status == "diverged", (waves, sim.status)
        assert sim.tether.failure.startswith("energy gained without work at the top"), \
            sim.tether.failure
        assert len(out.t) < 1000 and np.isfinite(out.positions).all()
        assert (out.tension / (LINE["youngs_modulus"] * AREA)).max() < 0.02


@pytest.mark.parametrize("integrator", ["rk4", "generalized-alpha"])
def test_under_a_wind_or_a_current_energy_gained_without_work_stops_the_run_saying_so(
        integrator):
    """The payload's drag turned around (it pushes along its velocity relative to the fluid)
    in a 3 m/s wind (air of 1.225 kg/m³, the line's own drag on) and in a 0.5 m/s current:
    the run stops with status diverged and the energy guard's message (2.8–3.2 J gained at
    t = 5.3–8.2 s), its strain (1.2–1.3 %, 0.7–0.8 %) far from what the other guards watch.  The
    guard watches such scenes (before, it looked away from them and both runs went on,
    status ok) and counts the drag's work (test_3d.py: the balance in a current), a loss of
    the wrong sign not as one."""
    wind = _flight(integrator, {"drag_area": 0.05, "drag_coefficient": 1.0})
    wind.tether.P[K.P_AIR_RHO] = 1.225
    wind.tether.P[K.P_ACDN] = 1.2
    wind.tether.set_wind([3.0, 0.0])
    current = _wet_flight(integrator, "vb-vfe", False, payload_drag=5e-5)
    current.tether.set_current([0.5, 0.0])
    for name, sim in (("wind", wind), ("current", current)):
        sim.tether.P[K.P_PCD] *= -1.0
        out = sim.advance(np.arange(1, 1001) / 100)
        assert sim.status == "diverged", (name, sim.status)
        assert sim.tether.failure.startswith("energy gained without work at the top"), \
            (name, sim.tether.failure)
        assert len(out.t) < 1000 and np.isfinite(out.positions).all()
        assert (out.tension / (LINE["youngs_modulus"] * AREA)).max() < 0.02, name


SCENARIOS = sorted(p.name for p in (Path(__file__).parent.parent / "config" / "scenarios")
                   .glob("*.yaml"))


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_shipped_scenario_runs_its_first_quarter_second_with_no_guard_tripping(name):
    """The shipped scenarios as they are, for 0.25 s: status ok.  The energy guard once held
    the paper's weightless model II (a beam released from a sine deflection, 1.7e-4 J of
    strain energy) to an absolute 1e-9 J and stopped it at t = 0.17 s."""
    from vbvfe_ros.scenario import load_scenario
    d = load_scenario(Path(__file__).parent.parent / "config" / "scenarios" / name).to_dict()
    d["duration"] = 0.25
    sim, out = _run(d)
    assert sim.status == "ok", (name, sim.tether.failure)
    assert np.isfinite(out.positions).all()


@pytest.mark.parametrize("integrator", ["rk4", "generalized-alpha"])
def test_energy_gained_without_work_at_the_top_stops_the_run_saying_so(integrator):
    """The payload's drag turned around (a sign error: it pushes along the velocity, in air
    of 1.225 kg/m³): the swing grows with no work at the top to pay for it.  The run stops
    with status diverged, the failure says energy was gained without work at the top, since
    when and when; its strain and speed stayed far from what the other guards watch (it
    would otherwise run on, status ok)."""
    sim = _flight(integrator, {"drag_area": 0.05, "drag_coefficient": 1.0})
    sim.tether.P[K.P_AIR_RHO] = 1.225
    sim.tether.P[K.P_PCD] *= -1.0
    out = sim.advance(np.arange(1, 1001) / 100)
    assert sim.status == "diverged"
    assert sim.tether.failure.startswith("energy gained without work at the top"), \
        sim.tether.failure
    assert "since t = 0 s" in sim.tether.failure and "at t = " in sim.tether.failure
    assert 300 < len(out.t) < 1000 and np.isfinite(out.positions).all()
    assert (out.tension / (LINE["youngs_modulus"] * AREA)).max() < 0.02


# --- statics ---------------------------------------------------------------------------------
def test_statics_refuses_a_floating_payload_with_the_reason(tmp_path, capsys):
    """A payload lighter than the water it displaces, hanging from a drone 4 m above the
    water: there is no static shape of a taut line (the paper's beam found a column pushing
    the drone up by 15 N).  The runner refuses it in one line naming initial.shape, with the
    net lift, and writes nothing; a payload that sinks still starts in equilibrium."""
    import yaml
    from vbvfe_ros import runner
    d = _scene([[0.0, 0.0, 0.0, 4.0], [1.0, 0.0, 0.0, 4.0]], 1.0, water=0.0, rate=100,
               bottom={"volume": 2e-3})
    src, out = tmp_path / "float.yaml", tmp_path / "float.mcap"
    src.write_text(yaml.safe_dump(d))
    assert runner.main(["run", str(src), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "initial.shape" in err[0] and "floats" in err[0], err
    lift = float(err[0].split("lifts ")[1].split(" N")[0])
    expected = RHO_W * 2e-3 * G - 0.5 * G - (LINE["density"] - RHO_W) * AREA * G * 6.0
    assert abs(lift / expected - 1) < 0.01, (lift, expected)
    assert not out.exists()
    sim, samples = _run(_scene([[0.0, 0.0, 0.0, 4.0], [1.0, 0.0, 0.0, 4.0]], 0.1, water=0.0,
                               rate=100))
    assert sim.status == "ok" and samples.tension.min() > 0.0


def test_a_drone_that_starts_to_bob_and_drifts_gives_verlet_and_rk4_one_flight():
    """The payload hanging at rest under a drone that starts to bob ±0.8 m at once (0.8 m/s
    from rest: the line goes slack and taut again) and drifts sideways at 1 m/s from 0.5 s,
    the default damping (ζ = 0.02) and drag: Verlet and RK4, each at its dt: auto, fly it
    to the end with the payload within 1 mm of each other at every sample (measured
    4.1e-5 m run alone and 1.2e-4 m in a clean clone's suite, both in the slack phase; why
    the two runs differ is not known).  With the dashpot's limit at h (c/L) gᵀM⁻¹g ≤ 1,
    Verlet diverged (strain 1.21 at t = 0.41 s)."""
    rows = [[round(t, 3), 1.0 * min(max(t - 0.5, 0.0), 2.0), 0.0, 9.0 + 0.8 * math.sin(t)]
            for t in np.arange(0.0, 10.0 + 1e-9, 0.05)]
    tips = {}
    for integrator in ("verlet", "rk4"):
        sim, out = _run(_scene(rows, 10.0, integrator=integrator, ancf=True, rate=100))
        assert sim.status == "ok", (integrator, sim.tether.failure)
        assert out.tension.min() >= 0.0 and out.tension.min() == 0.0     # it went slack
        tips[integrator] = out.positions[:, -1]
    assert np.abs(tips["verlet"] - tips["rk4"]).max() < 1e-3


@pytest.mark.parametrize("dt", ["auto", 1e-4])
def test_a_heavy_payload_dropped_on_its_unstretched_line_stays_finite(dt):
    """50 kg released on the 1 mm line hanging straight and unstretched (an element at rest
    length is taut or slack by its last bit), with the default damping (ζ = 0.02: c = 29
    N s): where taut and slack elements alternate the line's dashpot would act on single
    light nodes, 1e5 1/s, far beyond the step; held to what the step takes, the run is
    finite and never pushes (it diverged within 64 steps before)."""
    d = _scene([[0.0, 0.0, 0.0, 12.0], [1.0, 0.0, 0.0, 12.0]], 0.3, dt=dt, rate=100,
               bottom={"mass": 50.0}, initial_shape="straight", ancf=True)
    sim, out = _run(d)
    assert sim.status == "ok", sim.tether.failure
    assert np.isfinite(out.positions).all() and out.tension.min() >= 0.0
    pull = _pull(out)
    assert pull[-1] > 10.0 and np.all(np.diff(pull[5:]) > 0.0)     # taking up the load
