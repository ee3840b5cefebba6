"""vbvfe-analyze cost: writes bench/results_analysis.md.

1. Analysis wall time per simulated minute of a scene (default: the README's default scene):
   the runner records it, then analyse_recording re-simulates the reference and compares.
2. The sweep's scaling with cores: the same grid with 1 and with 2 worker processes (this
   machine has 2 cores), side by side in one run.

Usage: python bench/bench_analysis.py [--scenario FILE]
"""
import argparse
import datetime
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from common import write_report  # noqa: E402
from vbvfe_ros.analysis.compare import analyse_recording  # noqa: E402
from vbvfe_ros.analysis.sweep import run_sweep  # noqa: E402
from vbvfe_ros.runner import run_scenario  # noqa: E402
from vbvfe_ros.scenario import load_scenario  # noqa: E402

DEFAULT = os.path.join(HERE, "..", "config", "scenarios", "drone_lowering.yaml")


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
        f"Reproduce: `python bench/bench_analysis.py`; {datetime.date.today().isoformat()}, "
        f"a shared, noisy 2-core machine (1-minute load average {load:.2f} at the start).",
        ""]
    write_report(os.path.join(HERE, "results_analysis.md"), lines)


if __name__ == "__main__":
    main()
