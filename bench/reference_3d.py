"""Rebuild the 6 s reference of the 3D case (bench/reference_3d.json), read by
bench/bench_3d_peer.py.

The case (bench/exudyn_3d.py): model I's line (L = 10 m, D = 1 mm, ρ = 1780 kg/m³,
E = 1.3 GPa) with a 0.5 kg point-mass payload at the bottom, gravity 9.81 m/s² along −z, no
water, no air, no damping, hanging straight down from the top at the origin at rest in its
static equilibrium; the top's position is prescribed (its slope free): y 0 → 1 m over
0–2 s, then x 0 → 0.5 m over 2–4 s (quintic smoothsteps, C²), held until 6 s.

The reference is Exudyn's 3D ANCF cable (``ObjectANCFCable``) under generalized-α, refined until
it stops moving:

- in N: N = 20, 40, 80, 160 at one step (Δt = 1e-4 s; generalized-α's error hardly depends on
  N, so the differences at a common step are the spatial ones);
- in Δt, at N = 40: Δt = 2e-4, 1e-4, 5e-5; generalized-α is second order and its error falls
  by 4 per halving, so the tip of two runs is extrapolated (Richardson,
  (4 tip(Δt/2) − tip(Δt)) / 3), and the extrapolations from (2e-4, 1e-4) and (1e-4, 5e-5) are
  compared;
- the reference: N = 160, extrapolated from Δt = 1e-4 and 5e-5 (tip and top force).

Before that, the planar cross-check (the top moving along x only, 1 m over 0–2 s and 0.5 m over
2–4 s): the 3D cable against Exudyn's 2D cable (``ObjectANCFCable2D``) at the same N and Δt,
and against this package's planar model (conventional ANCF, N = 40 and 80, RK4 at 0.8 × its
stable step, mean-length axial force, linear bending, the same initial state), which shows that
the Exudyn setup is this package's physics.  The package part needs the package's own
requirements (numpy, scipy, numba) next to Exudyn; without them it is skipped with a note.

About 15 minutes on one core of a loaded 2-core machine (every run's wall time is written into
the reference, walls_s).  Exudyn is this script's own
requirement (``pip install -r bench/requirements.txt``); it is not run in CI.

    python bench/reference_3d.py [--out bench/reference_3d.json] [--skip-planar] [--quick]
"""
import argparse
import datetime
import json
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

import exudyn_3d as X  # noqa: E402
from common import MODEL_ONE_LINE  # noqa: E402

L, DURATION, RATE = X.L, X.DURATION, X.RATE
PATH = os.path.join(HERE, "reference_3d.json")
LADDER = (20, 40, 80, 160)          # N
DT = 1e-4                           # the N ladder's step; the reference: DT and DT / 2
DT_CHECK = (40, (2e-4, 1e-4, 5e-5))  # N and the steps of the Δt ladder


def distance(a, b):
    """Largest tip distance over the run, % of L, and when (s)."""
    e = 100.0 * np.linalg.norm(a - b, axis=1) / L
    return e.max(), e.argmax() / RATE


def force_distance(a, b):
    """Largest top-force difference over the run, N, and when (s)."""
    e = np.linalg.norm(a - b, axis=1)
    return e.max(), e.argmax() / RATE


def extrapolate(coarse, fine):
    """Richardson for a second-order method: the series at Δt and at Δt / 2 -> Δt → 0."""
    return (4.0 * fine - coarse) / 3.0


def load(path=PATH):
    """(times (k,), tip (k, 3), top force (k, 3), the reference's description) of the
    committed reference."""
    with open(path) as f:
        ref = json.load(f)
    return (np.asarray(ref["t"]), np.asarray(ref["tip"]), np.asarray(ref["top_force"]), ref)


def package_planar(n, duration, frac=0.8, bending="linear"):
    """This package's planar model on the planar case: (Δt, tip (k, 3), top force (k, 3), wall
    s), RK4 at frac × its stable step, the same initial state as Exudyn's."""
    from vbvfe_ros.model import Tether, TetherParams

    rows = X.top_rows(1e-3, X.DURATION, planar=True)[:, [0, 1, 3]]      # [[t, x, z], ...]

    def make(dt):
        t = Tether(TetherParams(**MODEL_ONE_LINE, elements=(n,), dt=dt, top=rows.tolist(),
                                bottom="payload", payload_mass=X.PAYLOAD, integrator="rk4",
                                bending=bending))
        r, d = X.hanging_shape(t.node_arclength())
        t.set_shape(r[:, [0, 2]], d[:, [0, 2]])
        return t

    dt = make(1e-5).stable_step(frac)
    t = make(dt)
    w0 = time.perf_counter()
    out = t.run(duration, RATE)
    wall = time.perf_counter() - w0
    assert t.status == "ok", t.status
    tip = np.zeros((len(out.t), 3))
    force = np.zeros((len(out.t), 3))
    tip[:, [0, 2]] = out.positions[:, -1]
    force[:, [0, 2]] = out.top_force
    return dt, tip, force, wall


