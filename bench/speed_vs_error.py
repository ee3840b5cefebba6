"""Speed against true error: integrator × step × N on
each case, real-time factor on one core against the error with respect to an independent
reference over the whole run.  Writes bench/results_speed_vs_error.md and bench/speed_vs_error.png
(RTF against error, log–log, one marker per method/integrator, the peers of
bench/results_peers.md on the model I panel).

Cases and their references:
- model I (fluorocarbon pendulum, L = 10 m, from 30°), 5 s: tip ε* (% of L, max over the 5 s
  at 50 Hz) against bench/reference_model1.json (the conventional ANCF refined to N = 320, RK4;
  bench/reference_model1.py);
- model 0 (the paper's very flexible beam, L = 1.2 m, released horizontal), 1 s: the tip's
  largest distance at t = 0.1, …, 1.0 s from Exudyn's converged ObjectANCFCable2D
  (test/test_bending.py, bench/exudyn_model0.py), with linear and material-curvature bending;
- the drone scene (config/scenarios/drone_lowering.yaml through the Simulation), the whole 41 s:
  the top force error against the neutral reference of bench/bench_water.py (the conventional
  ANCF with 240 elements), max over the run of |F − F_ref| / |F_ref|.
Last, the fastest configuration (method, N, integrator, step) reaching 1 %, 0.5 % and 0.1 %.

    python bench/speed_vs_error.py [--quick] [--drone-cache FILE.npz]

--quick: N up to 80 on the lines, one repeat, fewer drone rows (the same durations).  The full
run: N up to 160, the median of 3 (interleaved by repeat), and Fig. 5 (RTF as VB-VFE's short body
shrinks).  --drone-cache keeps the drone reference (about 3 minutes to make) between runs.
"""
import argparse
import dataclasses
import datetime
import importlib.util
import os
import re
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

import reference_model1  # noqa: E402
from common import MODEL_ONE_LINE, write_report  # noqa: E402
from vbvfe_ros.model import Tether, TetherParams, straight  # noqa: E402

FIG5_LINE = dict(diameter=1e-3, density=1780.0, youngs_modulus=1.3e9, compression=True)  # the paper's beam
MODEL0 = dict(length=1.2, diameter=0.05, density=5540.0, youngs_modulus=0.7e6, compression=True)
CASES = {
    "model I": dict(line=MODEL_ONE_LINE, angle=30.0),
    "model 0": dict(line=MODEL0, angle=90.0),
}
#: generalized-α: (Δt, ρ∞) of the rows; model I samples at 50 Hz, so 20 ms at most
IMPLICIT = ((2e-2, 0.5), (1e-2, 0.8), (5e-3, 0.8), (2e-3, 0.8), (1e-3, 0.8))
FRACS = (0.8, 0.4)                 # explicit steps: × the stability limit
TARGETS = (1.0, 0.5, 0.1)


