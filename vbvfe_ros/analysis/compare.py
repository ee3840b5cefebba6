"""Re-simulate a recording's inputs with a fine reference and compare (ε*, Eq. 25).

The recording is in world coordinates (x, y, z); the reference runs the recording's model
(planar or spatial, scene.model_dimension) and is compared in the world too: ε* is the 3D
distance between the recorded and the reference's material points, in % of the length out
L(t).  Points are matched at equal material coordinate from the payload end, σ = L(t) − s (s
from the top): with a winch at the top the line pays out there, so the bottom end is the one
material point that keeps its coordinate.

With the drum locked the reference is the conventional fixed-mesh ANCF (RK4, the stated
rule: reference_rule).  With a winch there is no fixed mesh (the length changes): the
reference is the same scene as one body at twice and then four times the elements (its count
following the length out), a smaller step and, on request, the other integrator
(WINCH_REFERENCE_INTEGRATOR says why not by default), refined until its tip moves less than a
stated tolerance (docs/accuracy.md says why that is independent of what it checks).  A
recorded reference (another recording of the same scene) can stand in for the
re-simulation."""
import dataclasses
import time
import warnings

import numpy as np
from scipy.interpolate import CubicSpline

from ..embedding import OUT_OF_PLANE, to_model, to_world
from ..io import McapRecorder, pose_track
from ..outputs import sample_messages
from ..model import Samples
from ..model.remesh import field_at
from ..model.topology import AirWaterTether
from ..scenario import parse_scenario
from ..scene import build_tether, model_dimension
from .pilot import pilot_quantities, sigma_star
from .recording import boundary_column, read_recording  # noqa: F401 (read_recording: API)

#: with a winch: the reference is refined (elements × 2, step ÷ 2) until its tip moves less
#: than this between two levels (% of L(t), the largest over the samples) ...
REFERENCE_TOLERANCE = 1e-3
#: ... within this many levels (2: 2N and 4N elements); past it, a warning and the last change
#: in the summary as the reference's own uncertainty
REFERENCE_LEVELS = 2
#: the integrator of a winch recording's reference: "other" (generalized-α for an RK4
#: recording, RK4 for the others), so that it shares no time discretisation with the
#: recording (test_analysis: on a payout from rest it agrees with the RK4 reference)
WINCH_REFERENCE_INTEGRATOR = "other"


def reference_rule(scenario, first_step=None, elements=None):
    """The stated rule for the reference: conventional ANCF (RK4) with twice the recording's
    total element count (at least 40), or `elements`, and a fixed step of half the
    recording's initial step (with dt: auto, half the first step the recording took), made
    smaller in proportion when the reference's elements are more than twice as many (its
    stability limit goes as 1/N).  An implicit recording's step says nothing of RK4's
    limit: the step is then None, for 0.4 × the reference's own limit (see
    analyse_recording)."""
    n = sum(scenario.method.elements)
    n_ref = elements or max(2 * n, 40)
    if scenario.method.integrator == "generalized-alpha":
        return n_ref, None
    dt = first_step if scenario.method.dt == "auto" else scenario.method.dt
    return n_ref, 0.5 * dt * min(1.0, 2.0 * n / n_ref)


def reference_integrator(scenario, winch, choice=None):
    """The reference's integrator: `choice` ("rk4", "generalized-alpha", or "other": the one
    the recording did not use), by default RK4 (the conventional ANCF's with the drum locked;
    with a winch WINCH_REFERENCE_INTEGRATOR)."""
    choice = choice or (WINCH_REFERENCE_INTEGRATOR if winch else "rk4")
    if choice == "other":
        return "rk4" if scenario.method.integrator == "generalized-alpha" else "generalized-alpha"
    if choice not in ("rk4", "generalized-alpha"):
        raise ValueError(f"reference_integrator must be rk4, generalized-alpha or other, got "
                         f"{choice!r}")
    return choice


