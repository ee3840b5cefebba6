"""Outputs, recordings and the analysis in world coordinates from model samples of 2 or 3
columns.  The spatial model's samples are stood in for by plain numpy arrays (no model), so
everything from the samples on is checked for the spatial scene too; the runs at the end
need the spatial model and are skipped without it."""
import copy
import dataclasses
import json
import math

import numpy as np
import pytest
import yaml

from vbvfe_ros import runner
from vbvfe_ros.analysis import analyse_recording
from vbvfe_ros.analysis.cli import main as analyze
from vbvfe_ros.analysis.compare import _reference_scenario, eps_star, world_distances
from vbvfe_ros.io import McapRecorder, pose_track, read_messages, read_metadata, tether_arrays
from vbvfe_ros.model import Samples, TetherParams
from vbvfe_ros.node.core import quaternion_rotate
from vbvfe_ros.outputs import sample_messages
from vbvfe_ros.scenario import load_scenario, parse_scenario
from vbvfe_ros.scene import model_dimension

SPATIAL_MODEL = "dimension" in {f.name for f in dataclasses.fields(TetherParams)}
MODEL1 = "config/scenarios/model1_vbvfe_alpha0.1.yaml"

SCENE = {
    "duration": 0.1,
    "tether": {"length": 10.0, "diameter": 0.001, "density": 1780.0, "youngs_modulus": 1.3e9},
    "top": {"fixed": [1.0, 0.5, 4.0]},
    "initial": {"shape": "straight", "angle_deg": 30, "azimuth_deg": 45},
    "method": {"elements": [4, 4], "initial_length_a": 5.0, "dt": 1e-5},
    "water": {"level": 0.0, "current": [0.3, 0.2, 0.0]},
    "output": {"rate": 100},
}


def _fake_samples(top, direction, n_samples=11, n_el=8, length=10.0):
    """Samples of a straight line from top along direction (d entries each), swinging a
    little about its top: what a model of len(top) columns would give."""
    d = len(top)
    t = np.arange(n_samples) / 100.0
    s = np.linspace(0.0, length, n_el + 1)
    positions = np.empty((n_samples, n_el + 1, d))
    gradients = np.empty_like(positions)
    for i, ti in enumerate(t):
        u = np.asarray(direction, dtype=float) + 0.05 * math.sin(7 * ti) * np.eye(d)[0]
        u /= np.linalg.norm(u)
        positions[i] = np.asarray(top) + s[:, None] * u
        gradients[i] = u
    tension = 0.1 + 0.01 * np.arange(n_el)[None, :] + 0.02 * t[:, None]
    top_force = 10.0 * (positions[:, 0, :] - positions[:, 1, :])
    top_force[:, -1] += 0.1 * t
    boundary = np.zeros((n_samples, len(Samples.BOUNDARY_LABELS)))
    boundary[:, 0], boundary[:, 1], boundary[:, 4] = 5.0, 5.0, 1e-5
    boundary[:, 5] = positions[:, n_el // 2, -1]       # the junction's height above z = 0
    boundary[:, 6] = length                            # the drum locked: its length out, at 0
    bodies = np.tile([4, 4], (n_samples, 1))
    return Samples(t, positions, gradients, tension, top_force, boundary, bodies)


def _record(path, scenario, samples, top):
    rec = McapRecorder(path)
    rec.add_metadata("scenario", {"yaml": json.dumps(scenario.to_dict()), "source": "test"})
    for k in range(len(samples.t)):
        for topic, type_name, data in sample_messages(samples, k, top):
            rec.write(topic, type_name, data, int(round(samples.t[k] * 1e9)))
    rec.close()


def _direction(angle_deg, azimuth_deg):
    th, ph = math.radians(angle_deg), math.radians(azimuth_deg)
    return np.array([math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), -math.cos(th)])


