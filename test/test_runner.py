"""The headless runner: a scenario file in, an MCAP file that a third-party reader opens out."""
import dataclasses
import math
import os
import re
import signal
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest
import yaml
from rosbags import highlevel, typesys

from vbvfe_ros import runner
from vbvfe_ros.io import TruncatedRecordingWarning, read_messages, read_metadata, tether_arrays
from vbvfe_ros.scenario import load_scenario, parse_scenario
from vbvfe_ros.simulation import Simulation

MODEL1 = "config/scenarios/model1_vbvfe_alpha0.1.yaml"

TOPICS = {"/tether/nodes": "geometry_msgs/msg/PoseArray",
          "/tether/tension": "std_msgs/msg/Float64MultiArray",
          "/tether/top_force": "geometry_msgs/msg/WrenchStamped",
          "/tether/boundary": "std_msgs/msg/Float64MultiArray",
          "/tether/bodies": "std_msgs/msg/Float64MultiArray",
          "/tether/top_pose": "geometry_msgs/msg/PoseStamped",      # the top as applied
          "/winch/state": "sensor_msgs/msg/JointState"}             # the drum (locked here)


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    d = tmp_path_factory.mktemp("run")
    scenario = yaml.safe_load(open("config/scenarios/model1_vbvfe_alpha0.2.yaml"))
    scenario["duration"] = 0.05
    scenario["output"]["rate"] = 1000
    src = d / "short.yaml"
    src.write_text(yaml.safe_dump(scenario))
    out = d / "short.mcap"
    assert runner.main([ "run", str(src), "--out", str(out)]) == 0
    return out, load_scenario(src)


def test_every_topic_decodes_with_rosbags_and_has_one_message_per_sample(recording):
    path, scenario = recording
    expected = round(scenario.duration * scenario.output.rate) + 1     # t = 0 .. duration
    typestore = typesys.get_typestore(typesys.Stores.ROS2_JAZZY)
    seen = {}
    with highlevel.AnyReader([path], default_typestore=typestore) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == TOPICS
        for conn, log_ns, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            seen.setdefault(conn.topic, []).append((log_ns, msg))
    for topic, msgs in seen.items():
        assert len(msgs) == expected, topic
        assert [t for t, _ in msgs] == [round(i * 1e6) for i in range(expected)]
    nodes = seen["/tether/nodes"][-1][1]
    assert nodes.header.frame_id == "world"
    assert len(nodes.poses) == 41                                     # junction once
    # the pendulum is inextensible to 1e-3: every node within its arc length of the pivot
    r = np.array([[p.position.x, p.position.y, p.position.z] for p in nodes.poses])
    assert np.all(r[:, 1] == 0.0)
    assert abs(np.linalg.norm(r[-1]) - 10.0) < 1e-2
    boundary = seen["/tether/boundary"][-1][1]
    assert ([d.label for d in boundary.layout.dim]
            == ["L_A,L_B,alpha,sigma_star,dt,junction_offset,length_out,payout_speed"])
    la, lb, alpha, sigma, dt, offset, length_out, payout_speed = boundary.data
    assert offset == 0.0                         # no water: the model's media do not part
    assert (length_out, payout_speed) == (10.0, 0.0)       # no winch: the drum locked
    for _, state in seen["/winch/state"]:
        assert list(state.name) == ["winch"]
        assert (list(state.position), list(state.velocity)) == ([10.0], [0.0])
    assert "/winch/events" not in seen                     # a locked drum never clamps
    assert la == pytest.approx(5.0 + 0.2 * 0.05) and lb == pytest.approx(5.0 - 0.2 * 0.05)
    assert alpha == 0.2
    # Eq. (26) with the shorter body B: σ* = α_s² t / (√(L g) L_s)
    assert sigma == pytest.approx(0.2 ** 2 * 0.05 / (math.sqrt(10 * 9.81) * lb), rel=1e-9)
    # released unstretched: no pull at t = 0; afterwards the pull on the pivot runs along the
    # first element, up to the inertia of the half element at the pivot (axial waves make it
    # swing between tension and compression)
    weight = 1780.0 * math.pi * 1e-6 / 4 * 10.0 * 9.81
    forces = [m.wrench.force for _, m in seen["/tether/top_force"]]
    assert math.hypot(forces[0].x, forces[0].z) < 0.01 * weight
    for (_, f), (_, n) in zip(seen["/tether/top_force"][5:], seen["/tether/nodes"][5:]):
        f = np.array([f.wrench.force.x, f.wrench.force.z])
        d = np.array([n.poses[1].position.x - n.poses[0].position.x,
                      n.poses[1].position.z - n.poses[0].position.z])
        assert abs(f[0] * d[1] - f[1] * d[0]) < 0.1 * np.linalg.norm(f) * np.linalg.norm(d)   # + inertia of the first half element

