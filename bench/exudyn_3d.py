"""The 3D case in Exudyn: model I's line hanging from a moving top with a payload, the top
moving out of the x–z plane (bench/reference_3d.py refines it into bench/reference_3d.json,
bench/bench_3d_peer.py compares the package's 3D model with it).

The case.  Model I's line (bench/common.py: L = 10 m, D = 1 mm, ρ = 1780 kg/m³, E = 1.3 GPa;
EA = E πD²/4, EI = E πD⁴/64, ρA), a point-mass payload of 0.5 kg at the bottom node, gravity
9.81 m/s² along −z, no water, no air, no damping.  The top node's position is prescribed, its
slope is free.  At t = 0 the line hangs straight down from the top at the origin, at rest, in
its static equilibrium (``initial="hanging"``: each point stretched by the weight below it,
ε(s) = g (m_p + ρA (L − s)) / EA, s the unstretched arc length from the top, the exact static
solution of the continuum and of the element, since r' is linear in s); ``initial="unstretched"``
starts it straight at its rest length instead (it then bounces axially for the whole run, as
nothing damps it).  The top moves in two legs, each a quintic smoothstep
S(u) = 10u³ − 15u⁴ + 6u⁵ (zero velocity and acceleration at both ends, so the path is C²):

    0 ≤ t ≤ 2 s:  y goes 0 → 1 m        (x = 0)
    2 ≤ t ≤ 4 s:  x goes 0 → 0.5 m      (y = 1 m)
    4 ≤ t ≤ 6 s:  held at (0.5, 1, 0) m

so the payload first swings in the y–z plane and is then pushed along x while it swings: its
path is a 3D one, not a swing in one vertical plane.  The planar version (``planar=True``, the
2D cross-check) moves the same two legs along x only: x goes 0 → 1 m over 0–2 s, then
1 → 1.5 m over 2–4 s, y = 0 throughout.

Exudyn.  N ``ObjectANCFCable`` elements (the 3D gradient-deficient cable: axial strain
|r'| − 1 at each Gauss point, curvature vector (r' × r'')/|r'|², energy ½ EA ε² + ½ EI |κ|²,
consistent mass) on ``NodePointSlope1`` nodes whose reference configuration is the straight
unstretched line (strain measured from the straight state, ``strainIsRelativeToReference`` 0),
default (full) Gauss integration (axial order 9, bending order 5), gravity as
``LoadMassProportional`` on every element and on the payload, the payload an ``ObjectMassPoint``
on the bottom cable node (its mass adds to that node's three position coordinates), the top
by three ``CoordinateConstraint`` between a ground node and the top node's position
coordinates with an offset user function (the constraint acts on the displacement, and the top
node's reference is the origin, so the offset is the top position).  ``dim=2`` builds the same
model with ``ObjectANCFCable2D`` on ``NodePoint2DSlope1`` nodes in Exudyn's x–y plane (world x–z)
and ``ObjectMassPoint2D`` (only for ``planar=True``): the cross-check of the 3D setup.
Solver: generalized-α (index 3, ρ∞ = 0.9, its default) at a fixed step, Newton tolerances
tightened (relative 1e-10, absolute 1e-12 instead of 1e-8 and 1e-10), sparse LU, one thread.

The top force is the force of the line on the top support (the package's ``top_force``): the
three constraints' Lagrange multipliers as Exudyn reports them (``OutputVariableType.Force``);
at rest it is (0, 0, −(ρAL + m_p) g) = (0, 0, −5.0421) N.

Exudyn is this script's own requirement (``pip install exudyn==1.13.6``); it is not run in CI.

    python bench/exudyn_3d.py [--elements 20] [--dt 1e-3] [--planar] [--dim 2] [--duration 6]
"""
import argparse
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from common import MODEL_ONE_LINE  # noqa: E402

L = MODEL_ONE_LINE["length"]
D = MODEL_ONE_LINE["diameter"]
RHO = MODEL_ONE_LINE["density"]
E = MODEL_ONE_LINE["youngs_modulus"]
AREA = math.pi * D**2 / 4
RHOA, EA, EI = RHO * AREA, E * AREA, E * math.pi * D**4 / 64
G = 9.81
PAYLOAD = 0.5
DURATION = 6.0
RATE = 100
#: the two legs of the top's motion: (start s, duration s, displacement (x, y, z) m)
LEGS_3D = ((0.0, 2.0, (0.0, 1.0, 0.0)), (2.0, 2.0, (0.5, 0.0, 0.0)))
LEGS_PLANAR = ((0.0, 2.0, (1.0, 0.0, 0.0)), (2.0, 2.0, (0.5, 0.0, 0.0)))
SOLVERS = {"GA": "GeneralizedAlpha", "RK44": "RK44"}


def smoothstep(u):
    """(S, S', S'') of the quintic smoothstep at u (clipped to [0, 1])."""
    u = np.clip(u, 0.0, 1.0)
    return (u**3 * (10 - 15 * u + 6 * u**2), 30 * u**2 * (1 - u)**2,
            60 * u * (1 - u) * (1 - 2 * u))