def exudyn_model0():
    """(times, tip) of Exudyn's converged model 0, as carried by test/test_bending.py."""
    tests = os.path.join(HERE, "..", "test")
    sys.path.insert(0, tests)
    spec = importlib.util.spec_from_file_location("test_bending",
                                                  os.path.join(tests, "test_bending.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.EXUDYN_TIMES, mod.EXUDYN_MODEL0


def model(case, elements, dt, integrator, rho_inf=0.8, bending="linear", length_a=None):
    c = CASES[case]
    t = Tether(TetherParams(elements=elements, dt=dt, integrator=integrator, rho_inf=rho_inf,
                            bending=bending, length_a=length_a, **c["line"]))
    straight(t, c["angle"])
    return t


def configs(case, ns):
    """(method, bending, elements, length_a, integrator, ρ∞, Δt, label of the step)."""
    out = []
    bendings = ("linear", "curvature") if case == "model 0" else ("linear",)
    length = CASES[case]["line"]["length"]
    for bending in bendings:
        meshes = [("ancf", (n,), None) for n in ns]
        if case == "model I":          # VB-VFE: two bodies of half the line each (α = 0)
            meshes += [("vb-vfe", (n // 2, n // 2), length / 2) for n in ns if n >= 20]
        for method, el, la in meshes:
            for integ in ("rk4", "verlet"):
                lim = model(case, el, 1e-5, integ, bending=bending, length_a=la).stable_step(1.0)
                for frac in FRACS:
                    out.append((method, bending, el, la, integ, 0.8, frac * lim,
                                f"{frac:g} × limit"))
            for dt, rho in IMPLICIT:
                out.append((method, bending, el, la, "generalized-alpha", rho, dt, f"ρ∞ {rho:g}"))
    return out


def line_case(case, ns, repeats):
    """Rows (method, bending, N, integrator, step label, Δt, RTF, error %) of one case."""
    if case == "model I":
        _t, tip_ref, _m = reference_model1.load()
        rate = 50
        tip_ref = tip_ref[::200 // rate]
        duration = 5.0
        grid = None
    else:
        grid, tip_ref = exudyn_model0()
        duration = float(grid[-1])
    length = CASES[case]["line"]["length"]
    cfg = configs(case, ns)
    walls = {k: [] for k in range(len(cfg))}
    errs = {}
    for rep in range(repeats):                       # interleaved: each repeat runs them all
        for k, (method, bending, el, la, integ, rho, dt, _lbl) in enumerate(cfg):
            t = model(case, el, dt, integ, rho, bending, la)
            w0 = time.perf_counter()
            out = t.run(duration, rate) if grid is None else t.advance(grid)
            walls[k].append(time.perf_counter() - w0)
            if rep == 0:
                ok = t.status == "ok" and len(out.positions) == len(tip_ref)
                errs[k] = (100 * np.linalg.norm(out.positions[:, -1] - tip_ref, axis=1).max()
                           / length if ok else float("nan"))
                print(f"{case} {method} {bending} {sum(el)} {integ} {dt:.3g}: "
                      f"RTF {duration / walls[k][0]:.3g} err {errs[k]:.2e} %", flush=True)
    return [(m, b, sum(el), i, lbl, dt, duration / float(np.median(walls[k])), errs[k])
            for k, (m, b, el, la, i, rho, dt, lbl) in enumerate(cfg)]


def drone_reference(cache):
    """The neutral reference of bench/bench_water.py: the conventional ANCF with 4N = 240."""
    if cache and os.path.exists(cache):
        z = np.load(cache)
        return z["t"], z["top_force"]
    import bench_water
    n = sum(bench_water.load_scenario(bench_water.DRONE).method.elements)
    ref, *_ = bench_water.drone_run(elements=4 * n)
    if cache:
        np.savez(cache, t=ref.t, top_force=ref.top_force)
    return ref.t, ref.top_force


DRONE_FULL = [("vb-vfe", (24, 6)), ("vb-vfe", (48, 12)), ("vb-vfe", (96, 24)),
              ("ancf", (20,)), ("ancf", (30,)), ("ancf", (60,)), ("ancf", (120,))]
DRONE_QUICK = [("vb-vfe", (24, 6)), ("vb-vfe", (48, 12)), ("ancf", (30,)), ("ancf", (60,))]


def drone_case(quick, cache):
    """Rows (method, N, integrator, step, RTF, steps, top force error max %) of the drone
    scene over the whole run, against the ANCF 240 reference."""
    import bench_water
    import vbvfe_ros.simulation as simulation
    t_ref, f_ref = drone_reference(cache)
    base = bench_water.load_scenario(bench_water.DRONE)
    rows = []
    steps_of = [("rk4", "auto"), ("verlet", "auto"), ("generalized-alpha", 5e-3),
                ("generalized-alpha", 1e-3)]
    for formulation, elements in (DRONE_QUICK if quick else DRONE_FULL):
        for integrator, dt in steps_of:
            kw = dict(formulation=formulation, elements=elements, integrator=integrator, dt=dt,
                      rho_inf=0.8 if integrator == "generalized-alpha" else None)
            if formulation == "ancf":
                kw.update(initial_length_a=None, alpha=0.0, alpha_max=None, track_time=None)
            sc = dataclasses.replace(base, method=dataclasses.replace(base.method, **kw))
            sim = simulation.Simulation(sc)
            times = np.arange(1, int(round(sc.duration * sc.output.rate)) + 1) / sc.output.rate
            w0 = time.perf_counter()
            out = sim.advance(times)
            wall = time.perf_counter() - w0
            if sim.status != "ok" or len(out.t) != len(t_ref):
                err = float("nan")
            else:
                err = 100 * (np.linalg.norm(out.top_force - f_ref, axis=1)
                             / np.linalg.norm(f_ref, axis=1)).max()
            rows.append((formulation, sum(elements), integrator, str(dt), sim.t / wall,
                         sim.steps_taken, err))
            print(f"drone {formulation} {elements} {integrator} {dt}: RTF {sim.t / wall:.3g} "
                  f"force {err:.3f} %", flush=True)
    return rows


def fastest(rows, err_of, rtf_of, targets=TARGETS):
    """{target: the row of the largest RTF with error < target (None if none)}."""
    out = {}
    for target in targets:
        ok = [r for r in rows if np.isfinite(err_of(r)) and err_of(r) < target]
        out[target] = max(ok, key=rtf_of) if ok else None
    return out


def parse_table():
    """The measured rows of bench/results_speed_vs_error.md: {stamp, panels, fig5, drone}."""
    text = open(os.path.join(HERE, "results_speed_vs_error.md")).read().splitlines()
    out = dict(stamp=text[2].split(", one core")[0], panels={c: [] for c in CASES}, fig5=[],
               drone=[])
    section = None
    for line in text:
        if line.startswith("## "):
            section = ("model I" if line.startswith("## model I") else
                       "model 0" if line.startswith("## model 0") else
                       "fig5" if line.startswith("## Fig. 5") else
                       "drone" if line.startswith("## drone") else None)
        if section == "fig5" and not line.startswith("## The"):
            out["fig5"].append(line)
        cells = [c.strip() for c in line.strip("|").split("|")] if line.startswith("| ") else []
        if not cells or cells[0] in ("method", "integrator") or cells[0].startswith("---"):
            continue
        num = lambda c: float(c) if c not in ("", "nan") else float("nan")   # noqa: E731
        if section in CASES and len(cells) == 8:
            m, b, n, i, lbl, dt, r, e = cells
            out["panels"][section].append((m, b, int(n), i, lbl, num(dt), num(r), num(e)))
        elif section == "drone" and len(cells) == 7:
            m, n, i, dt, r, st, e = cells
            out["drone"].append((m, int(n), i, dt, num(r), int(st), num(e)))
    return out


def peers_from_table():
    """(name, RTF, error) of the peer rows of bench/results_peers.md (for the plot)."""
    path = os.path.join(HERE, "results_peers.md")
    out = []
    if not os.path.exists(path):
        return out
    for line in open(path):
        m = re.match(r"\| ((?:scipy|Exudyn)[^|]*?)¹? \| ([0-9.e+-]+) \| ([0-9.e+-]+) \|", line)
        if m and "only" not in m.group(1):
            out.append((m.group(1), float(m.group(2)), float(m.group(3))))
    return out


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


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--drone-cache", help="an .npz for the drone reference")
    ap.add_argument("--no-drone", action="store_true")
    ap.add_argument("--from-table", action="store_true",
                    help="no runs: re-render the fastest-configuration table and the plot from "
                         "the measured rows of bench/results_speed_vs_error.md and the current "
                         "bench/results_peers.md")
    args = ap.parse_args()
    old = parse_table() if args.from_table else None
    ns = (10, 20, 40, 80) if args.quick else (10, 20, 40, 80, 160)
    repeats = 1 if args.quick else 3
    for integrator in ("rk4", "verlet", "generalized-alpha") if old is None else ():
        model("model I", (10,), 1e-3 if integrator == "generalized-alpha" else 1e-5,
              integrator).run(1e-2, 1000)
    mode = " --quick" if args.quick else ""
    stamp = (old["stamp"] if old else
             f"`python bench/speed_vs_error.py{mode}`, {datetime.date.today().isoformat()}")
    lines = ["# Speed against true error", "",
             f"{stamp}, one "
             f"core of a shared 2-core machine; RTF = simulated s per wall s, the median of "
             f"{repeats} (runs interleaved), a ratio between rows of this one run, not an absolute "
             "figure. Every error is against an independent reference over the whole run "
             "(stated per case). Explicit rows step at 0.8 and 0.4 × their stability limit; "
             "generalized-α at fixed steps. VB-VFE rows on the lines: two bodies of half the "
             "line each, α = 0.", ""]
    m1 = _t, _tip, meta = reference_model1.load()
    panels = {}
    for case in CASES:
        rows = old["panels"][case] if old else line_case(case, ns, repeats)
        panels[case] = rows
        if case == "model I":
            lines += ["## model I, 5 s", "",
                      "Tip ε* (% of L), the largest over 0–5 s at 50 Hz, against "
                      f"`bench/reference_model1.json`: {meta['what']}; "
                      + "; ".join(meta["convergence"]) + ". N = 160 is the finest row here.", ""]
        else:
            lines += ["## model 0, 1 s", "",
                      "The tip's largest distance (% of L) at t = 0.1, 0.2, …, 1.0 s from Exudyn "
                      "1.13.6's ObjectANCFCable2D converged (N = 160, generalized-α at Δt = 5e-5; "
                      "N = 80 → 160 moves it by 1.0e-4 % of L; test/test_bending.py, "
                      "bench/exudyn_model0.py). Exudyn's RK44 at N = 40 differs from its "
                      "generalized-α by 0.03 % of L at t = 0.2 s (bench/results_bending.md): "
                      "errors below about 0.03 % are within the reference's own spread. The 1 s "
                      "runs take a few ms of wall at the fastest rows: their RTFs scatter by 2× "
                      "and more.", ""]
        lines += ["| method | bending | N | integrator | step | Δt (s) | RTF | error max (% of L) |",
                  "|---|---|---|---|---|---|---|---|"]
        lines += [f"| {m} | {b} | {n} | {i} | {lbl} | {dt:.3g} | {r:.3g} | {e:.2e} |"
                  for m, b, n, i, lbl, dt, r, e in rows]
        lines.append("")
    if old and old["fig5"]:
        lines += [x for x in old["fig5"] if not x.startswith("Rows marked diverged")]
    elif not args.quick and not old:
        lines += ["## Fig. 5: RTF as the short body shrinks", "",
                  "Model I line, L = 1 m, VB-VFE 10 + 10, L_A from 0.5 m to 0.06 m at α = "
                  "−0.02 m/s (22 s); RTF over each window. The error here is the integration "
                  "error alone (tip ε* at the window ends against RK4 at 0.2 × its limit on the "
                  "same mesh), not a true error.", "",
                  "| integrator | step | RTF, L_A 0.5→0.4 | 0.4→0.3 | 0.3→0.2 | 0.2→0.1 | 0.1→0.06 "
                  "| integration error (%) | status |", "|---|---|---|---|---|---|---|---|---|"]
        lines += [f"| {i} | {st} | " + " | ".join(f"{r:.3g}" for r in rtf) + f" | {e:.2e} | {stat} |"
                  for i, st, rtf, e, stat in fig5_case()]
        lines.append("")
    if any("| diverged |" in x for x in lines):
        lines += ["Rows marked diverged stopped before the end (their RTF counts only the "
                  "windows before), so they give no figure.", ""]
    drone = (old["drone"] if old else
             [] if args.no_drone else drone_case(args.quick, args.drone_cache))
    if drone:
        lines += ["## drone_lowering, 41 s", "",
                  "`config/scenarios/drone_lowering.yaml` through the Simulation, the whole 41 s, "
                  "one run each. Top force error: max over the run of |F − F_ref| / |F_ref| "
                  "against the neutral reference of `bench/bench_water.py` (the conventional ANCF "
                  "with 240 elements, which VB-VFE 192+48 meets to 0.015 % in the top force, "
                  "bench/results_water.md). Step auto: 0.8 × the RK4 (Verlet) limit at the start, "
                  "then that Courant number on the shortest element.", "",
                  "| method | N | integrator | Δt (s) | RTF | steps | top force error max (%) |",
                  "|---|---|---|---|---|---|---|"]
        lines += [f"| {m} | {n} | {i} | {dt} | {r:.3g} | {st} | {e:.3f} |"
                  for m, n, i, dt, r, st, e in drone]
        lines.append("")
    lines += ["## The fastest configuration at each error", "",
              "Of the rows above (this run), the one of the largest RTF whose error is below the "
              "target: model I tip ε* over 5 s (% of L, against the N = 320 reference), model 0 "
              "tip (% of L, against Exudyn), drone top force (%, against ANCF 240).", "",
              "| case | target | method | bending | N | integrator | Δt (s) | RTF | error (%) |",
              "|---|---|---|---|---|---|---|---|---|"]
    for case, rows in panels.items():
        for target, r in fastest(rows, lambda r: r[7], lambda r: r[6]).items():
            lines.append(f"| {case} | < {target:g} % | " + (
                "none | | | | | | |" if r is None else
                f"{r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[5]:.3g} | {r[6]:.3g} | {r[7]:.2e} |"))
    for target, r in fastest(drone, lambda r: r[6], lambda r: r[4]).items() if drone else []:
        lines.append(f"| drone_lowering top force | < {target:g} % | " + (
            "none | | | | | | |" if r is None else
            f"{r[0]} | linear | {r[1]} | {r[2]} | {r[3]} | {r[4]:.3g} | {r[6]:.3f} |"))
    peers = peers_from_table()
    if peers:
        best = fastest([(n, r, e) for n, r, e in peers], lambda p: p[2], lambda p: p[1])
        for target, p in best.items():
            lines.append(f"| model I, peers at N = 40 (bench/results_peers.md) | < {target:g} % | "
                         + ("none | | | | | | |" if p is None else
                            f"{p[0]} | | 40 | | | {p[1]:.3g} (in the peers run: compare with our rows there, not here) | {p[2]:.2e} |"))
    lines.append("")
    if old:
        lines += [f"(The peers' rows and the plot re-rendered with `--from-table` on "
                  f"{datetime.date.today().isoformat()} from bench/results_peers.md; no rows "
                  "re-measured.)", ""]
    write_report(os.path.join(HERE, "results_speed_vs_error.md"), lines)
    plot(panels, drone, peers)


def plot(panels, drone, peers):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(panels) + (1 if drone else 0)
    fig, axes = plt.subplots(1, n, figsize=(5.2 * n, 4.4))
    marks = {"rk4": "o", "verlet": "s", "generalized-alpha": "^"}
    for ax, (case, rows) in zip(axes, panels.items()):
        for key in sorted({(m, b, i) for m, b, _n, i, *_ in rows}):
            sel = [r for r in rows if (r[0], r[1], r[3]) == key and np.isfinite(r[7])]
            label = f"{key[0]} {key[2]}" + (f" ({key[1]})" if case == "model 0" else "")
            ax.loglog([r[7] for r in sel], [r[6] for r in sel], marks[key[2]],
                      fillstyle="none" if key[0] == "vb-vfe" or key[1] == "curvature" else "full",
                      label=label, alpha=0.8)
        if case == "model I":
            for name, rtf, e in peers:
                ax.loglog([e], [rtf], "x" if name.startswith("Exudyn") else "+", color="k",
                          alpha=0.7)
            ax.loglog([], [], "x", color="k", label="Exudyn (N = 40; RTF from the peers run)")
            ax.loglog([], [], "+", color="k", label="scipy (N = 40; RTF from the peers run)")
            ax.set_title("model I, 5 s, against ANCF N = 320")
        else:
            ax.set_title("model 0, 1 s, against Exudyn")
        ax.set_xlabel("tip error max (% of L)")
    if drone:
        ax = axes[-1]
        for key in sorted({(m, i) for m, _n, i, *_ in drone}):
            sel = [r for r in drone if (r[0], r[2]) == key and np.isfinite(r[6])]
            ax.loglog([r[6] for r in sel], [r[4] for r in sel], marks[key[1]],
                      fillstyle="none" if key[0] == "vb-vfe" else "full",
                      label=f"{key[0]} {key[1]}")
        ax.set_title("drone_lowering, 41 s, against ANCF 240")
        ax.set_xlabel("top force error max (%)")
    axes[0].set_ylabel("real-time factor (this run)")
    for ax in axes:
        for target in TARGETS:
            ax.axvline(target, color="0.8", lw=0.8)
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "speed_vs_error.png"), dpi=100)


if __name__ == "__main__":
    main()
