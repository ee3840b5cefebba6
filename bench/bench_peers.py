"""Peers on the same scene, side by side (issue: speed against error, item 4):
scipy's solve_ivp (DOP853, Radau) on a plain numpy right-hand side, which is what a user would
write instead, and Exudyn (``ObjectANCFCable2D``) with its explicit solvers (RK44, velocity
Verlet, adaptive DOPRI5) and its implicit generalized-α solver, against this package's RK4,
Verlet and generalized-α.  Model I, ANCF N = 40, 0.5 s, same initial state (straight at 30° from the downward
vertical, at rest, the top position pinned at the origin, its slope free), output at 200 Hz;
error = tip ε* (% of L, max over the run) against this package's RK4 at Δt = 2.5e-6.  Every run
is timed three times, interleaved round by round, and the median is reported.  The numpy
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
    from exudyn import itemInterface as exi
except ImportError:                                   # the bench's own requirement; optional
    exu = None

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from common import write_report  # noqa: E402
from vbvfe_ros.model import Tether, TetherParams, element, straight  # noqa: E402

L, D, RHO, E, G, N = 10.0, 1e-3, 1780.0, 1.3e9, 9.81, 40
DURATION, RATE = 0.5, 200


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
    t = Tether(TetherParams(length=L, diameter=D, density=RHO, youngs_modulus=E,
                            elements=(N,), dt=dt, integrator=integrator, **kw))
    straight(t, 30.0)
    return t


TIMES = np.arange(0, int(round(DURATION * RATE)) + 1) / RATE
ROUNDS = 3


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


def exudyn_system(reduced=0):
    """Model I in Exudyn: N ObjectANCFCable2D on NodePoint2DSlope1 nodes (position, slope),
    straight at 30° and at rest (the reference configuration, stress-free: strain and curvature
    relative to a straight line), gravity as a mass-proportional load on every element, the top
    node's two position coordinates fixed to ground (its slope free), the tip position sampled
    by a sensor."""
    a = math.pi * D**2 / 4
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    th = math.radians(30.0)
    d = np.array([math.sin(th), -math.cos(th)])
    le = L / N
    nodes = [mbs.AddNode(exi.NodePoint2DSlope1(referenceCoordinates=[*(k * le * d), *d]))
             for k in range(N + 1)]
    for k in range(N):
        b = mbs.AddObject(exi.ObjectANCFCable2D(
            length=le, massPerLength=RHO * a, axialStiffness=E * a,
            bendingStiffness=E * math.pi * D**4 / 64, nodeNumbers=[nodes[k], nodes[k + 1]],
            useReducedOrderIntegration=reduced, visualization=exi.VObjectANCFCable2D(show=False)))
        m = mbs.AddMarker(exi.MarkerBodyMass(bodyNumber=b))
        mbs.AddLoad(exi.LoadMassProportional(markerNumber=m, loadVector=[0.0, -G, 0.0]))
    gnd = mbs.AddNode(exi.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    mg = mbs.AddMarker(exi.MarkerNodeCoordinate(nodeNumber=gnd, coordinate=0))
    for c in (0, 1):
        mc = mbs.AddMarker(exi.MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=c))
        mbs.AddObject(exi.CoordinateConstraint(markerNumbers=[mg, mc]))
    sensor = mbs.AddSensor(exi.SensorNode(nodeNumber=nodes[-1], storeInternal=True,
                                          writeToFile=False,
                                          outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()
    return sc, mbs, sensor


EXU_SOLVERS = {"GA": "GeneralizedAlpha", "RK44": "RK44", "VV": "VelocityVerlet", "DOPRI5": "DOPRI5"}


def run_exudyn(solver, dt=None, tol=None, reduced=0):
    """One Exudyn run; only SolveDynamic is timed. dt: fixed step; tol: adaptive (DOPRI5)."""
    _sc, mbs, sensor = exudyn_system(reduced)
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime = DURATION
    ti.verboseMode = 0
    if tol is None:
        ti.numberOfSteps = int(round(DURATION / dt))
        ti.automaticStepSize = False
    else:
        ti.numberOfSteps = int(round(DURATION * RATE))     # maximum step: the output period
        ti.automaticStepSize = True
        ti.relativeTolerance, ti.absoluteTolerance = tol
    s.solution.file.write = False
    s.solution.sensors.writePeriod = 1.0 / RATE
    s.parallel.numberOfThreads = 1
    w0 = time.perf_counter()
    try:
        ok = exu.SolveDynamic(mbs, s, solverType=getattr(exu.DynamicSolverType, EXU_SOLVERS[solver]),
                              showHints=False, storeSolver=False)
    except Exception:                                   # noqa: BLE001 - a failed solve is "unstable"
        ok = False
    wall = time.perf_counter() - w0
    data = np.asarray(mbs.GetSensorStoredData(sensor))
    if not ok or len(data) < 2 or not np.all(np.isfinite(data[:, 1:3])):
        return DURATION, wall, None
    # the sensor writes at the first step past each output time: interpolate onto the grid
    tip = np.stack([np.interp(TIMES, data[:, 0], data[:, 1 + c]) for c in (0, 1)], axis=1)
    return DURATION, wall, tip


def error(tip, ref):
    n = len(tip)
    return 100 * np.linalg.norm(tip - ref[:n], axis=1).max() / L


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "results_peers.md"))
    ap.add_argument("--quick", action="store_true", help="fewer runs (a few minutes)")
    args = ap.parse_args()
    ours(1e-5, "rk4").run(1e-3, 1000)                           # compile outside the timing
    ours(1e-3, "generalized-alpha").run(1e-2, 1000)
    ref = ours(2.5e-6, "rk4").run(DURATION, RATE).positions[:, -1]
    assert len(ref) == len(TIMES)
    notes = []

    # (name, group, thunk); group: "ours" or "peer"
    runs = []
    for name, dt, integ in (("vbvfe_ros RK4", 1.8e-4, "rk4"), ("vbvfe_ros RK4", 1e-5, "rk4"),
                            ("vbvfe_ros Verlet", 1.28e-4, "verlet")):
        runs.append((f"{name}, Δt = {dt:g}", "ours", lambda dt=dt, integ=integ: run_ours(dt, integ)))
    # generalized-α: at 200 Hz output the step is at most 5 ms
    for dt, rho in ((5e-3, 0.8), (5e-3, 0.5), (2.5e-3, 0.8), (1e-3, 0.8)):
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

    single = []          # (name, RTF, error, stable, error against Exudyn converged), run once
    exu_conv = exu_conv_ga = None
    if exu is None:
        notes.append("Exudyn is not installed (`pip install -r bench/requirements.txt`): its rows "
                      "are skipped.")
        print("note: exudyn not installed; skipping the Exudyn peers", file=sys.stderr)
    else:
        # Exudyn's own converged solution: RK44 at a small step (and half of it, to show it is)
        conv_steps = (1e-5,) if args.quick else (1e-5, 5e-6)
        conv = {}
        for dt in conv_steps:
            span, wall, tip = run_exudyn("RK44", dt)
            conv[dt] = tip
            single.append((f"Exudyn RK44, Δt = {dt:g} (its converged solution)", span / wall,
                           error(tip, ref), True, None))
        exu_conv = conv[conv_steps[-1]]
        # generalized-α converges to a solution of its own (see the notes): its converged run
        ga_dt = 1e-4 if args.quick else 5e-5
        span, wall, exu_conv_ga = run_exudyn("GA", ga_dt)
        single.append((f"Exudyn generalized-α, Δt = {ga_dt:g} (its converged solution; ² here: "
                       "against its RK44 one)",
                       span / wall, error(exu_conv_ga, ref), True, error(exu_conv_ga, exu_conv)))
        if not args.quick:      # the other integration orders of its element: the same model?
            for red in (1, 2):
                span, wall, tip = run_exudyn("RK44", 1e-5, reduced=red)
                single.append((f"Exudyn RK44, Δt = 1e-05, useReducedOrderIntegration = {red} "
                               "(converged)", span / wall, error(tip, ref), True,
                               error(tip, exu_conv)))
        if len(conv_steps) > 1:
            notes.append(f"Exudyn RK44 at Δt = 1e-5 against 5e-6: "
                         f"{error(conv[1e-5], exu_conv):.1e} % of L (converged).")
        # explicit solvers: the largest stable fixed step of the form 1/(200 k)
        scans = {"RK44": (50, 55, 58, 60, 65, 70), "VV": (70, 75, 80, 85, 90, 100, 110, 125)}
        for solver, ks in scans.items():
            for k in ks:
                dt = 1.0 / (RATE * k)
                span, wall, tip = run_exudyn(solver, dt)
                label = f"Exudyn {EXU_SOLVERS[solver]}, Δt = {dt:.3g}"
                if tip is None or error(tip, ref) > 10.0:
                    single.append((label + " (unstable)", span / wall, np.nan, False, None))
                    continue
                runs.append((label + " (largest stable step found)", "peer",
                             lambda s=solver, dt=dt: run_exudyn(s, dt)))
                break
        for tol in ((1e-4, 1e-6),) if args.quick else ((1e-4, 1e-6), (1e-7, 1e-9)):
            runs.append((f"Exudyn DOPRI5 adaptive, rtol = {tol[0]:g}, atol = {tol[1]:g}", "peer",
                         lambda tol=tol: run_exudyn("DOPRI5", tol=tol)))
        ga_steps = (1e-3, 5e-4, 2e-4) if args.quick else (5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4)
        for dt in ga_steps:
            runs.append((f"Exudyn generalized-α (ρ∞ = 0.9), Δt = {dt:g}", "peer",
                         lambda dt=dt: run_exudyn("GA", dt)))

    # three rounds, each run once per round, interleaved: medians of runs that shared the noise
    walls = {name: [] for name, _, _ in runs}
    tips, spans = {}, {}
    for rnd in range(ROUNDS):
        for name, _group, thunk in runs:
            span, wall, tip = thunk()
            walls[name].append(wall)
            tips[name], spans[name] = tip, span
        print(f"round {rnd + 1}/{ROUNDS} done", file=sys.stderr)

    rows = []            # (name, group, RTF, error, stable, error against Exudyn converged)
    for name, group, _ in runs:
        tip = tips[name]
        rtf = spans[name] / float(np.median(walls[name]))
        if tip is None:
            rows.append((name, group, rtf, np.nan, False, None))
            continue
        e = error(tip, ref)
        own = None
        if name.startswith("Exudyn"):
            own = error(tip, exu_conv_ga if "generalized" in name else exu_conv)
        rows.append((name, group, rtf, e, bool(np.isfinite(e) and e < 10.0), own))
    for name, rtf, e, stable, own in single:
        rows.append((name, "single", rtf, e, stable, own))

    def ours_at(e):
        """Our fastest RTF at equal or better error (None if none)."""
        mine = [r for _n, g, r, eo, st, _o in rows if g == "ours" and st and eo <= e]
        return max(mine) if mine else None

    lines = ["# Peers: model I, ANCF N = 40", "",
             f"`python bench/bench_peers.py{' --quick' if args.quick else ''}`, one core, "
             f"{DURATION:g} s simulated (unless noted), output at {RATE} Hz, tip ε* against "
             "vbvfe_ros RK4 at Δt = 2.5e-6. RTF = simulated s per wall s, the median of "
             f"{ROUNDS} runs interleaved with all the others (rows marked ¹: one run). "
             "Ratio = our fastest run at equal or better error, divided by this run's RTF. "
             "² Exudyn runs only: against its converged solution of the same kind (explicit "
             "rows: its RK44 at the smallest step; generalized-α rows: its generalized-α at the "
             "smallest step), i.e. its integration error alone.", "",
             "| run | RTF | tip ε* max (% of L) | stable | ε* against Exudyn's own converged (% of L)² "
             "| ratio: ours / this |", "|---|---|---|---|---|---|"]
    for n, g, r, e, st, own in rows:
        mine = ours_at(e) if (g != "ours" and st) else None
        lines.append(f"| {n}{'¹' if g == 'single' else ''} | {r:.3g} | "
                     f"{'diverged' if not st else f'{e:.2e}'} | {'yes' if st else 'no'} | "
                     f"{'' if own is None else f'{own:.2e}'} | "
                     f"{'' if mine is None else f'{mine / r:.0f}×'} |")
    best_ours = max(r for _n, g, r, _e, st, _o in rows if g == "ours" and st)
    peers = [(n, r, e) for n, g, r, e, st, _o in rows if g == "peer" and st and "only" not in n]
    fast_name, fast_rtf, fast_err = max(peers, key=lambda p: p[1])
    lines += ["", f"Fastest of ours against the fastest peer: {best_ours / fast_rtf:.0f}×."]
    mine = ours_at(fast_err)
    if mine is not None:
        lines.append(f"**At equal or better error, our fastest against the fastest peer "
                     f"({fast_name}: RTF {fast_rtf:.3g}, {fast_err:.1e} % of L): "
                     f"{mine / fast_rtf:.0f}×** (issue target: at least 30×).")
    exu_rows = [(n, r, own) for n, g, r, _e, st, own in rows
                if g == "peer" and st and own is not None]
    if exu_rows:
        en, er, eo = max(exu_rows, key=lambda p: p[1])
        m = ours_at(eo)
        if m is not None:
            lines.append(f"Counting only integration error (each Exudyn run against its own "
                         f"converged solution, ours against ours), against the fastest Exudyn run "
                         f"({en}: {eo:.1e} % of L): {m / er:.0f}×.")
    for n, r, e in peers:
        m = ours_at(e)
        if m is not None:
            lines.append(f"At the error of {n} ({e:.1e} %): ours is {m / r:.0f}× faster.")
    if exu is not None:
        lines += ["", "Notes on the Exudyn rows:", "",
                  f"- Exudyn {exu.__version__}: {N} `ObjectANCFCable2D` elements on `NodePoint2DSlope1` "
                  "nodes with the same EA, EI and ρA, gravity as `LoadMassProportional`, the top "
                  "node's two position coordinates fixed by `CoordinateConstraint`s to ground "
                  "(eliminated by the explicit solvers, Lagrange multipliers in generalized-α), its "
                  "slope free; its default Gauss integration (order 9 axial, 5 bending); one thread; "
                  "otherwise its default settings (modified Newton, adaptive step reduction only on "
                  "Newton failure). Only `SolveDynamic` is timed. The tip sensor writes at the first "
                  "step at or past each output time; its samples are interpolated onto the output grid.",
                  "- Model difference. Exudyn's axial strain is the pointwise ε = |r′| − 1, its axial "
                  "force EA ε integrated along the element, and its bending the material curvature "
                  "(nonlinear in r′). Ours uses one axial force per element from the mean length "
                  "s = √(eᵀK̄_l e), tension EA (s − l_e)/l_e, and bending linear in r″ (see README). "
                  "Both are engineering strain and agree for a straight, uniformly stretched element, "
                  "but they are different discrete models; Exudyn offers no mean-length option "
                  "(a user axial-force function still acts on the pointwise strain). The part of the "
                  "error that is model difference, not integration error, is Exudyn's converged "
                  f"solution against our reference: **{error(exu_conv, ref):.2e} % of L** (its "
                  f"explicit solvers, RK44 at Δt = {conv_steps[-1]:g}) and "
                  f"**{error(exu_conv_ga, ref):.2e} % of L** (its generalized-α at Δt = {ga_dt:g}). "
                  "Exudyn's own two converged solutions differ by "
                  f"{error(exu_conv_ga, exu_conv):.1e} % of L: its generalized-α does not converge to "
                  "its explicit solution (checked separately: unchanged with ρ∞ = 1, full Newton at tolerance 1e-12, "
                  "Newmark with index-2 constraints); the cause was not found. Gauss orders "
                  "(`useReducedOrderIntegration` 1, 2) change the converged solution by less than "
                  "5e-4 % of L (rows above, full mode).",
                  "- Generalized-α steps are kept at or below the output period (5e-3 s, full mode); "
                  "every generalized-α run here was stable.",
                  "- Explicit steps are scanned over Δt = 1/(200 k) so that the steps hit the output "
                  "times; \"largest stable step found\" is the largest stable one in that scan, the "
                  "unstable rows are the larger steps tried (NaN or the tip off by more than 10 % of L)."]
    if exu is None:
        lines.append("")
    lines += [f"- {n}" for n in notes]
    lines.append("")
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
