"""Benchmark of the air–water scene: VB-VFE with water-line tracking against the conventional
fixed-mesh ANCF (elements split at the crossing, mass matrix refactorised every evaluation),
side by side in one run, at equal element count, with the error of each against a fine
conventional reference.

    python bench/bench_water.py [--quick] [--out bench/results_water.md]

Scene 1: a 0.5 kg payload (0.2 L) under water on 10 m of fluorocarbon line; the top drifts
sideways at 0.05 m/s and descends 1 m at 0.2 m/s, then holds.  RTF = simulated s per wall s.

Scene 2, drone_lowering (config/scenarios/drone_lowering.yaml): the payload goes into the water
and out again, so VB-VFE's bodies are born, exchange elements and are absorbed.  Through the
Simulation (what the runner and the node use), at dt: auto: VB-VFE with tracking (elements
moving between the bodies, and without moving them), the conventional ANCF at equal N and at
smaller N, all against the conventional ANCF with 2N elements.
"""
import argparse
import datetime
import os
import platform
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from common import MODEL_ONE_LINE, write_report  # noqa: E402
import dataclasses  # noqa: E402
import vbvfe_ros.simulation as simulation  # noqa: E402
from vbvfe_ros.scenario import load_scenario  # noqa: E402
from vbvfe_ros.model import Samples, Tether, TetherParams, initial, solve_equilibrium  # noqa
from vbvfe_ros.model.tracking import WaterLineTracker, crossing_arclength  # noqa: E402

LINE = MODEL_ONE_LINE
SCENE = dict(water_level=0.0, water_density=1025.0, water_drag_normal=1.2,
             water_drag_tangential=0.008, added_mass=1.0, bottom="payload", payload_mass=0.5,
             payload_volume=2e-4, payload_drag_area=5e-3)


def top_path():
    t = np.arange(0.0, 10.01, 0.5)
    z = np.where(t < 1, 4.0, np.where(t < 6, 4.0 - 0.2 * (t - 1), 3.0))
    return np.c_[t, 0.05 * t, z]


def conventional(n, dt):
    t = Tether(TetherParams(elements=(n,), dt=dt, top=top_path(), **LINE, **SCENE))
    initial.straight(t, 0.0)
    solve_equilibrium(t)
    return t


def vbvfe(na, nb, dt, length_a):
    t = Tether(TetherParams(elements=(na, nb), length_a=length_a, dt=dt, step="reanchored",
                            top=top_path(), **LINE, **SCENE))
    initial.straight(t, 0.0)
    solve_equilibrium(t)
    return t


def run(tether, duration, rate, track):
    tracker = WaterLineTracker(alpha_max=0.5) if track else None
    parts = [tether.sample_now()]
    w0 = time.perf_counter()
    if tracker is None:
        parts.append(tether.advance(np.arange(1, int(duration * rate) + 1) / rate))
    else:
        for k in range(1, int(duration * rate) + 1):
            tracker.update(tether, 0.0)
            parts.append(tether.advance(np.array([k / rate])))
    wall = time.perf_counter() - w0
    assert tether.status == "ok"
    return Samples.concat(parts), duration / wall


DRONE = os.path.join(HERE, "..", "config", "scenarios", "drone_lowering.yaml")


def drone_run(elements=None, topology=None, vb_scale=1):
    """The drone scene through a Simulation: VB-VFE as shipped (elements=None; vb_scale
    multiplies its element counts), or the conventional ANCF with `elements`; topology:
    AirWaterTether options.  Returns the samples, RTF (stepping), steps, the simulation."""
    scenario = load_scenario(DRONE)
    if elements is None and vb_scale != 1:
        method = dataclasses.replace(scenario.method, elements=tuple(
            vb_scale * e for e in scenario.method.elements))
        scenario = dataclasses.replace(scenario, method=method)
    if elements is not None:
        method = dataclasses.replace(scenario.method, formulation="ancf", elements=(elements,),
                                     initial_length_a=None, alpha=0.0, alpha_max=None,
                                     track_time=None)
        scenario = dataclasses.replace(scenario, method=method)
    sim = simulation.Simulation(scenario, topology=topology)
    rate = scenario.output.rate
    times = np.arange(1, int(round(scenario.duration * rate)) + 1) / rate
    w0 = time.perf_counter()
    out = sim.advance(times)
    wall = time.perf_counter() - w0
    assert sim.status == "ok", sim.status
    return out, sim.t / wall, sim.steps_taken, sim


ADDED_MASS_NOTE = (
    "The tip: VB-VFE's ε* is the same at every N (60, 120, 240) because the two methods are "
    "two models in one term. VB-VFE's body B holds the added mass in its kinetic energy over "
    "a domain that grows as line enters the water, so its equations carry the added mass's "
    "momentum across the moving water line (of the order of C_a ρ_w A u v_n, u the speed of "
    "line entering, v_n its normal velocity: 1e-4 N here); the conventional ANCF solves "
    "M(t) q̈ = F without it. It moves the payload 0.15 mm sideways by t = 15 s. With "
    "C_a = 0 the tips agree to within 5e-8 m and both converge to one answer at rate 2.5 in N "
    "(test/test_water_convergence.py); see docs/accuracy.md.")


