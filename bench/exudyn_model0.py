"""Rebuild the Exudyn reference of the paper's model 0 (carried in test/test_bending.py).

Model 0: L = 1.2 m, D = 0.05 m, ρ = 5540 kg/m³, E = 0.7 MPa (EA = E πD²/4, EI = E πD⁴/64),
g = 9.81 m/s², pivoted at the origin (position fixed, slope free), released at rest straight and
horizontal along +x, 1 s, no damping.  Exudyn's ``ObjectANCFCable2D`` (N elements on
``NodePoint2DSlope1`` nodes whose reference configuration is the straight start, so it is
stress-free: axial strain |r'| − 1 and material curvature (r' × r'')/|r'|² measured from 0),
gravity as ``LoadMassProportional`` on every element (a distributed mass load), the pivot by two
``CoordinateConstraint`` on the top node's position, its explicit RK44 at a fixed step, default
(full) integration order: axial Gauss order 9 (5 points), bending order 5 (3 points).

The tip (x, z) at t = 0.1, 0.2, …, 1.0 s is printed for every (N, Δt) of the ladder and
the differences between rungs, so that the reference is seen to stop moving in N and Δt.
Exudyn is this script's own requirement (``pip install exudyn==1.13.6``); it is not run in CI.

    python bench/exudyn_model0.py [--elements 40 80 160 320] [--quick]
"""
import argparse
import math
import time

import numpy as np

L, D, RHO, E, G = 1.2, 0.05, 5540.0, 0.7e6, 9.81
TIMES = tuple(0.1 * k for k in range(1, 11))


def tip_history(n, dt, duration=1.0, solver="GA"):
    """The tip (x, z) of model 0 at TIMES with n ObjectANCFCable2D, Exudyn's solver (GA:
    generalized-α, ρ∞ = 0.9 by default; RK44) at the fixed step dt."""
    import exudyn as exu                       # only when run: not a requirement of the package
    from exudyn import itemInterface as exi

    a = math.pi * D**2 / 4
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    le = L / n
    nodes = [mbs.AddNode(exi.NodePoint2DSlope1(referenceCoordinates=[k * le, 0.0, 1.0, 0.0]))
             for k in range(n + 1)]
    for k in range(n):
        b = mbs.AddObject(exi.ObjectANCFCable2D(
            length=le, massPerLength=RHO * a, axialStiffness=E * a,
            bendingStiffness=E * math.pi * D**4 / 64, nodeNumbers=[nodes[k], nodes[k + 1]],
            visualization=exi.VObjectANCFCable2D(show=False)))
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
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.endTime = duration
    ti.numberOfSteps = int(round(duration / dt))
    ti.automaticStepSize = False
    ti.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = 0.01
    s.parallel.numberOfThreads = 1
    kind = {"GA": exu.DynamicSolverType.GeneralizedAlpha, "RK44": exu.DynamicSolverType.RK44}
    if not exu.SolveDynamic(mbs, s, solverType=kind[solver], showHints=False, storeSolver=False):
        raise RuntimeError(f"Exudyn {solver} failed at N = {n}, dt = {dt:g}")
    data = np.asarray(mbs.GetSensorStoredData(sensor))
    if not np.all(np.isfinite(data[:, 1:3])):
        raise RuntimeError(f"Exudyn {solver} not finite at N = {n}, dt = {dt:g}")
    ts = [t for t in TIMES if t <= duration + 1e-12]
    return np.array([[np.interp(t, data[:, 0], data[:, 1 + c]) for c in (0, 1)] for t in ts])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--elements", type=int, nargs="+", default=[40, 80, 160, 320])
    ap.add_argument("--solver", choices=("GA", "RK44"), default="GA")
    ap.add_argument("--quick", action="store_true", help="0.2 s only (a check of the setup)")
    args = ap.parse_args()
    import exudyn as exu
    duration = 0.2 if args.quick else 1.0
    print(f"Exudyn {exu.__version__}, ObjectANCFCable2D, {args.solver}, model 0, {duration:g} s",
          flush=True)
    runs = {}
    finest = {}
    for n in args.elements:
        # generalized-α: 1e-4 and half of it; RK44: stable at 2e-5 for N = 40, its limit
        # scales with the element length; the step is halved at every N to show it is converged
        base = 1e-4 if args.solver == "GA" else 2e-5 * 40.0 / n
        for dt in (base, base / 2):
            w0 = time.perf_counter()
            tip = tip_history(n, dt, duration, args.solver)
            runs[n, dt] = tip
            print(f"N = {n:4d}  dt = {dt:.3e}  ({time.perf_counter() - w0:6.1f} s wall)")
            for t, (x, z) in zip(TIMES, tip):
                print(f"    t = {t:.1f}  tip = ({x:+.7f}, {z:+.7f})")
        d = np.linalg.norm(runs[n, base] - runs[n, base / 2], axis=1).max()
        print(f"  N = {n}: step halved moves the tip by {100 * d / L:.2e} % of L at most",
              flush=True)
        finest[n] = runs[n, base / 2]
    ns = sorted(finest)
    for a, b in zip(ns, ns[1:]):
        d = np.linalg.norm(finest[a] - finest[b], axis=1).max()
        print(f"N = {a} -> {b}: the tip moves by {100 * d / L:.2e} % of L at most")
    print("finest:", repr(np.round(finest[ns[-1]], 7).tolist()))


if __name__ == "__main__":
    main()
