"""vbvfe-sim: the headless runner.  Reads a scenario file, steps the model and writes the tether
and winch topics to an MCAP file (ROS 2 profile), the same topics the live node publishes, in
world coordinates whichever model runs the scene (planar or spatial: outputs, embedding):
/winch/state at every sample, and each clamp of the drive on /winch/events at its time."""
import argparse
import contextlib
import json
import signal
import sys
import time

import numpy as np

from . import __version__
from .io import McapRecorder
from .outputs import WinchEvents, sample_messages
from .scenario import ScenarioError, load_scenario
from .scene import model_dimension
from .simulation import Simulation

#: samples stepped per call into the compiled loop (bounded memory, a crash loses little)
BATCH = 500


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived while the model was being built or stepped."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


class StopSignals:
    """The handler of SIGINT and SIGTERM for a run (``signal.signal(sig, stop)``).

    Inside ``interruptible()`` (building the model, stepping it) a signal raises Interrupted as
    soon as Python runs again: at once in Python code, and when a compiled call hands control
    back.  Anywhere else (recording a sample, finishing the file) it only sets ``signum``, and
    the run stops before it steps again: the recording holds whole samples and is finished."""

    def __init__(self):
        self.signum = None
        self._armed = False

    def __call__(self, signum, frame):
        if self.signum is None:
            self.signum = signum
        if self._armed:
            self._armed = False
            raise Interrupted(signum)

    @contextlib.contextmanager
    def interruptible(self):
        if self.signum is not None:           # it came while a sample was being recorded
            raise Interrupted(self.signum)
        self._armed = True
        try:
            yield
        finally:
            self._armed = False


def run_scenario(scenario, out, progress=None, stop=None):
    """Simulate `scenario` and record it to `out` (a path or a binary stream).
    Returns a summary dict (status, samples, steps, wall time, real-time factor, the model's
    dimension, and where and why a run that did not finish stopped).  `stop`: the
    StopSignals installed for SIGINT and SIGTERM, if any; an Interrupted before the first
    sample propagates (nothing is recorded then), one later ends the run with status
    "interrupted"."""
    stop = stop or StopSignals()
    wall0 = time.perf_counter()
    with stop.interruptible():
        sim = Simulation(scenario)
        first = sim.sample_now()
    n = int(round(scenario.duration * scenario.output.rate))
    times = np.arange(n + 1) / scenario.output.rate
    rec = McapRecorder(out)
    try:
        rec.add_metadata("scenario", {"yaml": json.dumps(scenario.to_dict()),
                                      "source": str(scenario.source)})

        events = WinchEvents(sim.winch_events)          # the scenario's drum: one plan

        def record(samples):
            for k in range(len(samples)):
                # the clamps that began since the last sample go first: the file in time order
                for t_event, _, (topic, type_name, data) in events.due(samples.t[k]):
                    rec.write(topic, type_name, data, int(round(t_event * 1e9)))
                top, _, _ = sim.top_motion(samples.t[k])
                log_ns = int(round(samples.t[k] * 1e9))
                for topic, type_name, data in sample_messages(samples, k, top):
                    rec.write(topic, type_name, data, log_ns)
            return len(samples)

        written = record(first)
        t_recorded = float(first.t[-1])
        step_wall = 0.0
        status = signum = None
        try:
            for i in range(1, n + 1, BATCH):
                w0 = time.perf_counter()
                with stop.interruptible():
                    samples = sim.advance(times[i:i + BATCH])
                step_wall += time.perf_counter() - w0
                written += record(samples)
                if len(samples):
                    t_recorded = float(samples.t[-1])
                if progress:
                    progress(sim.t, scenario.duration)
                if sim.status != "ok":
                    break
        except KeyboardInterrupt as exc:  # Interrupted, or Ctrl-C without a StopSignals
            status = "interrupted"
            signum = getattr(exc, "signum", signal.SIGINT)
        summary = {
            "status": status or sim.status,
            "t_end": t_recorded if status else sim.t, "samples": written,
            "steps": sim.steps_taken, "wall_s": time.perf_counter() - wall0,
            "step_wall_s": step_wall,
            "real_time_factor": sim.t / step_wall if step_wall > 0 else float("inf"),
            "dimension": model_dimension(scenario),
            "version": __version__,
        }
        if signum is not None:
            summary["signal"] = signal.Signals(signum).name
        elif summary["status"] != "ok":
            summary["stop"] = _why_stopped(sim, summary["status"])
        rec.add_metadata("run", {k: str(v) for k, v in summary.items()})
    finally:
        rec.close()                       # the file is finished however the run ended
    return summary


def _why_stopped(sim, status):
    """A model that stopped early, in words: what the model found, where and when
    (Tether.failure); with two bodies, their lengths, and for a body vanished, which one."""
    failure = sim.tether.failure
    if failure and status != "body vanished":
        status = f"{status}: {failure}"
    if sim.scenario.method.formulation != "vb-vfe" or 0 in sim.elements:
        return status
    la, lb, _ = sim.body_lengths()
    lengths = f"L_A = {la:.6g} m, L_B = {lb:.6g} m"
    if status != "body vanished":
        return f"{status} ({lengths})"
    body = "A (from the top)" if la <= lb else "B (to the bottom)"
    if min(la, lb) > 0.0:                 # the global time map ran out before the body did
        return f"body vanished: the step of the short body {body} fell to 0 ({lengths})"
    return (f"body {body} vanished ({lengths}): method.alpha took the internal boundary off "
            "the tether")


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
    stop = StopSignals()
    previous = {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        try:
            summary = run_scenario(scenario, args.out, stop=stop)
        except ScenarioError as exc:              # found while building the model
            print(f"vbvfe-sim: {args.scenario}: {exc}", file=sys.stderr)
            return 2
        except Interrupted as exc:
            print(f"vbvfe-sim: stopped by {signal.Signals(exc.signum).name} before the first "
                  "sample; nothing recorded", file=sys.stderr)
            return 128 + exc.signum
        return _report(summary, args.out)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _report(summary, out):
    """Print the summary line (and where a run that did not finish stopped); the exit code:
    0 finished, 3 the model stopped early, 128 + the signal's number when stopped by one
    (130 SIGINT, 143 SIGTERM)."""
    print(f"{out}: {summary['samples']} samples to t = {summary['t_end']:.6g} s, "
          f"{summary['steps']} steps, status {summary['status']}, "
          f"real-time factor {summary['real_time_factor']:.3g} (stepping only), "
          f"wall {summary['wall_s']:.3g} s")
    if summary["status"] == "interrupted":
        name = summary.get("signal", "SIGINT")
        print(f"vbvfe-sim: stopped by {name} at t = {summary['t_end']:.6g} s; {out} is "
              "complete up to there", file=sys.stderr)
        return 128 + signal.Signals[name]
    if summary["status"] != "ok":
        print(f"vbvfe-sim: the model stopped early at t = {summary['t_end']:.6g} s: "
              f"{summary['stop']}; the recording holds everything up to there",
              file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
