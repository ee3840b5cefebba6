"""vbvfe-analyze cost: writes bench/results_analysis.md.

1. Analysis wall time per simulated minute of a scene (default: drone_lowering, a mission
   with bodies born, moved and absorbed):
   the runner records it, then analyse_recording re-simulates the reference and compares.
2. The sweep's scaling with cores: the same grid with 1 and with 2 worker processes (this
   machine has 2 cores), side by side in one run.
3. A winch at the drone: a payload lowered from a fixed top by the drum alone (4 → 12.5 m of
   line at 0.5 m/s) into still water (the payload's entry makes body B; the element count
   doubles at 8 m), recorded through the model API, then analysed against the refined
   reference (one body, 2N then 4N elements, its count following L).

Usage: python bench/bench_analysis.py [--scenario FILE]
"""
import argparse
import datetime
import json
import os
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from common import write_report  # noqa: E402
from vbvfe_ros.analysis.compare import analyse_recording, world_distances  # noqa: E402
from vbvfe_ros.analysis.sweep import run_sweep  # noqa: E402
from vbvfe_ros.io import McapRecorder  # noqa: E402
from vbvfe_ros.model import Samples  # noqa: E402
from vbvfe_ros.outputs import sample_messages  # noqa: E402
from vbvfe_ros.runner import run_scenario  # noqa: E402
from vbvfe_ros.scenario import load_scenario, parse_scenario  # noqa: E402
from vbvfe_ros.simulation import Simulation  # noqa: E402

DEFAULT = os.path.join(HERE, "..", "config", "scenarios", "drone_lowering.yaml")
TRACKING = os.path.join(HERE, "..", "config", "scenarios", "hanging_payload_tracking.yaml")
#: the drum: from rest to 0.5 m/s in 1 s, paid out to 17 s, stopped in 1 s (rows [t, v, L])
WINCH_ROWS = [[0.0, 0.0, 4.0], [1.0, 0.5, 4.25], [17.0, 0.5, 12.25], [18.0, 0.0, 12.5]]


def winch_scene():
    """The tracking scene's line and payload, 4 m of it under a top fixed 8 m above still
    water, 20 s, sampled at 50 Hz: one body of 24 to begin with."""
    d = load_scenario(TRACKING).to_dict()
    d["duration"], d["output"]["rate"] = 20.0, 50
    d["top"] = {"fixed": [0.0, 0.0, 8.0]}
    d["tether"]["length"] = 4.0
    d["method"].update(elements=[16, 8], initial_length_a=2.0, dt="auto", alpha_max=1.0)
    return parse_scenario(d, source="bench")


