"""Speed against error (issue: speed against error, item 3): every explicit integrator × step ×
N on each case, real-time factor on one core (median of 3) against the tip error (ε*, % of L,
max over the run) with respect to a converged reference (RK4, N = 160, 0.2 × its stability
limit), and the energy drift.  Writes bench/results_speed_vs_error.md (a table per case) and
bench/speed_vs_error.png (RTF against ε*, log–log, one marker per method, a panel per case).

Cases: model I (fluorocarbon pendulum, L = 10 m, from 30°), model 0 (the paper's very flexible
beam, L = 1.2 m, released horizontal), a stiff steel wire (E = 200 GPa, D = 2 mm, L = 30 m,
from 30°), and the drone scene (`config/scenarios/drone_lowering.yaml` through the Simulation,
`dt: auto`, against the conventional ANCF with 120 elements).

    python bench/speed_vs_error.py [--quick] [--duration 0.5]

--quick: N ∈ {10, 20, 40, 80}, one repeat, the drone scene to 8 s (a few minutes); the full run
adds N = 160 (against an N = 320 reference), three repeats and the whole drone scene.
The implicit stepper is not in yet.
"""
import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from common import MODEL_ONE_LINE, write_report  # noqa: E402
from vbvfe_ros.model import Tether, TetherParams, straight  # noqa: E402

CASES = {
    "model I": dict(line=MODEL_ONE_LINE, angle=30.0),
    "model 0": dict(line=dict(length=1.2, diameter=0.05, density=5540.0, youngs_modulus=0.7e6),
                    angle=90.0),
    "steel wire": dict(line=dict(length=30.0, diameter=2e-3, density=7850.0,
                                 youngs_modulus=200e9), angle=30.0),
}


def model(case, n, dt, integrator):
    c = CASES[case]
    t = Tether(TetherParams(elements=(n,), dt=dt, integrator=integrator, **c["line"]))
    straight(t, c["angle"])
    return t


def line_case(case, duration, ns, repeats, rate=100):
    """Rows (integrator, N, Δt, RTF, ε*, drift) of one ANCF case."""
    length = CASES[case]["line"]["length"]
    n_ref = 2 * max(ns)
    ref = model(case, n_ref, 1e-5, "rk4")
    ref = model(case, n_ref, 0.2 * ref.stable_step(1.0), "rk4")
    tip_ref = ref.run(duration, rate).positions[:, -1]
    rows = []
    for integrator in ("rk4", "verlet"):
        for n in ns:
            limit = model(case, n, 1e-5, integrator).stable_step(1.0)
            for frac in (0.8, 0.4, 0.1):
                rtf = []
                for _ in range(repeats):
                    t = model(case, n, frac * limit, integrator)
                    e0 = t.energy().sum()
                    w0 = time.perf_counter()
                    out = t.run(duration, rate)
                    rtf.append(duration / (time.perf_counter() - w0))
                if t.status != "ok":
                    rows.append((integrator, n, frac * limit, float("nan"), float("nan"),
                                 float("nan")))
                    continue
                eps = 100 * np.linalg.norm(out.positions[:, -1] - tip_ref, axis=1).max() / length
                drift = abs(t.energy().sum() - e0)
                rows.append((integrator, n, frac * limit, float(np.median(rtf)), eps, drift))
                print(f"{case:10s} {integrator:7s} N {n:3d} dt {frac * limit:.3g}  RTF "
                      f"{np.median(rtf):8.2f}  eps* {eps:.2e} %  dE {drift:.1e} J", flush=True)
    return rows, n_ref


def drone_case(duration):
    """Rows (integrator, N, first Δt, RTF, ε*, top-force error %) of the drone scene."""
    import tempfile

    from vbvfe_ros.analysis.compare import analyse_recording
    from vbvfe_ros.runner import run_scenario
    from vbvfe_ros.scenario import load_scenario, parse_scenario
    base = load_scenario(os.path.join(HERE, "..", "config", "scenarios",
                                      "drone_lowering.yaml")).to_dict()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for formulation, elements in (("vb-vfe", [20, 20]), ("vb-vfe", [48, 12]),
                                      ("ancf", [40]), ("ancf", [60])):
            for integrator in ("rk4", "verlet"):
                d = {**base, "duration": min(duration, base["duration"])}
                d["method"] = {**base["method"], "integrator": integrator,
                               "formulation": formulation, "elements": elements}
                if formulation == "ancf":
                    for key in ("initial_length_a", "alpha", "alpha_max", "track_time", "vfe"):
                        d["method"].pop(key, None)
                    d["method"]["dimensionless"] = False
                rec = os.path.join(tmp, "run.mcap")
                run = run_scenario(parse_scenario(d), rec)
                a = analyse_recording(rec, reference_elements=120)
                s = a["summary"]
                pull = np.linalg.norm(a["top_force_reference"], axis=1).max()
                rows.append((f"{formulation} {integrator}", sum(elements), run["steps"],
                             run["real_time_factor"], s["eps_star_max"],
                             100 * s["top_force_error_max"] / pull))
                print(f"drone {formulation} {elements} {integrator}: RTF "
                      f"{run['real_time_factor']:.2f}, eps* {s['eps_star_max']:.2e} %, "
                      f"force {rows[-1][5]:.3f} %", flush=True)
    return rows


