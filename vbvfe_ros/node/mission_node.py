"""mission_node: flies a scenario's top trajectory through the topics a flight stack would use.

On every /clock (the simulator's time t) it publishes drone/pose for t + `lead`, stamped with
that time, the water level (`water.level` of the scenario, a number or a [[t, z], ...] table)
on water_level, and, when the scenario drives its winch (`winch.speed`, a number or a
[[t, v], ...] table linear between rows), the payout speed command for t on winch/speed_cmd,
before the pose; the scenario's uniform `water.current` and `air.wind` go out once, on
water/current and wind, before the first pose.  `drift_y` (m) moves the drone sideways (y)
by that much over the trajectory, on top of the scenario's (a smooth step: at rest at both
ends).  The names are relative, like sim_node's: in a namespace (`-r __ns:=/uav1`) it flies
the sim_node of that namespace.  Useful to drive sim_node without a flight stack, and for
tests.  It exits `linger` s after the trajectory's end.  With sim_node in lockstep the pair
runs as fast as the simulation can, deterministically.
"""
import os
import signal
import sys
import time

import numpy as np
from scipy.interpolate import CubicSpline

from ..scenario import ScenarioError, load_scenario

NAME = "mission_node"
#: the mission flown when none is named: the winch lowers a water sampler through the surface
DEFAULT_MISSION = "winch_sampling"


def default_scenario(name=DEFAULT_MISSION):
    """config/scenarios/<name>.yaml of the installed package (or of the source tree)."""
    try:
        from ament_index_python.packages import get_package_share_directory
        share = get_package_share_directory("vbvfe_ros")
        path = os.path.join(share, "config", "scenarios", f"{name}.yaml")
        if os.path.isfile(path):
            return path
    except Exception:                          # noqa: BLE001 - not in an ament prefix
        pass
    here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return os.path.join(here, "config", "scenarios", f"{name}.yaml")


