"""The winch's cost, side by side in one run: a scene stepped with the drum running against the
same scene with the drum locked, and the locked drum against the kernels before the winch (the
package at a base revision, imported beside this one).

    python bench/bench_winch.py [--base REV] [--quick] [--out bench/results_winch.md]

Cases: the fluorocarbon line (1 mm, E = 2 GPa, 10 m out) with a 0.5 kg payload hanging straight
down, the default damping (ζ = 0.02): the conventional single body (N = 20) in air, RK4 and
Verlet; VB-VFE 8+12 with body B in water (the junction at 4 m, α = 0.05 m/s), RK4.  Variants:
the base revision (drum locked: it has none), the drum locked, the drum paying out at a
constant 0.2 m/s, and paying out while it speeds up (L̈ = 0.5 m/s²: the accelerating ends'
terms too).  What is timed: process CPU time per step of a fixed-step run of 0.2 s (Δt = 2e-5 s,
samples at 100 Hz; no change of the element count within it), each variant's tether built and
compiled before; the variants of a case interleaved within each repeat, the order turned every
repeat; ratios taken repeat by repeat and given as their median (and 25th–75th percentile).
Checked before the timing (the run stops if not): the locked drum gives the base's positions
over 0.05 s to 1e-12 of L, and the running drum's length out is its profile's.
"""
import argparse
import importlib
import os
import platform
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from common import (base_package, interleaved_step_times, median_range,  # noqa: E402
                    write_report)
from vbvfe_ros import model  # noqa: E402

#: the last revision before the winch
BASE = "7116b88"
DT = 2e-5
LINE = dict(length=10.0, diameter=1e-3, density=1780.0, youngs_modulus=2.0e9, bottom="payload",
            payload_mass=0.5, dt=DT)
WATER = dict(elements=(8, 12), length_a=4.0, alpha=0.05, water_level=-4.0,
             payload_volume=2e-4, payload_drag_area=0.005, step="courant")
CASES = {
    "ANCF 20, payload in air, RK4": dict(elements=(20,)),
    "ANCF 20, payload in air, Verlet": dict(elements=(20,), integrator="verlet"),
    "VB-VFE 8+12, payload in water, RK4": dict(WATER),
}
RUNNING = {
    "drum locked": None,
    "paying out at 0.2 m/s": np.array([[0.0, 0.2, 10.0]]),
    "paying out, L̈ = 0.5 m/s²": np.array([[0.0, 0.2, 10.0], [10.0, 5.2, 37.0]]),
}


def build(pkg, case, winch):
    p = dict(LINE, **case)
    ea = p["youngs_modulus"] * np.pi * p["diameter"] ** 2 / 4.0
    rhoa = p["density"] * np.pi * p["diameter"] ** 2 / 4.0
    p["damping"] = pkg.axial_damping(0.02, ea, 10.0, rhoa, 0.5)
    if winch is not None:
        p["winch"] = winch
    t = pkg.Tether(pkg.TetherParams(**p))
    s = t.node_arclength()
    u = np.array([0.0, -1.0])
    t.set_shape(s[:, None] * u * (1.0 + 5.0 / ea), np.tile(u * (1.0 + 5.0 / ea), (len(s), 1)))
    t.set_material_rest()
    return t


def variants(base):
    out = {}
    for name, case in CASES.items():
        vs = {"base (no winch)": lambda case=case: build(base, case, None)}
        for label, rows in RUNNING.items():
            vs[label] = lambda case=case, rows=rows: build(model, case, rows)
        out[name] = vs
    return out


def check(vs, duration):
    ref = vs["base (no winch)"]().run(duration, 100)
    locked = vs["drum locked"]().run(duration, 100)
    assert np.abs(locked.positions - ref.positions).max() < 1e-12 * 10.0
    for label, rows in RUNNING.items():
        if rows is None:
            continue
        t = vs[label]()
        s = t.run(duration, 100)
        assert t.status == "ok", (label, t.failure)
        v = rows[0, 1] + (rows[1, 1] - rows[0, 1]) / (rows[1, 0] - rows[0, 0]) * s.t \
            if len(rows) > 1 else rows[0, 1] + 0 * s.t
        want = rows[0, 2] + 0.5 * (rows[0, 1] + v) * s.t
        assert np.abs(s.boundary[:, 6] - want).max() < 1e-12 * 10.0, label


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default=BASE)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(HERE, "results_winch.md"))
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
            rows.append((case, n, us, us / times["drum locked"], us / times["base (no winch)"]))
        print(case, {n: round(float(np.median(us)), 3) for n, us in times.items()}, flush=True)
    cpu = time.process_time() - c0

    lines = [
        "# The winch's cost",
        "",
        f"`python bench/bench_winch.py`, {time.strftime('%Y-%m-%d')}, on {platform.machine()}, "
        f"Python {platform.python_version()}, one core; base revision {args.base} (the kernels "
        f"before the winch); {cpu:.0f} s of CPU in all.",
        "",
        "What is timed: process CPU µs per step of a fixed-step run (Δt = 2e-5 s, "
        f"{duration} s simulated, samples at 100 Hz, no change of the element count in it) of "
        "the fluorocarbon line (10 m out) with a 0.5 kg payload hanging straight down, the "
        f"variants of a case interleaved in each of {repeats} repeats (the order turned every "
        "repeat); the ratios are taken repeat by repeat, then their median (25th–75th "
        "percentile).  Checked before the timing (the run stops if not): the locked drum gives "
        "the base's positions over 0.05 s to 1e-12 of L; a running drum's length out is its "
        "profile's to 1e-12 of L.",
        "",
        "| case | variant | µs per step (median) | against the drum locked | against the base |",
        "|---|---|---|---|---|",
    ]
    for case, n, us, al, ab in rows:
        lines.append(f"| {case} | {n} | {np.median(us):.3f} | {median_range(al)} | {median_range(ab)} |")
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
