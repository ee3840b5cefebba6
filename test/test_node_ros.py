"""sim_node over real DDS: another process (this one) publishes inputs and reads every output.
Each test has its own ROS_DOMAIN_ID; discovery is localhost only."""
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")

from analytical import hover_top_force  # noqa: E402
from ros_client import (ROOT, Client, executable, new_domain, node_env,  # noqa: E402
                        start_node, stop)
from vbvfe_ros.node.params import configure  # noqa: E402

#: the scene of these tests: the shipped parameters with the drone 4 m above the water
HOVER = {"top.fixed": [0.0, 0.0, 4.0]}


@pytest.fixture
def session(tmp_path):
    """(domain, client, start): start(params) runs sim_node; everything is stopped after."""
    domain = new_domain()
    client = Client(domain)
    procs = []

    def start(params, first=None, **kw):
        """first: see Client.wait_for_node (the test's first input, sent until it arrives)."""
        proc = start_node(domain, {**HOVER, **params}, log=str(tmp_path / "node.log"), **kw)
        procs.append(proc)
        assert client.wait_for_node(90.0, first), (tmp_path / "node.log").read_text()
        return proc

    yield domain, client, start
    for p in procs:
        stop(p)
    client.close()


def _force_z(msgs):
    return np.array([-m.wrench.force.z for m in msgs])


def _time(header):
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


def _counts(client):
    """The node's input counters from its latest /diagnostics ({} before the first)."""
    diag = client.diagnostics() or {}
    return {k[len("input."):]: int(v) for k, v in diag.items() if k.startswith("input.")}


def test_hover_pose_and_water_level_settle_to_the_static_pull_and_every_topic_arrives(session):
    _, client, start = session

    def send(k, t0):                           # climb 0.5 m in 4 s, hover; water at rest at 0
        t = t0 + 0.02 * k
        tau = min(t - t0, 4.0) / 4.0
        client.water(0.0)
        client.pose(0.0, 4.0 + 0.25 * (1 - np.cos(np.pi * tau)), stamp=t)
        return lambda: client.sim_time() >= t - 1e-9

    # lockstep: the node steps as the poses come, so the run does not depend on the load
    start({"lockstep": True}, first=lambda t0: send(1, t0))
    t0 = client.first_time()
    for k in range(2, 701):
        assert client.spin_until(send(k, t0), 10.0)
    # the last diagnostics: every pose taken
    assert client.spin_until(lambda: _counts(client).get("pose.accepted") == 700, 10.0), \
        _counts(client)
    t_sim = client.sim_time()
    forces = client.received["/tether/top_force"]
    stamps = np.array([_time(m.header) for m in forces])
    late = _force_z(forces)[stamps > t_sim - 3.0]
    expected = hover_top_force(configure(HOVER).values, 4.5)
    assert abs(late.mean() / expected - 1) < 0.01, (late.mean(), expected)
    # what is left is the payload's bounce on the elastic line (0.45 s), which water drag
    # damps only slowly: a few per cent
    assert np.ptp(late) / expected < 0.1, np.ptp(late)
    top = client.received["/tether/top_pose"][-1].pose.position
    assert abs(top.z - 4.5) < 1e-3
    for topic in set(Client.OUTPUTS) - {"/winch/events"}:      # (no command: no clamp)
        assert client.received[topic], f"nothing on {topic}"
    nodes = client.received["/tether/nodes"][-1]
    assert len(nodes.poses) == 41 and nodes.header.frame_id == "world"
    assert len(client.received["/tether/tension"][-1].data) == 40
    la, lb, alpha, sigma, dt, offset, length_out, speed = \
        client.received["/tether/boundary"][-1].data
    assert (length_out, speed) == (10.0, 0.0)      # no winch command: the drum at rest
    state = client.received["/winch/state"][-1]
    assert (list(state.name), list(state.position), list(state.velocity)) == \
        (["winch"], [10.0], [0.0])
    assert state.effort[0] == pytest.approx(expected, rel=0.05)    # the line's pull at the top
    assert la == pytest.approx(4.5, abs=0.02) and la + lb == pytest.approx(10.0)
    assert abs(offset) < 1e-3                  # the junction on the water line, as published
    markers = client.received["/tether/markers"][-1].markers
    assert [m.type for m in markers] == [4, 4, 2, 2]      # two line strips, junction, payload
    diag = client.diagnostics()
    assert diag["_level"] == 0, diag["_message"]
    assert int(diag["input.pose.accepted"]) == 700


def test_raising_the_water_level_moves_the_junction_up(session):
    _, client, start = session
    start({"real_time_factor": 2.0})
    # the junction settles on the water line first (the tracker takes ~1.5 s from the start)
    assert client.spin_until(lambda: client.received["/tether/boundary"]
                             and client.sim_time() > 2.0, 30)
    t0 = client.sim_time()
    la0 = client.received["/tether/boundary"][-1].data[0]
    level, end = 0.0, time.monotonic() + 30
    while level < 0.6 and time.monotonic() < end:     # the water rises 0.6 m at 0.3 m/s
        level = min(0.3 * (client.sim_time() - t0), 0.6)
        client.water(level)
        client.spin(0.05)
    assert level == 0.6
    t1 = client.sim_time()                     # then 4 s to settle, as from t0 + 2 s
    assert client.spin_until(lambda: client.sim_time() > max(t0 + 6.0, t1 + 4.0), 30)
    b = np.array([m.data for m in client.received["/tether/boundary"]])
    assert b[:, 2].min() < -0.2                 # α < 0: body A shortens as the water rises
    assert b[-1, 0] == pytest.approx(la0 - 0.6, abs=5e-3)


