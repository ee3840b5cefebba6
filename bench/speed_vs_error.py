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
Explicit rows step at 0.8, 0.4 and 0.1 × the stability limit; generalized-α rows at the
fixed steps of IMPLICIT (the line cases are sampled at 50 Hz).  A last table repeats model I
at N = 40 over 5 s, where the pendulum has swung back: the targets of the issue.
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

FIG5_LINE = dict(diameter=1e-3, density=1780.0, youngs_modulus=1.3e9)
CASES = {
    "model I": dict(line=MODEL_ONE_LINE, angle=30.0),
    "model 0": dict(line=dict(length=1.2, diameter=0.05, density=5540.0, youngs_modulus=0.7e6),
                    angle=90.0),
    "steel wire": dict(line=dict(length=30.0, diameter=2e-3, density=7850.0,
                                 youngs_modulus=200e9), angle=30.0),
}


#: generalized-α: (Δt, ρ∞) of the rows; the line cases sample at 50 Hz, so 20 ms at most
IMPLICIT = ((2e-2, 0.5), (1e-2, 0.8), (1e-2, 0.5), (5e-3, 0.8), (2e-3, 0.8))


def model(case, n, dt, integrator, rho_inf=0.8):
    """ρ∞ is read by generalized-α only."""
    c = CASES[case]
    t = Tether(TetherParams(elements=(n,), dt=dt, integrator=integrator, rho_inf=rho_inf,
                            **c["line"]))
    straight(t, c["angle"])
    return t


def _timed(case, n, dt, integrator, repeats, duration, rate, rho_inf=0.8):
    """(median RTF, the last tether, its samples, its initial energy)."""
    rtf = []
    for _ in range(repeats):
        t = model(case, n, dt, integrator, rho_inf)
        e0 = t.energy().sum()
        w0 = time.perf_counter()
        out = t.run(duration, rate)
        rtf.append(duration / (time.perf_counter() - w0))
    return float(np.median(rtf)), t, out, e0


def line_case(case, duration, ns, repeats, rate=50):
    """Rows (integrator, N, Δt, RTF, ε*, drift) of one ANCF case (the integrator's name
    carries ρ∞ for generalized-α), the reference's N, and the explicit rows' stability
    limits {(integrator, N): Δt}."""
    length = CASES[case]["line"]["length"]
    n_ref = 2 * max(ns)
    ref = model(case, n_ref, 1e-5, "rk4")
    ref = model(case, n_ref, 0.2 * ref.stable_step(1.0), "rk4")
    tip_ref = ref.run(duration, rate).positions[:, -1]
    rows = []
    limits = {}

    def row(name, n, dt, rtf, t, out, e0):
        if t.status != "ok":
            rows.append((name, n, dt, float("nan"), float("nan"), float("nan")))
            return
        eps = 100 * np.linalg.norm(out.positions[:, -1] - tip_ref, axis=1).max() / length
        drift = abs(t.energy().sum() - e0)
        rows.append((name, n, dt, rtf, eps, drift))
        print(f"{case:10s} {name:26s} N {n:3d} dt {dt:.3g}  RTF {rtf:8.2f}  eps* {eps:.2e} %  "
              f"dE {drift:.1e} J", flush=True)

    for integrator in ("rk4", "verlet"):
        for n in ns:
            limit = limits[integrator, n] = model(case, n, 1e-5, integrator).stable_step(1.0)
            for frac in (0.8, 0.4, 0.1):
                row(integrator, n, frac * limit,
                    *_timed(case, n, frac * limit, integrator, repeats, duration, rate))
    for dt, rho in IMPLICIT:
        for n in ns:
            row(f"generalized-alpha ρ∞ {rho:g}", n, dt,
                *_timed(case, n, dt, "generalized-alpha", repeats, duration, rate, rho))
    return rows, n_ref, limits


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
            for integrator in ("rk4", "verlet", "generalized-alpha"):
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


