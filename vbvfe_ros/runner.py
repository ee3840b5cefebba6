"""vbvfe-sim: the headless runner.  Reads a scenario file, steps the model and writes the tether
topics to an MCAP file (ROS 2 profile), the same topics the live node publishes."""
import argparse
import json
import signal
import sys
import time

import numpy as np

from . import __version__
from .io import McapRecorder
from .outputs import sample_messages
from .scenario import ScenarioError, load_scenario
from .simulation import Simulation

#: samples stepped per call into the compiled loop (bounded memory, a crash loses little)
BATCH = 500


def run_scenario(scenario, out, progress=None):
    """Simulate `scenario` and record it to `out` (a path or a binary stream).
    Returns a summary dict (status, samples, steps, wall time, real-time factor)."""
    wall0 = time.perf_counter()
    sim = Simulation(scenario)
    n = int(round(scenario.duration * scenario.output.rate))
    times = np.arange(n + 1) / scenario.output.rate
    with McapRecorder(out) as rec:
        rec.add_metadata("scenario", {"yaml": json.dumps(scenario.to_dict()),
                                      "source": str(scenario.source)})

        def record(samples):
            for k in range(len(samples)):
                top, _, _ = sim.top_motion(samples.t[k])
                log_ns = int(round(samples.t[k] * 1e9))
                for topic, type_name, data in sample_messages(samples, k, top):
                    rec.write(topic, type_name, data, log_ns)
            return len(samples)

        written = record(sim.sample_now())
        step_wall = 0.0
        status = None
        try:
            for i in range(1, n + 1, BATCH):
                w0 = time.perf_counter()
                samples = sim.advance(times[i:i + BATCH])
                step_wall += time.perf_counter() - w0
                written += record(samples)
                if progress:
                    progress(sim.t, scenario.duration)
                if sim.status != "ok":
                    break
                if _stop_requested:
                    status = "interrupted"
                    break
        except KeyboardInterrupt:         # Ctrl-C without our handler: keep what was recorded
            status = "interrupted"
        summary = {
            "status": status or sim.status, "t_end": sim.t, "samples": written,
            "steps": sim.steps_taken, "wall_s": time.perf_counter() - wall0,
            "step_wall_s": step_wall,
            "real_time_factor": sim.t / step_wall if step_wall > 0 else float("inf"),
            "version": __version__,
        }
        rec.add_metadata("run", {k: str(v) for k, v in summary.items()})
    return summary


_stop_requested = False


def _interrupt(signum, frame):
    """SIGINT/SIGTERM: stop after the batch in hand, so every recorded sample is whole."""
    global _stop_requested
    _stop_requested = True


def main(argv=None):
    parser = argparse.ArgumentParser(prog="vbvfe-sim", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="simulate a scenario file and record it to MCAP")
    run.add_argument("scenario", help="scenario YAML (see docs/scenario.md)")
    run.add_argument("--out", required=True, help="output .mcap file")
    args = parser.parse_args(argv)
    try:
        scenario = load_scenario(args.scenario)
    except (ScenarioError, OSError) as exc:
        print(f"vbvfe-sim: {args.scenario}: {exc}", file=sys.stderr)
        return 2
    signal.signal(signal.SIGTERM, _interrupt)
    signal.signal(signal.SIGINT, _interrupt)
    summary = run_scenario(scenario, args.out)
    print(f"{args.out}: {summary['samples']} samples to t = {summary['t_end']:.6g} s, "
          f"{summary['steps']} steps, status {summary['status']}, "
          f"real-time factor {summary['real_time_factor']:.3g} (stepping only), "
          f"wall {summary['wall_s']:.3g} s")
    if summary["status"] == "interrupted":
        print(f"vbvfe-sim: interrupted at t = {summary['t_end']:.6g} s; {args.out} is complete "
              "up to there", file=sys.stderr)
        return 130
    if summary["status"] != "ok":
        print(f"vbvfe-sim: the model stopped early ({summary['status']} at t = "
              f"{summary['t_end']:.6g} s); the recording holds everything up to there",
              file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
