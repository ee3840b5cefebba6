"""sim_node: the live ROS 2 node.  `ros2 run vbvfe_ros sim_node --ros-args --params-file F`.

Subscribes drone/pose (geometry_msgs/PoseStamped), water_level (std_msgs/Float64),
water/current and wind (geometry_msgs/Vector3Stamped) and winch/speed_cmd (std_msgs/Float64,
the drum's payout speed, m/s); publishes tether/nodes, tether/tension, tether/top_force,
tether/boundary, tether/bodies, tether/top_pose, tether/markers, winch/state
(sensor_msgs/JointState), winch/events (std_msgs/String), /clock and /diagnostics.  The model
is planar or spatial (method.dimension; a planar start goes spatial at the first input off
the x-z plane): the outputs are in world coordinates either way.  The names are relative, so
that `-r __ns:=/uav1` (or a launch file's namespace) moves them; /clock and /diagnostics stay
absolute, as ROS expects them.  Records every stream (the inputs as the bytes received) to a
rosbag2 directory when `record` is set.  The parameters marked
live in params.py take `ros2 param set`; ~/reset (std_srvs/Trigger) and ~/pause
(std_srvs/SetBool) control the run.  See docs/node.md.
"""
import gc
import json
import math
import os
import signal
import sys
import threading
import time
import traceback

from .. import __version__
from ..embedding import to_world
from .compile_watch import CompileWatch
from .core import MEDIA, SimCore
from .messages import clock_cdr, diagnostic_array, marker_array, message_class, serialize
from ..scenario import ScenarioError
from .params import BY_NAME, PARAMETERS, ParameterError, check, configure

NAME = "sim_node"
#: the wall time one stepping callback may take before it hands the executor back (s)
BUDGET = 0.02
#: the simulation may trail wall time by this many sample periods before it skips ahead
MAX_LAG_SAMPLES = 20
#: rewrite the bag's metadata.yaml this often (wall s), so a crash leaves it nearly current
METADATA_EVERY = 2.0
#: queue depth of the input subscriptions: every input is recorded, so a node busy stepping
#: on a loaded machine must not drop the poses that wait (2 s of a 50 Hz flight stack)
INPUT_DEPTH = 100

#: the streams by the names they have at the root namespace (and in a recording, wherever the
#: node runs); on DDS they are resolved in the node's namespace (ros_name)
OUTPUT_TYPES = {
    "/tether/nodes": "geometry_msgs/msg/PoseArray",
    "/tether/tension": "std_msgs/msg/Float64MultiArray",
    "/tether/top_force": "geometry_msgs/msg/WrenchStamped",
    "/tether/boundary": "std_msgs/msg/Float64MultiArray",
    "/tether/bodies": "std_msgs/msg/Float64MultiArray",
    "/tether/top_pose": "geometry_msgs/msg/PoseStamped",
    "/tether/markers": "visualization_msgs/msg/MarkerArray",
    "/winch/state": "sensor_msgs/msg/JointState",
    "/winch/events": "std_msgs/msg/String",
    "/clock": "rosgraph_msgs/msg/Clock",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
}
INPUT_TYPES = {
    "/water_level": "std_msgs/msg/Float64",
    "/water/current": "geometry_msgs/msg/Vector3Stamped",
    "/wind": "geometry_msgs/msg/Vector3Stamped",
    "/winch/speed_cmd": "std_msgs/msg/Float64",
    "/drone/pose": "geometry_msgs/msg/PoseStamped",
}
#: topics that stay absolute in any namespace: sim time is /clock for every node that uses it,
#: and diagnostics aggregators listen on /diagnostics
ABSOLUTE = ("/clock", "/diagnostics")


def ros_name(topic):
    """The name the node gives a stream on DDS: relative to its namespace, except ABSOLUTE."""
    return topic if topic in ABSOLUTE else topic.lstrip("/")


