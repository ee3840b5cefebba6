"""vbvfe-fly: sim_node plus mission_node on a scenario, recorded, with a one-line summary.

What the README's main command runs (a ROS 2 install would use a launch file; this machine has
no ros2 launch).  Both nodes run as separate processes on a private DDS domain, localhost only;
sim_node runs in lockstep with the mission, as fast as it can, and records a rosbag2 directory.
Ctrl-C stops both nodes, lets sim_node finish the recording and prints the summary of what was
flown up to then.
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import numpy as np

from .mission_node import default_scenario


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
    """Peak top force (N), final alpha, max sigma* and the simulated span of a recording."""
    from ..io.reader import mcap_file, tether_arrays
    arrays = tether_arrays(mcap_file(bag))
    force = np.linalg.norm(arrays["top_force"], axis=1)
    b = arrays["boundary"]
    return {"t_end": float(arrays["t"][-1]), "samples": len(arrays["t"]),
            "peak_top_force": float(np.nanmax(force)), "final_alpha": float(b[-1, 2]),
            "max_sigma_star": float(np.nanmax(b[:, 3])),
            "max_abs_y": float(np.nanmax(np.abs(arrays["nodes"][..., 1]))),
            "finite": bool(np.isfinite(arrays["nodes"]).all())}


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
    went along y."""
    try:
        s = summarize(out)
    except (IndexError, ValueError, KeyError, OSError):    # nothing (readable) in it
        return f"recording: {out}  |  no samples in it", None
    return (f"recording: {out}  |  t = {s['t_end']:.2f} s in {wall:.1f} s wall, peak top force "
            f"{s['peak_top_force']:.3f} N, final alpha {s['final_alpha']:+.4f} m/s, max sigma* "
            f"{s['max_sigma_star']:.3g}"
            + (f", line out to |y| = {s['max_abs_y']:.3f} m" if s["max_abs_y"] > 0 else "")), s


def main(argv=None):
    parser = argparse.ArgumentParser(prog="vbvfe-fly", description=__doc__)
    parser.add_argument("--scenario", default=None,
                        help="the mission: a scenario file with top.trajectory (default: "
                             "drone_lowering.yaml)")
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
    scenario = args.scenario or default_scenario()
    params = args.params or os.path.join(os.path.dirname(os.path.dirname(default_scenario())),
                                         "sim_node.yaml")
    out = args.out or os.path.join("runs", time.strftime("flight-%Y%m%d-%H%M%S"))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    env = node_env(random.randint(100, 200) if args.domain_id is None else args.domain_id)
    # the nodes run in sessions of their own: a Ctrl-C in the terminal reaches this process
    # alone, which stops them in order (one SIGINT each), so neither sees it twice
    sim = mission = None
    interrupted = timed_out = False
    wall0 = time.monotonic()
    try:
        sim = subprocess.Popen([_exe("sim_node"), "--ros-args", "--params-file", params,
                                "-p", f"record:={out}", "-p", "lockstep:=true",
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