def top_motion(t, planar=False):
    """(position, velocity, acceleration) of the top at times t: arrays (..., 3), world x, y, z."""
    t = np.asarray(t, dtype=float)
    out = [np.zeros(t.shape + (3,)) for _ in range(3)]
    for t0, span, disp in (LEGS_PLANAR if planar else LEGS_3D):
        s = smoothstep((t - t0) / span)
        for k in range(3):
            out[k] += (s[k] / span**k)[..., None] * np.asarray(disp)
    return tuple(out)


def top_rows(step=1e-3, duration=DURATION, planar=False):
    """[[t, x, y, z], ...] of the top at the given step: the package's top trajectory rows."""
    t = np.arange(0, int(round(duration / step)) + 1) * step
    return np.column_stack([t, top_motion(t, planar)[0]])


def hanging_shape(s, initial="hanging"):
    """(position, gradient ∂r/∂s) of points at unstretched arc lengths s below the top at the
    origin, the line straight down along −z: static equilibrium or unstretched."""
    s = np.asarray(s, dtype=float)
    if initial == "unstretched":
        z, slope = -s, -np.ones_like(s)
    elif initial == "hanging":
        w = G / EA
        # ε(s) = w (m_p + ρA (L − s)); z(s) = −∫₀ˢ (1 + ε) ds
        z = -(s + w * (PAYLOAD * s + RHOA * (L * s - s**2 / 2)))
        slope = -(1 + w * (PAYLOAD + RHOA * (L - s)))
    else:
        raise ValueError(f"initial: 'hanging' or 'unstretched', not {initial!r}")
    zero = np.zeros_like(s)
    return np.stack([zero, zero, z], axis=-1), np.stack([zero, zero, slope], axis=-1)


def system(n, dim=3, planar=False, initial="hanging"):
    """(SystemContainer, MainSystem, sensors dict) of the case with n elements."""
    import exudyn as exu                       # only when run: not a requirement of the package
    from exudyn import itemInterface as exi

    if dim == 2 and not planar:
        raise ValueError("the 2D Exudyn cable only models the planar case")
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    le = L / n
    s = np.arange(n + 1) * le
    ref_r, ref_d = hanging_shape(s, "unstretched")
    r, d = hanging_shape(s, initial)
    # world (x, y, z) -> the element's coordinates: 3D as is, 2D Exudyn's (x, y) = world (x, z)
    axes = [0, 1, 2] if dim == 3 else [0, 2]
    if dim == 3:
        node_t, cable_t, vcable_t, mass_t = (exi.NodePointSlope1, exi.ObjectANCFCable,
                                             exi.VObjectANCFCable, exi.ObjectMassPoint)
    else:
        node_t, cable_t, vcable_t, mass_t = (exi.NodePoint2DSlope1, exi.ObjectANCFCable2D,
                                             exi.VObjectANCFCable2D, exi.ObjectMassPoint2D)
    gravity = [0.0, 0.0, -G] if dim == 3 else [0.0, -G, 0.0]
    nodes = []
    for k in range(n + 1):
        ref = np.r_[ref_r[k, axes], ref_d[k, axes]]
        cur = np.r_[r[k, axes], d[k, axes]]
        nodes.append(mbs.AddNode(node_t(referenceCoordinates=ref.tolist(),
                                        initialCoordinates=(cur - ref).tolist())))
    for k in range(n):
        b = mbs.AddObject(cable_t(length=le, massPerLength=RHOA, axialStiffness=EA,
                                  bendingStiffness=EI, nodeNumbers=[nodes[k], nodes[k + 1]],
                                  visualization=vcable_t(show=False)))
        m = mbs.AddMarker(exi.MarkerBodyMass(bodyNumber=b))
        mbs.AddLoad(exi.LoadMassProportional(markerNumber=m, loadVector=gravity))
    payload = mbs.AddObject(mass_t(mass=PAYLOAD, nodeNumber=nodes[-1]))
    m = mbs.AddMarker(exi.MarkerBodyMass(bodyNumber=payload))
    mbs.AddLoad(exi.LoadMassProportional(markerNumber=m, loadVector=gravity))

    gnd = mbs.AddNode(exi.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    mg = mbs.AddMarker(exi.MarkerNodeCoordinate(nodeNumber=gnd, coordinate=0))
    constraints = []
    for c, axis in enumerate(axes):
        def offset(mbs_, t, item, value, axis=axis):          # noqa: ARG001 - Exudyn's signature
            return float(top_motion(t, planar)[0][axis])
        mc = mbs.AddMarker(exi.MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=c))
        constraints.append(mbs.AddObject(exi.CoordinateConstraint(
            markerNumbers=[mg, mc], offsetUserFunction=offset,
            visualization=exi.VCoordinateConstraint(show=False))))
    sensors = dict(
        tip=mbs.AddSensor(exi.SensorNode(nodeNumber=nodes[-1], storeInternal=True,
                                         writeToFile=False,
                                         outputVariableType=exu.OutputVariableType.Position)),
        top=mbs.AddSensor(exi.SensorNode(nodeNumber=nodes[0], storeInternal=True,
                                         writeToFile=False,
                                         outputVariableType=exu.OutputVariableType.Position)),
        force=[mbs.AddSensor(exi.SensorObject(objectNumber=c, storeInternal=True,
                                              writeToFile=False,
                                              outputVariableType=exu.OutputVariableType.Force))
               for c in constraints])
    mbs.Assemble()
    return sc, mbs, sensors