def test_bad_inputs_are_rejected_counted_and_the_outputs_stay_finite(session):
    _, client, start = session
    start({"real_time_factor": 1.0, "input.timeout": 0.5, "diagnostics_rate": 10.0})
    assert client.spin_until(lambda: client.diagnostics() is not None, 30)
    t = client.sim_time()
    # the fine pose and the fine level, each sent until the node has it (a second copy of the
    # pose is out of order, one of the level is a fine level too)
    assert client.deliver(lambda: client.pose(0.0, 4.0, stamp=t + 0.1),
                          lambda: _counts(client)["pose.accepted"] >= 1)
    assert client.deliver(lambda: client.water(0.0),
                          lambda: _counts(client)["water_level.accepted"] >= 1)
    fine = _counts(client)
    client.pose(0.0, float("nan"), stamp=t + 0.2)           # NaN
    client.pose(0.0, 4.0, stamp=t - 0.5)                    # older than the last one
    client.pose(0.0, 4.0, stamp=t + 1000.0)                 # from the future
    client.pose(300.0, 4.0, stamp=t + 0.25)                 # 300 m in 0.15 s
    client.pose(0.0, 1e12, stamp=t + 0.26)                  # absurd
    client.water(float("nan"))
    client.water(2.0)               # a jump (2 m at once): spread at 2 m/s, the drone in air
    bad = ("pose.non_finite", "pose.from_future", "pose.too_fast", "pose.absurd",
           "water_level.non_finite", "water_level.jump", "pose.silent")

    def seen():
        c = _counts(client)
        return (all(c[key] >= 1 for key in bad)
                and c["pose.out_of_order"] > fine["pose.out_of_order"]
                and c["water_level.accepted"] > fine["water_level.accepted"])
    # and then silence, for 2 s simulated
    assert client.spin_until(lambda: seen() and client.sim_time() > t + 2.0, 30), _counts(client)
    diag = client.diagnostics()
    counts = _counts(client)
    for key in bad:
        assert counts[key] >= 1, (key, counts)
    assert counts["pose.out_of_order"] >= fine["pose.out_of_order"] + 1, counts
    assert counts["pose.accepted"] == 1, counts
    assert counts["water_level.accepted"] == fine["water_level.accepted"] + 1, counts  # the jump
    assert diag["_level"] == 1 and "holding" in diag["_message"]
    assert diag["model"] == "ok"
    for m in client.received["/tether/nodes"][-50:]:
        assert all(np.isfinite([p.position.x, p.position.z]).all() for p in m.poses)
    assert np.isfinite(_force_z(client.received["/tether/top_force"])).all()
    assert client.sim_time() > t + 2.0                     # it kept going
    t_back = client.sim_time()                              # the input is back (unstamped)

    def recovered():
        diag = client.diagnostics()
        return (int(diag["input.pose.accepted"]) > 10 and diag["_level"] == 0
                and client.sim_time() >= t_back + 1.0
                and abs(client.received["/tether/top_pose"][-1].pose.position.x - 0.05) < 1e-3)
    end = time.monotonic() + 30
    while not recovered() and time.monotonic() < end:
        client.pose(0.05, 4.0)
        client.spin(0.05)
    diag = client.diagnostics()
    assert int(diag["input.pose.accepted"]) > 10 and diag["_level"] == 0, diag["_message"]
    assert diag["internal_errors"] == "0"
    assert abs(client.received["/tether/top_pose"][-1].pose.position.x - 0.05) < 1e-3


def _read_bag(path):
    from pathlib import Path

    from rosbags.highlevel import AnyReader
    counts = {}
    with AnyReader([Path(path)]) as reader:
        for con, _, raw in reader.messages():
            reader.deserialize(raw, con.msgtype)
            counts[con.topic] = counts.get(con.topic, 0) + 1
    return counts


def test_sigint_finishes_the_recording_and_rosbags_reads_every_topic(session, tmp_path):
    _, client, start = session
    bag = tmp_path / "flight"
    proc = start({"real_time_factor": 2.0, "record": str(bag), "diagnostics_rate": 10.0})

    def received():                        # taken or refused, every received message counts once
        counts = _counts(client)
        return {k: sum(v for key, v in counts.items() if key.startswith(f"{k}.")
                       and not key.endswith((".silent", ".jump", ".y_dropped")))
                for k in ("pose", "water_level")}
    # one of each first, sent until the node has it (DDS may lose a first message before both
    # ends have matched): from then on it gets every one
    assert client.deliver(lambda: client.pose(0.0, 4.0), lambda: _counts(client).get("pose.accepted", 0) >= 1, 20)
    assert client.deliver(lambda: client.water(0.0), lambda: _counts(client).get("water_level.accepted", 0) >= 1, 20)
    sent = received()
    for _ in range(29):
        client.pose(0.0, 4.0)
        client.water(0.0)
        sent = {k: v + 1 for k, v in sent.items()}
        client.spin(0.05)
    assert client.spin_until(lambda: received() == sent, 20), (received(), sent)
    assert client.spin_until(lambda: client.sim_time() > 1.05, 30)   # > 100 samples
    taken = received()
    assert stop(proc, signal.SIGINT) == 0
    counts = _read_bag(bag)
    # (no winch command: the drum at rest never clamps, /winch/events stays empty)
    expected = set(Client.OUTPUTS) - {"/winch/events"} | {"/drone/pose", "/water_level"}
    assert set(counts) == expected, counts
    # every input the node took is in the bag, byte for byte as received
    assert counts["/drone/pose"] == taken["pose"], (counts, taken)
    assert counts["/water_level"] == taken["water_level"], (counts, taken)
    assert counts["/tether/nodes"] > 100
    import yaml
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["message_count"] == sum(counts.values())
    hashes = {t["topic_metadata"]["name"]: t["topic_metadata"]["type_description_hash"]
              for t in meta["topics_with_message_count"]}
    assert all(h.startswith("RIHS01_") for h in hashes.values()), hashes
    from vbvfe_ros.io.reader import read_metadata
    md = read_metadata(bag / "flight_0.mcap")
    assert "scenario" in md and "parameters" in md


def test_sigkill_leaves_a_prefix_that_reads(session, tmp_path):
    _, client, start = session
    bag = tmp_path / "killed"
    proc = start({"real_time_factor": 4.0, "record": str(bag)})
    assert client.spin_until(lambda: client.sim_time() > 3.0, 60)     # a few chunks' worth
    proc.kill()
    proc.wait()
    from vbvfe_ros.io.reader import TruncatedRecordingWarning, tether_arrays
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        arrays = tether_arrays(bag / "killed_0.mcap")
    assert any(issubclass(w.category, TruncatedRecordingWarning) for w in caught)
    assert len(arrays["t"]) > 100 and np.isfinite(arrays["nodes"]).all()
    assert np.all(np.diff(arrays["t"]) > 0)
    # and vbvfe-analyze takes it, up to its end, with a warning
    from vbvfe_ros.analysis.compare import analyse_recording
    with pytest.warns(TruncatedRecordingWarning):
        result = analyse_recording(bag, reference_elements=40)
    assert result["summary"]["samples"] >= len(arrays["t"]) - 1
    assert result["summary"]["eps_star_max"] < 0.01       # hovering: VB-VFE = ANCF


