"""vbvfe-fly: sim_node plus mission_node on a scenario, recorded, with a one-line summary.

What the README's main command runs (a ROS 2 install would use a launch file; this machine has
no ros2 launch).  Both nodes run as separate processes on a private DDS domain, localhost only;
sim_node runs in lockstep with the mission, as fast as it can, and records a rosbag2 directory.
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
            "finite": bool(np.isfinite(arrays["nodes"]).all())}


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
    args = parser.parse_args(argv)
    scenario = args.scenario or default_scenario()
    params = args.params or os.path.join(os.path.dirname(os.path.dirname(default_scenario())),
                                         "sim_node.yaml")
    out = args.out or os.path.join("runs", time.strftime("flight-%Y%m%d-%H%M%S"))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    env = node_env(random.randint(100, 200))
    sim = subprocess.Popen([_exe("sim_node"), "--ros-args", "--params-file", params,
                            "-p", f"record:={out}", "-p", "lockstep:=true",
                            "-p", "real_time_factor:=0.0"], env=env)
    wall0 = time.monotonic()
    try:
        mission = subprocess.run([_exe("mission_node"), "--ros-args", "-p",
                                  f"scenario:={scenario}"], env=env, timeout=args.timeout)
    except subprocess.TimeoutExpired:
        print(f"vbvfe-fly: the mission took longer than {args.timeout:g} s", file=sys.stderr)
        mission = None
    finally:
        if sim.poll() is None:
            sim.send_signal(signal.SIGINT)
        try:
            sim.wait(timeout=30)
        except subprocess.TimeoutExpired:
            sim.kill()
    wall = time.monotonic() - wall0
    if sim.returncode not in (0, -signal.SIGINT) or not os.path.isdir(out):
        print(f"vbvfe-fly: sim_node failed (exit {sim.returncode})", file=sys.stderr)
        return 1
    s = summarize(out)
    print(f"recording: {out}  |  t = {s['t_end']:.2f} s in {wall:.1f} s wall, peak top force "
          f"{s['peak_top_force']:.3f} N, final alpha {s['final_alpha']:+.4f} m/s, max sigma* "
          f"{s['max_sigma_star']:.3g}")
    if mission is None or mission.returncode != 0 or not s["finite"]:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