def fitted_exponents(case, rows):
    out = []
    for integrator in ("rk4", "verlet"):
        sel = [(n, r) for i, n, dt, r, e, d in rows if i == integrator and np.isfinite(r) and abs(
            dt / model(case, n, 1e-5, integrator).stable_step(1.0) - 0.8) < 1e-6]
        if len(sel) < 2:
            continue
        ns, rtf = np.array([s[0] for s in sel]), np.array([s[1] for s in sel])
        slope = np.polyfit(np.log(ns), np.log(1.0 / rtf), 1)[0]
        out.append(f"{integrator}: cost per simulated second at 0.8 × the limit grows as "
                   f"N^{slope:.2f} (explicit: the step ∝ 1/N, the work per step ∝ N, so N²).")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--duration", type=float, default=0.5)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    ns = (10, 20, 40, 80) if args.quick else (10, 20, 40, 80, 160)
    repeats = 1 if args.quick else 3
    for integrator in ("rk4", "verlet"):                  # compile before timing
        model("model I", 10, 1e-5, integrator).run(1e-3, 1000)
    mode = "--quick" if args.quick else "full"
    lines = ["# Speed against error", "",
             f"`python bench/speed_vs_error.py{' --quick' if args.quick else ''}` ({mode}): one "
             f"core of a shared 2-core machine, median of {repeats}; tip ε* (% of L, max over "
             f"{args.duration:g} s) against RK4 at 0.2 × its stability limit with twice the "
             "largest N.", ""]
    panels = {}
    for case in CASES:
        rows, n_ref = line_case(case, args.duration, ns, repeats)
        panels[case] = rows
        lines += [f"## {case} (reference N = {n_ref})", "",
                  "| integrator | N | Δt (s) | RTF | tip ε* max (%) | energy drift (J) |",
                  "|---|---|---|---|---|---|"]
        lines += [f"| {i} | {n} | {dt:.3g} | {r:.3g} | {e:.2e} | {d:.1e} |"
                  for i, n, dt, r, e, d in rows]
        lines += [""] + fitted_exponents(case, rows) + [""]
    drone = drone_case(8.0 if args.quick else 41.0)
    lines += [f"## drone_lowering ({8.0 if args.quick else 41.0:g} s, `dt: auto`, against the "
              "conventional ANCF 120)", "",
              "| method | N | steps | RTF | tip ε* max (%) | top force error max (% of the peak pull) |",
              "|---|---|---|---|---|---|"]
    lines += [f"| {m} | {n} | {st} | {r:.3g} | {e:.2e} | {f:.3f} |" for m, n, st, r, e, f in drone]
    lines.append("")
    write_report(os.path.join(HERE, "results_speed_vs_error.md"), lines)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(panels) + 1, figsize=(4.2 * (len(panels) + 1), 4))
    for ax, (case, rows) in zip(axes, panels.items()):
        for integrator, marker in (("rk4", "o"), ("verlet", "s")):
            e = [r[4] for r in rows if r[0] == integrator]
            s = [r[3] for r in rows if r[0] == integrator]
            ax.loglog(e, s, marker, label=integrator)
        ax.set_title(case)
        ax.set_xlabel("tip ε* max (% of L)")
    for m in sorted({r[0] for r in drone}):
        axes[-1].loglog([r[4] for r in drone if r[0] == m], [r[3] for r in drone if r[0] == m],
                        "o", label=m)
    axes[-1].set_title("drone_lowering")
    axes[-1].set_xlabel("tip ε* max (% of L)")
    axes[0].set_ylabel("real-time factor")
    for ax in axes:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "speed_vs_error.png"), dpi=100)


if __name__ == "__main__":
    main()