# --- off the x-z plane: the lift, the current and the wind ----------------------------------
def test_a_pose_off_the_plane_lifts_the_live_node_and_current_and_wind_are_recorded_and_replayed(
        session, tmp_path):
    """A planar start (method.dimension auto, top.fixed y = 0), real time: a current of
    0.5 m/s along x on /water/current carries the payload (6 m under water) downstream, a
    wind on /wind is taken; then poses drift along y: the node goes spatial, /tether/nodes
    has y, /tether/top_force a y component.  The recording holds the current and the wind as
    sent; vbvfe-replay sends them back to a fresh node, which takes them and goes spatial too."""
    domain, client, start = session
    bag = tmp_path / "spatial"
    params = {"real_time_factor": 2.0, "diagnostics_rate": 10.0, "air.density": 1.2}
    proc = start({**params, "record": str(bag)})
    assert client.spin_until(lambda: client.diagnostics() is not None, 60.0)
    assert client.diagnostics()["dimension"] == "2"
    assert client.deliver(lambda: client.current((0.5, 0.0, 0.0)),
                          lambda: _counts(client)["water_current.accepted"] >= 1, 60.0)
    assert client.deliver(lambda: client.wind((3.0, 0.0, 0.0)),
                          lambda: _counts(client)["wind.accepted"] >= 1, 60.0)
    assert client.spin_until(lambda: client.received["/tether/nodes"][-1].poses[-1].position.x
                             > 0.05, 60.0), client.received["/tether/nodes"][-1].poses[-1]
    assert client.diagnostics()["dimension"] == "2"        # a current along x stays planar

    def spatial():
        nodes = client.received["/tether/nodes"][-1].poses
        return (client.diagnostics()["dimension"] == "3" and nodes[0].position.y > 0.25
                and nodes[-1].position.y > 0.01
                and any(abs(m.wrench.force.y) > 1e-3 for m in client.received["/tether/top_force"]))
    def settled():
        # the ramp is over and the top has come to its held pose: the last nodes the node
        # records are then there too (not an overshoot of the pose's extrapolation, which a
        # loaded machine's late poses make larger, on its way back)
        return (sent[0] >= 0.3 and spatial()
                and abs(client.received["/tether/nodes"][-1].poses[0].position.y - 0.3) < 0.02)
    sent = [0.0]
    t_wall, end = time.monotonic(), time.monotonic() + 120.0
    while not settled() and time.monotonic() < end:       # 0.3 m along y in 1 s, then held
        sent[0] = min(0.3, 0.3 * (time.monotonic() - t_wall))
        client.pose(0.0, 4.0, y=sent[0])
        client.spin(0.02)
    assert settled(), (client.diagnostics(), client.received["/tether/nodes"][-1].poses[0])
    diag = client.diagnostics()
    assert diag["water_current"] == "0.5 0 0" and diag["wind"] == "3 0 0", diag
    assert diag["lifted_at"] != "none" and diag["model"] == "ok" and diag["internal_errors"] == "0"
    taken = _counts(client)
    assert stop(proc) == 0

    from vbvfe_ros.io.reader import mcap_file, read_messages
    recorded = read_messages(mcap_file(bag), ["/water/current", "/wind", "/tether/nodes"])
    for topic, vector, key in (("/water/current", (0.5, 0.0, 0.0), "water_current"),
                               ("/wind", (3.0, 0.0, 0.0), "wind")):
        msgs = [m for _, m in recorded[topic]]
        assert len(msgs) >= taken[f"{key}.accepted"] >= 1, (topic, len(msgs), taken)
        assert all((m.vector.x, m.vector.y, m.vector.z) == vector and m.header.frame_id ==
                   "world" for m in msgs), topic
    assert recorded["/tether/nodes"][-1][1].poses[0].position.y > 0.25

    client.received.clear()                   # a fresh node; the replay sends it A's inputs
    start(params)
    replay = subprocess.run([executable("vbvfe-replay"), str(bag), "--rate", "4"],
                            env=node_env(domain), capture_output=True, text=True, timeout=300)
    assert replay.returncode == 0, replay.stdout + replay.stderr

    def replayed():
        d = client.diagnostics() or {}
        return (d.get("water_current") == "0.5 0 0" and d.get("wind") == "3 0 0"
                and d.get("dimension") == "3")
    assert client.spin_until(replayed, 60.0), client.diagnostics()


# --- the package as `ros2 run` finds it ---------------------------------------------------
@pytest.fixture(scope="module")
def colcon_install(tmp_path_factory):
    colcon = executable("colcon")
    if not os.path.exists(colcon):
        pytest.skip("colcon is not installed (pip install '.[test]')")
    ws = tmp_path_factory.mktemp("ws")
    src = ws / "src" / "vbvfe_ros"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
        ".git", ".venv", "runs", "build", "install", "log", "*.egg-info", "__pycache__"))
    env = dict(os.environ)
    listed = subprocess.run([colcon, "list"], cwd=ws, env=env, capture_output=True, text=True)
    assert "(ros.ament_python)" in listed.stdout, listed.stdout + listed.stderr
    built = subprocess.run([colcon, "build"], cwd=ws, env=env,
                           capture_output=True, text=True, timeout=600)
    assert built.returncode == 0, built.stdout + built.stderr
    # what `source install/setup.bash` needs (colcon-bash writes it)
    assert (ws / "install" / "setup.bash").is_file(), sorted(os.listdir(ws / "install"))
    _warm_numba_cache(ws / "install" / "vbvfe_ros")
    return ws / "install"


def _warm_numba_cache(prefix):
    """Copy this tree's numba cache files beside the installed modules.  numba keys a cached
    kernel on its source file's bytes, so the installed modules (the same bytes) load what
    this run compiled and the node starts in seconds (a first start compiles for minutes on
    a loaded machine); a module whose bytes differ from this tree's compiles as a fresh
    install does."""
    sites = list((prefix / "lib").glob("python3*/site-packages"))
    assert len(sites) == 1 and (sites[0] / "vbvfe_ros").is_dir(), sites
    src = os.path.join(ROOT, "vbvfe_ros")
    for folder, _, files in os.walk(src):
        if os.path.basename(folder) != "__pycache__":
            continue
        dest = sites[0] / "vbvfe_ros" / os.path.relpath(folder, src)
        if not dest.parent.is_dir():
            continue
        dest.mkdir(exist_ok=True)
        for name in files:
            if name.endswith((".nbi", ".nbc")):
                shutil.copy2(os.path.join(folder, name), dest / name)


