"""The paper's accuracy study (Figs. 11–13): ε* of VB-VFE against ANCF on model I over a grid
of boundary speeds and times, and the fit of ε* against σ* (Eq. 26)."""
import math
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from ..embedding import to_world
from ..model import Tether, TetherParams, straight
from .compare import eps_star

#: the paper's model I: its elastic beam (compression: true).  With a tether's default, a line
#: that goes slack, the free end's elements flip between slack and taut on the last bit: one
#: point's ε* was 0.016 % or 0.041 % as the kernels came compiled afresh or from the cache
MODEL_ONE = dict(length=10.0, diameter=1e-3, density=1780.0, youngs_modulus=1.3e9,
                 compression=True)


def _model(elements, alpha, axial, dt, vfe):
    kw = dict(elements=elements, dt=dt, axial=axial, vfe=vfe, **MODEL_ONE)
    if len(elements) == 2:
        kw.update(length_a=MODEL_ONE["length"] / 2, alpha=alpha, step="reanchored")
    t = Tether(TetherParams(**kw))
    straight(t, 30.0)
    return t


def _tip_track(args):
    """Tip positions (and σ*) at the given times for one model of the grid."""
    elements, alpha, axial, dt, times, vfe = args
    t = _model(elements, alpha, axial, dt, vfe)
    out = t.advance(np.asarray(times))
    if t.status != "ok":
        raise RuntimeError(f"alpha {alpha}: the model stopped at t = {t.t:.4g} s ({t.status})")
    return out.positions[:, -1], out.boundary[:, 3]


def _on_dask(scheduler, jobs):
    """The jobs on a Dask cluster (the package must be importable on its workers)."""
    from distributed import Client
    client = scheduler if isinstance(scheduler, Client) else Client(scheduler)
    try:
        return client.gather(client.map(_tip_track, jobs, pure=False))
    finally:
        if client is not scheduler:
            client.close()


def run_sweep(alphas, times, axial="mean-length", dt=1e-5, workers=None, vfe="ale",
              scheduler=None, elements=20):
    """ε* (tip, % of L) and σ* at every (α, t) of the grid; the least-squares line
    ε* = slope σ* + intercept; and the paper's check σ* < 0.38 ⇒ ε* < 5 %, as data.
    vfe: the VB-VFE model's kinetic energy, "ale" (the model's default) or "paper" (Eq. 16 as
    printed, the paper's own study).  elements: N per body of the VB-VFE model, against the
    conventional ANCF with 2N (the paper's: 20 + 20 against 40).
    The runs go to a process pool on this machine, or with `scheduler` (a Dask scheduler's
    address, e.g. tcp://host:8786, or a distributed.Client) to a Dask cluster."""
    times = sorted(float(x) for x in times)
    if int(elements) != elements or elements < 1:
        raise ValueError(f"elements must be a positive integer (per body), got {elements!r}")
    n = int(elements)
    jobs = [((2 * n,), 0.0, axial, dt, times, vfe)] + [((n, n), float(a), axial, dt, times, vfe)
                                                       for a in alphas]
    workers = workers or min(len(jobs), os.cpu_count() or 1)
    if scheduler is not None:
        results = _on_dask(scheduler, jobs)
    elif workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            results = list(pool.map(_tip_track, jobs))
    else:
        results = [_tip_track(j) for j in jobs]
    ref_tip = results[0][0]
    points = []
    for a, (tip, sigma) in zip(alphas, results[1:]):
        eps = eps_star(to_world(tip), ref_tip, MODEL_ONE["length"])     # 3D distances
        trf = math.sqrt(MODEL_ONE["density"] / MODEL_ONE["youngs_modulus"])
        for ti, e, s in zip(times, eps, sigma):
            # α_s* and α_s* t* of Figs. 11 and 12 (the shorter body: B for α > 0, A for α < 0)
            alpha_s = -abs(a)
            points.append({"alpha": float(a), "t": ti, "alpha_s_star": alpha_s * trf,
                           "alpha_s_star_t_star": alpha_s * ti / (MODEL_ONE["length"] / 2),
                           "sigma_star": float(s), "eps_star": float(e)})
    sigma = np.array([p["sigma_star"] for p in points])
    eps = np.array([p["eps_star"] for p in points])
    slope, intercept = np.polyfit(sigma, eps, 1)
    r = float(np.corrcoef(sigma, eps)[0, 1]) if len(points) > 2 else float("nan")
    below = sigma < 0.38
    return {
        "axial": axial, "vfe": vfe, "elements": [n, n], "reference_elements": 2 * n,
        "dt": dt, "alphas": [float(a) for a in alphas], "times": times,
        "points": points, "slope": float(slope), "intercept": float(intercept),
        "correlation": r,
        "paper_check": {"points_below_0.38": int(below.sum()),
                        "eps_below_5_percent": int(np.sum(eps[below] < 5.0)),
                        "holds": bool(np.all(eps[below] < 5.0))},
    }
