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


def drone_run(elements=None, topology=None):
    """The drone scene through a Simulation: VB-VFE as shipped (elements=None), or the
    conventional ANCF with `elements`; topology: AirWaterTether options.  Returns the samples,
    RTF (stepping), steps, the simulation."""
    scenario = load_scenario(DRONE)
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


def drone_section():
    scenario = load_scenario(DRONE)
    n = sum(scenario.method.elements)
    ref, ref_rtf, ref_steps, _ = drone_run(elements=2 * n)
    # the reference re-run at the VB-VFE material points is not needed for the tip and force
    z = ref.positions[:, -1, 1]
    wet = z < scenario.water.level_at(0.0)
    touch = ref.t[np.argmax(wet)]
    leave = ref.t[len(wet) - np.argmax(wet[::-1])]
    transient = ((ref.t >= touch) & (ref.t <= touch + 2.0)) | (np.abs(ref.t - leave) <= 1.0)
    rows = []
    cases = [(f"VB-VFE {n}, tracking, elements move (ratio 1.5)", None, None),
             (f"VB-VFE {n}, tracking, no element moves", None, {"ratio": 1e9}),
             (f"conventional ANCF {n}", n, None),
             (f"conventional ANCF {n * 2 // 3}", n * 2 // 3, None),
             (f"conventional ANCF {n // 2}", n // 2, None)]
    for name, elements, topo in cases:
        out, rtf, steps, sim = drone_run(elements, topo)
        eps = 100 * np.linalg.norm(out.positions[:, -1] - ref.positions[:, -1], axis=1) / 10.0
        err = (np.linalg.norm(out.top_force - ref.top_force, axis=1)
               / np.linalg.norm(ref.top_force, axis=1))
        changes = len(sim.events)
        born = [e[3][1] for e in sim.events if e[1] == "birth"]
        rows.append((name, rtf, steps, eps.max(), 100 * err[~transient].max(),
                     100 * err[transient].max(), changes, born[0] if born else 0))
        print(f"{name:44s} RTF {rtf:6.2f} steps {steps:7d} eps* {eps.max():.2e} % force "
              f"{100 * err[~transient].max():.3f} % / {100 * err[transient].max():.3f} % "
              f"changes {changes}", flush=True)
    lines = [
        "",
        "## drone_lowering (bodies born, moved and absorbed)",
        "",
        f"`config/scenarios/drone_lowering.yaml`, {scenario.duration:g} s simulated, through "
        "the Simulation (runner/node path), dt: auto (0.8 × the RK4 limit at the start; VB-VFE "
        "then keeps that Courant number on its shortest element). Reference: conventional ANCF "
        f"with {2 * n} elements (RTF {ref_rtf:.2f}, {ref_steps} steps). Tip ε* (Eq. 25) max; "
        "top force error max outside / inside the transients (entry: 2 s from the payload's "
        f"touching the water at {touch:.2f} s; exit: ±1 s around its leaving at {leave:.2f} s); "
        "changes of topology (births, moves, absorptions).",
        "",
        "| model | RTF | steps | tip ε* max (% of L) | top force error max (%), outside | inside transients | changes |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += [f"| {a} | {b:.2f} | {c} | {d:.2e} | {e:.3f} | {f:.3f} | {g} |"
              for a, b, c, d, e, f, g, _ in rows]
    vb, fixed, conv = rows[0], rows[1], rows[2]
    us = [41.0 / r[1] / r[2] * 1e6 for r in rows]
    why = ("the VFE/ALE inertia terms cost more than the split element's refactorisation of "
           "the banded mass matrix that they avoid" if us[0] > us[2] else
           "the split element's refactorisation of the banded mass matrix, which VB-VFE "
           "avoids, costs more than its VFE/ALE inertia terms")
    lines += [
        "",
        f"At equal N = {n}: VB-VFE runs {vb[1] / conv[1]:.2f}× the conventional ANCF's speed "
        f"({vb[2] / conv[2]:.2f}× its steps, {us[0]:.1f} against {us[2]:.1f} µs a step: "
        f"{why}). The conventional ANCF at N/2 is more accurate than VB-VFE at N against "
        "this (conventional) reference.",
        "",
        f"Moving elements: without it, body B keeps the {fixed[7]} elements it was born with "
        "while it grows to 6 m and body A's elements shrink with L_A, so the step shrinks: "
        f"{fixed[2] / vb[2]:.2f}× the steps, at {us[1]:.1f} µs a step (the drag on B is "
        f"evaluated per element, so a short B costs less a step): {fixed[1] / vb[1]:.2f}× the "
        f"speed, with a force error of {fixed[4]:.2f} % against {vb[4]:.2f} %. (Step times "
        "vary by ±20 % from run to run on this machine.) The step bound is what the "
        "moves buy: it matters when a body gets short (here L_A only goes down to 4 m, "
        "l_A to 0.07 m without moves).",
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
    ref_tether = conventional(80, dt)
    sc = crossing_arclength(ref_tether, 0.0)
    ref, ref_rtf = run(ref_tether, duration, rate, False)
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
        f"`python bench/bench_water.py{' --quick' if args.quick else ''}` on "
        f"{platform.machine()}, Python {platform.python_version()}, one core, "
        f"{duration:g} s simulated, Δt = 1e-5 s (RK4; the VB-VFE step follows the short "
        "body). Error against the conventional ANCF with N = 80 "
        f"(RTF {ref_rtf:.3f}): tip ε* (Eq. 25, % of L) and top force, max over the run.",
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