def _reference_scenario(scenario, top, elements, dt, integrator="rk4"):
    """The reference of a scenario: one body (formulation ancf) of `elements`, with
    `integrator` at a fixed step dt, in the recording's model dimension (a planar
    recording's top table loses its y: the planar model dropped it)."""
    dim = model_dimension(scenario)
    implicit = integrator == "generalized-alpha"
    method = dataclasses.replace(scenario.method, formulation="ancf", elements=(elements,),
                                 initial_length_a=None, alpha=0.0, dt=dt, dimensionless=False,
                                 alpha_max=None, track_time=None, integrator=integrator,
                                 rho_inf=0.8 if implicit else None,
                                 newton_tol=1e-10 if implicit else None, dimension=dim)
    d = dataclasses.replace(scenario, method=method).to_dict()
    if top is not None:
        top = np.array(top, dtype=float)
        if dim == 2:
            top[:, 1 + OUT_OF_PLANE] = 0.0
        d["top"] = {"trajectory": top.tolist()}
    return parse_scenario(d, source="reference")


def world_distances(nodes, reference):
    """Distances (m) between recorded world points nodes (…, 3) and a model's points
    reference (…, d), d = 2 or 3 (embedding.to_world): the 3D distance either way."""
    return np.linalg.norm(np.asarray(nodes, dtype=float) - to_world(reference), axis=-1)


def eps_star(nodes, reference, length):
    """ε* (Eq. 25, % of L) of every node: the world distance to the reference / L."""
    return 100.0 * world_distances(nodes, reference) / length


def _top_from_recording(path, t_end):
    """The top as applied: a table [t, x, y, z] up to t_end from /tether/top_pose (a node's
    recording: the filtered drone pose) or else /drone/pose (the runner's), or None if it
    never moved (the scenario's fixed top then stands)."""
    log_ns, pose = pose_track(path, "/tether/top_pose")
    if len(log_ns) == 0:
        log_ns, pose = pose_track(path)
    t = log_ns * 1e-9
    keep = t <= t_end + 1e-12
    t, pose = t[keep], pose[keep]
    if len(t) < 2 or np.ptp(pose, axis=0).max() == 0.0:
        return None
    # the model's top spline is at rest at its last row: run the table on past t_end along
    # its last slope, so that the stop falls outside the compared span (a recording that
    # ends mid-motion otherwise gets a reference that brakes hard in its last interval)
    h = t[-1] - t[-2]
    slope = (pose[-1] - pose[-2]) / h
    k = np.arange(1, 6)[:, None]
    return np.r_[np.c_[t, pose], np.c_[t[-1] + k[:, 0] * h, pose[-1] + k * h * slope]]


def _winch_from_recording(result):
    """The drum as recorded, as TetherParams.winch rows [t, v, L] at every sample (the speed
    linear between them, the last held after), or None if the drum never ran."""
    if not result["winch"]:
        return None
    return np.column_stack((result["t"], result["payout_speed"], result["length_out"]))


def _material_from_bottom(s_nodes, length, n_nodes):
    """σ = L(t) − s of sample i's own nodes: the material coordinate from the payload end."""
    return [length[i] - s_nodes[i, :n_nodes[i]] for i in range(len(n_nodes))]


