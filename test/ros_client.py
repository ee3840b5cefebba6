"""A ROS 2 client for the node tests: starts sim_node in its own process and talks to it over
real DDS (localhost only, a domain of its own)."""
import fcntl
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections import defaultdict

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PARAMS_FILE = os.path.join(ROOT, "config", "sim_node.yaml")

#: the domain locks this process holds, oldest first (held until it exits)
_claimed = []


def new_domain():
    """A ROS_DOMAIN_ID of this test alone, among the pytest processes of this machine too: each
    domain of 1..101 (valid ids, localhost discovery) has a lock file in the temp directory,
    and the domain is this test's while this process holds an exclusive lock on it.  The
    search starts at ROS_DOMAIN_ID when it is set (a block of domains given to this run),
    else at one of this process's own."""
    given = os.environ.get("ROS_DOMAIN_ID", "")
    start = int(given) - 1 if given.isdigit() and 1 <= int(given) <= 101 else os.getpid() % 101
    for i in range(101):
        domain = 1 + (start + i) % 101
        if any(d == domain for d, _ in _claimed):
            continue
        fd = os.open(os.path.join(tempfile.gettempdir(), f"vbvfe_ros_domain_{domain}.lock"),
                     os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)                        # another process has it
            continue
        _claimed.append((domain, fd))
        return domain
    if not _claimed:
        raise RuntimeError("every ROS domain 1..101 is taken by other test processes")
    domain, fd = _claimed.pop(0)               # all ours: the one used longest ago again
    _claimed.append((domain, fd))
    return domain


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


