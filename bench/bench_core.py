"""Benchmark of the model core (issue: tether model core): real-time factor of the paper's
model I, VB-VFE 20+20 (α = 0.1 m/s) and ANCF N = 40, RK4 (and velocity Verlet), on one core,
at Δt = 1e-5 and at 0.8 × the largest stable Δt (found by bisection), plus the numba compile
time.

    python bench/bench_core.py [--quick] [--out bench/results_core.md]

A speed figure is a ratio measured in this run: simulated seconds per wall second (median of
the repeats, with their spread), never an absolute time; the wall time per step is given
beside it.
"""
import argparse
import os
import platform
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from common import MODEL_ONE_LINE, write_report  # noqa: E402
from vbvfe_ros.model import Tether, TetherParams, straight  # noqa: E402

FLUOROCARBON = MODEL_ONE_LINE
VB = dict(elements=(20, 20), length_a=5.0, alpha=0.1, step="reanchored")
CASES = {
    "VB-VFE 20+20, α = 0.1, vfe: ale": dict(VB, vfe="ale"),
    "VB-VFE 20+20, α = 0.1, vfe: paper": dict(VB, vfe="paper"),
    "ANCF 40": dict(elements=(40,)),
    "VB-VFE 20+20, α = 0.1, vfe: ale, Verlet": dict(VB, vfe="ale", integrator="verlet"),
    "ANCF 40, Verlet": dict(elements=(40,), integrator="verlet"),
}


def model_one(dt, **case):
    t = Tether(TetherParams(dt=dt, **FLUOROCARBON, **case))
    straight(t, 30.0)
    return t


def real_time_factor(dt, duration, repeats=5, **case):
    """(median RTF, min RTF, max RTF, steps) of the repeats."""
    rtf = []
    for _ in range(repeats):
        t = model_one(dt, **case)
        w0 = time.perf_counter()
        t.run(duration, 100)
        rtf.append(duration / (time.perf_counter() - w0))
        assert t.status == "ok", (case, dt, t.status)
    return float(np.median(rtf)), min(rtf), max(rtf), t.steps_taken


def stays_bounded(dt, duration, **case):
    t = model_one(dt, **case)
    s = t.run(duration, 50)
    if t.status != "ok":
        return False
    stretch = np.linalg.norm(s.positions[:, -1], axis=1).max() / FLUOROCARBON["length"]
    return stretch < 1.01                      # the pendulum's tip stays on its circle


def stable_limit(duration, **case):
    lo, hi = 1e-5, 1e-3
    while hi / lo > 1.02:
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if stays_bounded(mid, duration, **case) else (lo, mid)
    return lo


def compile_time():
    """Wall time of a fresh process that imports and compiles the kernels (cache off)."""
    code = ("import time; t0 = time.perf_counter();"
            "from vbvfe_ros.model import Tether, TetherParams, straight;"
            "t = Tether(TetherParams(length=10.0, diameter=1e-3, density=1780.0,"
            " youngs_modulus=1.3e9, elements=(20, 20), length_a=5.0, alpha=0.1, dt=1e-5,"
            " step='reanchored')); straight(t, 30.0); t.run(1e-3, 1000);"
            "print(time.perf_counter() - t0)")
    env = dict(os.environ, NUMBA_DISABLE_CACHE="0", NUMBA_CACHE_DIR=os.path.join(HERE, ".nbcache"))
    subprocess.run(["rm", "-rf", env["NUMBA_CACHE_DIR"]], check=True)
    cold = float(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                                text=True, check=True, cwd=os.path.join(HERE, "..")).stdout)
    warm = float(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                                text=True, check=True, cwd=os.path.join(HERE, "..")).stdout)
    subprocess.run(["rm", "-rf", env["NUMBA_CACHE_DIR"]], check=True)
    return cold, warm


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="shorter runs")
    ap.add_argument("--out", default=os.path.join(HERE, "results_core.md"))
    args = ap.parse_args()
    run_s = 0.2 if args.quick else 1.0
    probe_s = 0.5 if args.quick else 2.0
    model_one(1e-5, **CASES["ANCF 40"]).run(1e-3, 1000)         # compile outside the timing
    rows = []
    for name, case in CASES.items():
        limit = stable_limit(probe_s, **case)
        for label, dt in (("1e-5", 1e-5), (f"0.8 × limit = {0.8 * limit:.3g}", 0.8 * limit)):
            rtf, lo, hi, steps = real_time_factor(dt, run_s, **case)
            rows.append((name, label, limit, rtf, lo, hi, steps / run_s))
            print(f"{name:24s} dt {label:24s} limit {limit:.3g}  RTF {rtf:8.2f} ({lo:.2f}-{hi:.2f})"
                  f"  {1e6 / (rtf * steps / run_s):.2f} us/step", flush=True)
    cold, warm = compile_time()
    lines = [
        "# Model core benchmark",
        "",
        f"`python bench/bench_core.py{' --quick' if args.quick else ''}`, {time.strftime('%Y-%m-%d')},"
        f" on {platform.processor() or platform.machine()},"
        f" Python {platform.python_version()}, one core, {run_s:g} s of model I per repeat,"
        " median of 5 (spread: lowest–highest of the 5). RTF = simulated seconds per wall"
        " second; µs per step = wall time per step at the median (a step, its samples"
        f" included). Stable limit: largest Δt whose {probe_s:g} s run keeps the tip within 1 %"
        " of L (bisection to 2 %).",
        "",
        "| case | Δt (s) | stable limit (s) | RTF (median) | RTF spread | µs per step |"
        " steps per simulated s |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, label, limit, rtf, lo, hi, sps in rows:
        lines.append(f"| {name} | {label} | {limit:.3g} | {rtf:.2f} | {lo:.2f}–{hi:.2f} |"
                     f" {1e6 / (rtf * sps):.2f} | {sps:.4g} |")
    lines += ["", f"Numba compile time (fresh process, empty cache): {cold:.1f} s; "
                  f"the same with the on-disk cache warm: {warm:.1f} s.", ""]
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
