"""Re-simulate a recording's inputs with a fine conventional ANCF reference and compare.

The recording is in world coordinates (x, y, z); the reference runs the recording's model
(planar or spatial, scene.model_dimension) and is compared in the world too: ε* is the 3D
distance between the recorded and the reference's material points."""
import dataclasses
import json
import time
import warnings

import numpy as np

from ..embedding import OUT_OF_PLANE, to_model, to_world
from ..io import McapRecorder, pose_track, read_metadata, tether_arrays
from ..io.reader import mcap_file
from ..outputs import sample_messages
from ..model.remesh import field_at
from ..scenario import parse_scenario
from ..scene import build_tether, model_dimension
from .pilot import pilot_quantities, sample_bodies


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


def _reference_scenario(scenario, top, elements, dt):
    """The conventional reference of a scenario, in the recording's model dimension (a
    planar recording's top table loses its y: the planar model dropped it)."""
    dim = model_dimension(scenario)
    method = dataclasses.replace(scenario.method, formulation="ancf", elements=(elements,),
                                 initial_length_a=None, alpha=0.0, dt=dt, dimensionless=False,
                                 alpha_max=None, track_time=None, integrator="rk4",
                                 rho_inf=None, dimension=dim)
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


def read_recording(path):
    """The scenario and the complete samples of a recording (a truncated one: up to its last
    whole sample, with a warning), as arrays; `complete` says whether every sample was."""
    path = mcap_file(path)                      # a node's rosbag2 directory: its .mcap
    meta = read_metadata(path)
    if "scenario" not in meta:
        raise ValueError(f"{path}: no scenario metadata record; not a vbvfe_ros recording")
    scenario = parse_scenario(json.loads(meta["scenario"]["yaml"]), source=str(path))
    arr = tether_arrays(path)
    t = np.asarray(arr["t"], dtype=float)
    if arr["tension"].shape[1] == 0:
        raise ValueError(f"{path}: no tension messages; not a vbvfe_ros tether recording")
    # a sample is whole with every tether topic (a node's bag may cut between them)
    complete = np.all(np.isfinite(arr["nodes"]), axis=(1, 2))
    for key in ("tension", "top_force", "boundary"):
        complete &= np.all(np.isfinite(arr[key]), axis=1)
    if not complete.all():
        warnings.warn(f"{path}: the last {np.sum(~complete)} sample(s) are incomplete "
                      "(a truncated recording); analysing up to the last whole sample")
    keep = np.nonzero(complete)[0]
    keep = keep[:np.argmax(np.diff(np.r_[keep, -1]) != 1) + 1] if len(keep) else keep
    if len(keep) == 0:
        raise ValueError(f"{path}: no complete sample to analyse")
    return {"path": path, "scenario": scenario, "t": t[keep], "nodes": arr["nodes"][keep],
            "tension": arr["tension"][keep], "top_force": arr["top_force"][keep],
            "boundary": arr["boundary"][keep],
            "counts": sample_bodies(arr["bodies"][keep], scenario.method.elements),
            "complete": bool(complete.all())}


def analyse_recording(path, reference_elements=None, reference_dt=None, progress=None,
                      save_reference=None, reference=True):
    """Everything vbvfe-analyze reports, as arrays and a summary dict.  With save_reference
    (a path), the reference run is recorded too, on the same topics; with reference=False,
    only what the recording itself gives (the pilot's quantities, no re-simulation)."""
    wall0 = time.perf_counter()
    rec = read_recording(path)
    path, scenario, t, boundary = rec["path"], rec["scenario"], rec["t"], rec["boundary"]
    pilot = pilot_quantities(t, rec["nodes"], rec["tension"], rec["top_force"], boundary,
                             rec["counts"], scenario.tether.length,
                             scenario.water.level_at if scenario.water is not None else None)
    sigma = boundary[:, 3]
    dim = model_dimension(scenario)
    result = {
        "t": t, "sigma_star": sigma, "alpha": boundary[:, 2], "L_A": boundary[:, 0],
        "boundary": boundary, "dimension": dim,
        "nodes": to_model(rec["nodes"], dim), "nodes_3d": rec["nodes"],
        "top_force_3d": rec["top_force"], "tension": rec["tension"],
        "top_force": to_model(rec["top_force"], dim), "scenario": scenario, "pilot": pilot,
    }
    summary = {
        "sigma_star_max": float(np.nanmax(sigma)) if np.any(np.isfinite(sigma)) else None,
        **pilot["summary"],
        "samples": int(len(t)),
        "truncated": not rec["complete"],
    }
    result["summary"] = summary
    if reference:
        result.update(_compare_with_reference(path, scenario, result, reference_elements,
                                              reference_dt, progress, save_reference))
        summary.update(result.pop("reference_summary"))
    summary["wall_s"] = time.perf_counter() - wall0
    return result


def _compare_with_reference(path, scenario, result, reference_elements, reference_dt, progress,
                            save_reference):
    """ε* of every sample against the conventional reference re-simulated from the
    recording's inputs, and the top force's error, both in the world (3D distances)."""
    t, nodes, force = result["t"], result["nodes_3d"], result["top_force_3d"]
    step = result["boundary"][1, 4] if len(t) > 1 else None
    n_ref, dt_ref = reference_rule(scenario, step, reference_elements)
    dt_ref = reference_dt or dt_ref
    top = _top_from_recording(path, t[-1])
    if dt_ref is None:                           # half of auto's 0.8 × the limit
        dt_ref = 0.5 * build_tether(_reference_scenario(scenario, top, n_ref, "auto")).params.dt
    ref = build_tether(_reference_scenario(scenario, top, n_ref, dt_ref))
    length = scenario.tether.length
    eps_tip, eps_worst, ref_force, ref_tip = [], [], [], []
    recorder = McapRecorder(save_reference) if save_reference else None
    for i, ti in enumerate(t):
        out = ref.sample_now() if ti <= ref.t else ref.advance(np.array([ti]))
        if recorder is not None:
            top_now, _, _ = ref.top_motion(ti)
            for topic, type_name, data in sample_messages(out, 0, top_now):
                recorder.write(topic, type_name, data, int(round(ti * 1e9)))
        if ref.status != "ok":
            raise RuntimeError(f"the reference stopped at t = {ref.t:.6g} s ({ref.status})")
        # the recording's nodes are material points s_k(t): from L_A(t) of /tether/boundary
        # and the element counts of /tether/bodies (which change with the topology)
        s = result["pilot"]["s_nodes"][i]
        r_ref = field_at(ref, s)[0]
        eps = eps_star(nodes[i], r_ref, length)
        eps_tip.append(eps[-1])
        eps_worst.append(eps.max())
        ref_force.append(out.top_force[0])
        ref_tip.append(r_ref[-1])
        if progress:
            progress(i + 1, len(t))
    if recorder is not None:
        recorder.close()
    ref_force = np.array(ref_force)
    eps_tip, eps_worst = np.array(eps_tip), np.array(eps_worst)
    return {
        "eps_star": eps_tip, "eps_star_worst_node": eps_worst,
        "top_force_reference": ref_force, "reference_tip": np.array(ref_tip),
        "reference": {"elements": n_ref, "dt": dt_ref},
        "reference_summary": {
            "eps_star_max": float(np.max(eps_tip)),
            "eps_star_final": float(eps_tip[-1]),
            "eps_star_worst_node_max": float(np.max(eps_worst)),
            "top_force_error_max": float(np.max(world_distances(force, ref_force))),
            "reference_elements": int(n_ref),
            "reference_dt": float(dt_ref),
        },
    }
