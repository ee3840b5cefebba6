"""The package's 3D model against Exudyn's 3D ANCF cable on the 3D case (bench/exudyn_3d.py):
model I's line with a 0.5 kg payload hanging from a top that moves y 0 → 1 m over 0–2 s, then
x 0 → 0.5 m over 2–4 s, held to 6 s; no water, no air, no damping.  ANCF N = 40, 6 s, the
same initial state (straight down from the top at the origin, at rest, in static equilibrium:
the analytic stretch ε(s) = g (m_p + ρA (L − s)) / EA set with ``tether.set_shape``), output at
100 Hz.  Error: the tip's largest distance over the whole run from the refined reference
bench/reference_3d.json (Exudyn ``ObjectANCFCable``, N = 160, generalized-α extrapolated to
Δt → 0; rebuilt by bench/reference_3d.py), % of L; the top force's largest difference (N).

- this package: ``TetherParams(..., dimension=3, top=rows, bottom='payload',
  payload_mass=0.5, elements=(40,), integrator='rk4')``, the top rows [[t, x, y, z], ...]
  sampled from the motion every 1 ms (the model runs a clamped cubic spline through them),
  RK4 at 0.8 × its stable step (``tether.stable_step(0.8)`` of the initial state), run with
  ``tether.run``; compiled outside the timing, timed up to three times, the median reported.
  Until the package has a 3D model (``dimension=3`` refused with a TypeError or ValueError) its
  row says so and only the Exudyn rows are run.
- Exudyn at N = 40: generalized-α at a few fixed steps, its default Newton settings and linear
  solver, one thread, the sensors writing at the output period; only ``SolveDynamic`` is timed.

RTF = simulated s per wall s.  Exudyn is this bench's own requirement
(``pip install -r bench/requirements.txt``); without it the Exudyn rows are skipped.

    python bench/bench_3d_peer.py [--out bench/results_3d_peer.md] [--quick]
"""
import argparse
import datetime
import os
import sys
import time

import numpy as np

try:
    import exudyn as exu
except ImportError:                                   # the bench's own requirement; optional
    exu = None

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

import exudyn_3d as X  # noqa: E402
import reference_3d  # noqa: E402
from common import MODEL_ONE_LINE, write_report  # noqa: E402
from vbvfe_ros.model import Tether, TetherParams  # noqa: E402

L, DURATION, RATE, N = X.L, X.DURATION, X.RATE, 40
TOP_STEP = 1e-3          # s between the top rows handed to the package
SAFETY = 0.8             # RK4 at this fraction of its stable step
ROUNDS = 3
LONG = 20.0              # s wall: a run this long in the first round is not repeated
EXUDYN_STEPS = (5e-3, 1e-3, 1e-4)


class NoThreeD(Exception):
    """The package refuses (or does not have) the 3D model."""


def package_tether(dt):
    """The package's 3D tether of the case at step dt, in its initial state.
    Raises NoThreeD if the package has no 3D model."""
    rows = X.top_rows(TOP_STEP)                       # [[t, x, y, z], ...], 0 to 6 s
    try:
        params = TetherParams(**MODEL_ONE_LINE, elements=(N,), dt=dt, dimension=3,
                              top=rows.tolist(), bottom="payload", payload_mass=X.PAYLOAD,
                              integrator="rk4")
        tether = Tether(params)
        if np.shape(tether.positions)[-1] != 3:
            raise ValueError(f"the tether's positions have {np.shape(tether.positions)[-1]} "
                             "columns, not 3 (x, y, z)")
        r, d = X.hanging_shape(tether.node_arclength())
        tether.set_shape(r, d)
    except (TypeError, ValueError) as err:
        raise NoThreeD(f"{type(err).__name__}: {err}") from err
    return tether


def run_package(dt):
    """(wall s, tip (k, 3), top force (k, 3)) of one 6 s run."""
    tether = package_tether(dt)
    w0 = time.perf_counter()
    out = tether.run(DURATION, RATE)
    wall = time.perf_counter() - w0
    if tether.status != "ok":
        raise RuntimeError(f"the package's run stopped: {tether.status}")
    return wall, out.positions[:, -1], out.top_force


def run_exudyn(dt):
    """(wall s of SolveDynamic, tip (k, 3), top force (k, 3)): Exudyn at N with its defaults."""
    out = X.run(N, dt, DURATION, newton_tol=None, sparse=False, every_step=False)
    return out["wall"], out["tip"], out["top_force"]


def errors(tip, force, ref_tip, ref_force):
    """(tip max % of L, top force max N) over the whole run."""
    n = min(len(tip), len(ref_tip))
    e = 100.0 * np.linalg.norm(tip[:n] - ref_tip[:n], axis=1).max() / L
    f = np.linalg.norm(force[:n] - ref_force[:n], axis=1).max()
    return e, f


