"""The headless runner: a scenario file in, an MCAP file that a third-party reader opens out."""
import math
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml
from rosbags import highlevel, typesys

from vbvfe_ros import runner
from vbvfe_ros.io import read_metadata, tether_arrays
from vbvfe_ros.scenario import load_scenario

MODEL1 = "config/scenarios/model1_vbvfe_alpha0.1.yaml"

TOPICS = {"/tether/nodes": "geometry_msgs/msg/PoseArray",
          "/tether/tension": "std_msgs/msg/Float64MultiArray",
          "/tether/top_force": "geometry_msgs/msg/WrenchStamped",
          "/tether/boundary": "std_msgs/msg/Float64MultiArray",
          "/tether/bodies": "std_msgs/msg/Float64MultiArray",
          "/drone/pose": "geometry_msgs/msg/PoseStamped"}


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
    assert [d.label for d in boundary.layout.dim] == ["L_A,L_B,alpha,sigma_star,dt"]
    la, lb, alpha, sigma, dt = boundary.data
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
    alpha = arr["boundary"][:, 2]
    assert junction_z[0] > 1.0                               # starts 1.5 m above the water
    assert np.abs(alpha).max() == pytest.approx(scenario.method.alpha_max)
    late = t >= 5.0
    assert np.abs(junction_z[late] - scenario.water.level).max() < 1e-3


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


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupted_run_leaves_a_complete_recording(tmp_path, sig):
    scenario = yaml.safe_load(open("config/scenarios/model1_vbvfe_alpha0.1.yaml").read())
    scenario["tether"]["youngs_modulus"] = 1.3e9
    scenario["method"]["dt"] = 1e-5
    scenario["duration"] = 60.0                      # far longer than the test waits
    scenario["method"]["alpha"] = 0.0                # 0.1 would take L_A off the tether at 50 s
    src = tmp_path / "long.yaml"
    src.write_text(yaml.safe_dump(scenario))
    out = tmp_path / "long.mcap"
    proc = subprocess.Popen([sys.executable, "-m", "vbvfe_ros.runner", "run", str(src),
                             "--out", str(out)], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while (not out.exists() or out.stat().st_size < 200_000) and time.monotonic() < deadline:
        time.sleep(0.2)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    meta = read_metadata(out)
    assert meta["run"]["status"] == "interrupted"            # the file was finished
    arr = tether_arrays(out)
    n = len(arr["t"])
    assert n > 10 and int(meta["run"]["samples"]) == n
    np.testing.assert_allclose(arr["t"], np.arange(n) / 1000.0, atol=1e-9)