def _force_error(out, ref):
    return (np.linalg.norm(out.top_force - ref.top_force, axis=1)
            / np.linalg.norm(ref.top_force, axis=1))


def drone_section():
    scenario = load_scenario(DRONE)
    n = sum(scenario.method.elements)
    # the neutral reference: both methods refined to 4N, their agreement stated
    ref, ref_rtf, ref_steps, _ = drone_run(elements=4 * n)
    check, check_rtf, _, _ = drone_run(vb_scale=4)
    agree = _force_error(check, ref)
    agree_tip = 100 * np.linalg.norm(check.positions[:, -1] - ref.positions[:, -1], axis=1) / 10
    print(f"reference: ANCF {4 * n} against VB-VFE {4 * n}: top force {100 * agree.max():.4f} %"
          f", tip {agree_tip.max():.2e} % of L", flush=True)
    z = ref.positions[:, -1, 1]
    wet = z < scenario.water.level_at(0.0)
    touch = ref.t[np.argmax(wet)]
    leave = ref.t[len(wet) - np.argmax(wet[::-1])]
    transient = ((ref.t >= touch) & (ref.t <= touch + 2.0)) | (np.abs(ref.t - leave) <= 1.0)
    rows = []
    cases = [(f"VB-VFE {2 * n}, tracking, elements move", None, None, 2),
             (f"conventional ANCF {2 * n}", 2 * n, None, 1),
             (f"VB-VFE {n}, tracking, elements move (ratio 1.5)", None, None, 1),
             (f"VB-VFE {n}, tracking, no element moves", None, {"ratio": 1e9}, 1),
             (f"conventional ANCF {n}", n, None, 1),
             (f"conventional ANCF {n * 2 // 3}", n * 2 // 3, None, 1),
             (f"conventional ANCF {n // 2}", n // 2, None, 1)]
    for name, elements, topo, scale in cases:
        out, rtf, steps, sim = drone_run(elements, topo, scale)
        eps = 100 * np.linalg.norm(out.positions[:, -1] - ref.positions[:, -1], axis=1) / 10.0
        err = _force_error(out, ref)
        changes = len(sim.events)
        born = [e[3][1] for e in sim.events if e[1] == "birth"]
        rows.append((name, rtf, steps, eps.max(), 100 * err[~transient].max(),
                     100 * err[transient].max(), 100 * err.max(), changes,
                     born[0] if born else 0))
        print(f"{name:44s} RTF {rtf:6.2f} steps {steps:7d} eps* {eps.max():.2e} % force "
              f"{100 * err[~transient].max():.3f} % / {100 * err[transient].max():.3f} % "
              f"changes {changes}", flush=True)
    lines = [
        "",
        "## drone_lowering (bodies born, moved and absorbed)",
        "",
        f"`config/scenarios/drone_lowering.yaml`, {scenario.duration:g} s simulated, through "
        "the Simulation (runner/node path), dt: auto (0.8 × the RK4 limit at the start; VB-VFE "
        "then keeps that Courant number on its shortest element), the line's default damping "
        "(ζ = 0.02). **Reference: neutral**, both methods refined to 4N: the conventional ANCF "
        f"with {4 * n} elements (RTF {ref_rtf:.2f}, {ref_steps} steps) and VB-VFE "
        f"{'+'.join(str(4 * e) for e in scenario.method.elements)} (RTF {check_rtf:.2f}) agree "
        f"to {100 * agree.max():.4f} % in the top force and {agree_tip.max():.1e} % of L at the "
        "tip over the whole run; every error below is against the conventional one of the two. "
        "Tip ε* (Eq. 25) max; top force error max outside / inside the transients (entry: 2 s "
        f"from the payload's touching the water at {touch:.2f} s; exit: ±1 s around its leaving "
        f"at {leave:.2f} s) and over the whole run; changes of topology (births, moves, "
        "absorptions).",
        "",
        "| model | RTF | steps | tip ε* max (% of L) | top force error max (%), outside | inside transients | whole run | changes |",
        "|---|---|---|---|---|---|---|---|",
    ]
    lines += [f"| {a} | {b:.2f} | {c} | {d:.2e} | {e:.3f} | {f:.3f} | {g:.3f} | {h} |"
              for a, b, c, d, e, f, g, h, _ in rows]
    vb2, conv2, vb, fixed, conv = rows[:5]
    us = [scenario.duration / r[1] / r[2] * 1e6 for r in rows]
    lines += [
        "",
        f"At equal N = {n}: VB-VFE's top force error is {vb[6]:.3f} % against the conventional "
        f"ANCF's {conv[6]:.3f} % over the whole run ({vb[4]:.3f} % against {conv[4]:.3f} % "
        f"outside the transients); it runs {vb[1] / conv[1]:.2f}× the conventional ANCF's "
        f"speed ({vb[2] / conv[2]:.2f}× its steps, {us[2]:.1f} against {us[4]:.1f} µs a step). "
        f"At N = {2 * n}: {vb2[6]:.3f} % against {conv2[6]:.3f} %, "
        f"{vb2[1] / conv2[1]:.2f}× the speed.",
        "",
        f"Moving elements: without it, body B keeps the {fixed[8]} elements it was born with "
        "while it grows to 6 m and body A's elements shrink with L_A, so the step shrinks: "
        f"{fixed[2] / vb[2]:.2f}× the steps, {fixed[1] / vb[1]:.2f}× the speed, with a force "
        f"error of {fixed[6]:.3f} % against {vb[6]:.3f} % (whole run). A move re-meshes both "
        "bodies; each new element is put at the old line's strain (remesh.restretch), without "
        "which a move jolted the pull by 0.03–0.2 % and VB-VFE 60 was 0.21 % off over the run. "
        "(Step times vary by ±20 % from run to run on this machine; the speeds are ratios of "
        "runs made side by side.)",
        "",
        ADDED_MASS_NOTE,
        "",
    ]
    return lines


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results_water.md"))
    ap.add_argument("--drone-only", action="store_true")
    args = ap.parse_args()
    drone = drone_section()
    if args.drone_only:
        write_report(args.out, ["# Air–water scene benchmark"] + drone)
        return
    duration = 2.0 if args.quick else 8.0
    rate, dt = 50, 1e-5
    ref_tether = conventional(160, dt)
    sc = crossing_arclength(ref_tether, 0.0)
    ref, ref_rtf = run(ref_tether, duration, rate, False)
    na_ref = round(160 * sc / LINE["length"])
    check, _ = run(vbvfe(na_ref, 160 - na_ref, dt, sc), duration, rate, True)
    agree = 100 * np.max(np.abs(check.top_force[:, 1] - ref.top_force[:, 1])
                         / np.abs(ref.top_force[:, 1]))
    agree_tip = 100 * np.max(np.linalg.norm(check.positions[:, -1] - ref.positions[:, -1],
                                            axis=1)) / 10
    print(f"scene 1 reference: ANCF 160 against VB-VFE {na_ref}+{160 - na_ref}: "
          f"top force {agree:.4f} %, tip {agree_tip:.2e} % of L", flush=True)
    rows = []
    for n in (20, 40):
        na = max(1, round(n * sc / LINE["length"]))
        for name, tether, track in (
                (f"VB-VFE {na}+{n - na}, tracking", vbvfe(na, n - na, dt, sc), True),
                (f"conventional ANCF {n}", conventional(n, dt), False)):
            out, rtf = run(tether, duration, rate, track)
            eps = 100 * np.linalg.norm(out.positions[:, -1] - ref.positions[:, -1], axis=1) / 10
            force = np.abs(out.top_force[:, 1] - ref.top_force[:, 1]) / np.abs(ref.top_force[:, 1])
            rows.append((name, n, rtf, eps.max(), 100 * force.max()))
            print(f"{name:28s} RTF {rtf:6.3f}  tip eps* max {eps.max():.2e} %  "
                  f"top force max {100 * force.max():.3f} %", flush=True)
    lines = [
        "# Air–water scene benchmark",
        "",
        f"`python bench/bench_water.py{' --quick' if args.quick else ''}`, "
        f"{datetime.date.today().isoformat()}, on "
        f"{platform.machine()}, Python {platform.python_version()}, one core, "
        f"{duration:g} s simulated, Δt = 1e-5 s (RK4; the VB-VFE step follows the short "
        "body). **Reference: neutral**, the conventional ANCF with N = 160 "
        f"(RTF {ref_rtf:.3f}), which VB-VFE {na_ref}+{160 - na_ref} meets to {agree:.4f} % in "
        f"the top force and {agree_tip:.1e} % of L at the tip; errors against the conventional "
        "one: tip ε* (Eq. 25, % of L) and top force, max over the whole run.",
        "",
        "| model | N | RTF | tip ε* max (% of L) | top force error max (%) |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| {name} | {n} | {rtf:.3f} | {eps:.2e} | {force:.3f} |"
              for name, n, rtf, eps, force in rows]
    for n in (20, 40):
        vb = [r for r in rows if r[1] == n and r[0].startswith("VB-VFE")][0]
        cv = [r for r in rows if r[1] == n and r[0].startswith("conventional")][0]
        lines.append("")
        lines.append(f"N = {n}: VB-VFE runs {vb[2] / cv[2]:.2f}× the conventional reference's "
                     "speed.")
    lines.append("")
    write_report(args.out, lines + drone)


if __name__ == "__main__":
    main()