def descriptor(p):
    """The ParameterDescriptor of a Param: its description, its range (of a number, or of each
    entry of a list), its choices in words, and read_only unless it is live.  Typing is
    dynamic, so that an integer is taken where a number is expected (`ros2 param set` sends
    50 as an integer); the node's own check refuses anything else, naming the parameter."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    extra = ""
    desc = ParameterDescriptor(description=p.description, dynamic_typing=True,
                               read_only=not p.live)
    if p.low is not None:
        extra = f"range [{p.low:g}, {p.high:g}]" + (" (each entry)" if p.kind.endswith("s")
                                                     else "")
        if p.kind == "ints":
            desc.integer_range = [IntegerRange(from_value=int(p.low), to_value=int(p.high),
                                               step=1)]
        else:
            desc.floating_point_range = [FloatingPointRange(from_value=float(p.low),
                                                            to_value=float(p.high), step=0.0)]
        if p.choices:                        # a number in the range, or a word (auto)
            extra += " or " + ", ".join(p.choices)
    elif p.choices:
        extra = "one of " + ", ".join(p.choices)
    desc.additional_constraints = extra + ("" if p.live else
                                           ("; " if extra else "") + "read-only while running")
    return desc


def declare_parameters(node):
    """Declare every parameter (with its descriptor); return {name: value}."""
    raw = {}
    for p in PARAMETERS:
        raw[p.name] = node.declare_parameter(p.name, p.default, descriptor(p)).value
    return raw


#: parameters that rclpy itself declares or reads
_ROS_OWN = ("use_sim_time", "start_type_description_service", "qos_overrides.")


def unknown_parameters(node):
    """Names given on the command line or in a parameter file that the node does not have."""
    overrides = getattr(node, "_parameter_overrides", {}) or {}
    names = {p.name for p in PARAMETERS}
    return sorted(n for n in overrides if n not in names and not n.startswith(_ROS_OWN))


def _guarded(method):
    """A callback that must not take the node down: an unexpected error is logged (once per
    kind, with its traceback) and counted in /diagnostics, and the node goes on."""
    def wrapper(self, *args):
        try:
            return method(self, *args)
        except Exception as exc:                  # noqa: BLE001 - the node must go on
            key = f"{method.__name__}: {type(exc).__name__}"
            self.errors[key] = self.errors.get(key, 0) + 1
            if self.errors[key] == 1:
                self.log.error(f"{key}: {exc}\n{traceback.format_exc()}")
    wrapper.__name__ = method.__name__
    return wrapper


class SimNode:
    """The rclpy wiring around SimCore."""

    def __init__(self, node, config):
        from rclpy.clock import Clock, ClockType
        self.node = node
        self.config = config
        self.rtf = config["real_time_factor"]
        self.lockstep = config["lockstep"]
        self.recorder = None
        self._record_lock = threading.Lock()
        self.errors = {}                             # unexpected errors in callbacks, by kind
        # "sim_node" at the root, "uav1/sim_node" in /uav1: two nodes on one /diagnostics
        self.qualified_name = node.get_fully_qualified_name().lstrip("/")
        if config["record"]:
            from ..io.rosbag2 import Rosbag2Recorder
            self.recorder = Rosbag2Recorder(config["record"])
            self.recorder.add_metadata("scenario", {"yaml": json.dumps(config.scenario.to_dict()),
                                                    "source": "sim_node parameters"})
            self.recorder.add_metadata("parameters", {k: json.dumps(v)
                                                      for k, v in config.values.items()})
            # the streams are recorded by their root names (OUTPUT_TYPES); where the node ran:
            self.recorder.add_metadata("node", {"version": __version__, "name": NAME,
                                                "fully_qualified_name": self.qualified_name,
                                                "namespace": node.get_namespace()})
        self.pubs = {topic: node.create_publisher(message_class(t), ros_name(topic), 10)
                     for topic, t in OUTPUT_TYPES.items()}
        self._set_markers_every()
        self.log = node.get_logger()
        self.core = None                             # SimCore emits its first sample at once
        # the first start compiles the kernels (numba's on-disk cache is cold): say so before
        # the wait, and how long it took after
        try:
            with CompileWatch(lambda: self.log.info(
                    "compiling the numba kernels (first start only, two to three minutes)...")) as watch:
                self.core = _in_a_thread(lambda: SimCore(config, self._emit, self._log))
        except BaseException:
            self.close()             # e.g. SIGINT while compiling: a recording begun is finished
            raise
        if watch.count:
            self.log.info(f"numba kernels compiled in {watch.seconds:.1f} s ({watch.count} "
                          "functions); later starts load them from the on-disk cache")
        from geometry_msgs.msg import PoseStamped, Vector3Stamped
        from std_msgs.msg import Float64
        self._pose_cls, self._float_cls, self._vector_cls = PoseStamped, Float64, Vector3Stamped
        # the environment and the winch first: when several wait, the executor takes them in
        # this order, and a mission (mission_node, vbvfe-replay) sends the level (current,
        # wind, winch command) before the pose it goes with
        node.create_subscription(Float64, ros_name("/water_level"), self._on_water, INPUT_DEPTH,
                                 raw=True)
        node.create_subscription(Vector3Stamped, ros_name("/water/current"), self._on_current,
                                 INPUT_DEPTH, raw=True)
        node.create_subscription(Vector3Stamped, ros_name("/wind"), self._on_wind, INPUT_DEPTH,
                                 raw=True)
        node.create_subscription(Float64, ros_name("/winch/speed_cmd"), self._on_winch,
                                 INPUT_DEPTH, raw=True)
        node.create_subscription(PoseStamped, ros_name("/drone/pose"), self._on_pose,
                                 INPUT_DEPTH, raw=True)
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._tick_timer = self._diag_timer = None
        self._start_timers()
        self._wall0 = None                           # real time starts with the first tick
        self._sim0 = self.core.sim.t
        self._fell_behind = 0                        # times it skipped ahead, in all
        self._behind_seen = 0                        # ... as of the last /diagnostics
        self._window = (time.monotonic(), self.core.sim.t)
        self._rtf_achieved = 0.0
        self._last_meta = time.monotonic()
        self._idle_since = time.monotonic()
        self._diag_due = 0.0                         # lockstep: simulated time of the next one
        self._last_diag = None                       # its bytes (repeated while waiting)
        self.paused = False
        self._lockstep_target = None                 # lockstep: the stamp to step to
        self._pending = {}                           # live parameters set, not yet applied
        node.add_on_set_parameters_callback(self._on_set_parameters)
        self._offer_services()
        self._first_status()
        self.log.info(f"{NAME} {__version__}: {config.scenario.method.formulation} "
                      f"{list(config.scenario.method.elements)}, publish {config['publish_rate']:g} Hz, "
                      f"real_time_factor {self.rtf:g}{', lockstep' if self.lockstep else ''}"
                      f"{', recording to ' + config['record'] if self.recorder else ''}")

    def _first_status(self):
        """Lockstep: the status at t = 0, at once (recorded; it is the same in every run), so
        that a replay that waits for /diagnostics can start; then one every 1/rate."""
        if self.lockstep:
            self._publish_diagnostics()
            self._diag_due = 1.0 / self.config["diagnostics_rate"]

    def _start_timers(self):
        """The stepping timer (not in lockstep) at the period that real_time_factor and
        publish_rate ask for, and the /diagnostics timer; replaced when those change."""
        for timer in (self._tick_timer, self._diag_timer):
            if timer is not None:
                self.node.destroy_timer(timer)
        self._tick_timer = None
        if not self.lockstep:
            period = (0.001 if self.rtf == 0 else
                      min(max(self.core.period / self.rtf, 0.001), 0.1))
            self._tick_timer = self.node.create_timer(period, self._tick, clock=self.steady)
        # in lockstep /diagnostics follow simulated time (_emit); this timer then only repeats
        # /clock and the last /diagnostics while the node waits for input
        rate = self.config["diagnostics_rate"]
        self._diag_timer = self.node.create_timer(1.0 / rate if not self.lockstep
                                                  else min(1.0 / rate, 0.5),
                                                  self._diagnose, clock=self.steady)

    def _offer_services(self):
        """~/reset and ~/pause (std_srvs); without std_srvs the node runs without them."""
        try:
            from std_srvs.srv import SetBool, Trigger
        except ImportError:
            self.log.warning("std_srvs is not installed: ~/reset and ~/pause are not offered "
                             "(pip install ros-jazzy-std-srvs)")
            return
        self.node.create_service(Trigger, "~/reset", self._on_reset)
        self.node.create_service(SetBool, "~/pause", self._on_pause)

    # --- plumbing -----------------------------------------------------------------------
    def _log(self, level, text):
        # (one call site per severity: rclpy refuses a call site that changes severity)
        if level == "warn":
            self.log.warning(text)
        elif level == "error":
            self.log.error(text)
        else:
            self.log.info(text)

    def _emit(self, topic, type_name, data, t):
        self.pubs[topic].publish(data)
        self._record(topic, type_name, data, t)
        if topic == "/clock":
            self._idle_since = time.monotonic()
            core = self.core
            if core is not None and self._markers_every and core.k % self._markers_every == 0:
                self._publish_markers(t)
            if core is not None and self.lockstep and t >= self._diag_due - 1e-9:
                # on the simulated clock: a lockstep recording depends on its inputs alone
                rate = self.config["diagnostics_rate"]
                self._diag_due = (math.floor(t * rate + 1e-9) + 1) / rate
                self._publish_diagnostics()

    def _set_markers_every(self):
        rate = self.config["markers_rate"]
        self._markers_every = (0 if rate <= 0 else
                               max(1, round(self.config["publish_rate"] / rate)))

    def _record(self, topic, type_name, data, t):
        with self._record_lock:     # (a start-up thread may still emit as close() runs)
            if self.recorder is not None and not self.recorder.closed:
                self.recorder.write(topic, type_name, data, int(round(t * 1e9)))

    def _publish_serialized(self, topic, msg, t):
        data = serialize(msg)               # (padding zeroed: the same message, the same bytes)
        self.pubs[topic].publish(data)
        self._record(topic, OUTPUT_TYPES[topic], data, t)
        return data

    def _publish_markers(self, t):
        core = self.core
        s = core.last
        points = to_world(s.positions[0, :s.n_nodes_of(0)])     # (a winch changes the count)
        na, nb = (int(n) for n in s.bodies[0])    # (N_A, 0) or (0, N_B): one body
        junction = points[na] if na and nb else None
        payload = points[-1] if self.config["bottom.type"] == "payload" else None
        level = core.sim.water_level if core.sim.water_level is not None else -1e9
        width = max(self.config["tether.diameter"], 0.01)
        self._publish_serialized("/tether/markers",
                                 marker_array(t, core.frame_id, points, level, junction, payload,
                                              width), t)

    # --- inputs -------------------------------------------------------------------------
    @_guarded
    def _on_pose(self, data):
        from rclpy.serialization import deserialize_message
        self._apply_pending()
        now = self.core.sim.t
        self._record("/drone/pose", "geometry_msgs/msg/PoseStamped", data, now)
        try:
            msg = deserialize_message(data, self._pose_cls)
        except Exception as exc:                  # noqa: BLE001 - undecodable bytes
            self.core.reject("pose", "non_finite")
            self.log.warning(f"pose: undecodable message ({exc})", once=True)
            return
        st = msg.header.stamp
        stamp = None if st.sec == 0 and st.nanosec == 0 else st.sec + 1e-9 * st.nanosec
        p, o = msg.pose.position, msg.pose.orientation
        reason = self.core.on_pose(stamp, (p.x, p.y, p.z), (o.x, o.y, o.z, o.w),
                                   msg.header.frame_id)
        if self.lockstep and reason is None:
            target = now + self.core.period if stamp is None else stamp
            self._lockstep_target = max(target, self._lockstep_target or target)
            if not self.paused:
                self.core.run_until(self._lockstep_target)

    @_guarded
    def _on_water(self, data):
        from rclpy.serialization import deserialize_message
        self._apply_pending()
        self._record("/water_level", "std_msgs/msg/Float64", data, self.core.sim.t)
        msg = deserialize_message(data, self._float_cls)
        self.core.on_water_level(float(msg.data))

    @_guarded
    def _on_winch(self, data):
        """A payout speed command (m/s, + pays out): recorded as received, then checked and
        handed to the drive (SimCore.on_winch_command)."""
        from rclpy.serialization import deserialize_message
        self._apply_pending()
        self._record("/winch/speed_cmd", INPUT_TYPES["/winch/speed_cmd"], data, self.core.sim.t)
        try:
            msg = deserialize_message(data, self._float_cls)
        except Exception as exc:                  # noqa: BLE001 - undecodable bytes
            self.core.reject("winch_command", "non_finite", f"undecodable message: {exc}")
            return
        self.core.on_winch_command(float(msg.data))

    def _on_vector(self, topic, kind, data, take):
        """A Vector3Stamped of the environment (world frame, m/s): recorded as received, then
        take(vector, frame_id) (SimCore.on_current or on_wind)."""
        from rclpy.serialization import deserialize_message
        self._apply_pending()
        self._record(topic, INPUT_TYPES[topic], data, self.core.sim.t)
        try:
            msg = deserialize_message(data, self._vector_cls)
        except Exception as exc:                  # noqa: BLE001 - undecodable bytes
            self.core.reject(kind, "non_finite", f"undecodable message: {exc}")
            return
        v = msg.vector
        take((v.x, v.y, v.z), msg.header.frame_id)

    @_guarded
    def _on_current(self, data):
        self._on_vector("/water/current", "water_current", data,
                        lambda v, frame: self.core.on_current(v, frame))

    @_guarded
    def _on_wind(self, data):
        self._on_vector("/wind", "wind", data, lambda v, frame: self.core.on_wind(v, frame))

    # --- stepping -----------------------------------------------------------------------
    @_guarded
    def _tick(self):
        self._apply_pending()
        core = self.core
        wall = time.monotonic()
        if self.paused:
            return
        deadline = wall + BUDGET
        if self.rtf == 0:
            core.run_until(float("inf"), deadline=deadline, clock=time.monotonic)
            return
        if self._wall0 is None:
            self._wall0 = wall
        target = self._sim0 + self.rtf * (wall - self._wall0)
        lag = target - core.sim.t
        if lag > MAX_LAG_SAMPLES * core.period:      # cannot keep up: say so, skip ahead
            self._fell_behind += 1
            if self._fell_behind == 1:
                self.log.warning("the simulation cannot keep up with real_time_factor "
                                 f"{self.rtf:g}; it runs slower (see /diagnostics)")
            self._wall0 = wall
            self._sim0 = core.sim.t
            target = core.sim.t + core.period
        core.run_until(target, deadline=deadline, clock=time.monotonic)

    def _publish_diagnostics(self):
        """/diagnostics of the state now.  In lockstep it carries only what the inputs decide
        (no achieved real-time factor, which is a wall-clock measurement)."""
        core = self.core
        values, sigma, silent = core.status_values()
        if not self.lockstep:
            values["real_time_factor"] = f"{self._rtf_achieved:.4g}"
            values["real_time_factor_target"] = f"{self.rtf:g}"
            values["fell_behind"] = str(self._fell_behind)
        values["paused"] = "true" if self.paused else "false"
        values["internal_errors"] = str(sum(self.errors.values()))
        behind_now, self._behind_seen = self._fell_behind > self._behind_seen, self._fell_behind
        level, notes = 0, []
        warn = self.config["sigma_warn"]
        if sigma > warn:
            level, notes = 1, notes + [f"sigma* {sigma:.3g} above {warn:g}"]
        if silent:
            level, notes = 1, notes + ["no drone pose: holding the last one"]
        if behind_now:
            level, notes = 1, notes + ["could not keep up with real_time_factor"]
        if self.paused:
            notes = notes + ["paused"]
        if core.stopped:
            level, notes = 2, [f"model stopped: {core.stopped}"]
        message = "; ".join(notes) or "ok"
        msg = diagnostic_array(core.sim.t, f"{self.qualified_name}: tether simulation",
                               level, message, values)
        self._last_diag = self._publish_serialized("/diagnostics", msg, core.sim.t)

    @_guarded
    def _diagnose(self):
        self._apply_pending()
        core = self.core
        wall = time.monotonic()
        w0, s0 = self._window
        if wall > w0:
            self._rtf_achieved = (core.sim.t - s0) / (wall - w0)
        self._window = (wall, core.sim.t)
        if not self.lockstep:
            self._publish_diagnostics()
        waiting = self.paused or wall - self._idle_since > 0.5
        if waiting and (self.lockstep or self.paused):
            # heartbeat, not recorded: who waits for /clock (or watches /diagnostics) sees it
            self.pubs["/clock"].publish(clock_cdr(core.sim.t))
            if self.lockstep and self._last_diag is not None:
                self.pubs["/diagnostics"].publish(self._last_diag)
        if self.recorder is not None and wall - self._last_meta > METADATA_EVERY:
            self.recorder.refresh()
            self._last_meta = wall

    # --- live parameters ----------------------------------------------------------------
    def _on_set_parameters(self, params):
        """rclpy's check of a set-parameters request (the descriptor has refused read-only
        parameters and floating-point values out of range already): every value through the
        node's own check, all or none; the accepted ones are applied at the next tick."""
        from rcl_interfaces.msg import SetParametersResult
        staged = {}
        for param in params:
            p = BY_NAME.get(param.name)
            if p is None:
                continue                             # rclpy's own (use_sim_time, ...)
            if not p.live:
                return SetParametersResult(successful=False,
                                           reason=f"parameter '{p.name}' is read-only while "
                                                  "the node runs")
            try:
                staged[p.name] = check(p.name, param.value)
            except ParameterError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        self._pending.update(staged)
        return SetParametersResult(successful=True)

    def _apply_pending(self):
        """The live parameters set since the last tick, taken between two samples and
        logged once."""
        if not self._pending:
            return
        pending, self._pending = self._pending, {}
        values, core = self.config.values, self.core
        changed = {k: v for k, v in pending.items() if v != values[k]}
        if not changed:
            return
        old = {k: values[k] for k in changed}
        values.update(changed)
        if "publish_rate" in changed:
            core.set_publish_rate(values["publish_rate"])
        if "real_time_factor" in changed:
            self.rtf = values["real_time_factor"]
        if {"publish_rate", "markers_rate"} & set(changed):
            self._set_markers_every()
        if {"publish_rate", "real_time_factor", "diagnostics_rate"} & set(changed):
            self._wall0 = None                       # real time from here on
            self._sim0 = core.sim.t
            self._start_timers()
        if {"input.max_speed", "input.max_future", "input.timeout", "input.smoothing_time",
                "water.max_rate"} & set(changed):
            core.set_input_limits(values["input.max_speed"], values["input.max_future"],
                                  values["input.timeout"], values["input.smoothing_time"],
                                  values["water.max_rate"])
        if set(MEDIA) & set(changed):
            core.set_media(values)
        if "winch.command_timeout" in changed:
            core.set_winch_timeout(values["winch.command_timeout"])
        words = ", ".join(f"{k} {old[k]!r} -> {v!r}" for k, v in changed.items())
        self.log.info(f"parameters set at t = {core.sim.t:.6g} s: {words}")
        if self.recorder is not None and not self.recorder.closed:
            self.recorder.add_metadata("parameters_set", {"t": repr(core.sim.t),
                                                          **{k: json.dumps(v)
                                                             for k, v in changed.items()}})

    # --- services -----------------------------------------------------------------------
    @_guarded
    def _on_reset(self, request, response):
        """Back to the start state: the tether in its static equilibrium at top.fixed, time 0,
        the tracker, the top filter, the input gates and every counter of the run, with the
        parameters in effect now (the live ones as last set).  Refused while recording: the
        recording's time would run back."""
        self._apply_pending()
        if self.recorder is not None:
            response.success = False
            response.message = ("refused: recording to " + self.recorder.path + "; a reset "
                                "would set its time back (record without reset, or restart)")
            return response
        old, self.core = self.core, None     # the new core's first sample: no markers, no status
        try:
            self.core = SimCore(configure(self.config.values), self._emit, self._log)
        except (ParameterError, ScenarioError) as exc:   # the live values as a new start
            self.core = old
            response.success = False
            response.message = f"refused: {exc}"
            return response
        self.config = self.core.config
        self._wall0, self._sim0 = None, 0.0
        self._fell_behind = self._behind_seen = 0
        self._window = (time.monotonic(), 0.0)
        self._diag_due = 0.0
        self._lockstep_target = None
        self._first_status()
        response.success = True
        response.message = "reset to t = 0"
        self.log.info("reset: back to the start state, t = 0")
        return response

    @_guarded
    def _on_pause(self, request, response):
        """data true: stepping stops (simulated time stands, /clock repeats it, /diagnostics
        go on and say paused); false: it resumes from there (not catching up)."""
        self._apply_pending()
        was, self.paused = self.paused, bool(request.data)
        if was and not self.paused:
            self._wall0, self._sim0 = None, self.core.sim.t
            if self.lockstep and self._lockstep_target is not None:
                self.core.run_until(self._lockstep_target)
        response.success = True
        response.message = (f"{'paused' if self.paused else 'running'} at "
                            f"t = {self.core.sim.t:.6g} s")
        if was != self.paused:
            self.log.info(response.message)
            if self.lockstep:
                self._publish_diagnostics()      # (the timer only repeats the last one)
        return response

    def close(self):
        if self.recorder is not None:
            with self._record_lock:
                self.recorder.close()  # (the ROS context may be gone: a signal shut it down)
            print(f"{NAME}: recording finished: {self.recorder.path} "
                  f"({self.recorder.message_count} messages)", file=sys.stderr)


