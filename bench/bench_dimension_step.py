"""The whole step for d in {2, 3}, side by side in one run: the spatial model's step against the
planar model's at equal N, and the planar model's step against the planar kernels before the
spatial model (the package at a base revision, imported beside this one).

    python bench/bench_dimension_step.py [--base REV] [--quick] [--out bench/results_dimension_step.md]

Cases: model I's line (bench/common.py) at 30° from the vertical, a payload of 0.5 kg where
named; the conventional ANCF (N = 40) and VB-VFE 20+20 at α = 0.1 m/s (vfe: ale), RK4 and
Verlet, and VB-VFE 16+24 with body B in water (added mass, buoyancy, drag, the payload's
buoyancy and drag).  Variants of a case: the base revision's planar model, this planar model,
this spatial model on the same planar state (y = 0), and the spatial model with the line turned
by 40° about the vertical (an out-of-plane state: the same work, checked to be the planar
model's numbers turned).  What is timed: process CPU time per step of a fixed-step run of 0.2 s
(Δt = 2e-5 s, samples at 100 Hz), each variant's tether built and compiled before; the
variants of a case interleaved within each repeat, the order turned every repeat; ratios taken
repeat by repeat and given as their median (and 25th–75th percentile).
"""
import argparse
import importlib
import math
import os
import platform
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from common import (MODEL_ONE_LINE, PLANAR_BASE, base_package,  # noqa: E402
                    interleaved_step_times, median_range, write_report)
from vbvfe_ros import model  # noqa: E402

#: the last revision before the spatial model's kernels
BASE = PLANAR_BASE
DT = 2e-5
VB = dict(elements=(20, 20), length_a=5.0, alpha=0.1, step="reanchored", vfe="ale")
PAYLOAD = dict(bottom="payload", payload_mass=0.5)
WATER = dict(elements=(16, 24), length_a=4.0, water_level=-4.0, payload_volume=2e-4,
             payload_drag_area=0.005, **PAYLOAD)
CASES = {
    "ANCF 40, RK4": dict(elements=(40,)),
    "VB-VFE 20+20, RK4": dict(VB),
    "ANCF 40, Verlet": dict(elements=(40,), integrator="verlet"),
    "VB-VFE 20+20, Verlet": dict(VB, integrator="verlet"),
    "ANCF 40, payload, RK4": dict(elements=(40,), **PAYLOAD),
    "VB-VFE 16+24, payload in water, RK4": dict(WATER),
}
ANGLE = math.radians(30.0)
TURN = math.radians(40.0)


def start(t, nd, turn):
    """Straight at ANGLE from the downward vertical, toward azimuth `turn` (3D), at rest."""
    s = t.node_arclength()
    if nd == 3:
        u = np.array([math.sin(ANGLE) * math.cos(turn), math.sin(ANGLE) * math.sin(turn),
                      -math.cos(ANGLE)])
    else:
        u = np.array([math.sin(ANGLE), -math.cos(ANGLE)])
    t.set_shape(s[:, None] * u, np.tile(u, (len(s), 1)))


def build(model, case, nd, turn=0.0):
    p = dict(MODEL_ONE_LINE, dt=DT, **case)
    if nd == 3:
        p["dimension"] = 3
        p["top"] = (0.0, 0.0, 0.0)
    t = model.Tether(model.TetherParams(**p))
    start(t, nd, turn)
    return t


def variants(base):
    out = {}
    for name, case in CASES.items():
        out[name] = {
            "base, d = 2": lambda case=case: build(base, case, 2),
            "d = 2": lambda case=case: build(model, case, 2),
            "d = 3, planar state": lambda case=case: build(model, case, 3),
            "d = 3, turned 40°": lambda case=case: build(model, case, 3, TURN),
        }
    return out


def check(vs, duration):
    """Every variant gives the base's numbers (planar, to round-off; turned: turned)."""
    ref = vs["base, d = 2"]()
    r = ref.run(duration, 100)
    rot = np.array([[math.cos(TURN), -math.sin(TURN), 0.0], [math.sin(TURN), math.cos(TURN), 0.0],
                    [0.0, 0.0, 1.0]])
    lift = np.stack([r.positions[..., 0], 0 * r.positions[..., 0], r.positions[..., 1]], -1)
    for name, make in vs.items():
        t = make()
        s = t.run(duration, 100)
        assert t.status == "ok", (name, t.failure)
        got = s.positions if s.positions.shape[-1] == 3 else np.stack(
            [s.positions[..., 0], 0 * s.positions[..., 0], s.positions[..., 1]], -1)
        want = lift @ rot.T if "turned" in name else lift
        err = np.abs(got - want).max()
        assert err < 1e-9 * 10.0, (name, err)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default=BASE)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results_dimension_step.md"))
    args = ap.parse_args(argv)
    repeats = 3 if args.quick else 15
    duration = 0.05 if args.quick else 0.2
    c0 = time.process_time()
    base = importlib.import_module(base_package(args.base).__name__ + ".model")
    table = variants(base)
    for vs in table.values():
        check(vs, 0.05)
    rows = []
    for case, vs in table.items():
        times = interleaved_step_times(vs, repeats, duration)
        for n, us in times.items():
            rows.append((case, n, us, us / times["base, d = 2"], us / times["d = 2"]))
        print(case, {n: round(float(np.median(us)), 3) for n, us in times.items()}, flush=True)
    cpu = time.process_time() - c0

    lines = [
        "# The whole step for d in {2, 3}",
        "",
        f"`python bench/bench_dimension_step.py`, {time.strftime('%Y-%m-%d')}, on "
        f"{platform.machine()}, Python {platform.python_version()}, one core; base revision "
        f"{args.base} (the planar kernels before the spatial model); {cpu:.0f} s of CPU in all.",
        "",
        "What is timed: process CPU µs per step of a fixed-step run (Δt = 2e-5 s, "
        f"{duration} s simulated, samples at 100 Hz) of model I's line (L = 10 m) at 30° from "
        "the vertical, the variants of a case interleaved in each of "
        f"{repeats} repeats (the order turned every repeat); the ratios are taken repeat by "
        "repeat, then their median (25th–75th percentile).  Checked before the timing (the run "
        "stops if not): every variant gives the base's positions over 0.05 s to 1e-9 of L "
        "(planar: the same numbers; turned 40° about the vertical: the turned numbers).",
        "",
        "| case | variant | µs per step (median) | against the base | against d = 2 |",
        "|---|---|---|---|---|",
    ]
    for case, n, us, ab, a2 in rows:
        lines.append(f"| {case} | {n} | {np.median(us):.3f} | {median_range(ab)} | {median_range(a2)} |")
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