def analyse_recording(path, reference_elements=None, reference_dt=None, progress=None,
                      save_reference=None, reference=True, reference_recording=None,
                      reference_tolerance=None, reference_levels=None,
                      reference_integrator_choice=None):
    """Everything vbvfe-analyze reports, as arrays and a summary dict.  With save_reference
    (a path), the reference run is recorded too, on the same topics; with reference=False,
    only what the recording itself gives (the pilot's quantities, no re-simulation); with
    reference_recording (a path), that recording is the reference instead of a re-simulation
    (the same scene, sampled at the same times).  reference_tolerance (% of L) and
    reference_levels: the refinement of the re-simulated reference (default: refined with a
    winch, REFERENCE_TOLERANCE within REFERENCE_LEVELS; one run by the stated rule with the
    drum locked); reference_integrator_choice: see reference_integrator."""
    wall0 = time.perf_counter()
    if reference_levels is not None and not (int(reference_levels) == reference_levels >= 1):
        raise ValueError(f"reference_levels must be a positive integer, got {reference_levels!r}")
    if reference_tolerance is not None and not reference_tolerance > 0.0:
        raise ValueError(f"reference_tolerance must be > 0 (% of L), got {reference_tolerance!r}")
    if reference_recording is not None and save_reference:
        raise ValueError("save_reference: with reference_recording nothing is re-simulated")
    rec = read_recording(path)
    path, scenario, t, boundary = rec["path"], rec["scenario"], rec["t"], rec["boundary"]
    length, payout, counts = rec["length_out"], rec["payout_speed"], rec["counts"]
    pilot = pilot_quantities(t, rec["nodes"], rec["tension"], rec["top_force"], boundary,
                             counts, length,
                             scenario.water.level_at if scenario.water is not None else None,
                             payout=payout)
    labels = rec["boundary_labels"]
    column = {name: boundary_column(boundary, labels, name)
              for name in ("L_A", "L_B", "alpha", "sigma_star")}
    sigma = sigma_star(length, column["L_A"], column["L_B"], column["alpha"], payout, counts,
                       scenario.gravity)
    dim = model_dimension(scenario)
    result = {
        "t": t, "sigma_star": sigma, "sigma_star_recorded": column["sigma_star"],
        "alpha": column["alpha"], "L_A": column["L_A"], "L_B": column["L_B"],
        "length_out": length, "payout_speed": payout, "counts": counts,
        "n_nodes": rec["n_nodes"], "winch": rec["winch"],
        "boundary": boundary, "dimension": dim,
        "nodes": to_model(rec["nodes"], dim), "nodes_3d": rec["nodes"],
        "top_force_3d": rec["top_force"], "tension": rec["tension"],
        "top_force": to_model(rec["top_force"], dim), "scenario": scenario, "pilot": pilot,
    }
    summary = {
        "sigma_star_max": float(np.nanmax(sigma)) if np.any(np.isfinite(sigma)) else None,
        **pilot["summary"],
        "winch": rec["winch"],
        "nodes_min": int(rec["n_nodes"].min()),
        "nodes_max": int(rec["n_nodes"].max()),
        "samples": int(len(t)),
        "truncated": not rec["complete"],
    }
    result["summary"] = summary
    if reference_recording is not None:
        result.update(_compare_with_recording(reference_recording, result))
        summary.update(result.pop("reference_summary"))
    elif reference:
        result.update(_compare_with_reference(path, scenario, result, reference_elements,
                                              reference_dt, progress, save_reference,
                                              reference_tolerance, reference_levels,
                                              reference_integrator_choice))
        summary.update(result.pop("reference_summary"))
    summary["wall_s"] = time.perf_counter() - wall0
    return result


def _errors(result, reference_points, reference_force):
    """ε* (Eq. 25, % of L(t)) of the tip (the payload end, σ = 0) and of the worst node at
    every sample, and the top force's error (N): `reference_points[i]` is the reference at
    sample i's own material points (from the top, like the recorded nodes), in the model's
    or the world's coordinates."""
    nodes, n_nodes, length = result["nodes_3d"], result["n_nodes"], result["length_out"]
    eps_tip, eps_worst = np.empty(len(n_nodes)), np.empty(len(n_nodes))
    for i, points in enumerate(reference_points):
        eps = eps_star(nodes[i, :n_nodes[i]], points, length[i])
        eps_tip[i], eps_worst[i] = eps[-1], eps.max()
    force_error = world_distances(result["top_force_3d"], reference_force)
    return eps_tip, eps_worst, force_error