def test_orientation_is_along_the_tangent_and_metadata_holds_the_scenario(recording):
    path, scenario = recording
    arr = tether_arrays(path)
    t = np.asarray(arr["t"])
    assert t[-1] == pytest.approx(scenario.duration)
    meta = read_metadata(path)
    assert "scenario" in meta and "run" in meta
    assert meta["run"]["status"] == "ok"
    # initial straight line at 30°: orientation x axis along (sin 30°, 0, -cos 30°)
    typestore = typesys.get_typestore(typesys.Stores.ROS2_JAZZY)
    with highlevel.AnyReader([path], default_typestore=typestore) as reader:
        conn = [c for c in reader.connections if c.topic == "/tether/nodes"]
        _, _, raw = next(reader.messages(connections=conn))
        pose = reader.deserialize(raw, conn[0].msgtype).poses[3]
    qx, qy, qz, qw = (pose.orientation.x, pose.orientation.y, pose.orientation.z,
                      pose.orientation.w)
    # rotate x̂ by the quaternion
    xhat = np.array([1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + qw * qz), 2 * (qx * qz - qw * qy)])
    np.testing.assert_allclose(xhat, [0.5, 0.0, -math.sqrt(3) / 2], atol=1e-12)


def test_bad_scenario_stops_with_the_key_named(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open("config/scenarios/model1_ancf.yaml").read().replace("length: 10.0", "length: -10.0"))
    assert runner.main(["run", str(bad), "--out", str(tmp_path / "x.mcap")]) == 2
    assert "tether.length" in capsys.readouterr().err
    assert not (tmp_path / "x.mcap").exists()


def test_tracking_scenario_puts_the_junction_on_the_water_line(tmp_path):
    out = tmp_path / "track.mcap"
    assert runner.main(["run", "config/scenarios/hanging_payload_tracking.yaml",
                        "--out", str(out)]) == 0
    arr = tether_arrays(out)
    scenario = load_scenario("config/scenarios/hanging_payload_tracking.yaml")
    n_a = scenario.method.elements[0]
    t = np.asarray(arr["t"])
    junction_z = arr["nodes"][:, n_a, 2]
    assert len(t) > 100
    # the junction starts on the water line of the initial (stretched) state, not on the
    # straight guess 1.5 m above it, and stays there
    assert np.abs(junction_z - scenario.water.level).max() < 1e-3


def _scenario_file(tmp_path, name="scenario.yaml", **changes):
    """model I (VB-VFE, α = 0.1) with top-level or 'section.key' changes, as a file."""
    d = load_scenario(MODEL1).to_dict()
    for dotted, value in changes.items():
        *section, key = dotted.split("__")
        (d[section[0]] if section else d)[key] = value
    path = tmp_path / name
    path.write_text(yaml.safe_dump(d))
    return path


