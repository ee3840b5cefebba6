"""vbvfe-fly: sim_node plus mission_node on a scenario, recorded, with a one-line summary.

What the README's main command runs (a ROS 2 install would use a launch file; this machine has
no ros2 launch).  Both nodes run as separate processes on a private DDS domain, localhost only;
sim_node runs in lockstep with the mission, as fast as it can, and records a rosbag2 directory.
sim_node takes its parameter file, and the scene of the mission's scenario over it (the
tether, the payload, the water, the air, the winch's limits, the top's start: params.
scene_parameters), so that the node simulates the scene the mission flies.  The default
mission is winch_sampling: the winch lowers a water sampler through the surface and reels it
back in; --mission drone_lowering flies the one before it.  Ctrl-C stops both nodes, lets
sim_node finish the recording and prints the summary of what was flown up to then.
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from collections import Counter

import numpy as np

from ..scenario import ScenarioError, load_scenario
from .mission_node import DEFAULT_MISSION, default_scenario
from .params import scene_parameters


def _exe(name):
    """The node executable next to this interpreter (a venv's bin/ or an ament lib/ dir)."""
    here = os.path.dirname(sys.executable)
    path = os.path.join(here, name)
    return path if os.path.exists(path) else shutil.which(name) or name


def node_env(domain_id):
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(domain_id)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.setdefault("RCUTILS_COLORIZED_OUTPUT", "0")
    return env


def summarize(bag):
    """Peak top force (N), final alpha, max sigma* and the simulated span of a recording; the
    peak line tension at the drum (N, /winch/state's effort; the top element's tension in a
    recording without it) and when; the range of the length out, the winch's clamps by kind,
    and the spans the bottom node (the sampler) was below the water level (wet_spans
    [(t0, t1)])."""
    from ..io.reader import mcap_file, tether_arrays, winch_track
    path = mcap_file(bag)
    arrays = tether_arrays(path)
    force = np.linalg.norm(arrays["top_force"], axis=1)
    b = arrays["boundary"]
    t = arrays["t"]
    nodes = arrays["nodes"]
    # each row holds its sample's nodes first, NaN after them (a winch changes the count)
    present = np.isfinite(nodes[..., 2])
    count = present.sum(axis=1)
    bottom_z = nodes[np.arange(len(t)), np.maximum(count - 1, 0), 2]
    winch = winch_track(path)
    if len(winch["t"]):
        tension_t, tension = winch["t"], winch["tension"]
    else:
        tension_t, tension = t, np.maximum(arrays["tension"][:, 0], 0.0)
    k = int(np.nanargmax(tension))
    return {"t_end": float(t[-1]), "samples": len(t),
            "peak_top_force": float(np.nanmax(force)), "final_alpha": float(b[-1, 2]),
            "max_sigma_star": float(np.nanmax(b[:, 3])),
            "max_abs_y": float(np.nanmax(np.abs(nodes[..., 1]))),
            "peak_tension": float(tension[k]), "peak_tension_t": float(tension_t[k]),
            "length_out": (float(np.nanmin(winch["length_out"])),
                           float(np.nanmax(winch["length_out"]))) if len(winch["t"]) else None,
            "clamps": dict(Counter(kind for _, kind, _ in winch["events"])),
            "wet_spans": wet_spans(t, bottom_z, _water_levels(path, t)),
            "finite": bool(all(np.isfinite(nodes[i, :count[i]]).all() for i in range(len(t)))
                           and (count > 0).all())}


def _water_levels(path, t):
    """The water level (m) at each time t of a node's recording: the last /water_level
    received at or before it, before the first one the node's parameter water.level (0
    without it)."""
    import json

    from ..io.reader import raw_messages, read_metadata
    start = json.loads(read_metadata(path).get("parameters", {}).get("water.level", "0.0"))
    received = raw_messages(path, {"/water_level"})
    times = np.array([ns * 1e-9 for ns, _, _ in received])
    levels = np.array([float(np.frombuffer(data, "<f8", 1, 4)[0]) for _, _, data in received])
    i = np.searchsorted(times, t, side="right") - 1
    return np.where(i >= 0, levels[np.maximum(i, 0)] if len(levels) else start, start)


def wet_spans(t, z, level):
    """[(t0, t1)] of the runs of samples with z < level (the first and last sample of each)."""
    wet = np.asarray(z) < np.asarray(level)
    spans, start = [], None
    for k, w in enumerate(wet):
        if w and start is None:
            start = k
        if start is not None and (not w or k == len(wet) - 1):
            end = k if w else k - 1
            spans.append((float(t[start]), float(t[end])))
            start = None
    return spans


def parameter_text(value):
    """A parameter value as `-p name:=value` writes it (YAML: true, 1.5, [0.0, 0.0, 8.0])."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(parameter_text(v) for v in value) + "]"
    if isinstance(value, float):
        text = repr(value)
        return text.replace("e", ".0e") if "e" in text and "." not in text else text  # 1.0e-06
    return str(value)


def stop_all(procs, timeout=30.0):
    """SIGINT to each process still running, then wait for them; one still running after
    `timeout` s, or at a second Ctrl-C, is killed."""
    procs = [p for p in procs if p is not None]
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    end = time.monotonic() + timeout
    for p in procs:
        while p.returncode is None:
            try:
                p.wait(timeout=max(end - time.monotonic(), 0.0))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
            except KeyboardInterrupt:          # asked again: wait no longer
                end = time.monotonic()


def summary_line(out, wall):
    """What was flown, from the recording: where it is, how far it got, the peak top force,
    the final alpha, the largest sigma* and, for a flight off the x-z plane, how far the line
    went along y; then the line: the peak tension at the drum and when, the length out, and
    when the sampler was wet."""
    try:
        s = summarize(out)
    except (IndexError, ValueError, KeyError, OSError):    # nothing (readable) in it
        return f"recording: {out}  |  no samples in it", None
    spans = s["wet_spans"]
    wet = (", ".join(f"{t0:.2f}-{t1:.2f} s ({t1 - t0:.1f} s)" for t0, t1 in spans)
           if spans else "never")
    length = s["length_out"]
    return (f"recording: {out}  |  t = {s['t_end']:.2f} s in {wall:.1f} s wall, peak top force "
            f"{s['peak_top_force']:.3f} N, final alpha {s['final_alpha']:+.4f} m/s, max sigma* "
            f"{s['max_sigma_star']:.3g}"
            + (f", line out to |y| = {s['max_abs_y']:.3f} m" if s["max_abs_y"] > 0 else "")
            + f"\nline: peak tension {s['peak_tension']:.3f} N at t = {s['peak_tension_t']:.2f} s"
            + (f", length out {length[0]:.3f}-{length[1]:.3f} m" if length else "")
            + (", winch clamps: " + ", ".join(f"{kind} {n}" for kind, n in s["clamps"].items())
               if s["clamps"] else "")
            + f"  |  sampler wet: {wet}"), s


def main(argv=None):
    parser = argparse.ArgumentParser(prog="vbvfe-fly", description=__doc__)
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--mission", default=None, metavar="NAME",
                       help="a shipped mission, config/scenarios/NAME.yaml: winch_sampling "
                            "(the default: the winch lowers a sampler through the surface "
                            "and reels it in) or drone_lowering (the drone itself lowers a "
                            "fixed line into the water and climbs back)")
    which.add_argument("--scenario", default=None, metavar="FILE",
                       help="the mission as any scenario file with top.trajectory (its "
                            "winch.speed, if any, drives the winch)")
    parser.add_argument("--params", default=None,
                        help="sim_node parameter file (default: config/sim_node.yaml)")
    parser.add_argument("--out", default=None, help="recording directory (default: "
                                                    "runs/flight-<time>)")
    parser.add_argument("--timeout", type=float, default=1800.0, help="give up after (wall s)")
    parser.add_argument("--domain-id", type=int, default=None,
                        help="ROS_DOMAIN_ID of the two nodes (default: a random one of 100-200)")
    parser.add_argument("--drift-y", type=float, default=0.0, metavar="M",
                        help="the drone drifts sideways (y) by M metres over the mission, at "
                             "rest at both ends (mission_node's drift_y; default 0: the "
                             "scenario's trajectory as it is)")
    args = parser.parse_args(argv)
    scenario = args.scenario or default_scenario(args.mission or DEFAULT_MISSION)
    params = args.params or os.path.join(os.path.dirname(os.path.dirname(default_scenario())),
                                         "sim_node.yaml")
    try:
        scene = scene_parameters(load_scenario(scenario))
    except (ScenarioError, OSError) as exc:
        print(f"vbvfe-fly: {scenario}: {exc}", file=sys.stderr)
        return 2
    out = args.out or os.path.join("runs", time.strftime("flight-%Y%m%d-%H%M%S"))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    env = node_env(random.randint(100, 200) if args.domain_id is None else args.domain_id)
    # the nodes run in sessions of their own: a Ctrl-C in the terminal reaches this process
    # alone, which stops them in order (one SIGINT each), so neither sees it twice
    sim = mission = None
    interrupted = timed_out = False
    wall0 = time.monotonic()
    try:
        overrides = [a for name, value in scene.items()
                     for a in ("-p", f"{name}:={parameter_text(value)}")]
        sim = subprocess.Popen([_exe("sim_node"), "--ros-args", "--params-file", params,
                                *overrides, "-p", f"record:={out}", "-p", "lockstep:=true",
                                "-p", "real_time_factor:=0.0"], env=env, start_new_session=True)
        mission = subprocess.Popen([_exe("mission_node"), "--ros-args", "-p",
                                    f"scenario:={scenario}", "-p",
                                    f"drift_y:={float(args.drift_y)!r}"],
                                   env=env, start_new_session=True)
        mission.wait(timeout=args.timeout)
    except subprocess.TimeoutExpired:
        print(f"vbvfe-fly: the mission took longer than {args.timeout:g} s", file=sys.stderr)
        timed_out = True
    except KeyboardInterrupt:
        interrupted = True
        print("vbvfe-fly: interrupted; stopping the nodes (the recording is finished, not lost)",
              file=sys.stderr)
    finally:
        stop_all([mission, sim])
    wall = time.monotonic() - wall0
    if sim is None or sim.returncode not in (0, -signal.SIGINT) or not os.path.isdir(out):
        print(f"vbvfe-fly: sim_node failed (exit {None if sim is None else sim.returncode})",
              file=sys.stderr)
        return 130 if interrupted else 1
    try:
        line, s = summary_line(out, wall)
    except KeyboardInterrupt:                  # asked again while reading the recording
        line, s, interrupted = f"recording: {out}", None, True
    print(("interrupted: " if interrupted else "") + line, flush=True)
    if interrupted:
        return 130
    if timed_out or mission.returncode != 0 or s is None or not s["finite"]:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
