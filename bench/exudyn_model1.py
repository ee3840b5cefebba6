"""Model I in Exudyn: the peer system of bench/bench_peers.py, and a refinement ladder over 5 s
to compare with the reference of bench/reference_model1.py.

Model I: the paper's fluorocarbon pendulum, L = 10 m, D = 1 mm, ρ = 1780 kg/m³, E = 1.3 GPa
(EA = E πD²/4, EI = E πD⁴/64), g = 9.81 m/s², the top position pinned at the origin (its slope
free), released at rest straight at 30° from the downward vertical, no damping.  Exudyn's
``ObjectANCFCable2D`` (N elements on ``NodePoint2DSlope1`` nodes whose reference configuration
is the straight start, so it is stress-free), gravity as ``LoadMassProportional`` on every
element, the pin by two ``CoordinateConstraint`` on the top node's position, default (full)
Gauss integration, one thread.  The tip sensor records every step; its samples are
interpolated onto the output grid (200 Hz).

The reference ladder runs Exudyn's explicit velocity Verlet (no numerical damping) at
N = 40, 80, 160, 320, the step halved at each N; its RK44 and its generalized-α (ρ∞ = 0.9, its
default) at N = 40 are the checks of the solver.  It prints how far the tip moves over 0–5 s
from rung to rung (% of L); with --out it writes the finest run, with --save-runs every run (the
.npz that bench/reference_model1.py --exudyn compares).  The default ladder is long (most
of an hour on one core); what was measured (Exudyn 1.13.6) is N = 40 only: over
5 s Exudyn does not converge in Δt — velocity Verlet Δt 2e-5 -> 1e-5 moves the tip by 0.09 % of
L, RK44 Δt 2e-5 -> 1e-5 by 0.019 % over the first 2 s, generalized-α Δt 1e-4 -> 5e-5 by 0.10 %
over the first 2 s, the runs parting at the whip at
t ≈ 1.5–1.6 s — where this package's RK4 at N = 40 moves by 3e-8 % for the same halving; so the
reference of model I is the refined run of bench/reference_model1.py, not this one.  Exudyn is this script's own requirement
(``pip install exudyn==1.13.6``); it is not run in CI.

    python bench/exudyn_model1.py [--ladder N:dt ...] [--check solver:N:dt ...] [--out FILE]
"""
import argparse
import datetime
import json
import math
import time

import numpy as np

L, D, RHO, E, G = 10.0, 1e-3, 1780.0, 1.3e9, 9.81
ANGLE = 30.0
SOLVERS = {"GA": "GeneralizedAlpha", "RK44": "RK44", "VV": "VelocityVerlet", "DOPRI5": "DOPRI5"}


def system(n, reduced=0):
    """(SystemContainer, MainSystem, tip sensor) of model I with n elements."""
    import exudyn as exu                       # only when run: not a requirement of the package
    from exudyn import itemInterface as exi

    a = math.pi * D**2 / 4
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    th = math.radians(ANGLE)
    d = np.array([math.sin(th), -math.cos(th)])
    le = L / n
    nodes = [mbs.AddNode(exi.NodePoint2DSlope1(referenceCoordinates=[*(k * le * d), *d]))
             for k in range(n + 1)]
    for k in range(n):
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


def run(n, solver, duration, times, dt=None, tol=None, reduced=0, every_step=True):
    """(wall s of SolveDynamic, tip (len(times), 2) or None if it failed or is not finite).
    dt: fixed step; tol: (rtol, atol) for adaptive DOPRI5 (largest step: the output period).
    every_step: the sensor records every step (else at the output period, as a user would)."""
    import exudyn as exu

    _sc, mbs, sensor = system(n, reduced)
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime = duration
    ti.verboseMode = 0
    period = float(times[1] - times[0])
    if tol is None:
        ti.numberOfSteps = int(round(duration / dt))
        ti.automaticStepSize = False
    else:
        ti.numberOfSteps = int(round(duration / period))
        ti.automaticStepSize = True
        ti.relativeTolerance, ti.absoluteTolerance = tol
    s.solution.file.write = False
    s.solution.sensors.writePeriod = (0.5 * dt if every_step and dt else period)
    s.parallel.numberOfThreads = 1
    w0 = time.perf_counter()
    try:
        ok = exu.SolveDynamic(mbs, s, solverType=getattr(exu.DynamicSolverType, SOLVERS[solver]),
                              showHints=False, storeSolver=False)
    except Exception:                                   # noqa: BLE001 - a failed solve: None
        ok = False
    wall = time.perf_counter() - w0
    data = np.asarray(mbs.GetSensorStoredData(sensor))
    if not ok or len(data) < 2 or not np.all(np.isfinite(data[:, 1:3])):
        return wall, None
    tip = np.stack([np.interp(times, data[:, 0], data[:, 1 + c]) for c in (0, 1)], axis=1)
    return wall, tip