def run(n, dt, duration=DURATION, rate=RATE, dim=3, planar=False, initial="hanging",
        solver="GA", rho_inf=0.9, newton_tol=1e-10, sparse=True, every_step=True):
    """Run the case: dict(t (k,), tip (k, 3), top (k, 3), top_force (k, 3), wall s of
    SolveDynamic, steps) on the output grid 0, 1/rate, …, duration; world x, y, z (for dim=2,
    y = 0).  Raises RuntimeError if the solve fails or is not finite.
    newton_tol: Newton's relative tolerance (the absolute one is 1e-2 × it); None: Exudyn's
    defaults (1e-8, 1e-10).  sparse: Eigen's sparse LU, else Exudyn's default dense solver.
    every_step: the sensors record every step (else at the output period, as a user would;
    with a step that divides the period the samples fall on the grid either way)."""
    import exudyn as exu

    _sc, mbs, sensors = system(n, dim, planar, initial)
    st = exu.SimulationSettings()
    ti = st.timeIntegration
    ti.endTime = duration
    ti.numberOfSteps = int(round(duration / dt))
    ti.automaticStepSize = False
    ti.verboseMode = 0
    ti.generalizedAlpha.spectralRadius = rho_inf
    if newton_tol is not None:
        ti.newton.relativeTolerance = newton_tol
        ti.newton.absoluteTolerance = 1e-2 * newton_tol
    if sparse:
        st.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    st.solution.file.write = False
    st.solution.sensors.writePeriod = 0.5 * dt if every_step else 1.0 / rate
    st.parallel.numberOfThreads = 1
    w0 = time.perf_counter()
    ok = exu.SolveDynamic(mbs, st, solverType=getattr(exu.DynamicSolverType, SOLVERS[solver]),
                          showHints=False, storeSolver=False)
    wall = time.perf_counter() - w0
    times = np.arange(0, int(round(duration * rate)) + 1) / rate
    axes = [0, 1, 2] if dim == 3 else [0, 2]

    def series(sensor, columns):
        """The sensor's samples on the output grid, in world columns (interpolated: exact
        when the step divides the output period)."""
        data = np.asarray(mbs.GetSensorStoredData(sensor))
        if not ok or len(data) < 2 or not np.all(np.isfinite(data[:, 1:])):
            raise RuntimeError(f"Exudyn {solver} failed at N = {n}, dt = {dt:g}")
        out = np.zeros((len(times), 3))
        for c, axis in columns:
            out[:, axis] = np.interp(times, data[:, 0], data[:, 1 + c])
        return out

    force = np.zeros((len(times), 3))
    for axis, sensor in zip(axes, sensors["force"]):
        force += series(sensor, [(0, axis)])
    rows = list(enumerate(axes))
    return dict(t=times, tip=series(sensors["tip"], rows), top=series(sensors["top"], rows),
                top_force=force, wall=wall, steps=ti.numberOfSteps)


def main():
    import exudyn as exu

    ap = argparse.ArgumentParser()
    ap.add_argument("--elements", type=int, default=20)
    ap.add_argument("--dt", type=float, default=1e-3)
    ap.add_argument("--duration", type=float, default=DURATION)
    ap.add_argument("--dim", type=int, choices=(2, 3), default=3)
    ap.add_argument("--planar", action="store_true")
    ap.add_argument("--initial", choices=("hanging", "unstretched"), default="hanging")
    args = ap.parse_args()
    out = run(args.elements, args.dt, args.duration, dim=args.dim, planar=args.planar,
              initial=args.initial)
    print(f"Exudyn {exu.__version__}, {'ObjectANCFCable' if args.dim == 3 else 'ObjectANCFCable2D'}"
          f", N = {args.elements}, dt = {args.dt:g}: {out['wall']:.1f} s wall")
    top = top_motion(out["t"], args.planar)[0]
    print(f"top: largest distance from its prescribed path {np.abs(out['top'] - top).max():.2e} m")
    for k in range(0, len(out["t"]), RATE // 2):
        print(f"t = {out['t'][k]:4.1f}  tip = {np.round(out['tip'][k], 6)}  "
              f"top force = {np.round(out['top_force'][k], 5)}")


if __name__ == "__main__":
    main()