@pytest.fixture
def spatial_recording(tmp_path):
    scenario = parse_scenario(SCENE)
    assert model_dimension(scenario) == 3
    top = np.array(scenario.top.fixed)
    samples = _fake_samples(top, _direction(30, 45))
    path = tmp_path / "spatial.mcap"
    _record(path, scenario, samples, top)
    return path, scenario, samples, top


def test_a_spatial_sample_is_recorded_as_it_is_the_world(spatial_recording):
    path, _, samples, top = spatial_recording
    arr = tether_arrays(path)
    assert np.array_equal(arr["nodes"], samples.positions)           # to the bit
    assert np.array_equal(arr["top_force"], samples.top_force)
    assert np.ptp(arr["nodes"][..., 1]) > 0 and np.all(arr["nodes"][..., 1] != 0.0)
    _, pose = pose_track(path, "/tether/top_pose")
    assert np.array_equal(pose, np.tile(top, (len(samples.t), 1)))
    last = read_messages(path, ["/tether/nodes"])["/tether/nodes"][-1][1]
    g = samples.gradients[-1]
    for k, p in enumerate(last.poses):
        o = p.orientation
        x_axis = quaternion_rotate((o.x, o.y, o.z, o.w), (1.0, 0.0, 0.0))
        assert np.allclose(x_axis, g[k] / np.linalg.norm(g[k]), rtol=0, atol=1e-12), k


def test_a_planar_sample_is_the_spatial_one_with_y_0(tmp_path):
    """The same line in the x–z plane from a planar model (x, z) and a spatial one
    (x, 0, z): the same recording, to the bit."""
    scenario = load_scenario(MODEL1)
    planar = _fake_samples(np.array([1.0, 4.0]), [0.5, -math.sqrt(3) / 2])
    spatial = _fake_samples(np.array([1.0, 0.0, 4.0]), [0.5, 0.0, -math.sqrt(3) / 2])
    assert np.array_equal(spatial.positions[..., [0, 2]], planar.positions)
    a, b = tmp_path / "planar.mcap", tmp_path / "spatial.mcap"
    _record(a, scenario, planar, np.array([1.0, 4.0]))
    _record(b, scenario, spatial, np.array([1.0, 0.0, 4.0]))
    ra, rb = tether_arrays(a), tether_arrays(b)
    for key in ("nodes", "top_force", "tension", "boundary"):
        assert ra[key].tobytes() == rb[key].tobytes(), key
    ma = read_messages(a, ["/tether/nodes"])["/tether/nodes"][-1][1]
    mb = read_messages(b, ["/tether/nodes"])["/tether/nodes"][-1][1]
    quat = [np.array([[p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w]
                      for p in m.poses]) for m in (ma, mb)]
    assert quat[0].tobytes() == quat[1].tobytes()