def _ros2_run_path(install):
    """What `ros2 run vbvfe_ros sim_node` runs: the ament index gives the package prefix."""
    code = ("from ament_index_python.packages import get_package_prefix;"
            "print(get_package_prefix('vbvfe_ros'))")
    env = dict(os.environ)
    env["AMENT_PREFIX_PATH"] = os.pathsep.join([str(install / "vbvfe_ros"),
                                                env.get("AMENT_PREFIX_PATH", sys.prefix)])
    prefix = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                            text=True, check=True).stdout.strip()
    return os.path.join(prefix, "lib", "vbvfe_ros", "sim_node"), env


def test_colcon_build_and_the_ament_index_find_sim_node_and_it_runs(colcon_install, tmp_path):
    exe, env = _ros2_run_path(colcon_install)
    assert exe.startswith(str(colcon_install)) and os.access(exe, os.X_OK), exe
    share = colcon_install / "vbvfe_ros" / "share" / "vbvfe_ros" / "config" / "sim_node.yaml"
    assert share.is_file()
    for launch in ("sim.launch.yaml", "sim.launch.py"):     # where `ros2 launch` finds them
        assert (colcon_install / "vbvfe_ros" / "share" / "vbvfe_ros" / "launch" / launch).is_file()
    domain = new_domain()
    client = Client(domain)
    env.update(node_env(domain))
    # the installed script runs from the installed package (not from the source tree)
    env["PYTHONPATH"] = os.pathsep.join(
        str(p) for p in (colcon_install / "vbvfe_ros" / "lib").glob("python3*/site-packages"))
    log = tmp_path / "sim_node.log"                  # a file: a pipe nobody reads can fill
    with open(log, "w") as out:
        proc = subprocess.Popen([exe, "--ros-args", "--params-file", str(share),
                                 "-p", "top.fixed:=[0.0,0.0,4.0]"], env=env, cwd=str(tmp_path),
                                stdout=out, stderr=subprocess.STDOUT, text=True)
    try:
        # the installed copy's numba cache is warmed from this tree's (_warm_numba_cache), but
        # whatever this run has not compiled yet the node compiles, a minute on a quiet
        # machine and several on a loaded one: so wait on the node, while its process lives,
        # up to a ceiling that only a hung node reaches
        assert _while_alive(proc, client.wait_for_node, CEILING), log.read_text()[-4000:]
        assert _while_alive(proc, lambda t: client.spin_until(
            lambda: len(client.received["/tether/top_force"]) > 20, t), CEILING), \
            log.read_text()[-4000:]
    finally:
        stop(proc)
        client.close()


#: s: how long a test waits on a process that is still running before it calls it hung
CEILING = 900.0


def _while_alive(proc, wait, ceiling):
    """wait(timeout) in 5 s slices until it holds (True), the process exits or the ceiling
    passes (False)."""
    deadline = time.monotonic() + ceiling
    while time.monotonic() < deadline:
        if wait(5.0):
            return True
        if proc.poll() is not None:
            return wait(1.0)
    return False


@pytest.mark.parametrize("body, words", [
    ("    tether.length: \"ten metres\"\n", ("tether.length", "must be a number")),
    ("    tether.lenght: 12.0\n", ("tether.lenght", "no such parameter")),
    ("    method.elements: [20, 0]\n", ("method.elements", "[1, 10000]")),
    ("    tether.length: [1, 2\n", ("cannot start", "params file")),       # not YAML
])
def test_a_bad_parameter_file_is_refused_naming_the_parameter(tmp_path, body, words):
    bad = tmp_path / "bad.yaml"
    bad.write_text("/**:\n  ros__parameters:\n" + body)
    domain = new_domain()
    proc = start_node(domain, params_file=str(bad), log=str(tmp_path / "log"))
    assert proc.wait(timeout=120) == 2
    text = (tmp_path / "log").read_text()
    assert all(w in text for w in words), text
    assert "Traceback" not in text


MISSION = """\
duration: 3.0
tether: {length: 10.0, diameter: 0.001, density: 1780.0, youngs_modulus: 1.3e9}
top:
  trajectory: [[0, 0, 0, 4.0], [2, 0.3, 0, 3.5], [3, 0.3, 0, 3.5]]
bottom: {type: payload, mass: 0.5, volume: 2.0e-4, drag_area: 0.005, drag_coefficient: 1.0}
initial: {shape: equilibrium}
water: {level: 0.0}
air: {wind: [2.0, 0.5, 0.0]}
method: {formulation: vb-vfe, elements: [20, 20], initial_length_a: 4.0, alpha: track, dt: auto}
output: {rate: 100}
"""


def _run(cmd, domain, timeout=300):
    return subprocess.run(cmd, env=node_env(domain), timeout=timeout, capture_output=True,
                          text=True)


