"""Peers on the same scene, side by side:
scipy's solve_ivp (DOP853, Radau) on a plain numpy right-hand side, which is what a user would
write instead, and Exudyn (``ObjectANCFCable2D``) with its explicit solvers (RK44, velocity
Verlet, adaptive DOPRI5) and its implicit generalized-α solver, against this package's RK4,
Verlet and generalized-α.  Model I, ANCF N = 40, 5 s, same initial state (straight at 30° from
the downward vertical, at rest, the top position pinned at the origin, its slope free), output
at 200 Hz; error = tip ε* (% of L, max over the whole run) against the refined reference
bench/reference_model1.json (N = 320, rebuilt by bench/reference_model1.py).  Every run is
timed up to three times, interleaved round by round, and the median is reported.  The numpy
right-hand side is written here from the element matrices alone (mean-length axial force,
bending, gravity, consistent mass), so the run is also an independent check of the model's
equations.

Exudyn is this bench's own extra requirement (``pip install -r bench/requirements.txt``); without
it the Exudyn rows are skipped with a note.

    python bench/bench_peers.py [--quick] [--out bench/results_peers.md]
"""
import argparse
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

try:
    import exudyn as exu
except ImportError:                                   # the bench's own requirement; optional
    exu = None

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

import exudyn_model1  # noqa: E402
import reference_model1  # noqa: E402
from common import MODEL_ONE_LINE, write_report  # noqa: E402
from vbvfe_ros.model import Tether, TetherParams, element, straight  # noqa: E402

L, D, RHO, E, G, N = 10.0, 1e-3, 1780.0, 1.3e9, 9.81, 40
DURATION, RATE = 5.0, 200


class NumpyAncf:
    """Plain numpy: global coordinates [r_k, r'_k] per node, the top position pinned."""

    def __init__(self):
        a = np.pi * D**2 / 4
        self.ea, self.ei, self.rhoa = E * a, E * np.pi * D**4 / 64, RHO * a
        self.l = L / N
        n = 2 * (N + 1)
        t = np.array([1.0, self.l, 1.0, self.l])
        m = np.zeros((n, n))
        for k in range(N):
            m[2 * k:2 * k + 4, 2 * k:2 * k + 4] += self.rhoa * self.l * np.outer(t, t) * element.MASS
        self.free = np.arange(1, n)                          # row 0: the pinned top position
        self.minv = np.linalg.inv(m[np.ix_(self.free, self.free)])
        self.t = t
        self.n = n

    def accel(self, q):
        l, t = self.l, self.t
        e = np.stack([q[0:-2:2], l * q[1:-1:2], q[2::2], l * q[3::2]], axis=1)   # (N, 4, 2)
        ke = np.einsum("ab,kbc->kac", element.K_AXIAL, e)
        s = np.sqrt(np.einsum("kac,kac->k", e, ke))
        f = (self.ea / l * (1 - l / s))[:, None, None] * ke
        f += self.ei / l**3 * np.einsum("ab,kbc->kac", element.K_BEND, e)
        f[:, :, 1] += self.rhoa * l * G * element.LOAD
        f *= t[None, :, None]
        glob = np.zeros((self.n, 2))
        for a in range(4):
            np.add.at(glob, 2 * np.arange(N) + a, -f[:, a])
        acc = np.zeros((self.n, 2))
        acc[self.free] = self.minv @ glob[self.free]
        return acc

    def rhs(self, _t, y):
        q = y[:2 * self.n].reshape(self.n, 2)
        v = y[2 * self.n:]
        return np.concatenate([v, self.accel(q).ravel()])


def ours(dt, integrator, **kw):
    t = Tether(TetherParams(**MODEL_ONE_LINE, elements=(N,), dt=dt, integrator=integrator, **kw))
    straight(t, 30.0)
    return t


TIMES = np.arange(0, int(round(DURATION * RATE)) + 1) / RATE
ROUNDS = 3
LONG = 20.0        # s wall: a run this long in the first round is not repeated


def run_ours(dt, integ, **kw):
    t = ours(dt, integ, **kw)
    w0 = time.perf_counter()
    out = t.run(DURATION, RATE)
    return DURATION, time.perf_counter() - w0, out.positions[:, -1]


def run_scipy(model, y0, method, span, opts):
    sel = TIMES[TIMES <= span + 1e-12]
    w0 = time.perf_counter()
    sol = solve_ivp(model.rhs, (0.0, span), y0, method=method, t_eval=sel, **opts)
    wall = time.perf_counter() - w0
    return span, wall, sol.y[2 * (model.n - 2):2 * (model.n - 2) + 2].T    # the bottom position row


def run_exudyn(solver, dt=None, tol=None):
    """One Exudyn run (bench/exudyn_model1.py's model I at N), the sensor at the output
    period as a user would set it; only SolveDynamic is timed."""
    wall, tip = exudyn_model1.run(N, solver, DURATION, TIMES, dt=dt, tol=tol, every_step=False)
    return DURATION, wall, tip