def reference_quality(meta):
    """A sentence on how far the reference still moves, from its refinement table."""
    rows = meta.get("refinement", [])
    n_rows = [r for r in rows if r["kind"] == "N"]
    x_rows = [r for r in rows if r["kind"] == "extrapolated dt"]
    parts = []
    if n_rows:
        r = n_rows[-1]
        parts.append(f"N {r['coarse']} → {r['fine']} moves its tip by {r['tip_pct_L']:.1e} % of L")
    if x_rows:
        r = x_rows[-1]
        parts.append(f"its Δt → 0 extrapolations from two pairs of steps differ by "
                     f"{r['tip_pct_L']:.1e} % of L")
    return "; ".join(parts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "results_3d_peer.md"))
    ap.add_argument("--quick", action="store_true", help="one round, Exudyn's coarser steps only")
    args = ap.parse_args()
    _times, ref_tip, ref_force, meta = reference_3d.load()
    assert len(ref_tip) == int(round(DURATION * RATE)) + 1, "the reference is not the 6 s case"
    rounds = 1 if args.quick else ROUNDS
    notes, runs = [], []          # runs: (name, thunk)

    # --- this package
    try:
        probe = package_tether(1e-5)
        dt = probe.stable_step(SAFETY)
        package_tether(dt).run(0.01, RATE)                          # compile outside the timing
        runs.append((f"vbvfe_ros RK4, N = {N}, Δt = {dt:.3g} ({SAFETY:g} × its stable step)",
                     lambda dt=dt: run_package(dt)))
    except NoThreeD as err:
        msg = (f"vbvfe_ros: the package's 3D model is not there yet — TetherParams(dimension=3) "
               f"refused ({err}); only the Exudyn rows are run.")
        print(msg, file=sys.stderr)
        notes.append(msg)

    # --- Exudyn
    if exu is None:
        msg = ("Exudyn is not installed (`pip install -r bench/requirements.txt`): its rows are "
               "skipped.")
        print(msg, file=sys.stderr)
        notes.append(msg)
    else:
        steps = EXUDYN_STEPS[:2] if args.quick else EXUDYN_STEPS
        for h in steps:
            runs.append((f"Exudyn {exu.__version__} ObjectANCFCable, N = {N}, generalized-α "
                         f"(ρ∞ = 0.9), Δt = {h:g}", lambda h=h: run_exudyn(h)))

    # --- rounds, interleaved; a run longer than LONG s in the first round is not repeated
    walls = {name: [] for name, _ in runs}
    results = {}
    for rnd in range(rounds):
        for name, thunk in runs:
            if rnd and walls[name][0] > LONG:
                continue
            wall, tip, force = thunk()
            walls[name].append(wall)
            results[name] = (tip, force)
            print(f"{name}: {wall:.2f} s wall", file=sys.stderr, flush=True)

    lines = ["# 3D peer: the 3D case, ANCF N = 40, 6 s", "",
             f"`python bench/bench_3d_peer.py{' --quick' if args.quick else ''}`, "
             f"{datetime.date.today().isoformat()}, one core of a shared machine. The case "
             "(bench/exudyn_3d.py): model I's line (L = 10 m, D = 1 mm, ρ = 1780 kg/m³, "
             "E = 1.3 GPa) with a 0.5 kg payload, gravity along −z, no water, air or damping, "
             "hanging at rest in static equilibrium from the top at the origin; the top's "
             "position is prescribed (slope free): y 0 → 1 m over 0–2 s, then x 0 → 0.5 m over "
             "2–4 s (quintic smoothsteps), held to 6 s, so the payload swings in 3D. Output at "
             f"{RATE} Hz. **Error: the tip's largest distance over the whole run from the "
             "reference `bench/reference_3d.json`, % of L**, and the top force's (the force of "
             "the line on the support) largest difference, N. The reference: Exudyn "
             f"ObjectANCFCable, N = {meta['elements']}, generalized-α extrapolated to Δt → 0 "
             f"from Δt = {meta['dt'][0]:g} and {meta['dt'][1]:g} s "
             f"({reference_quality(meta)}; `python bench/reference_3d.py`). "
             f"RTF = simulated s per wall s, the median of up to {rounds} runs interleaved "
             f"(a run over {LONG:g} s wall in the first round is not repeated).", "",
             "| run | RTF | tip ε max (% of L) | top force error max (N) | runs |",
             "|---|---|---|---|---|"]
    for name, _ in runs:
        tip, force = results[name]
        e, f = errors(tip, force, ref_tip, ref_force)
        rtf = DURATION / float(np.median(walls[name]))
        lines.append(f"| {name} | {rtf:.3g} | {e:.2e} | {f:.2e} | {len(walls[name])} |")
    lines += ["", "Notes:", ""]
    lines += [f"- {n}" for n in notes]
    check = meta.get("planar_check", {})
    if "package_N40_vs_exudyn" in check:
        lines.append(
            "- What to expect of a 3D model with this package's physics: on the planar version "
            "of the case (the top along x only) the package's planar model at N = 40 (RK4, 0.8 × "
            f"its stable step) is {check['package_N40_vs_exudyn']:.1e} % of L from Exudyn's 3D "
            f"cable, about its own change from N = 40 to 80 ({check['package_N40_vs_N80']:.1e} "
            f"%), and at N = 80 {check['package_N80_vs_exudyn']:.1e} % "
            "(bench/reference_3d.py, in the reference's planar_check). A tip error far above "
            "1e-6 % of L at N = 40 is a difference of physics, not of discretisation.")
    lines += ["- The package's run starts from the same state as Exudyn's: the analytic hanging "
              "stretch set with `tether.set_shape` (with the mean-length axial force that is "
              "the package's equilibrium only to about 1e-7 m at N = 40: its element has one "
              "strain, so the stretch within an element is held by the tension alone; Exudyn's "
              "pointwise strain |r′| − 1 makes that state its exact equilibrium).",
              "- Exudyn's rows use its defaults (Newton relative tolerance 1e-8, dense LU); the "
              "top is held by three `CoordinateConstraint`s with an offset user function (a "
              "Python call per constraint and Newton iteration), which Exudyn's explicit "
              "solvers do not support (they eliminate only constraints to a fixed ground).", ""]
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