def record_winch_run(scenario, rows, path):
    """The scene with the drum's rows (Tether.set_winch: the scenario's winch key is not read
    by this revision's Simulation), recorded as the runner records: each sample with its own
    node count.  Returns (simulated s, wall s, events)."""
    w0 = time.perf_counter()
    sim = Simulation(scenario)
    sim.tether.set_winch(rows)
    sim.tether.set_material_rest()
    rec = McapRecorder(path)
    rec.add_metadata("scenario", {"yaml": json.dumps(scenario.to_dict()), "source": "bench"})

    def write(samples):
        for k in range(len(samples)):
            n = samples.n_nodes_of(k)
            one = Samples(samples.t[k:k + 1], samples.positions[k:k + 1, :n],
                          samples.gradients[k:k + 1, :n], samples.tension[k:k + 1, :n - 1],
                          samples.top_force[k:k + 1], samples.boundary[k:k + 1],
                          samples.bodies[k:k + 1])
            top, _, _ = sim.top_motion(samples.t[k])
            for topic, type_name, data in sample_messages(one, 0, top):
                rec.write(topic, type_name, data, int(round(samples.t[k] * 1e9)))

    write(sim.sample_now())
    rate = scenario.output.rate
    times = np.arange(1, int(round(scenario.duration * rate)) + 1) / rate
    for i in range(0, len(times), 500):
        write(sim.advance(times[i:i + 500]))
        if sim.status != "ok":
            raise RuntimeError(f"the winch run stopped at t = {sim.t:.4g} s ({sim.status})")
    rec.close()
    return sim.t, time.perf_counter() - w0, sim.events


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--scenario", default=DEFAULT)
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    with tempfile.TemporaryDirectory() as tmp:
        rec = os.path.join(tmp, "run.mcap")
        run = run_scenario(scenario, rec)
        load = os.getloadavg()[0]
        w0 = time.perf_counter()
        result = analyse_recording(rec)
        wall = time.perf_counter() - w0
    s = result["summary"]
    per_minute = wall / (run["t_end"] / 60.0)
    grid = ([-0.2, -0.1, 0.1, 0.2], [0.5, 1.0])
    timings = {}
    for workers in (1, 2):
        w0 = time.perf_counter()
        vfe = run_sweep(*grid, workers=workers)["vfe"]        # the default form
        timings[workers] = time.perf_counter() - w0
    with tempfile.TemporaryDirectory() as tmp:
        rec = os.path.join(tmp, "winch.mcap")
        winch_t, winch_run_wall, events = record_winch_run(winch_scene(), WINCH_ROWS, rec)
        w0 = time.perf_counter()
        winch = analyse_recording(rec)
        winch_wall = time.perf_counter() - w0
    w = winch["summary"]
    force_error = world_distances(winch["top_force_3d"], winch["top_force_reference"])
    worst = int(np.argmax(force_error))
    birth = next((e[0] for e in events if e[1] == "birth"), None)
    lines = [
        "# vbvfe-analyze: cost", "",
        f"Scene `{os.path.basename(args.scenario)}`: {run['t_end']:.1f} s simulated, "
        f"{s['samples']} samples; reference ANCF N = {s['reference_elements']}, "
        f"Δt = {s['reference_dt']:.3g} s (the stated rule).", "",
        "| quantity | value |", "|---|---|",
        f"| analysis wall time | {wall:.1f} s |",
        f"| per simulated minute | {per_minute:.1f} s |",
        f"| ε* max (tip) / worst node | {s['eps_star_max']:.3g} / "
        f"{s['eps_star_worst_node_max']:.3g} % of L |",
        f"| top force error max | {s['top_force_error_max']:.3g} N |",
        f"| peak top force | {s['top_force_peak']:.4g} N at {s['top_force_peak_t']:.4g} s |",
        f"| peak tension | {s['tension_peak']:.4g} N, {s['tension_peak_s']:.3g} m from the "
        f"top, at {s['tension_peak_t']:.4g} s |",
        f"| wetted length | {s['wetted_length_min']:.3g} to {s['wetted_length_max']:.4g} m |",
        f"| sweep (vfe: {vfe}), {len(grid[0]) + 1} runs of model I to {grid[1][-1]:g} s, "
        "1 process | "
        f"{timings[1]:.1f} s |",
        f"| same, 2 processes | {timings[2]:.1f} s (speed-up {timings[1] / timings[2]:.2f} "
        "on 2 cores) |", "",
        "## A winch at the drone", "",
        f"The tracking scene's line and 0.5 kg payload under a top fixed 8 m above still water, "
        f"paid out by the drum alone: L(t) from {w['length_out_start']:.3g} to "
        f"{w['length_out_end']:.3g} m at up to {w['payout_speed_max']:.2g} m/s, "
        f"{winch_t:.0f} s at 50 Hz, {w['nodes_min']} to {w['nodes_max']} nodes; changes of "
        f"topology: " + ", ".join(f"{kind} at {t:.3g} s {old}→{new}"
                                  for t, kind, old, new in events) + ".", "",
        "| quantity | value |", "|---|---|",
        f"| the recorded run (VB-VFE, RK4, dt auto) | {winch_run_wall:.1f} s wall |",
        f"| analysis wall time (the refined reference) | {winch_wall:.1f} s |",
        f"| per simulated minute | {winch_wall / (winch_t / 60.0):.1f} s |",
        f"| reference | one body, {w['reference_elements'] // 2} then "
        f"{w['reference_elements']} elements at the start, {w['reference_integrator']}, "
        f"Δt = {w['reference_dt']:.3g} s at the start of the finest |",
        f"| reference's tip change at the last refinement | {w['reference_change']:.2g} % of L "
        f"(tolerance {w['reference_tolerance']:g} %, converged: {w['reference_converged']}) |",
        f"| ε* max (tip) / worst node | {w['eps_star_max']:.3g} / "
        f"{w['eps_star_worst_node_max']:.3g} % of L(t) |",
        f"| top force error max | {w['top_force_error_max']:.3g} N at "
        f"{winch['t'][worst]:.3g} s (peak pull {w['top_force_peak']:.3g} N) |",
        f"| top force error max before body B's birth ({birth:.3g} s) | "
        f"{force_error[winch['t'] < birth].max():.3g} N |" if birth is not None else "",
        f"| σ* max (from the body lengths) | {w['sigma_star_max']:.3g} |", "",
        f"Reproduce: `python bench/bench_analysis.py`; {datetime.date.today().isoformat()}, "
        f"a shared, noisy 2-core machine (1-minute load average {load:.2f} at the start).",
        ""]
    write_report(os.path.join(HERE, "results_analysis.md"), lines)


if __name__ == "__main__":
    main()
