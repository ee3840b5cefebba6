"""Where the planar model sits in the world (vbvfe_ros.embedding): its columns (x, z) are the
world's x and z, y is 0 in every output and must be 0 in a scenario's points.  The world
axes are written out here as numbers (0 = x, 1 = y, 2 = z), not taken from the module."""
import numpy as np
import pytest
import yaml

from vbvfe_ros import embedding as E
from vbvfe_ros import runner
from vbvfe_ros.io import pose_track, read_messages, tether_arrays
from vbvfe_ros.node.core import SimCore, quaternion_rotate
from vbvfe_ros.node.params import configure
from vbvfe_ros.scenario import ScenarioError, load_scenario, parse_scenario
from vbvfe_ros.simulation import Simulation

MODEL1 = "config/scenarios/model1_vbvfe_alpha0.2.yaml"


def test_model_columns_are_world_x_and_z_and_a_planar_point_goes_there_and_back():
    rng = np.random.default_rng(7)
    a = rng.normal(size=(4, 5, 2))
    w = E.to_world(a)
    assert w.shape == (4, 5, 3)
    assert np.array_equal(w[..., 0], a[..., 0]) and np.array_equal(w[..., 2], a[..., 1])
    assert np.all(w[..., 1] == 0.0)
    assert np.array_equal(E.to_model(w), a)                        # exactly, both ways
    assert np.array_equal(E.to_world(E.to_model(w)), w)
    assert E.model_point([1.5, 0.0, -2.0]) == (1.5, -2.0)
    assert np.array_equal(E.vertical(a), a[..., 1]) and np.array_equal(E.horizontal(a), a[..., 0])
    assert E.vertical(np.array([3.0, 4.0])) == 4.0
    assert np.array_equal(E.height(w), a[..., 1])
    assert np.array_equal(E.in_plane(a[..., 0], a[..., 1]), a)
    with pytest.raises(ValueError):
        E.to_world(w)                      # a world array is not a model array
    with pytest.raises(ValueError):
        E.to_model(a)


def test_a_point_off_the_plane_is_flagged_and_a_scenario_with_one_is_refused():
    assert E.is_planar([[1.0, 0.0, 2.0], [-3.0, -0.0, 4.0]])
    assert not E.is_planar([1.0, 1e-12, 2.0])
    assert E.is_planar([1.0, 1e-12, 2.0], tol=1e-9)
    assert not E.is_planar([[1.0, 0.0, 2.0], [0.0, 0.1, 0.0]])
    assert E.to_model([1.0, 0.7, 2.0]).tolist() == [1.0, 2.0]      # an input's y is dropped

    scenario = load_scenario(MODEL1).to_dict()
    scenario["top"] = {"fixed": [0.0, 0.25, 3.0]}
    with pytest.raises(ScenarioError, match=r"top\.fixed\[1\].*y must be 0 \(got 0\.25\)"):
        parse_scenario(scenario, source="test")
    scenario["top"] = {"trajectory": [[0.0, 0.0, 0.0, 3.0], [1.0, 0.5, -0.5, 3.0]]}
    with pytest.raises(ScenarioError,
                       match=r"top\.trajectory\[1\]\[2\].*y must be 0 \(got -0\.5\)"):
        parse_scenario(scenario, source="test")
    scenario["top"] = {"trajectory": [[0.0, 0.0, 0.0, 3.0], [1.0, 0.5, 0.0, 3.0]]}
    top = parse_scenario(scenario, source="test").top.trajectory
    assert top[1].tolist() == [1.0, 0.5, 0.0, 3.0]


def test_the_recorded_sample_is_the_model_sample_in_world_coordinates(tmp_path):
    """The runner's /tether/nodes, /tether/top_force and /tether/top_pose: y = 0, x and z
    the model's columns to the bit, each node's orientation turning x onto its tangent."""
    d = load_scenario(MODEL1).to_dict()
    d["duration"] = 0.01
    d["output"]["rate"] = 1000
    d["top"] = {"trajectory": [[0.0, 0.0, 0.0, 0.0], [0.01, 0.02, 0.0, -0.01]]}
    src = tmp_path / "short.yaml"
    src.write_text(yaml.safe_dump(d))
    out = tmp_path / "short.mcap"
    assert runner.main(["run", str(src), "--out", str(out)]) == 0

    scenario = load_scenario(src)
    sim = Simulation(scenario)
    first = sim.sample_now()
    rest = sim.advance(np.arange(1, 11) / 1000.0)
    positions = np.concatenate([first.positions, rest.positions])
    gradients = np.concatenate([first.gradients, rest.gradients])
    force = np.concatenate([first.top_force, rest.top_force])
    top = np.array([sim.top_motion(t)[0] for t in np.r_[first.t, rest.t]])

    arr = tether_arrays(out)
    nodes = arr["nodes"]
    assert nodes.shape == positions.shape[:2] + (3,)
    assert np.all(nodes[..., 1] == 0.0)
    assert np.array_equal(nodes[..., 0], positions[..., 0])
    assert np.array_equal(nodes[..., 2], positions[..., 1])
    assert np.ptp(nodes[..., 0]) > 0 and np.ptp(nodes[..., 2]) > 0     # both axes carry data
    assert np.all(arr["top_force"][:, 1] == 0.0)
    assert np.array_equal(arr["top_force"][:, [0, 2]], force)
    _, pose = pose_track(out, "/tether/top_pose")
    assert np.all(pose[:, 1] == 0.0)
    assert np.array_equal(pose[:, [0, 2]], top) and np.ptp(pose[:, 0]) > 0

    last = read_messages(out, ["/tether/nodes"])["/tether/nodes"][-1][1]
    g = gradients[-1]
    for k, p in enumerate(last.poses):
        o = p.orientation
        x_axis = quaternion_rotate((o.x, o.y, o.z, o.w), (1.0, 0.0, 0.0))
        tangent = np.array([g[k, 0], 0.0, g[k, 1]]) / np.linalg.norm(g[k])
        assert np.allclose(x_axis, tangent, rtol=0, atol=1e-12), k


def test_the_node_flies_a_poses_x_and_z_and_drops_its_y():
    config = configure({"top.fixed": [0.0, 0.0, 4.0], "publish_rate": 50.0})
    core = SimCore(config, lambda *a: None)
    identity = (0.0, 0.0, 0.0, 1.0)
    assert core.attach_point((1.0, 5.0, 2.0), identity) == (1.0, 2.0)
    assert core.filter.x.tolist() == [0.0, 4.0]                       # top.fixed's x, z
    assert core.on_pose(0.02, (0.01, 0.3, 4.005), identity) is None
    core.run_until(1.5)
    assert abs(core.last.positions[0, 0, 0] - 0.01) < 1e-3
    assert abs(core.last.positions[0, 0, 1] - 4.005) < 1e-3
    values = core.status_values()[0]
    assert values["top_force_z"] == f"{core.last.top_force[0, 1]:.6g}"