def _error_summary(eps_tip, eps_worst, force_error):
    return {"eps_star_max": float(np.max(eps_tip)), "eps_star_final": float(eps_tip[-1]),
            "eps_star_worst_node_max": float(np.max(eps_worst)),
            "top_force_error_max": float(np.max(force_error))}


def _compare_with_recording(ref_path, result):
    """ε* against a recorded reference: another recording of the scene with samples at the
    recording's times (each of its own node count); its line at the recording's material
    points is the not-a-knot cubic spline through its nodes in σ (exact for a line cubic in
    its material coordinate; O(h⁴) else)."""
    ref = read_recording(ref_path)
    t = result["t"]
    index = {int(round(ti * 1e9)): j for j, ti in enumerate(ref["t"])}
    rows = [index.get(int(round(ti * 1e9))) for ti in t]
    missing = [ti for ti, j in zip(t, rows) if j is None]
    if missing:
        raise ValueError(f"{ref['path']}: reference_recording has no sample at t = "
                         f"{missing[0]:.6g} s ({len(missing)} of the recording's "
                         f"{len(t)} times missing)")
    s_ref = pilot_quantities(ref["t"], ref["nodes"], ref["tension"], ref["top_force"],
                             ref["boundary"], ref["counts"], ref["length_out"])["s_nodes"]
    sigma_ref = _material_from_bottom(s_ref, ref["length_out"], ref["n_nodes"])
    sigma = _material_from_bottom(result["pilot"]["s_nodes"], result["length_out"],
                                  result["n_nodes"])
    points = []
    for i, j in enumerate(rows):
        line = CubicSpline(sigma_ref[j][::-1], ref["nodes"][j, :ref["n_nodes"][j]][::-1],
                           axis=0)
        points.append(line(sigma[i]))
    ref_force = ref["top_force"][rows]
    eps_tip, eps_worst, force_error = _errors(result, points, ref_force)
    return {
        "eps_star": eps_tip, "eps_star_worst_node": eps_worst,
        "top_force_reference": to_model(ref_force, result["dimension"]),
        "reference_tip": np.array([p[-1] for p in points]),
        "reference": {"recording": str(ref["path"])},
        "reference_summary": {**_error_summary(eps_tip, eps_worst, force_error),
                              "reference_recording": str(ref["path"])},
    }


def _own_sample(samples, i):
    """Sample i of `samples` alone, cut to its own nodes and elements (a winch pads the
    samples of one advance to the largest count)."""
    n = samples.n_nodes_of(i)
    return Samples(samples.t[i:i + 1], samples.positions[i:i + 1, :n],
                   samples.gradients[i:i + 1, :n], samples.tension[i:i + 1, :n - 1],
                   samples.top_force[i:i + 1], samples.boundary[i:i + 1],
                   samples.bodies[i:i + 1])


class _ReferenceRun:
    """One re-simulation of the recording's inputs: the tether of the reference scenario with
    the drum as recorded (its element count following the length out, as the recording's:
    topology 'resize'), stepped to every sample time; at each it gives the line at the
    recording's material points (matched from the payload end) and the top force."""

    def __init__(self, scenario, top, elements, dt, integrator, winch):
        tether = build_tether(_reference_scenario(scenario, top, elements, dt, integrator))
        self.model = tether
        if winch is not None:
            tether.set_winch(winch)
            tether.set_material_rest()            # the start at rest, with the drum running
            self.model = AirWaterTether(tether, None)
        self.elements, self.dt, self.integrator = elements, dt, integrator

    @property
    def tether(self):
        """The reference's tether now (with a winch: replaced at every change of count)."""
        return getattr(self.model, "tether", self.model)

    def run(self, t, sigma, progress=None, recorder=None):
        """(points per sample, top forces (n, d)) at the sample times t, with sigma[i]
        sample i's material coordinates from the payload end."""
        model = self.model
        points, forces = [], []
        for i, ti in enumerate(t):
            out = model.sample_now() if ti <= self.tether.t else model.advance(np.array([ti]))
            ref = self.tether
            if ref.status != "ok" or len(out) == 0:
                raise RuntimeError(f"the reference ({self.elements} elements, "
                                   f"{self.integrator}) stopped at t = {ref.t:.6g} s "
                                   f"({ref.status})")
            if recorder is not None:
                top_now, _, _ = ref.top_motion(ti)
                for topic, type_name, data in sample_messages(_own_sample(out, 0), 0, top_now):
                    recorder.write(topic, type_name, data, int(round(ti * 1e9)))
            # σ to the reference's own s: the same drum, but each model's own L(t)
            points.append(field_at(ref, ref.length_out(ti)[0] - sigma[i])[0])
            forces.append(out.top_force[0])
            if progress:
                progress(i + 1, len(t))
        return points, np.array(forces)