def fig5_case():
    """Rows (method, step rule, RTF per window of L_s, tip ε* at the end) of Fig. 5: the
    model I line of 1 m, VB-VFE 10 + 10, body A shrinking from 0.5 m to 0.06 m at
    α = −0.02 m/s over 22 s.  The explicit steppers take 0.8 × their limit at the start,
    then the dimensionless (re-anchored) step follows the short body; generalized-α keeps a
    fixed step, or follows the short body as well.  Reference: RK4, re-anchored, at
    0.2 × its limit."""
    def fig5(integrator, dt, step):
        t = Tether(TetherParams(length=1.0, elements=(10, 10), length_a=0.5, alpha=-0.02,
                                dt=dt, step=step, integrator=integrator, **FIG5_LINE))
        straight(t, 30.0)
        return t

    marks = np.array([5.0, 10.0, 15.0, 20.0, 22.0])          # L_A = 0.4, 0.3, 0.2, 0.1, 0.06
    limit = {i: fig5(i, 1e-5, "reanchored").stable_step(1.0) for i in ("rk4", "verlet")}
    ref = fig5("rk4", 0.2 * limit["rk4"], "reanchored")
    tip_ref = ref.advance(marks).positions[:, -1]
    runs = [("rk4", 0.8 * limit["rk4"], "reanchored"), ("verlet", 0.8 * limit["verlet"], "reanchored"),
            ("generalized-alpha", 5e-3, "fixed"), ("generalized-alpha", 1e-3, "fixed"),
            ("generalized-alpha", 5e-3, "reanchored")]
    rows = []
    for integrator, dt, step in runs:
        t = fig5(integrator, dt, step)
        rtf, t0 = [], 0.0
        tips = []
        for mark in marks:
            w0 = time.perf_counter()
            out = t.advance(np.array([mark]))
            rtf.append((mark - t0) / (time.perf_counter() - w0))
            t0 = mark
            tips.append(out.positions[-1, -1] if len(out) else np.full(2, np.nan))
        eps = 100 * np.linalg.norm(np.array(tips) - tip_ref, axis=1).max() / 1.0
        rows.append((integrator, f"{step}, first Δt {dt:.3g}", rtf, eps, t.status))
        print(f"fig5 {integrator} {step} dt {dt:.3g}: RTF {['%.3g' % r for r in rtf]} eps* "
              f"{eps:.2e} % {t.status}", flush=True)
    return rows


def model_one_long(repeats, duration=5.0, n=40, rate=50):
    """Rows (integrator, Δt, RTF, ε*, Newton iterations, factorisations, halvings) of model
    I at N = 40 over 5 s: the explicit pair at 0.8 × their limits and every implicit row."""
    ref = model("model I", 160, 1e-5, "rk4")
    ref = model("model I", 160, 0.2 * ref.stable_step(1.0), "rk4")
    tip_ref = ref.run(duration, rate).positions[:, -1]
    runs = [(i, 0.8 * model("model I", n, 1e-5, i).stable_step(1.0), None)
            for i in ("rk4", "verlet")] + [("generalized-alpha", dt, rho) for dt, rho in IMPLICIT]
    rows = []
    for integrator, dt, rho in runs:
        rtf, t, out, _ = _timed("model I", n, dt, integrator, repeats, duration, rate,
                                0.8 if rho is None else rho)
        eps = (100 * np.linalg.norm(out.positions[:, -1] - tip_ref, axis=1).max() / 10.0
               if t.status == "ok" else float("nan"))
        name = integrator if rho is None else f"generalized-alpha ρ∞ {rho:g}"
        ns = t.newton_stats()
        stats = (("", "", "") if rho is None else
                 (f"{ns['iterations_per_step']:.2f}", f"{ns['factored_per_step']:.2f}",
                  f"{int(round(ns['steps'] - duration / dt))}"))
        rows.append((name, dt, rtf, eps) + stats)
        print(f"model I 5 s {name:26s} dt {dt:.3g} RTF {rtf:8.2f} eps* {eps:.2e} %", flush=True)
    return rows