def _in_a_thread(build):
    """build() in a thread of its own while this, the main thread, waits for it: a signal then
    interrupts the wait, never numba or LLVM as they compile.  (A KeyboardInterrupt raised in
    there can land in a ctypes callback, which swallows it and leaves the compiler broken:
    the node then failed to start with "no compiled object yet", rc 1 or 2, in 2 of 10
    SIGINTs during a cold start, instead of stopping.)  build's exception is raised here; after
    a KeyboardInterrupt the thread is left to the process's exit (_exit_now_if_starting)."""
    out = {}

    def run():
        try:
            out["value"] = build()
        except BaseException as exc:      # noqa: BLE001 - raised in the waiting thread
            out["error"] = exc
    worker = threading.Thread(target=run, name=_STARTUP, daemon=True)
    worker.start()
    while worker.is_alive():
        worker.join(0.05)                 # (a signal's KeyboardInterrupt comes out of here)
    if "error" in out:
        raise out["error"]
    return out["value"]


#: the name of _in_a_thread's threads
_STARTUP = "sim_node start-up"


def _exit_now_if_starting(code):
    """Stopped while a start-up thread still compiles: exit at once, without waiting for it
    or letting the interpreter's shutdown meet it inside LLVM (the recording is finished)."""
    if any(t.name == _STARTUP for t in threading.enumerate()):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)


