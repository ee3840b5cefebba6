"""Where VB-VFE's step goes beyond the conventional ANCF's, side by side in one run: the
conventional ANCF (N = 40) against VB-VFE 20+20 with the junction held (α = 0: two bodies,
no VFE term at all), sliding with Eq. (16) as printed (vfe: paper: the VFE terms of the mass
solve, no ALE rows) and sliding with the material's kinetic energy (vfe: ale, the default:
the ALE rows too).

    python bench/bench_vbvfe_step.py [--quick] [--out bench/results_vbvfe_step.md]

Model I's line (bench/common.py) at 30° from the vertical, planar, RK4 and Verlet, α = 0.1 m/s
where it slides.  What is timed: process CPU µs per step of a fixed-step run of 0.2 s
(Δt = 2e-5 s, samples at 100 Hz), each variant's tether built and compiled before; the
variants of a case interleaved within each repeat, the order turned every repeat; ratios to
the conventional ANCF taken repeat by repeat and given as their median (25th–75th
percentile).  Checked before the timing (the run stops if not): every variant runs to the end
with status ok, and the two sliding forms differ (the switch reaches the kernels).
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

from bench_dimension_step import start  # noqa: E402
from common import (MODEL_ONE_LINE, interleaved_step_times, median_range,  # noqa: E402
                    write_report)
from vbvfe_ros import model  # noqa: E402

DT = 2e-5
VB = dict(elements=(20, 20), length_a=5.0, step="reanchored")
VARIANTS = {
    "ANCF 40": dict(elements=(40,)),
    "VB-VFE 20+20, junction held (α = 0)": dict(VB, alpha=0.0),
    "VB-VFE 20+20, sliding, vfe: paper (no ALE rows)": dict(VB, alpha=0.1, vfe="paper"),
    "VB-VFE 20+20, sliding, vfe: ale (the default)": dict(VB, alpha=0.1, vfe="ale"),
}
INTEGRATORS = ("rk4", "verlet")


def build(variant, integrator):
    t = model.Tether(model.TetherParams(dt=DT, integrator=integrator, **MODEL_ONE_LINE,
                                        **VARIANTS[variant]))
    start(t, 2, 0.0)
    return t


def check(integrator, duration):
    out = {}
    for name in VARIANTS:
        t = build(name, integrator)
        out[name] = t.run(duration, 100)
        assert t.status == "ok", (name, t.failure)
    paper, ale = (out[n].positions for n in list(VARIANTS)[2:])
    assert np.abs(paper - ale).max() > 1e-9, "vfe: paper and ale gave the same run"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results_vbvfe_step.md"))
    args = ap.parse_args(argv)
    repeats = 3 if args.quick else 15
    duration = 0.05 if args.quick else 0.2
    c0 = time.process_time()
    rows = []
    for integrator in INTEGRATORS:
        check(integrator, 0.05)
        vs = {name: (lambda name=name: build(name, integrator)) for name in VARIANTS}
        times = interleaved_step_times(vs, repeats, duration)
        for n, us in times.items():
            rows.append((integrator, n, us, us / times["ANCF 40"]))
        print(integrator, {n: round(float(np.median(us)), 3) for n, us in times.items()},
              flush=True)
    cpu = time.process_time() - c0
    lines = [
        "# Where VB-VFE's step goes",
        "",
        f"`python bench/bench_vbvfe_step.py`, {time.strftime('%Y-%m-%d')}, on "
        f"{platform.machine()}, Python {platform.python_version()}, one core; {cpu:.0f} s of "
        "CPU in all.",
        "",
        "What is timed: process CPU µs per step of a fixed-step run (Δt = 2e-5 s, "
        f"{duration} s simulated, samples at 100 Hz) of model I's line (L = 10 m) at 30° from "
        f"the vertical, planar, the variants interleaved in each of {repeats} repeats (the "
        "order turned every repeat); the ratios to the conventional ANCF are taken repeat by "
        "repeat, then their median (25th–75th percentile).  The junction held: two bodies and "
        "no VFE term; vfe: paper: the VFE terms of the mass solve (ȳ), no ALE rows; vfe: ale: "
        "the ALE rows of the material's kinetic energy too.",
        "",
        "| integrator | variant | µs per step (median) | against ANCF 40 |",
        "|---|---|---|---|",
    ]
    for integrator, n, us, r in rows:
        lines.append(f"| {integrator} | {n} | {np.median(us):.3f} | {median_range(r)} |")
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