def fitted_exponents(rows, limits):
    out = []
    for integrator in ("rk4", "verlet"):
        sel = [(n, r) for i, n, dt, r, e, d in rows if i == integrator and np.isfinite(r)
               and abs(dt / limits[integrator, n] - 0.8) < 1e-6]
        out += _exponent(sel, f"{integrator}: cost per simulated second at 0.8 × the limit",
                         "explicit: the step ∝ 1/N, the work per step ∝ N, so N²")
    for dt, rho in IMPLICIT:
        name = f"generalized-alpha ρ∞ {rho:g}"
        sel = [(n, r) for i, n, d, r, e, _ in rows if i == name and d == dt and np.isfinite(r)]
        out += _exponent(sel, f"{name}: cost per simulated second at Δt = {dt:g}",
                         "implicit: the work per step ∝ N, so N, if Newton's iterations do not "
                         "grow with N")
    return out


def _exponent(sel, what, expected):
    if len(sel) < 2:
        return []
    ns, rtf = np.array([s[0] for s in sel]), np.array([s[1] for s in sel])
    slope = np.polyfit(np.log(ns), np.log(1.0 / rtf), 1)[0]
    return [f"{what} grows as N^{slope:.2f} ({expected})."]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--duration", type=float, default=0.5)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    ns = (10, 20, 40, 80) if args.quick else (10, 20, 40, 80, 160)
    repeats = 1 if args.quick else 3
    for integrator in ("rk4", "verlet", "generalized-alpha"):    # compile before timing
        model("model I", 10, 1e-3 if integrator == "generalized-alpha" else 1e-5,
              integrator).run(1e-2, 1000)
    mode = "--quick" if args.quick else "full"
    lines = ["# Speed against error", "",
             f"`python bench/speed_vs_error.py{' --quick' if args.quick else ''}` ({mode}): one "
             f"core of a shared 2-core machine, median of {repeats}; tip ε* (% of L, max over "
             f"{args.duration:g} s) against RK4 at 0.2 × its stability limit with twice the "
             "largest N.", ""]
    panels = {}
    for case in CASES:
        rows, n_ref, limits = line_case(case, args.duration, ns, repeats)
        panels[case] = rows
        lines += [f"## {case} (reference N = {n_ref})", "",
                  "| integrator | N | Δt (s) | RTF | tip ε* max (%) | energy drift (J) |",
                  "|---|---|---|---|---|---|"]
        lines += [f"| {i} | {n} | {dt:.3g} | {r:.3g} | {e:.2e} | {d:.1e} |"
                  for i, n, dt, r, e, d in rows]
        lines += [""] + fitted_exponents(rows, limits) + [""]
    long_rows = model_one_long(repeats)
    lines += ["## model I, N = 40, 5 s (the targets)", "",
              "Against RK4 with N = 160 at 0.2 × its limit over the same 5 s.  Targets: explicit "
              "`dt: auto` RTF ≥ 150 at tip ε* < 0.01 %; implicit RTF ≥ 300 at < 0.1 % and ≥ 600 "
              "at < 1 %.", "",
              "| integrator | Δt (s) | RTF | tip ε* max (%) | Newton iterations a step | "
              "matrices factored a step | steps halved |",
              "|---|---|---|---|---|---|---|"]
    lines += [f"| {i} | {dt:.3g} | {r:.3g} | {e:.2e} | {it} | {fa} | {hv} |"
              for i, dt, r, e, it, fa, hv in long_rows]
    lines.append("")
    lines += ["## Fig. 5: RTF as the short body shrinks", "",
              "Model I line, L = 1 m, VB-VFE 10 + 10, L_A from 0.5 m to 0.06 m at α = −0.02 m/s "
              "(22 s); RTF over each window, tip ε* (% of L) the largest at the window ends "
              "against RK4 at 0.2 × its limit.", "",
              "| integrator | step | RTF, L_A 0.5→0.4 | 0.4→0.3 | 0.3→0.2 | 0.2→0.1 | 0.1→0.06 "
              "| tip ε* max (%) | status |", "|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {i} | {st} | " + " | ".join(f"{r:.3g}" for r in rtf) + f" | {e:.2e} | {stat} |"
              for i, st, rtf, e, stat in fig5_case()]
    lines.append("")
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
        for integrator, marker in (("rk4", "o"), ("verlet", "s"), ("generalized-alpha", "^")):
            e = [r[4] for r in rows if r[0].startswith(integrator)]
            s = [r[3] for r in rows if r[0].startswith(integrator)]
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