def error(tip, ref):
    n = len(tip)
    return 100 * np.linalg.norm(tip - ref[:n], axis=1).max() / L


def main():
    import datetime
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "results_peers.md"))
    ap.add_argument("--quick", action="store_true", help="fewer step sizes (same duration)")
    args = ap.parse_args()
    ours(1e-5, "rk4").run(1e-3, 1000)                           # compile outside the timing
    ours(1e-3, "generalized-alpha").run(1e-2, 1000)
    _times, ref, meta = reference_model1.load()
    assert len(ref) == len(TIMES)
    notes = []

    # (name, group, thunk); group: "ours" or "peer"
    runs = []
    for name, dt, integ in (("vbvfe_ros RK4", 1.8e-4, "rk4"), ("vbvfe_ros RK4", 1e-5, "rk4"),
                            ("vbvfe_ros Verlet", 1.28e-4, "verlet")):
        runs.append((f"{name}, Δt = {dt:g}", "ours", lambda dt=dt, integ=integ: run_ours(dt, integ)))
    # generalized-α: at 200 Hz output the step is at most 5 ms
    ga = ((5e-3, 0.8), (5e-3, 0.5), (1e-3, 0.8)) if args.quick else \
        ((5e-3, 0.8), (5e-3, 0.5), (2.5e-3, 0.8), (1e-3, 0.8), (2e-4, 0.8))
    for dt, rho in ga:
        runs.append((f"vbvfe_ros generalized-α (ρ∞ = {rho:g}), Δt = {dt:g}", "ours",
                     lambda dt=dt, rho=rho: run_ours(dt, "generalized-alpha", rho_inf=rho)))
    model = NumpyAncf()
    start = ours(1e-5, "rk4")
    y0 = np.concatenate([start.q.ravel(), np.zeros(start.q.size)])
    scipy_cases = [("DOP853", DURATION, dict(rtol=1e-4, atol=1e-6)),
                   ("Radau", 0.02, dict(rtol=1e-6, atol=1e-9))]
    if not args.quick:
        scipy_cases.insert(0, ("DOP853", DURATION, dict(rtol=1e-8, atol=1e-10)))
    for method, span, opts in scipy_cases:
        runs.append((f"scipy {method} (numpy RHS), {opts}" + (f", {span:g} s only" if span < DURATION else ""),
                     "peer", lambda m=method, s=span, o=opts: run_scipy(model, y0, m, s, o)))

    single = []          # (name, RTF, error, stable), run once
    if exu is None:
        notes.append("Exudyn is not installed (`pip install -r bench/requirements.txt`): its rows "
                      "are skipped.")
        print("note: exudyn not installed; skipping the Exudyn peers", file=sys.stderr)
    else:
        # explicit solvers: the largest fixed step of the form 1/(200 k) stable over the 5 s
        scans = {"RK44": (55, 58, 60, 65, 70), "VV": (80, 85, 90, 100, 110, 125)}
        for solver, ks in scans.items():
            for k in ks:
                dt = 1.0 / (RATE * k)
                span, wall, tip = run_exudyn(solver, dt)
                label = f"Exudyn {exudyn_model1.SOLVERS[solver]}, Δt = {dt:.3g}"
                if tip is None or error(tip, ref) > 10.0:
                    single.append((label + " (unstable)", span / wall, np.nan, False))
                    continue
                runs.append((label + " (largest stable step found)", "peer",
                             lambda s=solver, dt=dt: run_exudyn(s, dt)))
                break
        runs.append(("Exudyn DOPRI5 adaptive, rtol = 0.0001, atol = 1e-06", "peer",
                     lambda: run_exudyn("DOPRI5", tol=(1e-4, 1e-6))))
        ga_steps = (5e-3, 1e-3) if args.quick else (5e-3, 1e-3, 2e-4)
        for dt in ga_steps:
            runs.append((f"Exudyn generalized-α (ρ∞ = 0.9), Δt = {dt:g}", "peer",
                         lambda dt=dt: run_exudyn("GA", dt)))

    # up to three rounds, each run once per round, interleaved: medians of runs that shared
    # the noise; a run longer than LONG s in the first round is not repeated
    walls = {name: [] for name, _, _ in runs}
    tips, spans = {}, {}
    for rnd in range(ROUNDS):
        for name, _group, thunk in runs:
            if rnd and walls[name][0] > LONG:
                continue
            span, wall, tip = thunk()
            walls[name].append(wall)
            tips[name], spans[name] = tip, span
            print(f"{name}: {wall:.1f} s wall", file=sys.stderr, flush=True)
        print(f"round {rnd + 1}/{ROUNDS} done", file=sys.stderr)

    rows = []            # (name, group, RTF, error, stable, repeats)
    for name, group, _ in runs:
        tip = tips[name]
        rtf = spans[name] / float(np.median(walls[name]))
        if tip is None:
            rows.append((name, group, rtf, np.nan, False, len(walls[name])))
            continue
        e = error(tip, ref)
        rows.append((name, group, rtf, e, bool(np.isfinite(e) and e < 10.0), len(walls[name])))
    for name, rtf, e, stable in single:
        rows.append((name, "single", rtf, e, stable, 1))

    def ours_at(e):
        """Our fastest RTF at equal or better error (None if none)."""
        mine = [r for _n, g, r, eo, st, _k in rows if g == "ours" and st and eo <= e]
        return max(mine) if mine else None

    lines = ["# Peers: model I, ANCF N = 40, 5 s", "",
             f"`python bench/bench_peers.py{' --quick' if args.quick else ''}`, "
             f"{datetime.date.today().isoformat()}, one core of a shared 2-core machine, "
             f"{DURATION:g} s simulated (unless noted: the whole swing out and back, through the "
             "whip at the bottom at t ≈ 1.5–1.8 s), output at 200 Hz. **Error: tip ε* (% of L), "
             "the largest over the whole run, against the refined reference "
             "`bench/reference_model1.json`** (the conventional ANCF at N = 320, RK4 at "
             "0.2 × its limit; N = 160 → 320 moves its tip by 4.3e-3 % of L, so the reference "
             "is good to about 5e-4 %; `python bench/reference_model1.py`). Every row has "
             f"N = {N}, so an error is this N's discretisation error plus the integrator's. "
             "RTF = simulated s per wall s, the median of "
             f"{ROUNDS} runs interleaved with all the others (rows marked ¹: one run; a run "
             f"over {LONG:g} s wall in the first round is not repeated); speeds are ratios of "
             "runs made side by side in this one run, not absolute figures. "
             "Ratio = our fastest run at equal or better error, divided by this run's RTF.", "",
             "| run | RTF | tip ε* max (% of L) | stable | runs | ratio: ours / this |",
             "|---|---|---|---|---|---|"]
    for n, g, r, e, st, k in rows:
        mine = ours_at(e) if (g != "ours" and st) else None
        lines.append(f"| {n}{'¹' if k == 1 else ''} | {r:.3g} | "
                     f"{'diverged' if not st else f'{e:.2e}'} | {'yes' if st else 'no'} | {k} | "
                     f"{'' if mine is None else f'{mine / r:.0f}×'} |")
    best_ours = max(r for _n, g, r, _e, st, _k in rows if g == "ours" and st)
    peers = [(n, r, e) for n, g, r, e, st, _k in rows if g == "peer" and st and "only" not in n]
    fast_name, fast_rtf, fast_err = max(peers, key=lambda p: p[1])
    lines += ["", f"Fastest of ours against the fastest peer ({fast_name}, RTF {fast_rtf:.3g}, "
              f"{fast_err:.2e} % of L): {best_ours / fast_rtf:.0f}×."]
    for n, r, e in peers:
        m = ours_at(e)
        lines.append(f"At the error of {n} ({e:.2e} %): "
                     + (f"ours is {m / r:.0f}× faster." if m is not None else
                        "none of our rows is as accurate."))
    if exu is not None:
        lines += ["", "Notes on the Exudyn rows:", "",
                  f"- Exudyn {exu.__version__}: {N} `ObjectANCFCable2D` elements on "
                  "`NodePoint2DSlope1` nodes with the same EA, EI and ρA, gravity as "
                  "`LoadMassProportional`, the top node's two position coordinates fixed by "
                  "`CoordinateConstraint`s to ground, its slope free (bench/exudyn_model1.py); its "
                  "default Gauss integration; one thread; otherwise its default settings. Only "
                  "`SolveDynamic` is timed. The tip sensor writes at the output period; its "
                  "samples are interpolated onto the output grid.",
                  "- Exudyn's element has the pointwise axial strain and the material curvature; "
                  "ours at its default the element's mean-length axial force and bending linear in "
                  "r″. At model I's small strain both converge to one continuum: the reference's "
                  "own curvature run (N = 320) is 1.1e-4 % of L from the linear one. The Exudyn "
                  "runs at N = 40 are 0.2–0.4 % of L from the reference, about twice our N = 40, "
                  "and over 5 s they do not converge in Δt at N = 40: velocity Verlet at "
                  "Δt 2e-5 → 1e-5 moves the tip by 0.09 % of L, and the runs part at the whip "
                  "(t ≈ 1.5–1.8 s), while our RK4 at N = 40 moves by 3e-8 % for the same halving "
                  "(bench/exudyn_model1.py). Exudyn is therefore not the reference here.",
                  "- Explicit steps are scanned over Δt = 1/(200 k) so that the steps hit the output "
                  "times; \"largest stable step found\" is the largest stable one over the 5 s in "
                  "that scan, the unstable rows are the larger steps tried (NaN or the tip off by "
                  "more than 10 % of L)."]
    if exu is None:
        lines.append("")
    lines += [f"- {n}" for n in notes]
    lines.append("")
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
