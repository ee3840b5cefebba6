"""A ROS 2 client for the node tests: starts sim_node in its own process and talks to it over
real DDS (localhost only, a domain of its own)."""
import itertools
import os
import signal
import subprocess
import sys
import time
from collections import defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PARAMS_FILE = os.path.join(ROOT, "config", "sim_node.yaml")

_domains = itertools.count(0)


def new_domain():
    """A ROS_DOMAIN_ID of this test alone (0..101 are valid; spread by process id)."""
    return 1 + (os.getpid() * 7 + next(_domains)) % 100


def node_env(domain):
    """The environment vbvfe-fly gives its nodes (localhost only, the domain), unbuffered."""
    from vbvfe_ros.node.fly import node_env as fly_env
    env = fly_env(domain)
    env["PYTHONUNBUFFERED"] = "1"
    return env


def executable(name):
    return os.path.join(os.path.dirname(sys.executable), name)


def _value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(_value(x) for x in v) + "]"
    return str(v)


def start_node(domain, params=None, params_file=PARAMS_FILE, exe=None, log=None):
    """sim_node with the shipped parameter file and overrides {name: value}."""
    cmd = [exe or executable("sim_node"), "--ros-args"]
    if params_file:
        cmd += ["--params-file", params_file]
    for k, v in (params or {}).items():
        cmd += ["-p", f"{k}:={_value(v)}"]
    out = open(log, "w") if log else subprocess.DEVNULL
    return subprocess.Popen(cmd, env=node_env(domain), stdout=out, stderr=subprocess.STDOUT)


def stop(proc, sig=signal.SIGINT, timeout=30):
    if proc.poll() is None:
        proc.send_signal(sig)
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        return proc.wait()


class Client:
    """Subscribes every output of the node, publishes poses and water levels."""

    OUTPUTS = {
        "/tether/nodes": ("geometry_msgs.msg", "PoseArray"),
        "/tether/tension": ("std_msgs.msg", "Float64MultiArray"),
        "/tether/top_force": ("geometry_msgs.msg", "WrenchStamped"),
        "/tether/boundary": ("std_msgs.msg", "Float64MultiArray"),
        "/tether/bodies": ("std_msgs.msg", "Float64MultiArray"),
        "/tether/top_pose": ("geometry_msgs.msg", "PoseStamped"),
        "/tether/markers": ("visualization_msgs.msg", "MarkerArray"),
        "/clock": ("rosgraph_msgs.msg", "Clock"),
        "/diagnostics": ("diagnostic_msgs.msg", "DiagnosticArray"),
    }

    def __init__(self, domain, topics=None):
        """topics: the outputs to subscribe (default: all of OUTPUTS)."""
        import importlib

        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from geometry_msgs.msg import PoseStamped
        from std_msgs.msg import Float64

        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        self.rclpy = rclpy
        self.ctx = Context()
        rclpy.init(context=self.ctx, domain_id=domain, signal_handler_options=None)
        self.node = rclpy.create_node(f"test_client_{os.getpid()}", context=self.ctx)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)
        self.received = defaultdict(list)
        for topic, (module, name) in self.OUTPUTS.items():
            if topics is not None and topic not in topics:
                continue
            cls = getattr(importlib.import_module(module), name)
            self.node.create_subscription(cls, topic, self._keep(topic), 50)
        self.pose_pub = self.node.create_publisher(PoseStamped, "/drone/pose", 100)
        self.water_pub = self.node.create_publisher(Float64, "/water_level", 100)
        self._pose_cls, self._float_cls = PoseStamped, Float64

    def _keep(self, topic):
        def cb(msg):
            self.received[topic].append(msg)
        return cb

    def spin(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.01)

    def spin_until(self, predicate, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.01)
        return predicate()

    def sim_time(self):
        c = self.received["/clock"]
        return None if not c else c[-1].clock.sec + 1e-9 * c[-1].clock.nanosec

    def wait_for_node(self, timeout=60.0):
        """Until the node's /clock arrives and it listens to both inputs."""
        return self.spin_until(lambda: self.received["/clock"]
                               and self.pose_pub.get_subscription_count() > 0
                               and self.water_pub.get_subscription_count() > 0, timeout)

    def pose(self, x, z, stamp=None, y=0.0, w=1.0):
        msg = self._pose_cls()
        msg.header.frame_id = "world"
        if stamp is not None:
            sec = int(stamp // 1)
            msg.header.stamp.sec, msg.header.stamp.nanosec = sec, int(round((stamp - sec) * 1e9))
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = float(x), float(y), float(z)
        msg.pose.orientation.w = float(w)
        self.pose_pub.publish(msg)

    def water(self, level):
        self.water_pub.publish(self._float_cls(data=float(level)))

    def diagnostics(self):
        d = self.received["/diagnostics"]
        if not d:
            return None
        status = d[-1].status[0]
        out = {kv.key: kv.value for kv in status.values}
        out["_level"] = status.level[0] if isinstance(status.level, bytes) else status.level
        out["_message"] = status.message
        return out

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        self.rclpy.try_shutdown(context=self.ctx)