def test_a_lockstep_replay_reproduces_the_recording_bit_for_bit(tmp_path):
    """mission_node flies a node in lockstep (recording A); vbvfe-replay sends A's inputs to
    a fresh node in lockstep (recording B): every output message of B equals A's, byte for
    byte.  The mission's wind (sent once, on /wind) has a y component: both nodes go on in
    the spatial model from it (there is no air drag in the node's parameters: the wind does
    not move the line, so that the run stays comparable to the reference)."""
    from vbvfe_ros.io.reader import raw_messages
    mission = tmp_path / "mission.yaml"
    mission.write_text(MISSION)
    lockstep = {**HOVER, "lockstep": True, "real_time_factor": 0.0}
    bags = []
    for name in ("a", "b"):
        domain = new_domain()
        bag = tmp_path / name
        node = start_node(domain, {**lockstep, "record": str(bag)}, log=str(tmp_path / f"{name}.log"))
        if name == "a":
            done = _run([executable("mission_node"), "--ros-args", "-p", f"scenario:={mission}",
                         "-p", "linger:=0.5"], domain)
        else:
            done = _run([executable("vbvfe-replay"), str(bags[0]), "--lockstep"], domain)
        assert done.returncode == 0, done.stdout + done.stderr
        assert stop(node) == 0
        bags.append(bag)
    outputs = ["/tether/nodes", "/tether/tension", "/tether/top_force", "/tether/boundary",
               "/tether/top_pose"]
    a, b = (raw_messages(bag, outputs) for bag in bags)
    assert len(a) > 5 * 300                       # 3.5 s at 100 Hz, five topics
    assert a == b[:len(a)]                        # B may have run on a sample further
    inputs = ["/drone/pose", "/water_level", "/water/current", "/wind"]
    inputs_a, inputs_b = raw_messages(bags[0], inputs), raw_messages(bags[1], inputs)
    assert [m[1:] for m in inputs_a] == [m[1:] for m in inputs_b]
    assert [m[1] for m in inputs_a].count("/wind") == 1
    from vbvfe_ros.io.reader import read_messages
    diag = read_messages(next(bags[1].glob("*.mcap")), ["/diagnostics"])["/diagnostics"]
    values = {kv.key: kv.value for kv in diag[-1][1].status[0].values}
    assert values["dimension"] == "3" and values["wind"] == "2 0.5 0", values
    # a node's recording analyses like a runner's: the applied top from /tether/top_pose
    from vbvfe_ros.analysis.compare import analyse_recording
    summary = analyse_recording(bags[0])["summary"]
    assert summary["eps_star_max"] < 0.05, summary      # % of L, against ANCF 80
    assert summary["top_force_error_max"] < 0.05 * 3.0, summary


def test_lowering_the_drone_into_the_water_makes_body_b_appear(session):
    """The shipped scene: the drone 12 m above the water, the payload 2 m above it (one body
    in air).  A client lowers the drone at 0.5 m/s to 6 m (in lockstep): body B is born at
    the bottom when the payload enters, and the junction then follows the water line."""
    _, client, start = session

    def send(k, t0):                           # 12 m -> 6 m at 0.5 m/s, then 3 s of hover
        t = t0 + 0.02 * k
        client.pose(0.0, max(12.0 - 0.5 * (t - t0), 6.0), stamp=t)
        return lambda: client.sim_time() >= t - 1e-9

    start({"lockstep": True, "top.fixed": [0.0, 0.0, 12.0]}, first=lambda t0: send(1, t0))
    t0 = client.first_time()
    for k in range(2, 751):
        assert client.spin_until(send(k, t0), 10.0)
    # the markers of the last sample (published after its /clock)
    assert client.spin_until(lambda: client.received["/tether/markers"] and _time(
        client.received["/tether/markers"][-1].markers[0].header) >= client.sim_time() - 1e-6,
        10.0)
    b = np.array([m.data for m in client.received["/tether/boundary"]])
    assert b[0, 1] == 0.0 and b[0, 0] == pytest.approx(10.0)      # one body, all in air
    born = np.nonzero(b[:, 1] > 0)[0]
    assert len(born) and np.all(b[born[0]:, 1] > 0)              # born once, and it stays
    la, lb = b[-1, :2]
    assert la == pytest.approx(6.0, abs=0.03) and la + lb == pytest.approx(10.0)
    junction = [m for m in client.received["/tether/markers"][-1].markers if m.id == 2][0]
    assert junction.action == 0 and abs(junction.pose.position.z) < 0.01
    assert np.isfinite(_force_z(client.received["/tether/top_force"])).all()


# --- the winch ----------------------------------------------------------------------------
#: the drone 8 m above the water with 4 m of line out (the payload in air, 4 m above it)
WINCH = {"top.fixed": [0.0, 0.0, 8.0], "tether.length": 4.0, "winch.max_speed": 1.0,
         "winch.max_acceleration": 0.5}


def test_winch_commands_over_dds_pay_out_bad_ones_are_counted_and_silence_holds_the_drum(
        session, tmp_path):
    """winch/speed_cmd at 0.6 m/s: /winch/state (JointState "winch") ramps at no more than
    max_acceleration to 0.6 m/s and its length grows; NaN and 30 m/s are rejected and
    counted; the commander falls silent: after winch.command_timeout the drum stops and
    holds.  The recording holds every command as received (the rejected ones too),
    /winch/state for every sample and the clamps as /winch/events, and rosbags reads them."""
    from pathlib import Path

    from rosbags.highlevel import AnyReader
    _, client, start = session
    bag = tmp_path / "winch"
    # a timeout of 2 s: on a loaded machine this client can stall for over 0.5 s between its
    # 20 Hz commands, and the node then rightly saw a silence before the one asked for
    proc = start({**WINCH, "real_time_factor": 1.0, "record": str(bag),
                  "diagnostics_rate": 10.0, "winch.command_timeout": 2.0})
    assert client.deliver(lambda: client.winch(0.6),
                          lambda: _counts(client).get("winch_command.accepted", 0) >= 1, 30.0)
    client.winch(float("nan"))
    client.winch(30.0)
    end = time.monotonic() + 60.0                 # commands at ~20 Hz until the drum is at 0.6
    while time.monotonic() < end and not (
            client.received["/winch/state"]
            and client.received["/winch/state"][-1].velocity[0] == pytest.approx(0.6)):
        client.winch(0.6)
        client.spin(0.05)
    counts = _counts(client)
    assert counts["winch_command.non_finite"] == 1 and counts["winch_command.absurd"] == 1
    # silence (2 s): the command is set to 0 and the drum brakes to rest at 0.5 m/s^2 (1.2 s)
    assert client.spin_until(lambda: _counts(client)["winch_command.silent"] == 1 and
                             client.received["/winch/state"][-1].velocity[0] == 0.0, 60.0), \
        _counts(client)
    t_rest = _time(client.received["/winch/state"][-1].header)
    assert client.spin_until(lambda: client.sim_time() > t_rest + 1.0, 30.0)
    states = client.received["/winch/state"]
    assert {tuple(m.name) for m in states} == {("winch",)}
    t = np.array([_time(m.header) for m in states])
    length = np.array([m.position[0] for m in states])
    speed = np.array([m.velocity[0] for m in states])
    assert np.all(np.abs(np.diff(speed)) <= 0.5 * np.diff(t) + 1e-9)     # within the drive's
    assert speed.max() == pytest.approx(0.6, abs=1e-12) and speed.min() >= 0.0
    assert length[-1] > 4.0 + 0.6 and np.all(np.diff(length) >= -1e-12)
    held = t > t_rest
    assert held.sum() > 10 and np.ptp(length[held]) < 1e-12 and np.all(speed[held] == 0.0)
    assert [e.data.split(" ", 2)[1] for e in client.received["/winch/events"]].count(
        "max_acceleration") >= 1
    diag = client.diagnostics()
    assert diag["winch_command"] == "0" and diag["internal_errors"] == "0"
    assert float(diag["winch_length_out"]) == pytest.approx(length[-1], abs=1e-5)
    received = sum(v for k, v in _counts(client).items()
                   if k.startswith("winch_command.") and k != "winch_command.silent")
    assert stop(proc, signal.SIGINT) == 0
    seen = {}
    with AnyReader([Path(bag)]) as reader:
        for con, log_ns, raw in reader.messages():
            seen.setdefault(con.topic, []).append((log_ns, reader.deserialize(raw, con.msgtype)))
    commands = [m.data for _, m in seen["/winch/speed_cmd"]]
    assert len(commands) == received                      # every one, as received
    assert 30.0 in commands and any(math.isnan(c) for c in commands)
    assert len(seen["/winch/state"]) == len(seen["/tether/nodes"])
    recorded = np.array([m.position[0] for _, m in seen["/winch/state"]])
    assert np.all(np.diff(recorded) >= -1e-12) and recorded[-1] == pytest.approx(length[-1])
    for log_ns, event in seen["/winch/events"]:
        t_event, kind, text = event.data.split(" ", 2)
        assert log_ns == round(float(t_event) * 1e9) and kind in (
            "max_speed", "max_acceleration", "min_length", "max_length") and text


