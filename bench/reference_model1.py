"""Rebuild the 5 s reference of model I (bench/reference_model1.json), read by
bench/bench_peers.py and bench/speed_vs_error.py.

Model I: the paper's fluorocarbon pendulum (L = 10 m, D = 1 mm, ρ = 1780 kg/m³, E = 1.3 GPa),
the top pinned at the origin, released at rest straight at 30° from the downward vertical, no
damping, 5 s (it swings out, through the bottom at t ≈ 1.5 s, where the tip whips, and back).
The reference is the conventional ANCF refined until it stops moving: RK4 at 0.2 × its
stability limit, N = 80 → 160 → 320 (linear bending, the default), the step halved at N = 80,
and the material-curvature bending at N = 320; the finest linear run is written, the tip (x, z)
at 200 Hz.  With --exudyn, the runs of bench/exudyn_model1.py (an .npz of its --save-runs) are
compared with it.  About 4 minutes on one core.

    python bench/reference_model1.py [--exudyn runs.npz] [--out bench/reference_model1.json]
"""
import argparse
import datetime
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from common import MODEL_ONE_LINE  # noqa: E402
from vbvfe_ros.model import Tether, TetherParams, straight  # noqa: E402

L, DURATION, RATE, ANGLE = MODEL_ONE_LINE["length"], 5.0, 200, 30.0
PATH = os.path.join(HERE, "reference_model1.json")


def tip_run(n, frac=0.2, bending="linear"):
    """The tip (x, z) of model I at RATE over DURATION: RK4 at frac × its stability limit."""
    t = Tether(TetherParams(elements=(n,), dt=1e-5, bending=bending, **MODEL_ONE_LINE))
    straight(t, ANGLE)
    dt = frac * t.stable_step(1.0)
    t = Tether(TetherParams(elements=(n,), dt=dt, bending=bending, **MODEL_ONE_LINE))
    straight(t, ANGLE)
    out = t.run(DURATION, RATE)
    assert t.status == "ok", t.status
    return dt, out.positions[:, -1]


def distance(a, b):
    """Largest tip distance over the run, % of L, and when."""
    e = 100.0 * np.linalg.norm(a - b, axis=1) / L
    return e.max(), e.argmax() / RATE


def load():
    """(times, tip (n, 2), the reference's description) of the committed reference."""
    with open(PATH) as f:
        ref = json.load(f)
    tip = np.asarray(ref["tip"])
    return np.arange(len(tip)) / ref["rate"], tip, ref


def write(path, tip, log, n, dt, command):
    out = dict(
        what=f"model I tip (x, z) in m at {RATE} Hz from t = 0 to {DURATION:g} s: vbvfe_ros "
             f"conventional ANCF, N = {n}, RK4 at Δt = {dt:.4g} s (0.2 × its stability limit), "
             "linear bending, mean-length axial force",
        date=datetime.date.today().isoformat(), command=command, elements=n, dt=dt,
        rate=RATE, duration=DURATION, convergence=log, tip=np.round(tip, 9).tolist())
    with open(path, "w") as f:
        json.dump(out, f, indent=0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exudyn", help="an .npz of bench/exudyn_model1.py --save-runs")
    ap.add_argument("--out", default=PATH)
    args = ap.parse_args()
    log = []

    def say(text):
        print(text, flush=True)
        log.append(text)

    runs = {n: tip_run(n) for n in (80, 160, 320)}
    for a, b in ((80, 160), (160, 320)):
        d, when = distance(runs[a][1], runs[b][1])
        say(f"RK4, N {a} -> {b}: the tip moves by {d:.2e} % of L at most (at t = {when:.2f} s)")
    dt_half, half = tip_run(80, 0.1)
    d, _ = distance(half, runs[80][1])
    say(f"RK4, N = 80: Δt {runs[80][0]:.3g} -> {dt_half:.3g} moves the tip by {d:.1e} % of L")
    _, curv = tip_run(320, bending="curvature")
    d, when = distance(curv, runs[320][1])
    say(f"N = 320: bending on the material curvature against linear: {d:.2e} % of L "
        f"(at t = {when:.2f} s)")
    if args.exudyn:
        exu = np.load(args.exudyn)
        for key in exu.files:
            d, when = distance(exu[key], runs[320][1][:len(exu[key])])
            say(f"Exudyn {key} (solver_N_Δt) against this reference: {d:.2e} % of L "
                f"(at t = {when:.2f} s)")
    write(args.out, runs[320][1], log, 320, runs[320][0], "python bench/reference_model1.py")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