def smooth_step(u):
    """0 at u <= 0, 1 at u >= 1, 3u² − 2u³ between: at rest at both ends."""
    u = min(max(float(u), 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


class Mission:
    """Top position (x, y, z) and water level as functions of time, from a scenario; the
    drone drifts by drift_y (m) along y over the trajectory (smooth_step of t / t_end)."""

    def __init__(self, scenario, drift_y=0.0):
        self.drift_y = float(drift_y)
        top = scenario.top
        if top.trajectory is not None:
            tab = np.asarray(top.trajectory, dtype=float)
            self._spline = CubicSpline(tab[:, 0], tab[:, 1:4], bc_type="clamped", axis=0)
            self.t_end = float(tab[-1, 0])
            self._last = tab[-1, 1:4]
        else:
            self._spline = None
            self.t_end = 0.0
            self._last = np.asarray(top.fixed, dtype=float)
        water = getattr(scenario, "water", None)
        level = None if water is None else water.level
        self._level = None if level is None else np.atleast_2d(np.asarray(level, dtype=float))
        current = None if water is None else water.current
        #: the uniform current (u, v, w) and wind of the scene (m/s), or None; a depth table
        #: has no message (Vector3Stamped is one vector): not sent
        self.current_table = isinstance(current, np.ndarray) and current.ndim == 2
        self.current = None if current is None or self.current_table else tuple(current)
        air = getattr(scenario, "air", None)
        self.wind = None if air is None or air.wind is None else tuple(air.wind)
        winch = getattr(scenario, "winch", None)
        #: the winch's speed command as a table (m, 2) of [t, v], or None: no winch driven
        self._winch = None if winch is None else np.atleast_2d(np.asarray(
            [[0.0, winch.speed]] if np.ndim(winch.speed) == 0 else winch.speed, dtype=float))

    def position(self, t):
        if self._spline is None or t >= self.t_end:
            p = np.array(self._last, dtype=float)
        else:
            p = np.array(self._spline(max(t, 0.0)), dtype=float)
        if self.drift_y and self.t_end > 0.0:
            p[1] += self.drift_y * smooth_step(t / self.t_end)
        return p

    def winch_speed(self, t):
        """The payout speed command (m/s, + pays out) for t, or None without one: the table
        linear between its rows, held beyond its ends."""
        if self._winch is None:
            return None
        return float(np.interp(t, self._winch[:, 0], self._winch[:, 1]))

    def water_level(self, t):
        if self._level is None:
            return None
        if self._level.shape[1] == 1:
            return float(self._level[0, 0])
        return float(np.interp(t, self._level[:, 0], self._level[:, 1]))


def main(args=None):
    try:
        return _fly(args)
    except KeyboardInterrupt:                  # a signal while it started
        return 0


def _fly(args):
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rcl_interfaces.msg import ParameterDescriptor
    from geometry_msgs.msg import PoseStamped, Vector3Stamped
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64

    from rclpy.signals import SignalHandlerOptions

    # SIGINT and SIGTERM end the loop below as a KeyboardInterrupt, with the ROS context still
    # up (rclpy's own handlers would shut it down first: the last log line could not go out)
    def interrupt(signum, frame):
        raise KeyboardInterrupt
    signal.signal(signal.SIGTERM, interrupt)
    signal.signal(signal.SIGINT, interrupt)
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node(NAME)
    scenario_path = node.declare_parameter(
        "scenario", default_scenario(),
        ParameterDescriptor(description="scenario file whose top.trajectory, water.level, "
                                        "water.current, air.wind and winch.speed are "
                                        "flown")).value
    lead = node.declare_parameter(
        "lead", 0.01, ParameterDescriptor(description="each pose is for /clock + lead (s)")).value
    linger = node.declare_parameter(
        "linger", 1.0, ParameterDescriptor(description="exit this long after the trajectory "
                                                       "ends (s); negative: never")).value
    frame_id = node.declare_parameter("frame_id", "world").value
    drift_y = node.declare_parameter(
        "drift_y", 0.0, ParameterDescriptor(description="the drone drifts sideways (y) by this "
                                                        "much over the trajectory (m), at rest "
                                                        "at both ends")).value
    try:
        mission = Mission(load_scenario(scenario_path), drift_y)
    except (ScenarioError, OSError) as exc:
        print(f"{NAME}: {scenario_path}: {exc}", file=sys.stderr)
        node.destroy_node()
        rclpy.try_shutdown()
        return 2
    pose_pub = node.create_publisher(PoseStamped, "drone/pose", 10)
    water_pub = node.create_publisher(Float64, "water_level", 10)
    winch_pub = (node.create_publisher(Float64, "winch/speed_cmd", 10)
                 if mission.winch_speed(0.0) is not None else None)
    # the environment's velocities, once (they are uniform and constant in a scenario)
    once = {topic: (node.create_publisher(Vector3Stamped, topic, 10), vector)
            for topic, vector in (("water/current", mission.current), ("wind", mission.wind))
            if vector is not None}
    if mission.current_table:
        node.get_logger().warning("water.current is a depth table: not sent (water/current "
                                  "takes one vector)")
    state = {"last": -1.0, "done": False, "sent": 0.0}

    def on_clock(msg):
        t = msg.clock.sec + 1e-9 * msg.clock.nanosec
        if pose_pub.get_subscription_count() == 0 or water_pub.get_subscription_count() == 0 \
                or (winch_pub is not None and winch_pub.get_subscription_count() == 0) \
                or any(pub.get_subscription_count() == 0 for pub, _ in once.values()):
            return                              # nobody listens yet: the pose would be lost
        now = time.monotonic()
        if t <= state["last"] and now - state["sent"] < 0.5:
            return                              # a heartbeat of a time just answered
        state["last"], state["sent"] = max(t, state["last"]), now
        for topic, (pub, vector) in list(once.items()):
            out = Vector3Stamped()
            out.header.frame_id = frame_id
            out.vector.x, out.vector.y, out.vector.z = (float(c) for c in vector)
            pub.publish(out)
            del once[topic]
        level = mission.water_level(t)
        if level is not None:
            water_pub.publish(Float64(data=level))
        if winch_pub is not None:
            winch_pub.publish(Float64(data=mission.winch_speed(t)))
        tp = t + float(lead)
        pose = PoseStamped()
        pose.header.frame_id = frame_id
        sec = int(tp // 1)
        pose.header.stamp.sec, pose.header.stamp.nanosec = sec, int(round((tp - sec) * 1e9))
        if pose.header.stamp.nanosec >= 1_000_000_000:
            pose.header.stamp.sec += 1
            pose.header.stamp.nanosec -= 1_000_000_000
        x, y, z = (float(v) for v in mission.position(tp))
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = x, y, z
        pose.pose.orientation.w = 1.0
        pose_pub.publish(pose)
        if 0 <= linger and t > mission.t_end + linger:
            state["done"] = True

    node.create_subscription(Clock, "/clock", on_clock, 10)
    node.get_logger().info(f"flying {scenario_path} (trajectory to t = {mission.t_end:g} s"
                           + (f", drifting {mission.drift_y:g} m along y" if mission.drift_y
                              else "")
                           + (", the winch's speed on winch/speed_cmd" if winch_pub is not None
                              else "") + ")")
    try:
        while rclpy.ok() and not state["done"]:
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    for sig in (signal.SIGINT, signal.SIGTERM):  # the clean-up is short: let it finish
        signal.signal(sig, signal.SIG_IGN)
    node.get_logger().info(f"mission finished at t = {state['last']:.3f} s" if state["last"] >= 0
                           else "mission stopped before the first /clock")
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