def test_a_winchs_padded_samples_go_out_with_their_own_nodes_and_the_drum(tmp_path):
    """One call's samples of a winch run are padded to the largest node count with NaN
    (Samples.n_nodes_of): each sample goes out with its own nodes and elements only, and
    /winch/state says its length out (the boundary's length_out), payout speed and the
    tension of its top element (the line's pull at the drum; 0 if it would push)."""
    from rosbags import highlevel, typesys
    scenario = load_scenario(MODEL1)
    samples = _fake_samples(np.array([1.0, 0.0, 4.0]), [0.5, 0.0, -math.sqrt(3) / 2])
    n = len(samples.t)
    counts = np.array([8, 8, 7, 7, 6, 6, 6, 7, 8, 8, 8])[:n]           # elements of each
    for k, n_el in enumerate(counts):
        samples.positions[k, n_el + 1:] = samples.gradients[k, n_el + 1:] = np.nan
        samples.tension[k, n_el:] = np.nan
        samples.bodies[k] = (n_el - n_el // 2, n_el // 2)
        samples.boundary[k, 6:8] = 10.0 - 0.1 * k, -0.5 * (k > 0)
    samples.tension[3, 0] = -0.2                        # a top element in compression
    assert [samples.n_nodes_of(k) for k in range(n)] == list(counts + 1)
    path = tmp_path / "winch.mcap"
    _record(path, scenario, samples, np.array([1.0, 0.0, 4.0]))
    store = typesys.get_typestore(typesys.Stores.ROS2_JAZZY)
    seen = {}
    with highlevel.AnyReader([path], default_typestore=store) as reader:
        for conn, _, raw in reader.messages():
            seen.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
    for k, n_el in enumerate(counts):
        poses = seen["/tether/nodes"][k].poses
        assert len(poses) == n_el + 1 and len(seen["/tether/tension"][k].data) == n_el
        got = np.array([[p.position.x, p.position.y, p.position.z] for p in poses])
        assert np.array_equal(got, samples.positions[k, :n_el + 1])
        state = seen["/winch/state"][k]
        assert list(state.name) == ["winch"] and state.header.frame_id == "world"
        assert (state.header.stamp.sec, state.header.stamp.nanosec) == (0, round(k * 1e7))
        assert list(state.position) == [10.0 - 0.1 * k]
        assert list(state.velocity) == [-0.5 * (k > 0)]
        assert list(state.effort) == [max(samples.tension[k, 0], 0.0)]
    assert list(seen["/winch/state"][3].effort) == [0.0]
    arr = tether_arrays(path)
    assert arr["nodes"].shape == (n, 9, 3)
    assert [int(np.isfinite(arr["nodes"][k, :, 0]).sum()) for k in range(n)] == list(counts + 1)
    assert arr["boundary_labels"] == list(Samples.BOUNDARY_LABELS)
    assert list(arr["boundary"][:, 6]) == [10.0 - 0.1 * k for k in range(n)]


def test_the_pilots_view_of_a_spatial_recording(spatial_recording):
    path, scenario, samples, _ = spatial_recording
    r = analyse_recording(path, reference=False)
    assert r["dimension"] == 3
    assert np.array_equal(r["nodes"], samples.positions) and np.array_equal(r["nodes_3d"],
                                                                            samples.positions)
    magnitude = np.linalg.norm(samples.top_force, axis=1)
    assert r["summary"]["top_force_peak"] == magnitude.max()
    # the line runs 10 m from z = 4 down at 30°, nearly straight: about 10 − 4 / cos 30° wet
    wet = r["pilot"]["wetted_length"]
    assert np.all(np.abs(wet - (10.0 - 4.0 / np.abs(samples.gradients[:, 0, 2]))) < 1e-9)


def test_vbvfe_analyze_plots_a_spatial_recording_from_above_too(spatial_recording, tmp_path):
    path = spatial_recording[0]
    out = tmp_path / "analysis"
    assert analyze([str(path), "--out", str(out), "--no-reference"]) == 0
    report = (out / "report.md").read_text()
    assert "seen from above (x–y)" in report
    for name in ("snapshots.png", "top_force.png", "tension_along_line.png", "wetted_sigma.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_eps_star_is_the_3d_distance_and_the_planar_one_to_the_bit():
    rng = np.random.default_rng(3)
    nodes = rng.normal(size=(21, 3))
    ref = rng.normal(size=(21, 3))
    assert np.array_equal(world_distances(nodes, ref), np.linalg.norm(nodes - ref, axis=1))
    assert np.array_equal(eps_star(nodes, ref, 10.0),
                          100.0 * np.linalg.norm(nodes - ref, axis=1) / 10.0)
    planar_nodes, planar_ref = rng.normal(size=(21, 2)), rng.normal(size=(21, 2))
    world = np.column_stack((planar_nodes[:, 0], np.zeros(21), planar_nodes[:, 1]))
    assert eps_star(world, planar_ref, 10.0).tobytes() == (
        100.0 * np.linalg.norm(planar_nodes - planar_ref, axis=1) / 10.0).tobytes()


def test_the_reference_runs_in_the_recordings_dimension():
    top = np.array([[0.0, 0.0, 0.3, 12.0], [1.0, 1.0, -0.2, 11.0]])
    spatial = _reference_scenario(parse_scenario(SCENE), top, 40, 1e-5)
    assert spatial.method.dimension == 3 and spatial.method.formulation == "ancf"
    assert np.array_equal(spatial.top.trajectory, top)
    assert spatial.water.current == (0.3, 0.2, 0.0)
    planar = _reference_scenario(load_scenario(MODEL1), top, 40, 1e-5)   # a drone pose's y
    assert planar.method.dimension == 2 and model_dimension(planar) == 2
    assert np.array_equal(planar.top.trajectory[:, [0, 1, 3]], top[:, [0, 1, 3]])
    assert np.all(planar.top.trajectory[:, 2] == 0.0)


# --------------------------------------------------------------------------- with a model

def _run(tmp_path, d, name):
    src = tmp_path / f"{name}.yaml"
    src.write_text(yaml.safe_dump(d))
    out = tmp_path / f"{name}.mcap"
    return runner.main(["run", str(src), "--out", str(out)]), out


def test_the_runner_records_the_planar_models_dimension(tmp_path):
    d = load_scenario(MODEL1).to_dict()
    d["duration"], d["output"]["rate"] = 0.01, 1000
    code, out = _run(tmp_path, d, "planar")
    assert code == 0 and read_metadata(out)["run"]["dimension"] == "2"


@pytest.mark.skipif(SPATIAL_MODEL, reason="the model has the spatial fields")
def test_without_the_spatial_model_a_spatial_scene_is_refused_in_one_line(tmp_path, capsys):
    d = copy.deepcopy(SCENE)
    code, out = _run(tmp_path, d, "spatial")
    err = capsys.readouterr().err.strip()
    assert code == 2 and not out.exists()
    assert "top.fixed[1]: " in err and "spatial model" in err and "\n" not in err


@pytest.mark.skipif(not SPATIAL_MODEL, reason="needs the spatial model (TetherParams.dimension)")
def test_a_planar_scene_on_the_spatial_model_is_the_planar_run(tmp_path):
    d = load_scenario(MODEL1).to_dict()
    d["duration"], d["output"]["rate"] = 0.05, 200
    code2, out2 = _run(tmp_path, d, "d2")
    d["method"]["dimension"] = 3
    code3, out3 = _run(tmp_path, d, "d3")
    assert code2 == code3 == 0
    assert read_metadata(out3)["run"]["dimension"] == "3"
    a2, a3 = tether_arrays(out2), tether_arrays(out3)
    assert np.all(a3["nodes"][..., 1] == 0.0)
    np.testing.assert_allclose(a3["nodes"], a2["nodes"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(a3["top_force"], a2["top_force"], rtol=0, atol=1e-9)


@pytest.mark.skipif(not SPATIAL_MODEL, reason="needs the spatial model (TetherParams.dimension)")
def test_model_one_turned_about_z_is_model_one_turned(tmp_path):
    """The pendulum from 30° at azimuth 0 (planar) and at azimuth 90 (spatial): the same
    swing turned by 90° about z."""
    d = load_scenario(MODEL1).to_dict()
    d["duration"], d["output"]["rate"] = 0.2, 50
    code2, out2 = _run(tmp_path, d, "az0")
    d["initial"]["azimuth_deg"] = 90.0
    code3, out3 = _run(tmp_path, d, "az90")
    assert code2 == code3 == 0
    a2, a3 = tether_arrays(out2)["nodes"], tether_arrays(out3)["nodes"]
    turned = np.stack((-a2[..., 1], a2[..., 0], a2[..., 2]), axis=-1)
    np.testing.assert_allclose(a3, turned, rtol=0, atol=1e-8)