def main(args=None):
    # SIGINT and SIGTERM only ask the spin loop to stop: rclpy's own handlers would raise
    # KeyboardInterrupt inside whatever callback runs, e.g. while the recorder writes a chunk.
    # While the node starts (the first start compiles for two to three minutes) they stop it
    # at once.
    stop = []
    starting = [True]

    def on_signal(signum, frame):
        stop.append(signum)
        if starting[0]:
            starting[0] = False        # once: a second signal must not cut the clean-up short
            raise KeyboardInterrupt
    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        return _run(args, stop, starting)
    except KeyboardInterrupt:          # a signal before rclpy was up
        print(f"{NAME}: stopped while starting", file=sys.stderr)
        return 0
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _run(args, stop, starting):
    """Start the node and spin it until `stop` is not empty; 0, or 2 when it cannot start.
    starting[0] is set False once the node spins."""
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    from rclpy.exceptions import ParameterException
    from rclpy.signals import SignalHandlerOptions

    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:               # noqa: BLE001 - e.g. a parameter file that is not YAML
        print(f"{NAME}: cannot start: {exc}", file=sys.stderr)
        return 2
    node = None
    try:
        node = rclpy.create_node(NAME)
        unknown = unknown_parameters(node)
        if unknown:
            raise ParameterError(unknown[0], "no such parameter (a typo?); the parameters are "
                                             "listed in docs/node.md")
        config = configure(declare_parameters(node))
        sim_node = SimNode(node, config)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        starting[0] = False
    except (ParameterError, ParameterException, FileExistsError, ScenarioError) as exc:
        # ScenarioError: found building the model (a payload that floats, say)
        print(f"{NAME}: {exc}", file=sys.stderr)
        if node is not None:
            node.get_logger().fatal(f"refusing to start: {exc}")
            node.destroy_node()
        rclpy.try_shutdown()
        return 2
    except KeyboardInterrupt:
        print(f"{NAME}: stopped while starting", file=sys.stderr)
        _exit_now_if_starting(0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        return 0
    gc.freeze()        # what start-up built stays: the collector's full passes skip it (jitter)
    try:
        while not stop:                    # a signal ends the loop after the callback it hit
            executor.spin_once(timeout_sec=0.1)
    except ExternalShutdownException:
        pass
    finally:
        sim_node.close()
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
