"""Bending forms side by side (tether.bending: linear | curvature): accuracy and cost.

Accuracy: the paper's model 0 (35 % strain, large curvature), conventional ANCF at N = 10, 20,
40, 80, RK4 at Δt = 4e-4/N s, the tip's largest distance (% of L) over t = 0.1, 0.2, …, 1.0 s
from Exudyn's converged ObjectANCFCable2D (the values carried in test/test_bending.py, rebuilt
by bench/exudyn_model0.py).  Cost: wall time per step of RK4 (model 0 and model I, ANCF
N = 40) and of generalized-α (model I), curvature over linear, the runs interleaved round by
round, the median of 5.

    python bench/bench_bending.py [--out bench/results_bending.md]
"""
import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(HERE, "..", "test"))
sys.path.insert(0, HERE)

from common import write_report  # noqa: E402
from model_cases import FLUOROCARBON, PAPER_BEAM  # noqa: E402
from test_bending import EXUDYN_MODEL0, EXUDYN_TIMES, MODEL0  # noqa: E402
from vbvfe_ros.model import Tether, TetherParams, initial  # noqa: E402

FORMS = ("linear", "curvature")


def model0(n, bending, dt=None):
    t = Tether(TetherParams(elements=(n,), dt=dt or 4e-4 / n, bending=bending, **MODEL0))
    initial.straight(t, 90.0)
    return t


def model1(n, bending, integrator="rk4", dt=1e-5):
    t = Tether(TetherParams(length=10.0, elements=(n,), dt=dt, bending=bending,
                            integrator=integrator, **FLUOROCARBON, **PAPER_BEAM))
    initial.straight(t, 30.0)
    return t


def model0_error(n, bending):
    t = model0(n, bending)
    out = t.advance(EXUDYN_TIMES)
    assert t.status == "ok", t.failure
    return 100.0 * np.linalg.norm(out.positions[:, -1] - EXUDYN_MODEL0, axis=1).max() / 1.2


def per_step(make, duration):
    t = make()
    w0 = time.perf_counter()
    t.advance(np.array([duration]))
    wall = time.perf_counter() - w0
    assert t.status == "ok", t.failure
    return wall / t.steps_taken


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "results_bending.md"))
    args = ap.parse_args()
    rows = []
    for n in (10, 20, 40, 80):
        rows.append([n] + [f"{model0_error(n, b):.3f}" for b in FORMS])
        print(rows[-1], flush=True)
    cases = {
        "model 0, ANCF 40, RK4, Δt = 1e-5": (lambda b: model0(40, b, 1e-5), 0.05),
        "model I, ANCF 40, RK4, Δt = 1e-5": (lambda b: model1(40, b), 0.05),
        "model I, ANCF 40, generalized-α, Δt = 1e-3": (
            lambda b: model1(40, b, "generalized-alpha", 1e-3), 0.5),
    }
    for make, duration in cases.values():                  # compile outside the timing
        for b in FORMS:
            per_step(lambda: make(b), duration / 50)
    times = {(c, b): [] for c in cases for b in FORMS}
    for _ in range(5):
        for c, (make, duration) in cases.items():
            for b in FORMS:
                times[c, b].append(per_step(lambda: make(b), duration))
    cost = []
    for c in cases:
        lin, cur = (np.median(times[c, b]) for b in FORMS)
        cost.append([c, f"{1e6 * lin:.2f}", f"{1e6 * cur:.2f}", f"{cur / lin:.2f}"])
        print(cost[-1], flush=True)
    lines = [
        "# Bending: linear against the material curvature",
        "",
        f"`python bench/bench_bending.py`, {time.strftime('%Y-%m-%d')}, one core.",
        "",
        "Model 0 (L = 1.2 m, D = 0.05 m, E = 0.7 MPa, 35 % strain), conventional ANCF, RK4 at "
        "Δt = 4e-4/N s: the tip's largest distance over t = 0.1, 0.2, …, 1.0 s from Exudyn 1.13.6's "
        "ObjectANCFCable2D converged (N = 160, generalized-α Δt = 5e-5; test/test_bending.py, "
        "bench/exudyn_model0.py), % of L.",
        "",
        "| N | linear | curvature |",
        "|---|---|---|",
        *("| " + " | ".join(str(x) for x in r) + " |" for r in rows),
        "",
        "Cost per step (µs, the median of 5 interleaved runs), curvature over linear:",
        "",
        "| case | linear | curvature | ratio |",
        "|---|---|---|---|",
        *("| " + " | ".join(r) + " |" for r in cost),
        "",
    ]
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