def main():
    import exudyn as exu

    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=PATH)
    ap.add_argument("--date", default=datetime.date.today().isoformat(),
                    help="the date written into the reference (default: today)")
    ap.add_argument("--skip-planar", action="store_true", help="no planar cross-check")
    ap.add_argument("--quick", action="store_true",
                    help="a check of the script: 1 s, N <= 40, 10 × the steps; writes nothing "
                         "unless --out is given")
    args = ap.parse_args()
    quick = args.quick
    duration = 1.0 if quick else DURATION
    scale = 10.0 if quick else 1.0
    ladder = tuple(n for n in LADDER if n <= 40) if quick else LADDER
    dt_ref = DT * scale
    n_check, dt_check = DT_CHECK[0], tuple(h * scale for h in DT_CHECK[1])
    if quick and args.out == PATH:
        args.out = None
    log, walls = [], {}
    w_start = time.perf_counter()

    def say(text):
        print(text, flush=True)
        log.append(text)

    def exu_run(n, dt, **kw):
        out = X.run(n, dt, duration, **kw)
        key = f"N = {n}, Δt = {dt:g}" + "".join(f", {k} = {v}" for k, v in kw.items())
        walls[key] = round(out["wall"], 1)
        print(f"  {key}: {out['wall']:.1f} s wall", flush=True)
        return out

    say(f"Exudyn {exu.__version__}, generalized-α (ρ∞ = 0.9), {duration:g} s, output at {RATE} Hz")
    planar = {}
    if not args.skip_planar:
        n = 40
        e3 = exu_run(n, dt_ref, planar=True)
        e2 = exu_run(n, dt_ref, planar=True, dim=2)
        d, when = distance(e3["tip"], e2["tip"])
        fd, _ = force_distance(e3["top_force"], e2["top_force"])
        say(f"planar, N = {n}, Δt = {dt_ref:g}: the 3D cable (ObjectANCFCable) against the 2D one "
            f"(ObjectANCFCable2D): tip {d:.1e} % of L, top force {fd:.1e} N at most; the 3D "
            f"tip's y: {np.abs(e3['tip'][:, 1]).max():.1e} m")
        e3h = exu_run(n, dt_ref / 2, planar=True)
        exu_tip = extrapolate(e3["tip"], e3h["tip"])
        exu_force = extrapolate(e3["top_force"], e3h["top_force"])
        try:
            runs = {m: package_planar(m, duration) for m in (40, 80)}
        except ImportError as err:
            say(f"planar: the package is not importable here ({err}): its cross-check is skipped")
            runs = {}
        for m, (h, tip, force, wall) in runs.items():
            d, when = distance(tip, exu_tip)
            fd, fwhen = force_distance(force, exu_force)
            say(f"planar: this package's planar model (RK4 at Δt = {h:.3g}, N = {m}) against "
                f"Exudyn's 3D cable (N = {n}, Δt → 0): tip {d:.2e} % of L (t = {when:.2f} s), "
                f"top force {fd:.1e} N (t = {fwhen:.2f} s) at most")
            planar[f"package_N{m}_vs_exudyn"] = d
        if runs:
            d, when = distance(runs[40][1], runs[80][1])
            say(f"planar: this package's planar model, N 40 -> 80: tip {d:.2e} % of L at most "
                f"(its own discretisation error at N = 40)")
            planar["package_N40_vs_N80"] = d

    # --- 3D: refinement in N at one step
    tips, forces = {}, {}
    for n in ladder:
        out = exu_run(n, dt_ref)
        tips[n, dt_ref], forces[n, dt_ref] = out["tip"], out["top_force"]
    table = []
    for a, b in zip(ladder, ladder[1:]):
        d, when = distance(tips[a, dt_ref], tips[b, dt_ref])
        fd, fwhen = force_distance(forces[a, dt_ref], forces[b, dt_ref])
        say(f"3D, Δt = {dt_ref:g}: N {a} -> {b} moves the tip by {d:.2e} % of L at most "
            f"(t = {when:.2f} s), the top force by {fd:.1e} N (t = {fwhen:.2f} s)")
        table.append(dict(kind="N", coarse=a, fine=b, dt=dt_ref, tip_pct_L=float(f"{d:.3e}"),
                          top_force_N=float(f"{fd:.3e}")))

    # --- 3D: refinement in Δt at one N, and the extrapolation
    for h in dt_check:
        if (n_check, h) not in tips:
            out = exu_run(n_check, h)
            tips[n_check, h], forces[n_check, h] = out["tip"], out["top_force"]
    for a, b in zip(dt_check, dt_check[1:]):
        d, when = distance(tips[n_check, a], tips[n_check, b])
        fd, _ = force_distance(forces[n_check, a], forces[n_check, b])
        say(f"3D, N = {n_check}: Δt {a:g} -> {b:g} moves the tip by {d:.2e} % of L at most "
            f"(t = {when:.2f} s), the top force by {fd:.1e} N")
        table.append(dict(kind="dt", elements=n_check, coarse=a, fine=b,
                          tip_pct_L=float(f"{d:.3e}"), top_force_N=float(f"{fd:.3e}")))
    ext = [extrapolate(tips[n_check, a], tips[n_check, b]) for a, b in zip(dt_check, dt_check[1:])]
    ext_f = [extrapolate(forces[n_check, a], forces[n_check, b])
             for a, b in zip(dt_check, dt_check[1:])]
    for k in range(len(ext) - 1):
        d, when = distance(ext[k], ext[k + 1])
        fd, _ = force_distance(ext_f[k], ext_f[k + 1])
        say(f"3D, N = {n_check}: the extrapolation from Δt ({dt_check[k]:g}, {dt_check[k + 1]:g}) "
            f"against ({dt_check[k + 1]:g}, {dt_check[k + 2]:g}): tip {d:.2e} % of L "
            f"(t = {when:.2f} s), top force {fd:.1e} N at most")
        table.append(dict(kind="extrapolated dt", elements=n_check,
                          steps=[dt_check[k], dt_check[k + 1], dt_check[k + 2]],
                          tip_pct_L=float(f"{d:.3e}"), top_force_N=float(f"{fd:.3e}")))

    # --- the reference: the finest N, extrapolated from dt_ref and dt_ref / 2
    n_ref = ladder[-1]
    if (n_ref, dt_ref / 2) not in tips:
        out = exu_run(n_ref, dt_ref / 2)
        tips[n_ref, dt_ref / 2], forces[n_ref, dt_ref / 2] = out["tip"], out["top_force"]
    tip = extrapolate(tips[n_ref, dt_ref], tips[n_ref, dt_ref / 2])
    force = extrapolate(forces[n_ref, dt_ref], forces[n_ref, dt_ref / 2])
    d, when = distance(tips[n_ref, dt_ref / 2], tip)
    say(f"3D, N = {n_ref}: the run at Δt = {dt_ref / 2:g} is {d:.2e} % of L from the "
        f"extrapolation (t = {when:.2f} s): the time error the extrapolation removes")
    wall_total = time.perf_counter() - w_start
    say(f"built in {wall_total / 60:.1f} min")
    if not args.out:
        return
    times = np.arange(0, int(round(duration * RATE)) + 1) / RATE
    out = dict(
        what=f"3D case tip (x, y, z) in m and top force (x, y, z) in N (the force of the line "
             f"on the top support) at {RATE} Hz from t = 0 to {duration:g} s: Exudyn "
             f"ObjectANCFCable, N = {n_ref}, generalized-α (ρ∞ = 0.9, index 3), extrapolated "
             f"from Δt = {dt_ref:g} and {dt_ref / 2:g} s (Richardson, second order)",
        case=dict(line=MODEL_ONE_LINE, payload_mass=X.PAYLOAD, gravity=X.G,
                  damping="none", water="none", air="none",
                  initial="hanging: straight down from the top at the origin, at rest, in static "
                          "equilibrium (ε(s) = g (m_p + ρA (L − s)) / EA, s the unstretched "
                          "arc length from the top)",
                  top="position prescribed, slope free; quintic smoothstep S(u) = 10u³ − 15u⁴ "
                      "+ 6u⁵ legs: y 0 → 1 m over 0–2 s, then x 0 → 0.5 m over 2–4 s, held "
                      "at (0.5, 1, 0) m to 6 s (bench/exudyn_3d.py: top_motion, top_rows)",
                  legs=[dict(start=t0, duration=span, displacement=list(disp))
                        for t0, span, disp in X.LEGS_3D]),
        exudyn=exu.__version__, solver="GeneralizedAlpha, spectralRadius 0.9, index 3, "
        "Newton relative tolerance 1e-10 (absolute 1e-12), EigenSparse, fixed step",
        element="ObjectANCFCable (axial strain |r'| - 1 at Gauss order 9, curvature "
                "(r' x r'')/|r'|^2 at order 5, consistent mass) on NodePointSlope1",
        date=args.date, command="python bench/reference_3d.py",
        elements=n_ref, dt=[dt_ref, dt_ref / 2], rate=RATE, duration=duration,
        build_minutes=round(wall_total / 60, 1), walls_s=walls,
        refinement=table, planar_check=planar, convergence=log,
        t=np.round(times, 6).tolist(), tip=np.round(tip, 12).tolist(),
        top_force=np.round(force, 9).tolist())
    with open(args.out, "w") as f:
        json.dump(out, f, indent=0, ensure_ascii=False)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
