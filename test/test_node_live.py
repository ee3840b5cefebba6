"""sim_node while it runs, over real DDS: live parameters through the node's own
~/set_parameters service, ~/reset and ~/pause, the attachment offset, and lockstep recordings
that depend on their inputs alone.  Each test has its own ROS_DOMAIN_ID; discovery is
localhost only."""
import math
import time

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")

from analytical import hover_top_force  # noqa: E402
from ros_client import Client, new_domain, start_node, stop  # noqa: E402
from vbvfe_ros.node.params import configure  # noqa: E402

#: the drone 4 m above still water: two bodies, the payload under water
HOVER = {"top.fixed": [0.0, 0.0, 4.0]}


@pytest.fixture
def live_node(tmp_path):
    """(client, start): start(params) runs sim_node and waits for it; stopped after."""
    domain = new_domain()
    client = Client(domain)
    procs = []

    def start(params, **kw):
        proc = start_node(domain, {**HOVER, **params}, log=str(tmp_path / "node.log"), **kw)
        procs.append(proc)
        assert client.wait_for_node(90.0), (tmp_path / "node.log").read_text()
        return proc

    yield client, start
    for p in procs:
        stop(p)
    client.close()


def _t(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


def _clock_times(client, since=0):
    return np.array([_t(m.clock) for m in client.received["/clock"][since:]])


def _assert_rate(t, rate, seconds):
    """The /clock times t (increasing) of a window `seconds` long lie on the grid of `rate`
    samples per simulated second, no two closer than its period; at least 40 % of the window's
    samples arrived.
    The publishers keep the last 10 messages (reliable), so a test client that falls behind on
    a loaded machine loses some (46 and 88 of 100 seen): the rate is in the spacing, not in
    the count."""
    period = 1.0 / rate
    steps = np.diff(t) / period
    assert len(t) >= 0.4 * rate * seconds, len(t)
    assert np.allclose(steps, np.round(steps), atol=1e-6), steps
    assert np.round(steps).min() == 1, steps


def _mean_pull(client, t0, t1):
    """Mean upward pull of the tether on the drone over simulated [t0, t1] (N)."""
    msgs = client.received["/tether/top_force"]
    t = np.array([_t(m.header.stamp) for m in msgs])
    f = np.array([-m.wrench.force.z for m in msgs])
    inside = (t >= t0) & (t <= t1)
    assert inside.sum() > 10, (t0, t1, t[:1], t[-1:])
    return f[inside].mean()


# --- without DDS: what the node hands the model, and the bytes it writes -------------------
def _hover_core(**over):
    from vbvfe_ros.node.core import SimCore
    config = configure({**HOVER, "publish_rate": 50.0, **over})
    return SimCore(config, lambda *args: None), config


@pytest.mark.parametrize("integrator", ["rk4", "generalized-alpha"])
def test_a_live_water_density_in_the_core_gives_the_closed_form_hover_pull(integrator):
    """SimCore.set_media mid-run (what the node does at a tick): 1025 -> 1500 kg/m^3 while
    hovering; the pull settles to the closed form of the new density (generalized-alpha
    restarts its acceleration from the new mass)."""
    core, config = _hover_core(**{"method.integrator": integrator})
    core.run_until(1.0)
    values = {**config.values, "water.density": 1500.0}
    core.set_media(values)
    pulls = []
    while core.sim.t < 16.0 - 1e-9:
        assert core.step_sample()
        pulls.append(-core.last.top_force[0, 1])
    late = np.array(pulls)[-400:]           # the last 8 s: the payload still bounces on the line
    expected = hover_top_force(values, 4.0)
    assert abs(late.mean() / expected - 1) < 1e-3, (late.mean(), expected)     # 1.8e-4


def test_a_live_added_mass_rebuilds_the_mass_factors_a_new_model_would_have():
    """water.density and water.added_mass are in the mass factors of the two bodies
    (C_a rho_w A): after set_media they equal those of a tether built with the new values."""
    import dataclasses

    from vbvfe_ros.model import _kernels as K
    from vbvfe_ros.model.tether import Tether
    core, config = _hover_core()
    core.run_until(0.2)
    tether = core.sim.tether
    before = tether.mass.copy()
    core.set_media({**config.values, "water.added_mass": 0.4, "water.density": 1100.0})
    fresh = Tether(dataclasses.replace(tether.params))
    assert (fresh.n_a, fresh.n_b) == (tether.n_a, tether.n_b)
    assert fresh.params.added_mass == 0.4 and fresh.params.water_density == 1100.0
    assert not np.array_equal(before, tether.mass)
    assert np.array_equal(fresh.mass, tether.mass)
    for lo, hi in ((K.P_J, K.P_J + 13), (K.P_JB, K.P_JB + 8), (K.P_RHOA_B, K.P_RHOA_B + 1),
                   (K.P_RHOW, K.P_RHOW + 1)):
        assert np.array_equal(fresh.P[lo:hi], tether.P[lo:hi]), (lo, hi)


def test_markers_and_diagnostics_serialize_to_what_rclpy_decodes_with_zero_padding():
    """messages.serialize against rclpy's own serializer and deserializer: the same length,
    the same decoded message, and where the bytes differ (padding) ours are zero."""
    from rclpy.serialization import deserialize_message, serialize_message
    from vbvfe_ros.node.messages import diagnostic_array, marker_array, serialize
    points = np.array([[0.0, 0.0, 4.0], [0.0, 0.0, 1.0], [0.05, 0.0, -1.0], [0.1, 0.0, -6.0]])
    for msg in (marker_array(1.23, "world", points, 0.0, points[2], points[-1], 0.01),
                diagnostic_array(1.5, "sim_node: tether simulation", 1, "sigma* high",
                                 {"t": "1.5", "sigma_star": "0.4", "paused": "false"})):
        ours, theirs = serialize(msg), serialize_message(msg)
        assert len(ours) == len(theirs)
        assert deserialize_message(ours, type(msg)) == deserialize_message(theirs, type(msg))
        assert all(a == 0 for a, b in zip(ours, theirs) if a != b)


def test_the_attach_point_is_the_offset_rotated_by_the_pose_quaternion():
    """Against rotation matrices: a 90 degree yaw (about z) and a 30 degree pitch (about y),
    an unnormalised quaternion taken as its unit one."""
    core, _ = _hover_core(attach_offset=[0.3, 0.1, 0.2])
    offset = np.array([0.3, 0.1, 0.2])
    for axis, angle, scale in (("z", math.pi / 2, 1.0), ("y", math.pi / 6, 2.5)):
        c, s = math.cos(angle), math.sin(angle)
        rot = {"z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
               "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])}[axis]
        half = {"z": (0, 0, math.sin(angle / 2)), "y": (0, math.sin(angle / 2), 0)}[axis]
        q = scale * np.array([*half, math.cos(angle / 2)])
        top = np.array([1.0, -2.0, 4.0]) + rot @ offset
        assert np.allclose(core.attach_world((1.0, -2.0, 4.0), q), top, atol=1e-12)
        # the planar model's point (no lift: attach_point only converts)
        assert np.allclose(core.attach_point((1.0, -2.0, 4.0), q), (top[0], top[2]),
                           atol=1e-12)
    assert core.on_pose(None, (0.0, 0.0, 4.0), (0.0, 0.0, 0.0, 0.0)) == "bad_orientation"


# --- parameters ----------------------------------------------------------------------------
def test_every_parameter_is_described_with_its_range_and_only_the_live_ones_can_change(live_node):
    client, start = live_node
    start({})
    d = client.describe_parameters(["publish_rate", "water.density", "tether.length",
                                    "method.elements", "lockstep", "attach_offset"])
    assert not d["publish_rate"].read_only and not d["water.density"].read_only
    assert d["tether.length"].read_only and d["lockstep"].read_only
    assert d["attach_offset"].read_only
    r = d["publish_rate"].floating_point_range[0]
    assert (r.from_value, r.to_value) == (0.1, 10000.0)
    assert "unstretched tether length" in d["tether.length"].description
    e = d["method.elements"].integer_range[0]
    assert (e.from_value, e.to_value) == (1, 10000)
    w = client.describe_parameters(["winch.max_speed", "winch.min_length",
                                    "winch.command_timeout"])
    assert w["winch.max_speed"].read_only and w["winch.min_length"].read_only
    assert not w["winch.command_timeout"].read_only
    r = w["winch.max_speed"].floating_point_range[0]
    assert (r.from_value, r.to_value) == (1e-6, 20.0)
    assert "or auto" in w["winch.min_length"].additional_constraints
    (result,) = client.set_parameters({"winch.max_speed": 1.0})
    assert not result.successful and "winch.max_speed" in result.reason
    (result,) = client.set_parameters({"winch.command_timeout": 2})
    assert result.successful, result.reason
    assert client.get_parameters(["winch.command_timeout", "winch.max_speed"]) == {
        "winch.command_timeout": 2, "winch.max_speed": 2.0}


def test_a_refused_change_keeps_the_old_value_and_an_accepted_publish_rate_changes_the_rate(
        live_node):
    """Out of range, of the wrong type, or read-only: refused, with a reason that names the
    parameter, and the node goes on at 100 samples per simulated second.  publish_rate 25
    (an integer, as `ros2 param set` sends it): 25 samples per simulated second from then on,
    counted on /clock against the node's own simulated time."""
    client, start = live_node
    start({"real_time_factor": 2.0})
    t0 = client.sim_time()
    assert client.spin_until(lambda: client.sim_time() > t0 + 1.0, 60)
    for values, name in (({"publish_rate": 1e6}, "publish_rate"),
                         ({"publish_rate": "fast"}, "publish_rate"),
                         ({"publish_rate": 0.01}, "publish_rate"),
                         ({"sigma_warn": -1.0}, "sigma_warn"),
                         ({"tether.length": 12.0}, "tether.length"),
                         ({"method.elements": [10, 10]}, "method.elements")):
        (result,) = client.set_parameters(values)
        assert not result.successful, values
        assert name in result.reason, (values, result.reason)
    assert client.get_parameters(["publish_rate", "tether.length"]) == {
        "publish_rate": 100.0, "tether.length": 10.0}
    n = len(client.received["/clock"])
    t_refused = client.sim_time()
    assert client.spin_until(lambda: client.sim_time() > t_refused + 1.2, 60)
    # windows of 1 s and 2 s whose ends lie half a sample period off the samples' times
    t = np.unique(_clock_times(client, n))
    _assert_rate(t[(t > t_refused + 0.105) & (t <= t_refused + 1.105)], 100.0, 1.0)

    (result,) = client.set_parameters({"publish_rate": 25})
    assert result.successful, result.reason
    t_set = client.sim_time()
    assert client.get_parameters(["publish_rate"]) == {"publish_rate": 25}
    assert client.spin_until(lambda: client.sim_time() > t_set + 3.0, 60)
    t = np.unique(_clock_times(client))
    _assert_rate(t[(t > t_set + 0.505) & (t <= t_set + 2.505)], 25.0, 2.0)
    diag = client.diagnostics()
    assert diag["internal_errors"] == "0" and diag["model"] == "ok"


def test_a_live_water_density_changes_the_hover_pull_by_the_buoyancy_of_the_closed_form(
        live_node):
    """Hovering 4 m above the water (6 m of line and the payload under water): water.density
    1025 -> 1500 kg/m^3 lowers the pull by g (1500 - 1025) (A L_B + V), the extra buoyancy of
    the submerged line and payload (test/analytical.hover_top_force)."""
    client, start = live_node
    start({"real_time_factor": 3.0, "publish_rate": 50.0})
    t0 = client.sim_time()                     # (the node may have run for a while)
    assert client.spin_until(lambda: client.sim_time() > t0 + 3.0, 60)
    before = _mean_pull(client, t0 + 0.5, t0 + 3.0)
    (result,) = client.set_parameters({"water.density": 1500.0})
    assert result.successful, result.reason
    t_set = client.sim_time()
    assert client.spin_until(lambda: client.sim_time() > t_set + 8.0, 90)
    after = _mean_pull(client, t_set + 4.0, t_set + 8.0)
    old = hover_top_force(configure(HOVER).values, 4.0)
    new = hover_top_force(configure({**HOVER, "water.density": 1500.0}).values, 4.0)
    print(f"hover pull: {before:.5f} N (closed form {old:.5f}), after {after:.5f} N "
          f"(closed form {new:.5f}); change {before - after:.5f} N (closed form {old - new:.5f})")
    assert abs(before / old - 1) < 0.01, (before, old)
    assert abs(after / new - 1) < 0.01, (after, new)
    assert abs((before - after) / (old - new) - 1) < 0.01, (before - after, old - new)
    assert client.diagnostics()["model"] == "ok"


# --- services ------------------------------------------------------------------------------
def _nodes_at(client, t, since=0):
    """The first /tether/nodes message stamped t (s) from index `since` on, or None."""
    for m in client.received["/tether/nodes"][since:]:
        if abs(_t(m.header.stamp) - t) < 1e-9:
            return m
    return None


def _xz(msg):
    return np.array([[p.position.x, p.position.z] for p in msg.poses])


def test_reset_returns_to_the_start_state_and_pause_stops_simulated_time(live_node):
    """~/reset: time 0, the tether at rest in its static equilibrium (what a fresh model of
    these parameters starts from), the input counters at 0, after the drone moved and the
    water rose.  ~/pause true: simulated time stands while /clock goes on repeating it; false:
    it runs on from there."""
    import std_srvs.srv as srv          # a dependency (setup.py, package.xml): not skipped
    from vbvfe_ros.simulation import Simulation
    client, start = live_node
    start({"real_time_factor": 2.0, "diagnostics_rate": 10.0})
    t0 = client.sim_time()
    assert client.spin_until(lambda: client.sim_time() > t0 + 0.5, 60)
    assert client.deliver(lambda: client.pose(0.2, 4.3),
                          lambda: abs(client.received["/tether/top_pose"][-1].pose.position.x
                                      - 0.2) < 1e-3, 60)
    client.water(0.1)
    assert client.spin_until(
        lambda: int(client.diagnostics()["input.water_level.accepted"]) >= 1, 30)

    starts = []
    for _ in range(2):
        n = len(client.received["/tether/nodes"])
        reply = client.call(srv.Trigger, "/sim_node/reset", srv.Trigger.Request())
        assert reply is not None and reply.success, reply
        assert client.spin_until(lambda: _nodes_at(client, 0.0, n) is not None, 30)
        starts.append(_nodes_at(client, 0.0, n))
        m = len(client.received["/diagnostics"])
        assert client.spin_until(lambda: len(client.received["/diagnostics"]) > m + 1, 30)
        diag = client.diagnostics()
        assert diag["input.pose.accepted"] == "0" and diag["input.water_level.accepted"] == "0"
        assert float(diag["t"]) < 2.0                            # counted from 0 again
        # and the run goes on from there; the second reset comes after another move
        assert client.deliver(lambda: client.pose(-0.2, 4.1),
                              lambda: abs(client.received["/tether/top_pose"][-1].pose.position.x
                                          + 0.2) < 1e-3, 60)
    fresh = Simulation(configure(HOVER).scenario).sample_now()
    for msg in starts:
        assert np.allclose(_xz(msg), fresh.positions[0], rtol=0, atol=1e-9)
    assert np.array_equal(_xz(starts[0]), _xz(starts[1]))
    assert not np.allclose(_xz(client.received["/tether/nodes"][-1]), fresh.positions[0],
                           atol=1e-3)                           # it had moved

    reply = client.call(srv.SetBool, "/sim_node/pause", srv.SetBool.Request(data=True))
    assert reply is not None and reply.success, reply
    # what was on its way arrives first (a loaded machine delays it by far more than a tick)
    assert _until_the_clock_stands(client), client.sim_time()
    n = len(client.received["/clock"])
    t_paused = client.sim_time()
    client.spin(2.0)
    held = _clock_times(client, n)
    assert len(held) >= 2 and np.all(held == t_paused), (t_paused, held)
    assert client.diagnostics()["paused"] == "true"
    reply = client.call(srv.SetBool, "/sim_node/pause", srv.SetBool.Request(data=False))
    assert reply is not None and reply.success, reply
    assert client.spin_until(lambda: client.sim_time() > t_paused + 0.5, 30)
    assert client.diagnostics()["internal_errors"] == "0"


def _until_the_clock_stands(client, still=1.0, ceiling=120.0):
    """Spin until /clock has shown one time for `still` s of wall time (the paused node
    repeats it), up to `ceiling`; False if it never stood."""
    end = time.monotonic() + ceiling
    last, since = client.sim_time(), time.monotonic()
    while time.monotonic() < end:
        client.spin(0.1)
        now = client.sim_time()
        if now != last:
            last, since = now, time.monotonic()
        elif time.monotonic() - since >= still:
            return True
    return False


# --- the attachment point ------------------------------------------------------------------
@pytest.mark.parametrize("axis, expected", [
    # attach_offset (0.3, 0, 0.2) under the drone at (0, 0, 4):
    (None, (0.3, 0.0, 4.2)),                  # level: the offset as it is
    ("z", (0.0, 0.3, 4.2)),                   # yawed 90°: x goes to y (the node lifts)
    ("y", (0.2, 0.0, 3.7)),                   # pitched 90° about y: x -> -z, z -> x
])
def test_the_top_is_the_pose_plus_the_attach_offset_rotated_by_its_orientation(live_node, axis,
                                                                               expected):
    client, start = live_node
    start({"attach_offset": [0.3, 0.0, 0.2]})
    s = math.sin(math.pi / 4)
    q = {None: (0.0, 0.0, 0.0, 1.0), "z": (0.0, 0.0, s, s), "y": (0.0, s, 0.0, s)}[axis]

    def top():
        p = client.received["/tether/top_pose"][-1].pose.position
        return p.x, p.y, p.z
    assert client.deliver(lambda: client.pose(0.0, 4.0, q=q),
                          lambda: np.allclose(top(), expected, atol=1e-4), 60), top()


# --- lockstep recordings -------------------------------------------------------------------
def _per_topic(bag):
    """{topic: [(log_time, publish_time, bytes)]} of a rosbag2 directory, read with the mcap
    package's own reader, as a user would."""
    from mcap.reader import make_reader
    (path,) = bag.glob("*.mcap")
    out = {}
    with open(path, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(log_time_order=False):
            out.setdefault(channel.topic, []).append(
                (message.log_time, message.publish_time, bytes(message.data)))
    return out


def test_two_lockstep_runs_with_the_same_inputs_record_the_same_bytes_on_every_topic(tmp_path):
    """The same water level and 150 stamped poses, each sent once the node's clock reached the
    one before, and a live water.density set at 1.5 s, to two fresh lockstep nodes: every
    topic of the two recordings holds the same messages, byte for byte, at the same log times
    -- /clock and /diagnostics (timed by simulated time in lockstep) included.  The applied
    top is /tether/top_pose, the poses as received /drone/pose; the change is in the
    recording's metadata."""
    from vbvfe_ros.io.reader import read_metadata
    recordings = []
    n_poses = 150
    for name in ("a", "b"):
        domain = new_domain()
        client = Client(domain)
        bag = tmp_path / name
        proc = start_node(domain, {**HOVER, "lockstep": True, "record": str(bag),
                                   "diagnostics_rate": 5.0, "markers_rate": 10.0},
                          log=str(tmp_path / f"{name}.log"))
        try:
            assert client.wait_for_node(90.0), (tmp_path / f"{name}.log").read_text()
            client.water(0.0)
            for k in range(1, n_poses + 1):
                t = 0.02 * k
                client.pose(0.1 * math.sin(math.pi * t), 4.0 + 0.1 * (1 - math.cos(math.pi * t)),
                            stamp=t)
                assert client.spin_until(lambda: client.sim_time() >= t - 1e-9, 30.0), k
                if k == 75:                    # taken before the next pose is stepped
                    (result,) = client.set_parameters({"water.density": 1100.0})
                    assert result.successful, result.reason
        finally:
            assert stop(proc) == 0
            client.close()
        recordings.append(_per_topic(bag))
    a, b = recordings
    assert set(a) == set(b)
    assert {"/tether/top_pose", "/drone/pose", "/water_level", "/clock", "/diagnostics",
            "/tether/markers", "/tether/nodes"} <= set(a), sorted(a)
    assert len(a["/drone/pose"]) == n_poses and len(a["/water_level"]) == 1
    assert len(a["/clock"]) == 2 * n_poses + 1                   # t = 0, then every 10 ms
    assert len(a["/diagnostics"]) >= 14                         # 3 s of simulated time at 5 Hz
    for topic in a:
        assert len(a[topic]) == len(b[topic]), topic
        assert a[topic] == b[topic], topic
    changed = read_metadata(next((tmp_path / "a").glob("*.mcap")))["parameters_set"]
    assert changed == {"t": "1.5", "water.density": "1100.0"}, changed


def test_in_lockstep_a_pause_holds_the_poses_and_the_node_steps_to_them_when_resumed(live_node):
    import std_srvs.srv as srv          # a dependency (setup.py, package.xml): not skipped
    client, start = live_node
    start({"lockstep": True})
    client.water(0.0)
    assert client.deliver(lambda: client.pose(0.0, 4.0, stamp=0.1),
                          lambda: client.sim_time() >= 0.1 - 1e-9, 30)
    reply = client.call(srv.SetBool, "/sim_node/pause", srv.SetBool.Request(data=True))
    assert reply is not None and reply.success, reply
    n = len(client.received["/clock"])
    client.pose(0.0, 4.0, stamp=0.3)
    client.spin(2.0)                                # the heartbeat /clock comes twice a second
    assert client.spin_until(lambda: len(client.received["/clock"]) > n + 1, 60)
    held = np.unique(_clock_times(client, n))
    assert np.all(held <= 0.1 + 1e-9), held
    reply = client.call(srv.SetBool, "/sim_node/pause", srv.SetBool.Request(data=False))
    assert reply is not None and reply.success, reply
    assert client.spin_until(lambda: client.sim_time() >= 0.3 - 1e-9, 30)
    # the /diagnostics of the steps to it come on their own topic: /clock's 0.3 can arrive
    # first (seen once in a loaded clean clone); the heartbeat repeats the last of them
    assert client.spin_until(
        lambda: (client.diagnostics() or {}).get("input.pose.accepted") == "2", 30), \
        client.diagnostics()