def start_node(domain, params=None, params_file=PARAMS_FILE, exe=None, log=None, ros_args=()):
    """sim_node with the shipped parameter file and overrides {name: value}; ros_args: more
    ROS arguments, e.g. ("-r", "__ns:=/uav1")."""
    cmd = [exe or executable("sim_node"), "--ros-args"]
    if params_file:
        cmd += ["--params-file", params_file]
    for k, v in (params or {}).items():
        cmd += ["-p", f"{k}:={_value(v)}"]
    cmd += list(ros_args)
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
    """Subscribes every output of the node, publishes poses, water levels, currents, winds
    and winch speed commands."""

    OUTPUTS = {
        "/tether/nodes": ("geometry_msgs.msg", "PoseArray"),
        "/tether/tension": ("std_msgs.msg", "Float64MultiArray"),
        "/tether/top_force": ("geometry_msgs.msg", "WrenchStamped"),
        "/tether/boundary": ("std_msgs.msg", "Float64MultiArray"),
        "/tether/bodies": ("std_msgs.msg", "Float64MultiArray"),
        "/tether/top_pose": ("geometry_msgs.msg", "PoseStamped"),
        "/tether/markers": ("visualization_msgs.msg", "MarkerArray"),
        "/winch/state": ("sensor_msgs.msg", "JointState"),
        "/winch/events": ("std_msgs.msg", "String"),
        "/clock": ("rosgraph_msgs.msg", "Clock"),
        "/diagnostics": ("diagnostic_msgs.msg", "DiagnosticArray"),
    }

    def __init__(self, domain, topics=None):
        """topics: the outputs to subscribe (default: all of OUTPUTS)."""
        import importlib

        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from geometry_msgs.msg import PoseStamped, Vector3Stamped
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
        self.current_pub = self.node.create_publisher(Vector3Stamped, "/water/current", 100)
        self.wind_pub = self.node.create_publisher(Vector3Stamped, "/wind", 100)
        self.winch_pub = self.node.create_publisher(Float64, "/winch/speed_cmd", 100)
        self._pose_cls, self._float_cls, self._vector_cls = PoseStamped, Float64, Vector3Stamped
        self._service_clients = {}

    def listen(self, namespace, topic):
        """Subscribe an output (a key of OUTPUTS, its name at the root) of the node in
        `namespace` ("/uav1"); its messages go to received[namespace + topic]."""
        import importlib
        module, name = self.OUTPUTS[topic]
        full = namespace.rstrip("/") + topic
        cls = getattr(importlib.import_module(module), name)
        self.node.create_subscription(cls, full, self._keep(full), 50)
        return full

    def publisher(self, topic):
        """A publisher of an input ("/uav1/drone/pose", "/uav1/water_level",
        "/uav1/water/current", "/uav1/wind", "/uav1/winch/speed_cmd")."""
        cls = (self._pose_cls if topic.endswith("/drone/pose") else
               self._vector_cls if topic.endswith(("/water/current", "/wind")) else
               self._float_cls)
        return self.node.create_publisher(cls, topic, 100)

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

    def deliver(self, send, received, timeout=30.0, resend=3.0):
        """send() until received() holds (checked while spinning), again every `resend` s: the
        first message on a topic can be lost while the node's end is still matching the
        client's.  Returns the number of sends, or 0 when received() did not hold in time."""
        end = time.monotonic() + timeout
        sends = 0
        while time.monotonic() < end:
            send()
            sends += 1
            if self.spin_until(received, min(resend, max(end - time.monotonic(), 0.0))):
                return sends
        return 0

    def wait_for_node(self, timeout=60.0, first=None):
        """Until the node's /clock arrives and it listens to both inputs; with `first`, until
        it has received an input too.  first(t0) sends the test's first input (t0: the node's
        first /clock) and returns a predicate that holds once the node has it; it is sent
        again (deliver) until then.  In lockstep the predicate is the clock reaching the
        pose's stamp, and a copy of a stamped pose the node already has is rejected as out of
        order: the accepted counts do not change."""
        if not self.spin_until(lambda: self.received["/clock"]
                               and self.pose_pub.get_subscription_count() > 0
                               and self.water_pub.get_subscription_count() > 0, timeout):
            return False
        if first is None:
            return True
        t0 = self.first_time()
        received = []

        def send():
            received[:] = [first(t0)]
        return self.deliver(send, lambda: received[0](), timeout) > 0

    def first_time(self):
        """The node's first /clock time (s)."""
        c = self.received["/clock"][0]
        return c.clock.sec + 1e-9 * c.clock.nanosec

    def pose(self, x, z, stamp=None, y=0.0, w=1.0, frame_id="world", pub=None, q=None):
        """A pose on /drone/pose (or on `pub`, a publisher()); q: its orientation (x, y, z, w),
        else (0, 0, 0, w)."""
        msg = self._pose_cls()
        msg.header.frame_id = frame_id
        if stamp is not None:
            sec = int(stamp // 1)
            msg.header.stamp.sec, msg.header.stamp.nanosec = sec, int(round((stamp - sec) * 1e9))
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = float(x), float(y), float(z)
        o = msg.pose.orientation
        o.x, o.y, o.z, o.w = (float(c) for c in (q if q is not None else (0.0, 0.0, 0.0, w)))
        (pub or self.pose_pub).publish(msg)

    def water(self, level, pub=None):
        (pub or self.water_pub).publish(self._float_cls(data=float(level)))

    def winch(self, speed, pub=None):
        """A payout speed command (m/s, + pays out) on /winch/speed_cmd."""
        (pub or self.winch_pub).publish(self._float_cls(data=float(speed)))

    def _vector(self, pub, vector, frame_id):
        msg = self._vector_cls()
        msg.header.frame_id = frame_id
        msg.vector.x, msg.vector.y, msg.vector.z = (float(c) for c in vector)
        pub.publish(msg)

    def current(self, vector, frame_id="world", pub=None):
        """The water's velocity (u, v, w) (m/s, world frame) on /water/current."""
        self._vector(pub or self.current_pub, vector, frame_id)

    def wind(self, vector, frame_id="world", pub=None):
        """The air's velocity (u, v, w) (m/s, world frame) on /wind."""
        self._vector(pub or self.wind_pub, vector, frame_id)

    def diagnostics(self, name=None):
        """The latest /diagnostics status (of the node whose status is `name`, if given) as
        {key: value}, with _level and _message; None before the first."""
        status = next((m.status[0] for m in reversed(self.received["/diagnostics"])
                       if name is None or m.status[0].name == name), None)
        if status is None:
            return None
        out = {kv.key: kv.value for kv in status.values}
        out["_level"] = status.level[0] if isinstance(status.level, bytes) else status.level
        out["_message"] = status.message
        return out

    # --- the node's parameter services and its own services ------------------------------
    def call(self, srv_type, name, request, timeout=30.0):
        """Call service `name` (e.g. "/sim_node/set_parameters") once; its response, or None
        when the service did not answer in time."""
        client = self._service_clients.get(name)
        if client is None:
            client = self._service_clients[name] = self.node.create_client(srv_type, name)
        if not self.spin_until(client.service_is_ready, timeout):
            return None
        future = client.call_async(request)
        self.spin_until(future.done, timeout)
        return future.result() if future.done() else None

    def set_parameters(self, values, node="/sim_node"):
        """rcl_interfaces/srv/SetParameters with {name: value}: [SetParametersResult]."""
        from rcl_interfaces.srv import SetParameters
        from rclpy.parameter import Parameter
        request = SetParameters.Request(parameters=[
            Parameter(name, value=value).to_parameter_msg() for name, value in values.items()])
        response = self.call(SetParameters, f"{node}/set_parameters", request)
        assert response is not None, f"{node}/set_parameters did not answer"
        return list(response.results)

    def get_parameters(self, names, node="/sim_node"):
        """{name: value} from rcl_interfaces/srv/GetParameters."""
        from rcl_interfaces.srv import GetParameters
        from rclpy.parameter import parameter_value_to_python
        response = self.call(GetParameters, f"{node}/get_parameters",
                             GetParameters.Request(names=list(names)))
        assert response is not None, f"{node}/get_parameters did not answer"
        return {n: parameter_value_to_python(v) for n, v in zip(names, response.values)}

    def describe_parameters(self, names, node="/sim_node"):
        """{name: ParameterDescriptor} from rcl_interfaces/srv/DescribeParameters."""
        from rcl_interfaces.srv import DescribeParameters
        response = self.call(DescribeParameters, f"{node}/describe_parameters",
                             DescribeParameters.Request(names=list(names)))
        assert response is not None, f"{node}/describe_parameters did not answer"
        return {d.name: d for d in response.descriptors}

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        self.rclpy.try_shutdown(context=self.ctx)