def distance(a, b):
    """Largest tip distance over the run, % of L."""
    return 100.0 * np.linalg.norm(a - b, axis=1).max() / L


def main():
    import exudyn as exu

    ap = argparse.ArgumentParser()
    ap.add_argument("--ladder", nargs="+",
                    default=["40:2e-5", "40:1e-5", "80:2e-5", "80:1e-5", "160:1e-5", "160:5e-6",
                             "320:5e-6"],
                    help="N:Δt of the rungs (the last one is written), in order")
    ap.add_argument("--solver", default="VV", choices=sorted(SOLVERS))
    ap.add_argument("--check", nargs="*", default=["RK44:40:2e-5", "GA:40:1e-4", "GA:40:5e-5"],
                    help="solver:N:Δt of runs compared with the ladder's run at that N")
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--rate", type=int, default=200)
    ap.add_argument("--save-runs", help="an .npz file for every run's tip series")
    ap.add_argument("--out", help="a .json for the finest run")
    args = ap.parse_args()
    times = np.arange(0, int(round(args.duration * args.rate)) + 1) / args.rate
    print(f"Exudyn {exu.__version__}, ObjectANCFCable2D, model I, {args.duration:g} s", flush=True)
    runs, log, walls = {}, [], {}

    def say(text):
        print(text, flush=True)
        log.append(text)

    def one(solver, n, dt):
        wall, tip = run(n, solver, args.duration, times, dt=dt)
        if tip is None or distance(tip, np.zeros_like(tip)) > 1e3:
            raise RuntimeError(f"Exudyn {solver} failed at N = {n}, dt = {dt:g}")
        runs[solver, n, dt] = tip
        walls[solver, n, dt] = wall
        print(f"{solver:4s} N = {n:4d}  dt = {dt:.2e}  ({wall:6.1f} s wall)", flush=True)
        if args.save_runs:
            np.savez(args.save_runs, **{f"{s}_{m}_{h:g}": t for (s, m, h), t in runs.items()})
        return tip

    ladder = [(int(a), float(b)) for a, b in (r.split(":") for r in args.ladder)]
    finest = {}
    for n, dt in ladder:
        tip = one(args.solver, n, dt)
        if n in finest:
            say(f"{args.solver}, N = {n}: Δt {finest[n][0]:g} -> {dt:g} moves the tip by "
                f"{distance(finest[n][1], tip):.2e} % of L at most")
        finest[n] = (dt, tip)
    ns = sorted(finest)
    for a, b in zip(ns, ns[1:]):
        say(f"{args.solver}: N {a} (Δt {finest[a][0]:g}) -> {b} (Δt {finest[b][0]:g}) moves the "
            f"tip by {distance(finest[a][1], finest[b][1]):.2e} % of L at most")
    for item in args.check:
        solver, n, dt = item.split(":")
        n, dt = int(n), float(dt)
        tip = one(solver, n, dt)
        if n in finest:
            say(f"N = {n}: {solver} at Δt {dt:g} against {args.solver} at Δt {finest[n][0]:g}: "
                f"{distance(tip, finest[n][1]):.2e} % of L at most")
    n_ref, (dt_ref, ref) = ns[-1], finest[ns[-1]]
    out = dict(
        what=f"model I tip (x, z) in m at {args.rate} Hz from t = 0, Exudyn ObjectANCFCable2D, "
             f"{SOLVERS[args.solver]}",
        exudyn=exu.__version__, date=datetime.date.today().isoformat(),
        command="python bench/exudyn_model1.py --solver " + args.solver + " --ladder "
                + " ".join(args.ladder),
        elements=n_ref, dt=dt_ref, rate=args.rate, duration=args.duration,
        convergence=log,
        tip=np.round(ref, 9).tolist())
    if args.out:
        with open(args.out, "w") as f:
            json.dump(out, f, indent=0)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