WINCH_MISSION = """\
duration: 3.0
tether: {length: 4.0, diameter: 0.001, density: 1780.0, youngs_modulus: 1.3e9}
top:
  trajectory: [[0, 0, 0, 8.0], [3, 0.3, 0, 8.0]]
bottom: {type: payload, mass: 0.5, volume: 2.0e-4, drag_area: 0.005, drag_coefficient: 1.0}
initial: {shape: equilibrium}
water: {level: 0.0}
winch:
  speed: [[0, 0], [0.5, 0], [0.7, 0.8], [1.8, 0.8], [2.0, -0.5]]
  max_speed: 1.0
  max_acceleration: 2.0
method: {formulation: vb-vfe, elements: [20, 20], alpha: track, dt: auto}
output: {rate: 100}
"""


def test_a_lockstep_replay_sends_the_winch_commands_back_and_the_drum_repeats(tmp_path):
    """mission_node flies a winch.speed table (it sends winch/speed_cmd before each pose) to a
    node in lockstep (recording A); vbvfe-replay sends A's inputs, the speed commands among
    them, to a fresh node (recording B): the same commands reach it, and /winch/state,
    /winch/events and the tether topics repeat A's byte for byte."""
    from vbvfe_ros.io.reader import raw_messages, winch_track
    mission = tmp_path / "mission.yaml"
    mission.write_text(WINCH_MISSION)
    lockstep = {**WINCH, "winch.max_acceleration": 2.0, "lockstep": True,
                "real_time_factor": 0.0}
    bags = []
    for name in ("a", "b"):
        domain = new_domain()
        bag = tmp_path / name
        node = start_node(domain, {**lockstep, "record": str(bag)},
                          log=str(tmp_path / f"{name}.log"))
        if name == "a":
            done = _run([executable("mission_node"), "--ros-args", "-p", f"scenario:={mission}",
                         "-p", "linger:=0.5"], domain)
        else:
            done = _run([executable("vbvfe-replay"), str(bags[0]), "--lockstep"], domain)
        assert done.returncode == 0, done.stdout + done.stderr
        assert stop(node) == 0
        bags.append(bag)
    inputs = ["/drone/pose", "/water_level", "/winch/speed_cmd"]
    inputs_a, inputs_b = raw_messages(bags[0], inputs), raw_messages(bags[1], inputs)
    assert [m[1:] for m in inputs_a] == [m[1:] for m in inputs_b]
    commands = [m for m in inputs_a if m[1] == "/winch/speed_cmd"]
    assert len(commands) > 300                            # one a sample, 3.5 s at 100 Hz
    outputs = ["/tether/nodes", "/tether/tension", "/tether/boundary", "/winch/state",
               "/winch/events"]
    a, b = (raw_messages(bag, outputs) for bag in bags)
    assert len(a) > 4 * 300
    assert a == b[:len(a)]                                # B may have run on a sample further
    track = winch_track(bags[0])
    # the table's 0.8 m/s (reached at 2 m/s^2), then -0.5 m/s: out and in again
    assert track["payout_speed"].max() == pytest.approx(0.8, abs=1e-9)
    assert track["payout_speed"][-1] == pytest.approx(-0.5, abs=1e-9)
    assert track["length_out"].max() > 4.0 + 0.8
    assert {kind for _, kind, _ in track["events"]} >= {"max_acceleration"}


WET_MISSION = """\
duration: 12.0
tether: {length: 3.0, diameter: 0.001, density: 1780.0, youngs_modulus: 1.3e9}
top:
  trajectory: [[0, 0, 0, 4.0], [12, 0.5, 0, 4.0]]
bottom: {type: payload, mass: 0.5, volume: 2.0e-4, drag_area: 0.005, drag_coefficient: 1.0}
initial: {shape: equilibrium}
water: {level: 0.0}
winch:
  speed: [[0, 0], [1.0, 0], [1.5, 0.5], [4.5, 0.5], [5.0, 0], [7.0, 0], [7.5, -0.5],
          [10.5, -0.5], [11.0, 0]]
  max_speed: 1.0
  max_acceleration: 1.0
method: {formulation: vb-vfe, elements: [20, 20], alpha: track, dt: auto}
output: {rate: 100}
"""


