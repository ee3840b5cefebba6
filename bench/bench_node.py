"""The live node under load, over real DDS (localhost, a private domain): writes
bench/results_node.md.

1. achieved real-time factor at `real_time_factor: 0`, against the headless Simulation of the
   same scene stepped in this process (a ratio measured side by side: what the ROS shell costs);
2. CPU use of the node process at `real_time_factor: 1` (N = 40), and the jitter of its
   100 Hz output as received by another process (|interval − 10 ms|, p50 / p99);
3. latency from a pose message to the first /tether/top_force that reflects it (a 5 cm
   sideways step of the drone: the first sample with a sideways pull).

Usage: python bench/bench_node.py [--seconds 20]
"""
import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "test"))

from common import write_report  # noqa: E402
from ros_client import Client, new_domain, start_node, stop  # noqa: E402
from vbvfe_ros.node.core import SimCore  # noqa: E402
from vbvfe_ros.node.params import configure  # noqa: E402

SCENE = {"top.fixed": [0.0, 0.0, 4.0]}


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def headless_rtf(seconds):
    """Simulated s per wall s of SimCore stepping the same scene with no ROS at all."""
    core = SimCore(configure(SCENE), lambda *a: None)
    core.run_until(0.5)                                # warm (compiled kernels are cached)
    w0, t0 = time.perf_counter(), core.sim.t
    while time.perf_counter() - w0 < seconds:
        core.step_sample()
    return (core.sim.t - t0) / (time.perf_counter() - w0)


def run_fast(seconds):
    domain = new_domain()
    client = Client(domain, topics=("/clock",))
    proc = start_node(domain, {**SCENE, "real_time_factor": 0.0, "diagnostics_rate": 1.0})
    try:
        assert client.wait_for_node(120)
        client.spin(2.0)
        w0, t0 = time.monotonic(), client.sim_time()
        client.spin(seconds)
        return (client.sim_time() - t0) / (time.monotonic() - w0)
    finally:
        stop(proc)
        client.close()


def run_real_time(seconds):
    domain = new_domain()
    # a light client: what it receives is what it measures (a client that decodes all
    # eight topics at 100 Hz is itself the bottleneck of a jitter measurement)
    client = Client(domain, topics=("/clock", "/tether/top_force", "/tether/top_pose"))
    proc = start_node(domain, {**SCENE, "real_time_factor": 1.0, "publish_rate": 100.0},
                      log=os.environ.get("BENCH_NODE_LOG"))
    try:
        assert client.wait_for_node(120)
        client.spin(2.0)
        arrivals = []
        client.node.create_subscription(
            type(client.received["/clock"][-1]), "/clock",
            lambda m: arrivals.append(time.monotonic()), 100)
        c0, w0 = cpu_seconds(proc.pid), time.monotonic()
        client.spin(seconds)
        cpu = (cpu_seconds(proc.pid) - c0) / (time.monotonic() - w0)
        gaps = np.diff(np.array(arrivals))
        jitter = np.abs(gaps - 0.01)
        rate = len(gaps) / (arrivals[-1] - arrivals[0])
        # latency: the drone steps 5 cm sideways once the top has come to rest; the first
        # /tether/top_pose that moves is the sample that took the pose in, and the
        # /tether/top_force of that sample (published just before it) reflects it
        forces, tops = [], []
        pose_cls = type(client.received["/tether/top_pose"][-1])
        force_cls = type(client.received["/tether/top_force"][-1])
        stamp = lambda m: m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec  # noqa: E731
        client.node.create_subscription(
            force_cls, "/tether/top_force",
            lambda m: forces.append((time.monotonic(), stamp(m))), 100)
        client.node.create_subscription(
            pose_cls, "/tether/top_pose",
            lambda m: tops.append((time.monotonic(), stamp(m), m.pose.position.x)), 100)
        lat = []
        x = 0.0
        for k in range(10):
            client.pose(x, 4.0)
            client.spin(2.5)                           # the filter settles (τ = 0.1 s)
            rest = tops[-1][2]
            n0 = len(tops)
            x = 0.05 if x <= 0.0 else -0.05
            sent = time.monotonic()
            client.pose(x, 4.0)
            moved = None
            while time.monotonic() - sent < 2.0 and moved is None:
                client.executor.spin_once(timeout_sec=0.0005)
                moved = next((tp for tp in tops[n0:] if abs(tp[2] - rest) > 1e-9), None)
            if moved is not None:
                got = next((f[0] for f in forces if abs(f[1] - moved[1]) < 1e-9), moved[0])
                lat.append(got - sent)
        return cpu, jitter, np.array(lat), rate
    finally:
        stop(proc)
        client.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=20.0)
    args = parser.parse_args()
    fast = run_fast(args.seconds)
    bare = headless_rtf(args.seconds)
    cpu, jitter, lat, rate = run_real_time(args.seconds)
    lines = [
        "# sim_node under load", "",
        "Scene: the shipped parameters with the drone hovering 4 m above still water "
        "(VB-VFE [20, 20], N = 40, RK4, `dt: auto`, water-line tracking, 100 Hz output, "
        "markers 10 Hz). One client process on a private DDS domain, localhost only, that "
        "subscribes only what it measures (/clock; top force and top pose for the latency). "
        f"Measured over {args.seconds:g} s of wall time each, on a shared 2-core machine, "
        f"{time.strftime('%Y-%m-%d')}.", "",
        "| quantity | value |", "|---|---|",
        f"| real-time factor at `real_time_factor: 0` | {fast:.1f} |",
        f"| same scene, SimCore stepped with no ROS, same run | {bare:.1f} |",
        f"| node / no ROS | {fast / bare:.2f} |",
        f"| CPU of the node at `real_time_factor: 1` | {100 * cpu:.0f} % of one core (target < 50 %) |",
        f"| output rate received at `real_time_factor: 1` | {rate:.1f} Hz (asked 100) |",
        f"| jitter of the 100 Hz output, p50 / p99 | {1e3 * np.percentile(jitter, 50):.2f} / "
        f"{1e3 * np.percentile(jitter, 99):.2f} ms (target p99 < 5 ms) |",
        f"| pose -> first top force reflecting it, median / max of {len(lat)} | "
        f"{1e3 * np.median(lat):.1f} / {1e3 * lat.max():.1f} ms |", "",
        "Reproduce: `python bench/bench_node.py`.", ""]
    write_report(os.path.join(HERE, "results_node.md"), lines)


if __name__ == "__main__":
    main()
