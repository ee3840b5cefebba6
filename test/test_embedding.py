"""Where the model sits in the world (vbvfe_ros.embedding): the planar model's columns (x, z)
are the world's x and z, y is 0 in every output of it; the spatial model's columns (x, y, z)
are the world's.  The world axes are written out here as numbers (0 = x, 1 = y, 2 = z), not
taken from the module."""
import numpy as np
import pytest
import yaml

from vbvfe_ros import embedding as E
from vbvfe_ros import runner
from vbvfe_ros.io import pose_track, read_messages, tether_arrays
from vbvfe_ros.node.core import SimCore, quaternion_rotate
from vbvfe_ros.node.params import configure
from vbvfe_ros.scenario import ScenarioError, load_scenario, parse_scenario
from vbvfe_ros.scene import model_dimension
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
    assert np.array_equal(E.horizontal_part(a), a[..., :1])
    assert np.array_equal(E.horizontal_norm(a), np.abs(a[..., 0]))
    assert np.array_equal(E.join(a[..., :1], a[..., 1]), a)
    assert E.dimension(a) == 2 and E.MODEL_DIM == 2             # model.tether's ND today
    with pytest.raises(ValueError):
        E.to_world(rng.normal(size=(3, 4)))        # neither a planar nor a spatial model array
    with pytest.raises(ValueError):
        E.to_model(a)                              # a model array is not a world array
    with pytest.raises(ValueError):
        E.to_model(w, 4)


def test_the_spatial_model_is_the_world_itself():
    """d = 3: every function is the identity on the columns (x, y, z), the vertical the
    last; the planar functions' results are the spatial ones' with y = 0."""
    rng = np.random.default_rng(11)
    a = rng.normal(size=(4, 5, 3))
    w = E.to_world(a)
    assert np.array_equal(w, a) and w is not a                      # a copy, to the bit
    assert np.array_equal(E.to_model(w, 3), a) and np.array_equal(E.to_model(w, dim=2),
                                                                   a[..., [0, 2]])
    assert E.model_point([1.5, -0.25, -2.0], 3) == (1.5, -0.25, -2.0)
    assert E.model_point([1.5, -0.25, -2.0]) == (1.5, -2.0)
    assert np.array_equal(E.vertical(a), a[..., 2]) and E.vertical(np.array([1.0, 2.0, 3.0])) == 3
    assert np.array_equal(E.horizontal(a), a[..., 0])
    assert np.array_equal(E.horizontal_part(a), a[..., :2])
    assert np.allclose(E.horizontal_norm(a), np.hypot(a[..., 0], a[..., 1]), rtol=0, atol=0)
    assert E.horizontal_norm([3.0, -4.0, 7.0]) == 5.0
    assert np.array_equal(E.join(a[..., :2], a[..., 2]), a)
    assert E.join([1.0, 2.0], 3.0).tolist() == [1.0, 2.0, 3.0]
    assert E.join(np.array([[1.0, 2.0]]), [3.0, 4.0]).tolist() == [[1.0, 2.0, 3.0],
                                                                    [1.0, 2.0, 4.0]]
    assert E.dimension(a) == 3
    assert np.array_equal(E.height(w), a[..., 2])
    planar = rng.normal(size=(6, 2))
    assert np.array_equal(E.to_model(E.to_world(planar), 3),
                          np.column_stack((planar[:, 0], np.zeros(6), planar[:, 1])))


def test_tangent_quaternions_turn_x_onto_the_tangent_in_3d_and_are_the_planar_ones_in_the_plane():
    rng = np.random.default_rng(5)
    g = rng.normal(size=(200, 3)) * rng.choice([1e-3, 1.0, 1e3], size=(200, 1))
    g = np.r_[g, [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1],
                  [-1, 1e-9, 0], [-1, 0, 1e-12], [2, 3, 0]]]
    q = E.tangent_quaternions(g)
    assert q.shape == (len(g), 4)
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, rtol=0, atol=1e-15)
    for k in range(len(g)):
        x_axis = quaternion_rotate(tuple(q[k]), (1.0, 0.0, 0.0))
        assert np.allclose(x_axis, g[k] / np.linalg.norm(g[k]), rtol=0, atol=1e-12), g[k]
    # the planar model's tangents (x, z) and the same in 3D (x, 0, z): the same bits, and a
    # rotation about y alone, by atan2(-z, x)
    planar = rng.normal(size=(500, 2))
    planar = np.r_[planar, [[1, 0], [-1, 0], [0, 1], [0, -1], [-1, -0.0], [1, -0.0]]]
    q2, q3 = E.tangent_quaternions(planar), E.tangent_quaternions(E.to_world(planar))
    assert q2.tobytes() == q3.tobytes()
    phi = np.arctan2(-planar[:, 1], planar[:, 0])
    assert np.array_equal(q2[:, 1], np.sin(phi / 2)) and np.array_equal(q2[:, 3], np.cos(phi / 2))
    assert np.all(q2[:, [0, 2]] == 0.0)
    assert E.tangent_quaternions(np.zeros(3)).tolist() == [0.0, 0.0, 0.0, 1.0]


def test_a_point_off_the_plane_is_flagged_and_makes_the_scene_spatial_unless_it_is_planar():
    assert E.is_planar([[1.0, 0.0, 2.0], [-3.0, -0.0, 4.0]])
    assert not E.is_planar([1.0, 1e-12, 2.0])
    assert E.is_planar([1.0, 1e-12, 2.0], tol=1e-9)
    assert not E.is_planar([[1.0, 0.0, 2.0], [0.0, 0.1, 0.0]])
    assert E.to_model([1.0, 0.7, 2.0]).tolist() == [1.0, 2.0]      # an input's y is dropped

    scenario = load_scenario(MODEL1).to_dict()
    assert model_dimension(parse_scenario(scenario)) == 2
    scenario["top"] = {"fixed": [0.0, 0.25, 3.0]}
    assert model_dimension(parse_scenario(scenario, source="test")) == 3
    scenario["method"]["dimension"] = 2
    with pytest.raises(ScenarioError, match=r"^top\.fixed\[1\]: planar model "
                                            r"\(method\.dimension: 2\): y must be 0 "
                                            r"\(got 0\.25\)$"):
        parse_scenario(scenario, source="test")
    scenario["top"] = {"trajectory": [[0.0, 0.0, 0.0, 3.0], [1.0, 0.5, -0.5, 3.0]]}
    with pytest.raises(ScenarioError,
                       match=r"^top\.trajectory\[1\]\[2\]: .*y must be 0 \(got -0\.5\)$"):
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
    """With method.dimension: 2 the planar node flies a pose's x and z and drops its y (with
    auto it would lift to the spatial model: test_node_core)."""
    config = configure({"top.fixed": [0.0, 0.0, 4.0], "publish_rate": 50.0,
                        "method.dimension": 2})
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