def test_vbvfe_fly_flies_a_winch_mission_and_says_the_peak_tension_and_when_it_was_wet(
        tmp_path):
    """vbvfe-fly on a winch mission: the drone holds 4 m over the water with 3 m of line out
    (the sampler 1 m above the water); the winch lowers it 1.75 m, holds, and reels it back.
    The node gets the mission's scene (3 m of line, the winch's limits) over its parameter
    file; the printout gives the peak tension at the drum and the wet span, which is when
    the drum's length out (plus the line's stretch) exceeds the 4 m down to the water."""
    from vbvfe_ros.model.winch import profile_at
    mission = tmp_path / "wet.yaml"
    mission.write_text(WET_MISSION)
    out = tmp_path / "flight"
    domain = new_domain()
    done = subprocess.run([executable("vbvfe-fly"), "--scenario", str(mission), "--out",
                           str(out), "--domain-id", str(domain)], env=node_env(domain),
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout + done.stderr
    m = re.search(r"^line: peak tension (\d+\.\d+) N at t = (\d+\.\d+) s, length out "
                  r"(\d+\.\d+)-(\d+\.\d+) m.*\|  sampler wet: (\d+\.\d+)-(\d+\.\d+) s",
                  done.stdout, re.M)
    assert m, done.stdout + done.stderr
    peak, _, shortest, longest, wet0, wet1 = map(float, m.groups())
    assert (shortest, longest) == (3.0, 4.75)
    # at least the payload's and the line's weight in air (4.95 N); the braking of the drum
    # (1 m/s^2 on 0.5 kg) rings on top of it
    assert 4.9 < peak < 7.0
    # when the length out passes 4 m plus the stretch (EA = 1021 N, ~5 N: 2 cm)
    from vbvfe_ros.scenario import load_scenario
    from vbvfe_ros.scene import winch_plan
    rows, _ = winch_plan(load_scenario(mission))
    t = np.linspace(0.0, 12.0, 120001)
    deep = profile_at(rows, t)[0] > 4.0 - 0.02
    assert wet0 == pytest.approx(t[deep][0], abs=0.1) and wet1 == pytest.approx(t[deep][-1],
                                                                                  abs=0.1)
    from vbvfe_ros.node.fly import summarize
    s = summarize(out)
    assert s["wet_spans"] == [(pytest.approx(wet0, abs=0.006), pytest.approx(wet1, abs=0.006))]
    assert s["finite"] and s["t_end"] > 12.0


# --- names, namespaces and frames ---------------------------------------------------------
def test_two_nodes_in_two_namespaces_run_side_by_side_on_one_domain(tmp_path):
    """The node's topic names are relative: `-r __ns:=/uav1` moves them all but /clock and
    /diagnostics.  Two nodes (payloads of 0.5 and 1 kg) in /uav1 and /uav2 on one domain: each
    one's top force arrives on its own name with its own value, nothing on the root names, an
    input sent to one namespace reaches that node alone, and each node's /diagnostics status
    names it."""
    domain = new_domain()
    client = Client(domain)
    masses = {"/uav1": 0.5, "/uav2": 1.0}
    procs = []
    try:
        for ns, mass in masses.items():
            client.listen(ns, "/tether/top_force")
            client.listen(ns, "/tether/top_pose")
            procs.append(start_node(domain, {**HOVER, "bottom.mass": mass, "diagnostics_rate": 5.0},
                                    log=str(tmp_path / f"{ns[1:]}.log"),
                                    ros_args=("-r", f"__ns:={ns}")))
        names = {ns: f"{ns[1:]}/sim_node: tether simulation" for ns in masses}

        def running():
            return (all(len(client.received[f"{ns}/tether/top_force"]) > 20 for ns in masses)
                    and all(client.diagnostics(n) for n in names.values()))
        assert client.spin_until(running, 120.0), (
            {topic: len(msgs) for topic, msgs in client.received.items()},
            {p.name: p.read_text()[-2000:] for p in tmp_path.glob("*.log")})
        assert client.received["/clock"]                          # /clock stays absolute
        for topic in Client.OUTPUTS:                              # the rest moved
            if topic not in ("/clock", "/diagnostics"):
                assert not client.received[topic], f"something on {topic} at the root"
        for ns, mass in masses.items():
            late = _force_z(client.received[f"{ns}/tether/top_force"][-10:])
            expected = hover_top_force(configure({**HOVER, "bottom.mass": mass}).values, 4.0)
            assert abs(late.mean() / expected - 1) < 0.03, (ns, late.mean(), expected)
        # a pose for /uav1 moves /uav1's top alone, a water level for /uav2 reaches /uav2 alone
        pose1, water2 = client.publisher("/uav1/drone/pose"), client.publisher("/uav2/water_level")

        def top_x(ns):
            return client.received[f"{ns}/tether/top_pose"][-1].pose.position.x
        assert client.deliver(lambda: client.pose(0.05, 4.0, pub=pose1),
                              lambda: abs(top_x("/uav1") - 0.05) < 1e-3, 60.0)
        assert client.deliver(lambda: client.water(0.0, pub=water2), lambda: int(
            client.diagnostics(names["/uav2"])["input.water_level.accepted"]) >= 1, 60.0)
        seen = len(client.received["/diagnostics"])
        assert client.spin_until(lambda: any(m.status[0].name == names["/uav1"] for m in
                                             client.received["/diagnostics"][seen:]), 30.0)
        d1, d2 = client.diagnostics(names["/uav1"]), client.diagnostics(names["/uav2"])
        assert int(d1["input.pose.accepted"]) >= 1 and d2["input.pose.accepted"] == "0"
        assert d1["input.water_level.accepted"] == "0"
        assert top_x("/uav2") == 0.0
    finally:
        for p in procs:
            stop(p)
        client.close()


def test_a_pose_in_another_frame_is_rejected_counted_and_logged_once(session, tmp_path):
    """frame_id odom: poses stamped in `world` are rejected (input.pose.wrong_frame), the
    first one logged; poses in `odom` or without a frame are flown."""
    _, client, start = session
    proc = start({"frame_id": "odom", "diagnostics_rate": 10.0})
    assert client.spin_until(lambda: client.diagnostics() is not None, 60.0)
    # the first pose, sent until the node has it: in no frame at all
    assert client.deliver(lambda: client.pose(0.0, 4.0, frame_id=""),
                          lambda: _counts(client)["pose.accepted"] >= 1, 60.0)
    for _ in range(5):
        client.pose(0.3, 4.0, frame_id="world")
    assert client.spin_until(lambda: _counts(client)["pose.wrong_frame"] == 5, 60.0), \
        _counts(client)
    accepted = _counts(client)["pose.accepted"]
    assert client.received["/tether/top_pose"][-1].pose.position.x == pytest.approx(0.0, abs=1e-9)
    client.pose(0.05, 4.0, frame_id="odom")
    assert client.spin_until(
        lambda: abs(client.received["/tether/top_pose"][-1].pose.position.x - 0.05) < 1e-3
        and _counts(client)["pose.accepted"] == accepted + 1, 60.0), _counts(client)
    assert _counts(client)["pose.wrong_frame"] == 5
    assert client.received["/tether/nodes"][-1].header.frame_id == "odom"
    assert client.diagnostics()["internal_errors"] == "0"
    assert stop(proc) == 0
    log = (tmp_path / "node.log").read_text()
    lines = [line for line in log.splitlines() if "wrong frame" in line]
    assert len(lines) == 1 and "'world'" in lines[0] and "'odom'" in lines[0], log


# --- first start -------------------------------------------------------------------------
def _wait_for_text(path, text, proc, timeout):
    """Until `text` is in the file at `path` (a log); False if `proc` ended or time ran out."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if path.exists() and text in path.read_text():
            return True
        if proc.poll() is not None:
            return path.exists() and text in path.read_text()
        time.sleep(0.2)
    return False


@pytest.mark.slow
def test_a_cold_start_says_it_compiles_stops_at_sigint_and_a_warm_start_does_not_compile(
        tmp_path, monkeypatch):
    """An empty on-disk numba cache (NUMBA_CACHE_DIR): the node logs a line before it
    compiles; SIGINT then stops it at once (no minute of compiling first), the recording it
    began finished.  The next start compiles, with a line saying how long it took; the one
    after loads everything from the cache and says nothing of compiling."""
    from vbvfe_ros import __version__
    domain = new_domain()
    # start_node's environment is this process's
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba_cache"))
    log = tmp_path / "a.log"
    proc = start_node(domain, {**HOVER, "record": str(tmp_path / "bag")}, log=str(log))
    assert _wait_for_text(log, "compiling the numba kernels", proc, 300.0), log.read_text()
    asked = time.monotonic()
    assert stop(proc, signal.SIGINT, timeout=60) == 0, log.read_text()
    assert time.monotonic() - asked < 30.0
    text = log.read_text()
    assert "stopped while starting" in text and "recording finished" in text, text
    assert "Traceback" not in text
    assert (tmp_path / "bag" / "metadata.yaml").is_file()
    runs = {}
    for name in ("b", "c"):
        log = tmp_path / f"{name}.log"
        proc = start_node(domain, HOVER, log=str(log))
        try:
            # the start-up line comes after the kernels are ready
            assert _wait_for_text(log, f"sim_node {__version__}:", proc, 600.0), \
                log.read_text()
        finally:
            assert stop(proc) == 0
        runs[name] = log.read_text()
    assert "compiling the numba kernels" in runs["b"], runs["b"]
    assert re.search(r"numba kernels compiled in \d+\.\d s \(\d+ functions\)", runs["b"])
    assert "compiling" not in runs["c"] and "compiled" not in runs["c"], runs["c"]


# --- Ctrl-C on vbvfe-fly ------------------------------------------------------------------
LONG_MISSION = MISSION.replace("duration: 3.0", "duration: 600.0").replace(
    "[3, 0.3, 0, 3.5]]", "[600, 0.3, 0, 3.5]]")


def test_ctrl_c_on_vbvfe_fly_prints_what_was_flown_and_where_the_recording_is(tmp_path):
    """vbvfe-fly on a 600 s mission, interrupted as a terminal's Ctrl-C does (SIGINT to its
    process group) once the recording has samples: it stops both nodes, and prints the
    summary of what was flown and where the recording is; no traceback anywhere."""
    mission = tmp_path / "long.yaml"
    mission.write_text(LONG_MISSION)
    params = tmp_path / "params.yaml"                 # the shipped file, the drone at 4 m
    params.write_text(open(os.path.join(ROOT, "config", "sim_node.yaml")).read().replace(
        "top.fixed: [0.0, 0.0, 12.0]", "top.fixed: [0.0, 0.0, 4.0]"))
    out = tmp_path / "flight"
    domain = new_domain()
    # as from a terminal: SIGINT at its default (a test run started in the background of a
    # shell without job control ignores SIGINT, and a process inherits that: vbvfe-fly then
    # never saw the Ctrl-C, the test waited 120 s and the nodes ran on)
    fly = subprocess.Popen([executable("vbvfe-fly"), "--scenario", str(mission), "--params",
                            str(params), "--out", str(out), "--domain-id", str(domain)],
                           env=node_env(domain), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True, start_new_session=True,
                           preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        import yaml

        def samples():
            try:
                meta = yaml.safe_load((out / "metadata.yaml").read_text())
                return meta["rosbag2_bagfile_information"]["message_count"]
            except (OSError, TypeError, KeyError, yaml.YAMLError):
                return 0
        end = time.monotonic() + 180.0
        while samples() < 1000 and fly.poll() is None and time.monotonic() < end:
            time.sleep(0.2)
        assert fly.poll() is None and samples() >= 1000, samples()
        os.killpg(fly.pid, signal.SIGINT)                 # what Ctrl-C in a terminal does
        stdout, stderr = fly.communicate(timeout=120)
    finally:
        if fly.poll() is None:
            # its nodes run in sessions of their own: killed too, or they fly on and publish
            # into the next run that takes this domain
            nodes = [int(p) for task in os.listdir(f"/proc/{fly.pid}/task")
                     for p in open(f"/proc/{fly.pid}/task/{task}/children").read().split()]
            os.killpg(fly.pid, signal.SIGKILL)
            fly.wait()
            for pid in nodes:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
    assert fly.returncode == 130, stdout + stderr
    assert "Traceback" not in stdout + stderr, stdout + stderr
    assert "context is invalid" not in stderr, stderr     # mission_node's last line went out
    m = re.search(r"^interrupted: recording: (\S+)  \|  t = (\d+\.\d+) s in .* peak top force "
                  r"(\d+\.\d+) N", stdout, re.M)
    assert m, stdout + stderr
    assert m.group(1) == str(out) and float(m.group(2)) > 0.5
    assert float(m.group(3)) > 1.0                       # the payload hangs on it
    assert "recording finished" in stderr                # sim_node closed the bag itself
    from vbvfe_ros.node.fly import summarize
    assert summarize(out)["t_end"] == pytest.approx(float(m.group(2)), abs=0.01)