def _compare_with_reference(path, scenario, result, reference_elements, reference_dt, progress,
                            save_reference, tolerance=None, levels=None, integrator=None):
    """ε* of every sample against the reference re-simulated from the recording's inputs (the
    top as applied and, with a winch, the drum as recorded), and the top force's error, both
    in the world (3D distances).  With a winch (or a tolerance given) the reference is refined
    level by level until its tip moves less than the tolerance."""
    t = result["t"]
    winch = _winch_from_recording(result)
    step = result["boundary"][1, 4] if len(t) > 1 else None
    n_ref, dt_ref = reference_rule(scenario, step, reference_elements)
    dt_ref = reference_dt or dt_ref
    integrator = reference_integrator(scenario, winch is not None, integrator)
    if dt_ref is None and integrator == "generalized-alpha":
        dt_ref = 0.5 * step                      # half the recording's first step
    refine = winch is not None or tolerance is not None
    tolerance = (REFERENCE_TOLERANCE if tolerance is None else tolerance) if refine else None
    levels = (levels or REFERENCE_LEVELS) if refine else 1
    top = _top_from_recording(path, t[-1])
    sigma = _material_from_bottom(result["pilot"]["s_nodes"], result["length_out"],
                                  result["n_nodes"])
    length = result["length_out"]
    previous = change = None
    for level in range(levels):
        n_k = n_ref * 2 ** level
        if dt_ref is None:                       # half of auto's 0.8 × the limit
            auto = _reference_scenario(scenario, top, n_k, "auto", integrator)
            dt_k = 0.5 * build_tether(auto).params.dt
        else:
            dt_k = dt_ref / 2 ** level
        run = _ReferenceRun(scenario, top, n_k, dt_k, integrator, winch)
        # each level is recorded over the last: the file ends with the finest, the one used
        recorder = McapRecorder(save_reference) if save_reference else None
        try:
            points, forces = run.run(t, sigma, progress, recorder)
        finally:
            if recorder is not None:
                recorder.close()
        tips = np.array([p[-1] for p in points])
        if previous is not None:
            change = float(np.max(100.0 * world_distances(to_world(tips), previous) / length))
            if change < tolerance:
                break
        previous = tips
    converged = change is not None and change < tolerance
    if refine and levels > 1 and not converged:
        warnings.warn(f"the reference did not converge: its tip moved {change:.3g} % of L "
                      f"from {n_k // 2} to {n_k} elements (tolerance {tolerance:g} %); that "
                      "change is reported as its uncertainty (reference_change)")
    eps_tip, eps_worst, force_error = _errors(result, points, forces)
    summary = {**_error_summary(eps_tip, eps_worst, force_error),
               "reference_elements": int(n_k), "reference_dt": float(dt_k),
               "reference_integrator": integrator}
    if refine:
        summary.update(reference_change=change, reference_tolerance=tolerance,
                       reference_converged=converged)
    return {
        "eps_star": eps_tip, "eps_star_worst_node": eps_worst,
        "top_force_reference": forces, "reference_tip": np.array([p[-1] for p in points]),
        "reference": {"elements": n_k, "dt": dt_k, "integrator": integrator},
        "reference_summary": summary,
    }