def _cli(*args, timeout=120):
    return subprocess.run([sys.executable, "-m", "vbvfe_ros.runner", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


def _read_whole(path):
    """Every message of a recording, refusing one that is not finished (truncated)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", TruncatedRecordingWarning)
        return read_messages(path)


@pytest.mark.parametrize("changes, key, fragment", [
    ({"tether__youngs_modulus": 1e20}, "tether.youngs_modulus", "[1e5, 1e12] Pa"),
    ({"method__elements": [100000, 100000]}, "method.elements", "at most 2000 elements"),
    ({"tether__diameter": 1e-12}, "tether.diameter", "[1e-5, 1] m"),
    ({"method__alpha": -1.5}, "method.alpha", "below 0 (body A vanishes) at t = 3.33333 s"),
    ({"method__alpha": [[0, 0.1], [1.0, 3.0]]}, "method.alpha",
     "above tether.length (body B vanishes) at t = 2.63333 s"),
], ids=["E-1e20", "200000-elements", "D-1e-12", "alpha-constant", "alpha-table"])
def test_absurd_input_stops_the_cli_with_one_line_naming_the_key(tmp_path, changes, key,
                                                                 fragment):
    src = _scenario_file(tmp_path, **changes)
    out = tmp_path / "x.mcap"
    proc = _cli("run", src, "--out", out)
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"vbvfe-sim: {src}: {key}: ")
    assert fragment in lines[0]
    assert not out.exists()


def test_a_vanished_body_is_named_with_its_time(tmp_path, monkeypatch, capsys):
    """Validation keeps α from taking L_A off the tether; a scenario built past it (as an
    in-process caller can) shows what the runner says when the model reports a vanished
    body: body A, 1 element, reaches L_A = 0 at t = 0.0202 s between two samples."""
    valid = parse_scenario(load_scenario(MODEL1).to_dict() | {
        "duration": 0.01, "gravity": 0.0, "output": {"rate": 100.0},
        "method": load_scenario(MODEL1).to_dict()["method"] | {
            "elements": [1, 20], "initial_length_a": 0.0101, "alpha": -0.5,
            "dimensionless": False}})
    scenario = dataclasses.replace(
        valid, duration=1.0, output=dataclasses.replace(valid.output, rate=1.0),
        tether=dataclasses.replace(valid.tether, youngs_modulus=1e4))
    monkeypatch.setattr(runner, "load_scenario", lambda path: scenario)
    out = tmp_path / "vanish.mcap"
    assert runner.main(["run", "unused.yaml", "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    stop = re.search(r"stopped early at t = ([0-9.e+-]+) s: body A \(from the top\) vanished "
                     r"\(L_A = (\S+) m", err)
    assert stop, err
    assert 0.0202 <= float(stop.group(1)) < 0.0203 and float(stop.group(2)) <= 0.0
    assert "method.alpha" in err
    assert read_metadata(out)["run"]["status"] == "body vanished"


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_inside_a_long_stepping_call_stops_the_run_there(tmp_path, monkeypatch,
                                                                   capsys, sig):
    """The compiled loop hands control back to Python now and then; a signal seen there ends
    the run at once (not when the batch is done), after the samples already recorded."""
    stand_in = {"calls": 0, "signalled": None}

    class SlowSecondBatch(Simulation):
        def advance(self, sample_times):
            stand_in["calls"] += 1
            if stand_in["calls"] == 2:            # a call that would run for ever
                stand_in["signalled"] = time.monotonic()
                os.kill(os.getpid(), sig)
                give_up = time.monotonic() + 30.0
                while time.monotonic() < give_up:
                    time.sleep(0.01)              # Python gets control back, as from numba
            return super().advance(sample_times)

    monkeypatch.setattr(runner, "Simulation", SlowSecondBatch)
    ignore = lambda signum, frame: None           # noqa: E731
    before_int = signal.getsignal(signal.SIGINT)      # what main must put back (a test run
    # before this one in the same process may have left it other than Python's default)
    before = signal.signal(signal.SIGTERM, ignore)    # were main to install none: no kill
    try:
        src = _scenario_file(tmp_path, duration=2.0)
        out = tmp_path / "stopped.mcap"
        rc = runner.main(["run", str(src), "--out", str(out)])
        waited = time.monotonic() - stand_in["signalled"]
        assert signal.getsignal(signal.SIGTERM) is ignore            # restored by main
    finally:
        signal.signal(signal.SIGTERM, before)
    assert rc == 128 + sig
    assert waited < 10.0                          # not the 30 s the call would have taken
    assert signal.getsignal(signal.SIGINT) is before_int                   # restored
    err = capsys.readouterr().err
    assert f"stopped by {signal.Signals(sig).name} at t = 0.5 s" in err
    msgs = _read_whole(out)
    t_ns = [t for t, _ in msgs["/tether/nodes"]]
    assert t_ns == [round(i * 1e6) for i in range(runner.BATCH + 1)]   # the first batch, whole
    meta = read_metadata(out)["run"]
    assert meta["status"] == "interrupted" and meta["signal"] == signal.Signals(sig).name


def test_a_run_that_fails_still_finishes_its_file(tmp_path, monkeypatch):
    """An error out of the model (not a signal) passes through, and the file it leaves is
    finished, with every sample recorded before it."""
    class FailingSecondBatch(Simulation):
        calls = 0

        def advance(self, sample_times):
            FailingSecondBatch.calls += 1
            if FailingSecondBatch.calls == 2:
                raise RuntimeError("the model broke")
            return super().advance(sample_times)

    monkeypatch.setattr(runner, "Simulation", FailingSecondBatch)
    out = tmp_path / "failed.mcap"
    with pytest.raises(RuntimeError, match="the model broke"):
        runner.run_scenario(load_scenario(_scenario_file(tmp_path, duration=2.0)), out)
    assert len(_read_whole(out)["/tether/nodes"]) == runner.BATCH + 1


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_an_interrupted_run_leaves_a_complete_recording(tmp_path, sig):
    """`vbvfe-sim run` in its own process, stopped by a signal while it runs: exit code
    128 + the signal's number, one line saying where it stopped, and a finished file that
    holds every sample up to there."""
    src = _scenario_file(tmp_path, "long.yaml", duration=600.0,   # far longer than the test
                         method__alpha=0.0)        # (α = 0.1 would take L_A off at 50 s)
    out = tmp_path / "long.mcap"
    proc = subprocess.Popen([sys.executable, "-m", "vbvfe_ros.runner", "run", str(src),
                             "--out", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 120
        while ((not out.exists() or out.stat().st_size < 200_000) and proc.poll() is None
               and time.monotonic() < deadline):
            time.sleep(0.1)
        assert proc.poll() is None and out.stat().st_size >= 200_000, "the run never grew"
        proc.send_signal(sig)
        stdout, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 128 + sig, err
    stop = re.fullmatch(rf"vbvfe-sim: stopped by {signal.Signals(sig).name} at t = (\S+) s; "
                        rf"{re.escape(str(out))} is complete up to there\n", err)
    assert stop, err
    assert "status interrupted" in stdout
    meta = read_metadata(out)
    assert meta["run"]["status"] == "interrupted"            # the file was finished
    msgs = _read_whole(out)
    n = len(msgs["/tether/nodes"])
    assert n > 10 and int(meta["run"]["samples"]) == n
    for topic, messages in msgs.items():                     # every sample whole
        assert [t for t, _ in messages] == [round(i * 1e6) for i in range(n)], topic
    assert float(stop.group(1)) == pytest.approx((n - 1) / 1000.0, abs=1e-9)


WINCH_SCENE = """\
duration: 3.5
tether: {length: 2.0, diameter: 0.001, density: 1780.0, youngs_modulus: 1.3e9}
top: {fixed: [0.0, 0.0, 8.0]}
bottom: {type: payload, mass: 0.5, volume: 2.0e-4, drag_area: 0.005, drag_coefficient: 1.0}
initial: {shape: equilibrium}
water: {level: 0.0}
winch:
  speed: [[0, 0], [0.2, 0], [0.4, 2.0], [2.6, 2.0], [2.8, 0]]
  max_speed: 1.0
  max_acceleration: 2.0
method: {formulation: vb-vfe, elements: [5, 5], alpha: track, dt: auto}
output: {rate: 100}
"""


def test_the_runner_records_the_drum_at_every_sample_and_its_clamps_at_their_times(tmp_path):
    """A winch pays 2.5 m out to 4.5 m (its command ramps faster than max_acceleration and
    beyond max_speed): /winch/state at every sample is the drum's profile (length out, payout
    speed), /winch/events holds each clamp of the plan once, at its time and in time order,
    with its words; the element count grows (the 10 elements would pass twice their length),
    and every sample's nodes and elements are its own (rosbags reads them)."""
    from vbvfe_ros.model.winch import profile_at
    from vbvfe_ros.scene import winch_plan
    src = tmp_path / "winch.yaml"
    src.write_text(WINCH_SCENE)
    out = tmp_path / "winch.mcap"
    assert runner.main(["run", str(src), "--out", str(out)]) == 0
    rows, events = winch_plan(load_scenario(src))
    assert [kind for _, kind, _ in events] == ["max_acceleration", "max_speed",
                                               "max_acceleration"]
    typestore = typesys.get_typestore(typesys.Stores.ROS2_JAZZY)
    seen, order = {}, []
    with highlevel.AnyReader([out], default_typestore=typestore) as reader:
        for conn, log_ns, raw in reader.messages():
            seen.setdefault(conn.topic, []).append((log_ns, reader.deserialize(raw,
                                                                               conn.msgtype)))
            order.append((log_ns, conn.topic))
    assert set(seen) == set(TOPICS) | {"/winch/events"}
    states = seen["/winch/state"]
    assert len(states) == 351
    t = np.array([log_ns * 1e-9 for log_ns, _ in states])
    length, speed, _ = profile_at(rows, t)
    assert np.abs(np.array([m.position[0] for _, m in states]) - length).max() < 1e-9
    assert np.abs(np.array([m.velocity[0] for _, m in states]) - speed).max() < 1e-9
    assert length[-1] == pytest.approx(4.5, abs=1e-9)
    got = [(log_ns, m.data) for log_ns, m in seen["/winch/events"]]
    assert got == [(round(te * 1e9), f"{te:.6f} {kind} {text}") for te, kind, text in events]
    assert [log_ns for log_ns, _ in order] == sorted(log_ns for log_ns, _ in order)
    bodies = np.array([m.data for _, m in seen["/tether/bodies"]]).sum(axis=1).astype(int)
    assert bodies[0] == 10 and bodies[-1] > 10 and np.all(np.diff(bodies) >= 0)
    for (_, nodes), (_, tension), n_el in zip(seen["/tether/nodes"], seen["/tether/tension"],
                                              bodies):
        assert len(nodes.poses) == n_el + 1 and len(tension.data) == n_el
    # the payload goes down with the line (and its few cm of stretch)
    bottom = seen["/tether/nodes"][-1][1].poses[-1].position
    assert bottom.z == pytest.approx(8.0 - 4.5, abs=0.05)
    assert read_metadata(out)["run"]["status"] == "ok"
