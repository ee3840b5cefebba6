"""What the line law costs: the step of model I (and of a payload line in water) with the
paper's elastic beam (compression: true, no damping), with a line that goes slack, and with
the slack line and its material damping (ζ = 0.02), side by side in one run, on one core;
and the same step of the package at TABLE_REV, the code of bench/results_core.md when the
line law was asked for (the elastic beam was its only law), imported beside this one.

    python bench/bench_line_law.py [--quick] [--out bench/results_line_law.md]

Each figure is a ratio measured in this run (the variants interleaved, median of the
repeats): µs per step and the cost of each variant against the elastic beam of this code and
against the step of TABLE_REV.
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

from common import MODEL_ONE_LINE, base_package, write_report  # noqa: E402
from vbvfe_ros.model import Tether, TetherParams, axial_damping, initial, straight  # noqa: E402

LINE = {k: v for k, v in MODEL_ONE_LINE.items() if k != "compression"}
#: the package when the line law was asked for: bench/results_core.md was measured on its
#: kernels (982f2e3; the kernel commits between them are refactors, results bit-identical)
TABLE_REV = "ff95684"
TABLE = "the table's code"
AREA = np.pi * LINE["diameter"] ** 2 / 4
VB = dict(elements=(20, 20), length_a=5.0, alpha=0.1, step="reanchored")
PAYLOAD = dict(bottom="payload", payload_mass=0.5, payload_volume=2e-4, water_level=0.0,
               top=(0.0, 4.0))
IN_AIR = dict(bottom="payload", payload_mass=0.5, top=(0.0, 12.0))
CASES = {
    "model I, ANCF 40, RK4": dict(elements=(40,)),
    "model I, VB-VFE 20+20 (α 0.1), RK4": dict(VB),
    "model I, ANCF 40, Verlet": dict(elements=(40,), integrator="verlet"),
    "model I, VB-VFE 20+20 (α 0.1), Verlet": dict(VB, integrator="verlet"),
    "payload in water, VB-VFE 16+24, RK4": dict(PAYLOAD, elements=(16, 24), length_a=4.0),
    "payload in air, ANCF 40, RK4": dict(IN_AIR, elements=(40,)),
    "payload in air, ANCF 40, Verlet": dict(IN_AIR, elements=(40,), integrator="verlet"),
}


def variants(case):
    payload = case.get("payload_mass", 0.0)
    c = axial_damping(0.02, LINE["youngs_modulus"] * AREA, LINE["length"],
                      LINE["density"] * AREA, payload, "payload" if payload else "free")
    return {"elastic beam": dict(compression=True), "slack line": dict(compression=False),
            "slack line, ζ = 0.02": dict(compression=False, damping=c)}


def build(dt, case, law, model=None):
    """The case's tether in this package, or (model: TABLE_REV's model, law empty) in that."""
    if model is None:
        t = Tether(TetherParams(dt=dt, **LINE, **case, **law))
    else:
        t = model.Tether(model.TetherParams(dt=dt, **LINE, **case))
    if "payload_mass" in case:
        (model.initial if model else initial).straight(t, 20.0)
    else:
        (model.straight if model else straight)(t, 30.0)
    t._next_check = np.inf            # the step's own cost, without its periodic check
    return t


def step_cost(dt, duration, case, law, model=None):
    t = build(dt, case, law, model)
    w0 = time.process_time()
    t.run(duration, 100)
    wall = time.process_time() - w0
    assert t.status == "ok", (case, law, t.failure)
    return 1e6 * wall / t.steps_taken


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="shorter runs")
    ap.add_argument("--out", default=os.path.join(HERE, "results_line_law.md"))
    args = ap.parse_args()
    run_s, repeats, dt = (0.1, 3, 2e-5) if args.quick else (0.3, 11, 2e-5)
    base_package(TABLE_REV)
    import vbvfe_ros_base.model as table
    rows = []
    for name, case in CASES.items():
        laws = dict(variants(case), **{TABLE: {}})
        models = {k: (table if k == TABLE else None) for k in laws}
        for k, law in laws.items():
            build(dt, case, law, models[k]).run(1e-3, 1000)   # compile outside the timing
        times = {k: [] for k in laws}
        for _ in range(repeats):                          # interleaved: the same load on each
            for k, law in laws.items():
                times[k].append(step_cost(dt, run_s, case, law, models[k]))
        beam = np.array(times["elastic beam"])
        old = np.array(times[TABLE])
        for k in laws:
            med = float(np.median(times[k]))
            ratio = float(np.median(np.array(times[k]) / beam))   # repeat by repeat
            then = float(np.median(np.array(times[k]) / old))
            rows.append((name, k, med, min(times[k]), max(times[k]), ratio, then))
            print(f"{name:42s} {k:22s} {med:6.2f} us/step  x{ratio:.3f}  x{then:.3f} of "
                  f"{TABLE_REV}", flush=True)
    lines = [
        "# The line law's cost",
        "",
        f"`python bench/bench_line_law.py{' --quick' if args.quick else ''}`, "
        f"{time.strftime('%Y-%m-%d')}, on {platform.processor() or platform.machine()}, "
        f"Python {platform.python_version()}, one core; Δt = {dt:g} s fixed, {run_s:g} s "
        f"simulated per repeat, median of {repeats} (spread lowest–highest), the four "
        "variants of a case interleaved. Cost = µs of process CPU time per step against "
        "the elastic beam of the same case, taken repeat by repeat (the same load on both) "
        "and given as the median of those ratios; against the table's code, the same against "
        f"the step of the package at {TABLE_REV} (the code of bench/results_core.md when the "
        "line law was asked for; its elastic beam was its only law), imported beside this "
        "one. A line's default damping is ζ = 0.02 with a payload and none without: the "
        "model I rows with ζ = 0.02 (a free end) are not a default.",
        "",
        "| case | line law | µs per step (median) | spread | cost against the beam | "
        "against the table's code |",
        "|---|---|---|---|---|---|",
    ]
    for name, law, med, lo, hi, ratio, then in rows:
        lines.append(f"| {name} | {law} | {med:.2f} | {lo:.2f}–{hi:.2f} | {ratio:.3f} | "
                     f"{then:.3f} |")
    write_report(args.out, lines + [""])


if __name__ == "__main__":
    main()
