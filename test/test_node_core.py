"""The live node's logic without DDS: parameters, the top filter, the input gates, SimCore."""
import math
import os

import numpy as np
import pytest
import yaml

from analytical import hover_top_force

from vbvfe_ros.node.core import SimCore
from vbvfe_ros.node.inputs import PoseGate, TopFilter, WaterGate
from vbvfe_ros.node.params import PARAMETERS, ParameterError, configure

HERE = os.path.dirname(__file__)
PARAMS_FILE = os.path.join(HERE, "..", "config", "sim_node.yaml")


# --- parameters ---------------------------------------------------------------------------
def test_the_shipped_parameter_file_sets_every_parameter_and_is_valid():
    with open(PARAMS_FILE) as f:
        doc = yaml.safe_load(f)
    values = doc["/**"]["ros__parameters"]
    assert set(values) == {p.name for p in PARAMETERS}
    config = configure(values)
    assert config.scenario.method.alpha == "track"
    assert config["real_time_factor"] == 1.0 and config["sigma_warn"] == 0.38


@pytest.mark.parametrize("name, value", [
    ("tether.length", "ten"), ("tether.length", -1.0), ("method.elements", [0, 20]),
    ("bottom.volume", -1e-4), ("bottom.type", "anchor"), ("method.dt", "fast"),
    ("real_time_factor", -1.0), ("lockstep", "yes"), ("top.fixed", [0.0, 12.0]),
    ("publish_rate", 0.0), ("water.level", "high"),
    ("tether.bending", "cubic"), ("method.newton_tol", 0.0), ("method.dimension", 4),
    ("method.dimension", "planar"), ("method.dimension", 2.0), ("method.dimension", True),
    ("winch.max_speed", 0.0), ("winch.max_speed", 25.0), ("winch.max_acceleration", "fast"),
    ("winch.min_length", "short"), ("winch.min_length", 0.0), ("winch.min_length", 20.0),
    ("winch.max_length", 5.0), ("winch.max_length", float("nan")),
    ("winch.command_timeout", 0.0),
])
def test_a_bad_parameter_is_refused_with_its_name(name, value):
    with pytest.raises(ParameterError) as err:
        configure({name: value})
    assert err.value.name == name, str(err.value)
    assert name in str(err.value)
    assert "\n" not in str(err.value)


def test_a_planar_model_refuses_a_top_off_the_plane_and_auto_starts_it_spatial():
    """method.dimension 2: top.fixed with y != 0 is refused, naming top.fixed; auto (the
    default) and 3 take it, and the scene starts the spatial model there; auto with y = 0
    starts planar.  "2" and "3" are taken as words too (a parameter file may quote them)."""
    with pytest.raises(ParameterError) as err:
        configure({"top.fixed": [0.0, 1.0, 12.0], "method.dimension": 2})
    assert err.value.name == "top.fixed" and "top.fixed" in str(err.value), str(err.value)
    from vbvfe_ros.scene import model_dimension
    for dim, top, want in (("auto", [0.0, 1.0, 12.0], 3), ("auto", [0.0, 0.0, 12.0], 2),
                           (3, [0.0, 0.0, 12.0], 3), ("3", [0.0, 1.0, 12.0], 3),
                           ("2", [0.0, 0.0, 12.0], 2)):
        config = configure({"top.fixed": top, "method.dimension": dim})
        assert config["method.dimension"] in ("auto", 2, 3)
        assert model_dimension(config.scenario) == want, (dim, top)


def test_the_bending_form_and_newtons_tolerance_reach_the_model():
    """The scenario keys tether.bending and method.newton_tol, as node parameters."""
    from vbvfe_ros.model import _kernels as K
    from vbvfe_ros.simulation import Simulation
    config = configure({"tether.bending": "curvature", "method.integrator": "generalized-alpha",
                        "method.newton_tol": 1e-10, "top.fixed": [0.0, 0.0, 4.0]})
    assert config.scenario.tether.bending == "curvature"
    tether = Simulation(config.scenario).tether
    assert tether.I[K.I_BENDING] == K.BENDING_CURVATURE
    assert tether.P[K.P_GA_TOL] == 1e-10


def test_the_winch_parameters_are_the_drives_limits_and_auto_its_defaults():
    """winch.* set the drive the node's simulation follows its commands with; auto lengths
    (and the parameters' defaults) are the drive's own defaults: 0.5 m and 3 x the length
    out, 2 m/s and 1 m/s^2."""
    from vbvfe_ros.model import winch
    from vbvfe_ros.simulation import Simulation
    config = configure({"winch.max_speed": 1.5, "winch.max_acceleration": 0.25,
                        "winch.min_length": 1.0, "winch.max_length": 30.0, "tether.length": 8})
    drive = Simulation(config.scenario).winch
    assert (drive.max_speed, drive.max_acceleration, drive.min_length, drive.max_length) == \
        (1.5, 0.25, 1.0, 30.0)
    default = configure({"tether.length": 8})
    assert default.scenario.winch is None            # the defaults: no winch: section needed
    drive = Simulation(default.scenario).winch
    assert (drive.max_speed, drive.max_acceleration, drive.min_length, drive.max_length) == \
        (winch.MAX_SPEED, winch.MAX_ACCELERATION, 0.5, winch.MAX_LENGTH_FACTOR * 8.0)


def test_a_line_the_paper_vfe_form_runs_refuses_the_winch_and_the_node_goes_on():
    """method.vfe paper has no material velocity to carry the line that enters at the drum:
    the node starts (its drum at rest, no winch: section), a speed command is rejected as
    no_winch (counted, logged once with the reason) and the simulation goes on; winch limits
    with it stop the start, naming the limit and why."""
    core, messages, logs = _recording_core(**{"method.vfe": "paper"})
    assert core.sim.scenario.winch is None
    core.run_until(0.1)
    assert core.on_winch_command(0.5) == "no_winch"
    assert core.on_winch_command(0.5) == "no_winch"
    core.run_until(1.0)
    values = core.status_values()[0]
    assert values["input.winch_command.no_winch"] == "2"
    assert values["input.winch_command.accepted"] == "0" and values["winch_command"] == "none"
    refused = [text for _, text in logs if "no winch" in text]
    assert len(refused) == 1 and "method.vfe: paper" in refused[0], logs
    assert core.sim.winch_state()[:2] == (10.0, 0.0)
    assert core.finite_outputs() and core.sim.status == "ok"
    assert core.status_values()[0]["input.winch_command.silent"] == "0"   # never heard
    with pytest.raises(ParameterError) as err:
        configure({"method.vfe": "paper", "winch.max_speed": 1.0})
    assert err.value.name == "winch.max_speed" and "method.vfe" in str(err.value)


def test_the_scene_of_a_mission_is_what_vbvfe_fly_gives_the_node():
    """scene_parameters: drone_lowering's scene is the shipped parameter file's (today's
    mission flies as before); winch_sampling's sets the line out, the top's start, the air
    and the winch's limits, and every value passes the node's own checks."""
    from vbvfe_ros.node.params import BY_NAME, scene_parameters
    from vbvfe_ros.scenario import load_scenario
    with open(PARAMS_FILE) as f:
        shipped = yaml.safe_load(f)["/**"]["ros__parameters"]
    lowering = scene_parameters(load_scenario(os.path.join(HERE, "..", "config", "scenarios",
                                                           "drone_lowering.yaml")))
    assert {"tether.length", "top.fixed", "bottom.mass", "water.level"} <= set(lowering)
    assert not any(name.startswith("method.") for name in lowering)
    assert {k: v for k, v in lowering.items() if shipped[k] != v} == {}
    scenario = load_scenario(os.path.join(HERE, "..", "config", "scenarios",
                                          "winch_sampling.yaml"))
    sampling = scene_parameters(scenario)
    assert sampling["tether.length"] == scenario.tether.length
    assert sampling["top.fixed"] == list(scenario.top.start)
    for key in ("max_speed", "max_acceleration", "min_length", "max_length"):
        if getattr(scenario.winch, key) is not None:
            assert sampling[f"winch.{key}"] == getattr(scenario.winch, key), key
    assert all(BY_NAME[k].scene for k in sampling)
    configure({**shipped, **sampling})                  # a scene the node takes


def test_integers_are_taken_where_numbers_are_expected():
    config = configure({"water.density": 1000, "top.fixed": [0, 0, 4]})
    assert config["water.density"] == 1000.0 and config.scenario.water.density == 1000.0
    assert config.scenario.top.fixed == (0.0, 0.0, 4.0)


# --- top filter ---------------------------------------------------------------------------
def _run_filter(f, poses, rate=100.0, t_end=None):
    """Feed (t, x, z) poses at their times; return the pieces' breaks and coefficients."""
    out = []
    t, h = 0.0, 1.0 / rate
    i = 0
    t_end = poses[-1][0] if t_end is None else t_end
    while t < t_end - 1e-12:
        while i < len(poses) and poses[i][0] <= t + 1e-12:
            f.set_target(poses[i][1:], poses[i][0])
            i += 1
        out.append(f.pieces(t, t + h))
        t += h
    return out


def _eval(b, c, tau):
    j = min(int(np.searchsorted(b, tau, side="right")) - 1, len(c) - 1)
    d = tau - b[j]
    p = c[j, 0] + d * (c[j, 1] + d * (c[j, 2] + d * c[j, 3]))
    v = c[j, 1] + d * (2 * c[j, 2] + 3 * d * c[j, 3])
    a = 2 * c[j, 2] + 6 * d * c[j, 3]
    return p, v, a


def test_the_top_motion_is_continuous_in_position_velocity_and_acceleration():
    f = TopFilter((0.0, 4.0), smoothing_time=0.1, hold_after=1.0)
    poses = [(0.1 * k, 0.3 * math.sin(k), 4.0 - 0.05 * k) for k in range(30)]   # jerky input
    pieces = _run_filter(f, poses)
    for (b0, c0), (b1, c1) in zip(pieces, pieces[1:]):
        end = _eval(b0, c0, b1[0])                      # the run-on piece ends where the next starts
        start = _eval(b1, c1, b1[0])
        for e, s in zip(end, start):
            np.testing.assert_allclose(e, s, atol=1e-9)


def test_a_steady_climb_is_followed_without_lag():
    """A drone climbing at 0.5 m/s: the velocity feed-forward removes the ramp lag (a plain
    third-order follower would trail by 3 τ u = 0.15 m)."""
    f = TopFilter((0.0, 4.0), smoothing_time=0.1, hold_after=1.0)
    poses = [(0.02 * k, 0.0, 4.0 + 0.5 * 0.02 * k) for k in range(251)]          # 50 Hz, 5 s
    b, c = _run_filter(f, poses)[-1]
    p, v, _ = _eval(b, c, b[-2])
    assert abs(p[1] - (4.0 + 0.5 * b[-2])) < 1e-3
    assert abs(v[1] - 0.5) < 1e-3


def test_a_step_of_the_pose_settles_without_overshoot_beyond_a_percent():
    f = TopFilter((0.0, 4.0), smoothing_time=0.1, hold_after=10.0)
    pieces = _run_filter(f, [(0.0, 1.0, 4.0)], t_end=2.0)
    xs = np.array([c[0, 0, 0] for _, c in pieces])
    assert xs.max() < 1.0 * 1.01 + 0.0       # critically damped: (nearly) no overshoot
    assert abs(xs[-1] - 1.0) < 1e-3


def test_a_silent_input_holds_the_last_pose():
    f = TopFilter((0.0, 4.0), smoothing_time=0.1, hold_after=0.5)
    poses = [(0.02 * k, 0.0, 4.0 - 0.5 * 0.02 * k) for k in range(51)]           # to t = 1 s
    pieces = _run_filter(f, poses, t_end=4.0)
    b, c = pieces[-1]
    p, v, _ = _eval(b, c, b[-2])
    # the target ran on at 0.5 m/s for hold_after, then held: it stops near 4 − 0.5 (1 + 0.5)
    assert f.silent(4.0)
    assert abs(v[1]) < 1e-3
    assert 3.2 < p[1] < 3.55


# --- input gates --------------------------------------------------------------------------
def test_the_pose_gate_rejects_each_kind_of_bad_pose():
    g = PoseGate(max_speed=20.0, max_future=0.5)
    q = (0.0, 0.0, 0.0, 1.0)
    assert g.check(1.0, (0, 0, 4), q, now=1.0) is None
    assert g.check(1.1, (0, 0, float("nan")), q, now=1.1) == "non_finite"
    assert g.check(1.1, (0, 0, 4), (0, 0, float("inf"), 1), now=1.1) == "non_finite"
    assert g.check(1.1, (0, 0, 1e9), q, now=1.1) == "absurd"
    assert g.check(0.9, (0, 0, 4), q, now=1.1) == "out_of_order"
    assert g.check(1.0, (0, 0, 4), q, now=1.1) == "out_of_order"     # a repeated stamp
    assert g.check(5.0, (0, 0, 4), q, now=1.1) == "from_future"
    assert g.check(1.1, (0, 0, 10), q, now=1.1) == "too_fast"       # 6 m in 0.1 s
    assert g.check(1.1, (0, 0, 4.5), q, now=1.1) is None             # 5 m/s is fine


def test_the_pose_gate_takes_its_frame_or_none_and_rejects_any_other():
    g = PoseGate(max_speed=20.0, max_future=0.5, frame_id="world")
    q = (0.0, 0.0, 0.0, 1.0)
    assert g.check(1.0, (0, 0, 4), q, now=1.0, frame_id="world") is None
    assert g.check(1.1, (0, 0, 4), q, now=1.1, frame_id="") is None       # no frame: ours
    assert g.check(1.2, (0, 0, 4), q, now=1.2, frame_id="map") == "wrong_frame"
    assert g.check(1.2, (0, 0, 4), q, now=1.2, frame_id="World") == "wrong_frame"
    # a rejected pose is not remembered: the next one in the frame is measured from 1.1 s
    assert g.last_t == 1.1
    assert PoseGate(20.0, 0.5, frame_id="odom").check(1.0, (0, 0, 4), q, 1.0, "odom") is None


def test_the_water_gate_rejects_nan_and_spreads_a_jump():
    g = WaterGate(0.0, max_rate=2.0)
    assert g.check(float("nan"), 0.0) == "non_finite"
    assert g.check(0.01, 0.1) is None
    assert g.check(3.0, 0.2) == "jump"                   # 3 m in 0.1 s
    assert g.level_at(0.7) == pytest.approx(0.01 + 2.0 * 0.5)   # from 0.2 s at 2 m/s
    assert g.level_at(5.0) == 3.0


# --- SimCore ------------------------------------------------------------------------------
def _core(**over):
    values = {"top.fixed": [0.0, 0.0, 4.0], "publish_rate": 50.0}
    values.update(over)
    config = configure(values)
    out = []
    core = SimCore(config, lambda topic, t, data, time: out.append((topic, time)))
    return core, config, out


def _hover_pull(**over):
    """(The pull on the drone / its closed-form static value − 1 at 50 Hz over 8 s, core)."""
    core, config, _ = _core(**over)
    expected = hover_top_force(config.values, 4.0)
    forces = []
    for _ in range(400):
        assert core.step_sample()
        forces.append(-core.last.top_force[0, 1])
    return np.array(forces) / expected - 1, core


def test_hovering_the_top_force_holds_the_static_value_while_the_tracker_runs():
    """A hanging payload under water with the water-line tracker on, 8 s: the pull on the
    drone stays at the closed-form static value.  (Before α changes kept the material's
    velocity, each change of α kicked the line and this pull rang by ±8 %.)"""
    error, _ = _hover_pull()
    assert np.abs(error).max() < 1e-3, error


def test_hovering_with_generalized_alpha_holds_the_static_value_after_its_first_step():
    """The same hover with generalized-α at 10 ms: its first step (from a_0 = q̈_0, while
    the tracker's first α kicks in) overshoots by 0.13 %; from 0.2 s the pull holds within
    1e-4, closer than RK4's 4e-4; /diagnostics says how hard Newton works."""
    error, core = _hover_pull(**{"method.integrator": "generalized-alpha"})
    assert np.abs(error).max() < 2e-3, error
    assert np.abs(error[10:]).max() < 1e-4, np.abs(error[10:]).max()
    assert 1.0 <= float(core.status_values()[0]["newton_iterations_per_step"]) < 15.0


def test_bad_inputs_are_counted_and_the_simulation_goes_on_with_finite_outputs():
    core, config, out = _core()
    q = (0.0, 0.0, 0.0, 1.0)
    core.run_until(0.2)
    assert core.on_pose(None, (0.0, 0.0, float("nan")), q) == "non_finite"
    assert core.on_pose(None, (500.0, 0.0, 4.0), q) == "too_fast"
    assert core.on_pose(100.0, (0.0, 0.0, 4.0), q) == "from_future"
    assert core.on_pose(0.3, (0.1, 0.0, 4.0), q) is None
    assert core.on_pose(0.25, (0.1, 0.0, 4.0), q) == "out_of_order"
    assert core.on_water_level(float("inf")) == "non_finite"
    assert core.on_water_level(1.0) == "jump"
    core.run_until(3.0)                                   # the pose goes silent after 1 s
    assert core.finite_outputs()
    values, sigma, silent = core.status_values()
    assert silent
    for key in ("pose.non_finite", "pose.too_fast", "pose.from_future", "pose.out_of_order",
                "water_level.non_finite", "water_level.jump", "pose.silent"):
        assert values[f"input.{key}"] == "1", key
    assert core.sim.water_level == pytest.approx(1.0)    # the jump, spread at 2 m/s
    assert abs(core.last.positions[0, 0, 0] - 0.1) < 1e-3      # the accepted pose was flown
    topics = {t for t, _ in out}
    assert {"/tether/nodes", "/tether/tension", "/tether/top_force", "/tether/boundary",
            "/tether/top_pose", "/clock"} <= topics


def test_a_pose_in_another_frame_is_counted_logged_once_and_not_flown():
    config = configure({"top.fixed": [0.0, 0.0, 4.0]})
    logs = []
    core = SimCore(config, lambda *a: None, lambda level, text: logs.append((level, text)))
    q = (0.0, 0.0, 0.0, 1.0)
    core.run_until(0.1)
    for k in range(3):
        assert core.on_pose(None, (0.1, 0.0, 4.0), q, "map") == "wrong_frame"
    core.run_until(0.5)
    values = core.status_values()[0]
    assert values["input.pose.wrong_frame"] == "3" and values["input.pose.accepted"] == "0"
    frame_logs = [text for _, text in logs if "frame" in text]
    assert len(frame_logs) == 1 and "'map'" in frame_logs[0] and "'world'" in frame_logs[0]
    assert abs(core.last.positions[0, 0, 0]) < 1e-9                # the top did not move
    assert core.on_pose(None, (0.1, 0.0, 4.0), q, "world") is None
    assert core.on_pose(None, (0.1, 0.0, 4.0), q, "") is None


@pytest.mark.parametrize("integrator", ["rk4", "generalized-alpha"])
def test_raising_the_water_moves_the_junction_up_with_it(integrator):
    core, config, _ = _core(**{"method.integrator": integrator})
    core.run_until(0.5)
    la0 = core.sim.body_lengths()[0]
    core.on_water_level(0.5)                 # 0.5 m in 0.5 s: within water.max_rate
    core.run_until(0.7)
    alpha = core.sim.body_lengths()[2]
    core.run_until(4.0)
    la1 = core.sim.body_lengths()[0]
    assert alpha < -0.1                      # body A shrinks while the water rises
    assert la1 == pytest.approx(la0 - 0.5, abs=2e-3)


# --- the model's dimension: the lift, y dropped, the current and the wind -------------------
def _recording_core(**over):
    """(core, messages {topic: [(t, bytes)]}, logs [(level, text)]) of a core hovering 4 m
    above the water at 50 Hz."""
    from collections import defaultdict
    config = configure({**{"top.fixed": [0.0, 0.0, 4.0], "publish_rate": 50.0}, **over})
    messages, logs = defaultdict(list), []
    core = SimCore(config, lambda topic, type_name, data, t: messages[topic].append((t, data)),
                   lambda level, text: logs.append((level, text)))
    return core, messages, logs


def _published(messages):
    """(times (n,), node positions (n, nodes, 3), top forces (n, 3)) of the samples published
    on /tether/nodes and /tether/top_force, read back from their bytes (world frame)."""
    from vbvfe_ros.io.reader import _fast_pose_array, _fast_wrench_force
    t = np.array([t for t, _ in messages["/tether/nodes"]])
    nodes = np.array([_fast_pose_array(d).reshape(-1, 3) for _, d in messages["/tether/nodes"]])
    force = np.array([_fast_wrench_force(d) for _, d in messages["/tether/top_force"]])
    return t, nodes, force


#: an environment set before the lift (with air drag on, so that the wind acts), carried into
#: the spatial model: its w must stay the vertical (the planar model holds (u, w))
_ENVIRONMENT = {"air.density": 1.2, "bottom.drag_area": 0.01}


def _fly_sideways(dimension):
    """A core of method.dimension `dimension` fed stamped poses at 50 Hz: 0.5 s in the x–z
    plane, a wind (2, 0, 0.5) m/s and a current (0.3, 0, 0) m/s, then 1.5 s drifting along y
    at 0.2 m/s.  (core, messages, logs, the sample index of the first pose off the plane)."""
    core, messages, logs = _recording_core(**{"method.dimension": dimension, **_ENVIRONMENT})
    q = (0.0, 0.0, 0.0, 1.0)
    first_off = None
    for k in range(1, 101):
        t = 0.02 * k
        if k == 10:
            assert core.on_wind((2.0, 0.0, 0.5)) is None
            assert core.on_current((0.3, 0.0, 0.0)) is None
        y = 0.2 * max(t - 0.5, 0.0)
        if y > 0 and first_off is None:
            first_off = k
        assert core.on_pose(t, (0.1 * math.sin(2.0 * t), y, 4.0), q) is None
        assert core.run_until(t) == 1
    return core, messages, logs, first_off


def test_poses_off_the_plane_lift_a_planar_start_once_and_it_goes_on_without_a_jump():
    """method.dimension auto, top.fixed with y = 0: the node starts planar and lifts its
    simulation to the spatial model at the first pose whose top leaves the x–z plane (logged
    once, with the time); its published node positions then have y != 0 and the top force a
    y component.  Against the same inputs to a node that started spatial (dimension 3):
    every published force and node position agrees to 1e-9 (relative to the largest force,
    of L), before the lift, across it and after it: the lift carries the state, the top
    filter, the wind and the current over without a jump."""
    auto, m_auto, logs, first_off = _fly_sideways("auto")
    spatial, m_spatial, _, _ = _fly_sideways(3)
    assert spatial.status_values()[0]["lifted_at"] == "none"
    values = auto.status_values()[0]
    # the pose stamped 0.52 s arrives at 0.5 s: the model steps to it spatial
    assert values["dimension"] == "3" and values["lifted_at"] == "0.500000", values
    assert values["wind"] == "2 0 0.5" and values["water_current"] == "0.3 0 0"
    lifts = [text for level, text in logs if "leaves the x-z plane" in text]
    assert len(lifts) == 1 and "t = 0.5 s" in lifts[0] and logs[0][0] == "info", logs
    t, nodes, force = _published(m_auto)
    t3, nodes3, force3 = _published(m_spatial)
    assert np.array_equal(t, t3) and len(t) == 101
    lifted = t > 0.5 + 1e-9                  # the samples the spatial model stepped to
    assert np.all(nodes[~lifted, :, 1] == 0.0) and np.all(force[~lifted, 1] == 0.0)
    assert abs(nodes[-1, 0, 1] - 0.3) < 1e-3                     # the top follows the drone
    assert np.all(nodes[-1, :, 1] > 0.01)                        # and the line behind it
    assert force[-1, 1] < -1e-3                                  # pulled back along -y
    scale = np.abs(force3).max()
    assert np.abs(force - force3).max() <= 1e-9 * scale, np.abs(force - force3).max() / scale
    assert np.abs(nodes - nodes3).max() <= 1e-9 * 10.0
    # across the lift (samples k - 1 and k, at 0.5 and 0.52 s) the force moves as much as
    # the spatial run's does over that sample
    k = first_off
    jump, step = (np.linalg.norm(force[k] - force[k - 1]),
                  np.linalg.norm(force3[k] - force3[k - 1]))
    assert abs(jump - step) <= 1e-9 * scale, (jump, step)


def test_with_dimension_2_a_pose_y_is_dropped_counted_and_logged_once():
    core, messages, logs = _recording_core(**{"method.dimension": 2})
    q = (0.0, 0.0, 0.0, 1.0)
    for k in range(1, 26):
        t = 0.02 * k
        assert core.on_pose(t, (0.1 * t, 0.3 * t, 4.0), q) is None    # y from the first pose
        core.run_until(t)
    assert core.on_pose(0.52, (0.052, 1e-10, 4.0), q) is None         # within 1e-9 m: in
    core.run_until(0.52)
    values = core.status_values()[0]
    assert values["input.pose.y_dropped"] == "25" and values["input.pose.accepted"] == "26"
    assert values["dimension"] == "2" and values["lifted_at"] == "none"
    dropped = [text for _, text in logs if "dropped" in text]
    assert len(dropped) == 1 and "method.dimension: 2" in dropped[0], logs
    _, nodes, force = _published(messages)
    assert np.all(nodes[..., 1] == 0.0) and np.all(force[:, 1] == 0.0)
    assert core.sim.dimension == 2 and core.sim.status == "ok"
    assert nodes[-1, 0, 0] > 0.02                    # x and z are flown


def test_bad_currents_and_winds_are_rejected_counted_and_the_simulation_goes_on():
    """/water/current and /wind: non-finite, faster than the scenario's limits (15 and
    100 m/s) or in another frame: rejected, counted, each kind logged once; the simulation
    goes on with the last accepted one.  With dimension 2 a v != 0 is dropped and counted,
    the rest taken.  A scene without water refuses a current."""
    core, _, logs = _recording_core(**{"method.dimension": 2})
    core.run_until(0.1)
    nan, inf = float("nan"), float("inf")
    assert core.on_current((0.2, 0.0, 0.0)) is None
    for bad, reason in (((nan, 0.0, 0.0), "non_finite"), ((0.0, inf, 0.0), "non_finite"),
                        ((15.01, 0.0, 0.0), "absurd"), ((10.0, 10.0, 6.0), "absurd")):
        assert core.on_current(bad) == reason, bad
    assert core.on_current((0.2, 0.0, 0.0), "map") == "wrong_frame"
    assert core.on_current((0.2, 0.0, 0.0), "world") is None
    assert core.on_current((14.0, 0.0, 0.0), "map") == "wrong_frame"
    for bad, reason in (((nan, 0.0, 0.0), "non_finite"), ((0.0, 0.0, -inf), "non_finite"),
                        ((100.5, 0.0, 0.0), "absurd")):
        assert core.on_wind(bad) == reason, bad
    assert core.on_wind((3.0, 0.0, 0.0), "map") == "wrong_frame"
    assert core.on_wind((99.0, 0.0, 0.0)) is None
    assert core.on_wind((3.0, 0.0, 0.0)) is None
    assert core.on_current((0.25, 0.1, 0.0)) is None                 # v dropped (dim 2)
    assert core.on_wind((3.0, -0.5, 0.0)) is None
    core.run_until(1.0)
    assert core.finite_outputs() and core.sim.status == "ok" and core.sim.dimension == 2
    values = core.status_values()[0]
    expected = {"water_current.non_finite": 2, "water_current.absurd": 2,
                "water_current.wrong_frame": 2, "water_current.accepted": 3,
                "water_current.y_dropped": 1, "wind.non_finite": 2, "wind.absurd": 1,
                "wind.wrong_frame": 1, "wind.accepted": 3, "wind.y_dropped": 1,
                "water_current.no_water": 0}
    for key, n in expected.items():
        assert values[f"input.{key}"] == str(n), (key, values[f"input.{key}"])
    assert values["water_current"] == "0.25 0.1 0" and values["wind"] == "3 -0.5 0"
    from vbvfe_ros.model import _kernels as K
    P = core.sim.tether.P                     # what the planar model has: (u, w)
    assert list(P[K.P_CUR:K.P_CUR + 2]) == [0.25, 0.0]
    assert list(P[K.P_WIND:K.P_WIND + 2]) == [3.0, 0.0]
    rejected = [text for level, text in logs if "rejected" in text]
    assert len(rejected) == 6, rejected                # once per kind and reason
    assert any("'map'" in text and "'world'" in text for text in rejected)

    import dataclasses
    config = configure({"top.fixed": [0.0, 0.0, 4.0], "method.formulation": "ancf",
                        "method.elements": [20]})
    dry = dataclasses.replace(config, scenario=dataclasses.replace(config.scenario, water=None))
    logs = []
    core = SimCore(dry, lambda *a: None, lambda level, text: logs.append(text))
    for _ in range(2):
        assert core.on_current((0.2, 0.0, 0.0)) == "no_water"
    assert core.status_values()[0]["input.water_current.no_water"] == "2"
    assert len([text for text in logs if "no water" in text]) == 1, logs
    assert core.run_until(0.1) == 10 and core.finite_outputs()


@pytest.mark.parametrize("current, axis, sign", [((0.5, 0.0, 0.0), 0, 1.0),
                                                 ((-0.5, 0.0, 0.0), 0, -1.0),
                                                 ((0.0, 0.5, 0.0), 1, 1.0)])
def test_a_current_moves_the_hanging_payload_downstream(current, axis, sign):
    """The payload hangs 6 m under water: a current of 0.5 m/s carries it downstream (its
    drag and the line's), by the same amount whichever way the current flows (a current along
    y lifts the planar start to the spatial model first); the top stays where it is."""
    core, _, _ = _recording_core()
    core.run_until(0.2)
    assert core.on_current(current) is None
    core.run_until(3.0)
    payload = core.last.positions[0, -1]
    world = np.zeros(3)
    world[[0, 2] if core.sim.dimension == 2 else [0, 1, 2]] = payload
    assert core.sim.dimension == (3 if axis == 1 else 2)
    assert sign * world[axis] > 0.8, world              # 0.987 m after 2.8 s, still drifting
    assert abs(world[1 - axis]) < 1e-12
    assert abs(core.sim.top_motion(core.sim.t)[0][0]) < 1e-12


def test_the_node_documentation_lists_every_parameter_with_its_default():
    with open(os.path.join(HERE, "..", "docs", "node.md")) as f:
        rows = [line for line in f if line.startswith("| `")]
    documented = {row.split("`")[1]: row.split("|")[2].strip() for row in rows}
    for p in PARAMETERS:
        assert p.name in documented, p.name
        d = p.default
        text = ("true" if d else "false") if isinstance(d, bool) else (
            f'"{d}"' if isinstance(d, str) else str(d))
        assert documented[p.name] == text, (p.name, documented[p.name], text)


# --- the first start's compilation --------------------------------------------------------
def test_the_compile_watch_announces_a_cold_cache_once_and_is_silent_when_warm(tmp_path,
                                                                               monkeypatch):
    """A function of its own (njit, cache=True) in a module of the test's: the first call
    compiles it (on_first once, counted, timed), a fresh import loads it from the on-disk
    cache (nothing counted); a function without cache=True is never counted."""
    import importlib
    import sys

    from vbvfe_ros.node.compile_watch import CompileWatch
    name = f"watch_kernels_{os.getpid()}"
    (tmp_path / f"{name}.py").write_text(
        "from numba import njit\n\n\n@njit(cache=True)\ndef twice(x):\n    return 2.0 * x\n\n\n"
        "@njit\ndef thrice(x):\n    return 3.0 * x\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    announced = []
    with CompileWatch(lambda: announced.append(1)) as cold:
        module = importlib.import_module(name)
        assert module.twice(1.5) == 3.0 and module.thrice(1.0) == 3.0
    assert announced == [1] and cold.count == 1 and cold.names == ["twice"]
    assert cold.seconds > 0.0
    del sys.modules[name]
    with CompileWatch(lambda: announced.append(2)) as warm:
        module = importlib.import_module(name)
        assert module.twice(2.0) == 4.0
    assert announced == [1] and warm.count == 0 and warm.seconds == 0.0


def test_a_signal_while_the_model_builds_interrupts_the_wait_and_never_the_build():
    """sim_node builds its model (a first start compiles for a minute) in a thread of its own
    while the main thread waits (_in_a_thread): a signal's exception comes out of the wait,
    and the build goes on untouched to its end (raised inside numba or LLVM, a
    KeyboardInterrupt can land in a ctypes callback, which swallows it and leaves the
    compiler broken).  The build here, pure Python, sends the signal itself and then runs
    until the test has seen the exception; a build's own error comes out of the wait too."""
    import signal
    import threading
    import time

    from vbvfe_ros.node.sim_node import _in_a_thread

    class Stop(Exception):
        pass

    def on_signal(signum, frame):
        raise Stop
    release, progress = threading.Event(), {"steps": 0, "done": False}

    def build():
        os.kill(os.getpid(), signal.SIGUSR1)        # handled by the main thread
        while not release.is_set():
            progress["steps"] += 1                  # bytecodes: where a handler could run
        progress["done"] = True
        return "built"
    previous = signal.signal(signal.SIGUSR1, on_signal)
    try:
        with pytest.raises(Stop):
            _in_a_thread(build)
        assert not progress["done"]
        release.set()
        end = time.monotonic() + 60.0
        while not progress["done"] and time.monotonic() < end:
            time.sleep(0.01)
        assert progress["done"] and progress["steps"] > 0
    finally:
        release.set()
        signal.signal(signal.SIGUSR1, previous)
    assert _in_a_thread(lambda: "built") == "built"

    def fails():
        raise ValueError("initial.shape: no equilibrium")
    with pytest.raises(ValueError, match="initial.shape"):
        _in_a_thread(fails)


def test_vbvfe_replay_hands_the_ros_arguments_after_its_own_to_rclpy():
    from vbvfe_ros.node.replay import split_ros_args
    assert split_ros_args(["bag", "--lockstep", "--ros-args", "-r", "__ns:=/uav1"]) == (
        ["bag", "--lockstep"], ["--ros-args", "-r", "__ns:=/uav1"])
    assert split_ros_args(["bag", "--rate", "2"]) == (["bag", "--rate", "2"], [])


# --- the winch ----------------------------------------------------------------------------
#: the drone 8 m above the water with 4 m of line out: the payload hangs in air, 4 m above it
WINCH_SCENE = {"top.fixed": [0.0, 0.0, 8.0], "tether.length": 4.0, "publish_rate": 50.0,
               "winch.max_speed": 1.0, "winch.max_acceleration": 0.5}


def _winch_core(**over):
    """(core, messages {topic: [(t, bytes)]} in emit order, logs) of WINCH_SCENE."""
    return _recording_core(**{**WINCH_SCENE, **over})


def _winch_states(messages):
    """(t, length out, payout speed, tension at the drum) of the /winch/state messages."""
    from vbvfe_ros.io.reader import _fast_joint_state
    rows = []
    for t, data in messages["/winch/state"]:
        names, position, velocity, effort = _fast_joint_state(data)
        assert names == ["winch"]
        rows.append((t, position[0], velocity[0], effort[0]))
    return tuple(np.array(c) for c in zip(*rows))


def _events(messages):
    """[(log time, (t, kind, text))] of the /winch/events messages, in emit order."""
    from vbvfe_ros.io.reader import parse_event
    return [(t, parse_event(data[8:-1].decode())) for t, data in messages["/winch/events"]]


def _command(core, speed, t_end, every=0.1):
    """A commander sending `speed` every `every` s (simulated) from now until t_end."""
    while core.sim.t < t_end - 1e-9:
        assert core.on_winch_command(speed) is None
        core.run_until(min(core.sim.t + every, t_end))


def test_a_speed_command_pays_the_line_out_ramping_at_the_drives_acceleration():
    """0.8 m/s from t = 0.2 s (max_acceleration 0.5 m/s^2), sent every 0.1 s: /winch/state's
    speed ramps at exactly 0.5 m/s^2 to 0.8 m/s and its length is the integral; the payload
    goes down with the line; the effort is the pull of the line at the drum (the payload's
    and the line's weight at constant speed), the tension sim.winch_state says."""
    core, messages, logs = _winch_core()
    core.run_until(0.2)
    _command(core, 0.8, 3.2)
    t, length, speed, tension = _winch_states(messages)
    assert len(t) == 161 and np.all(np.diff(t) > 0)
    ramp = np.clip(0.5 * (t - 0.2), 0.0, 0.8)
    assert np.abs(speed - ramp).max() < 1e-9, np.abs(speed - ramp).max()
    assert np.all(np.abs(np.diff(speed) / np.diff(t)) <= 0.5 * (1 + 1e-9))
    integral = 4.0 + np.where(t < 1.8, 0.25 * np.clip(t - 0.2, 0.0, None) ** 2,
                              0.64 + 0.8 * (t - 1.8))
    assert np.abs(length - integral).max() < 1e-9
    assert length[-1] == pytest.approx(5.76, abs=1e-9)
    assert core.sim.winch_state()[:2] == pytest.approx((length[-1], speed[-1]), abs=1e-12)
    assert tension[-1] == core.sim.winch_state()[2]
    # the payload (the last node) hangs the length out (and its 3 cm of stretch) below
    bottom = core.last.positions[0, core.last.n_nodes_of(0) - 1]
    assert bottom[-1] == pytest.approx(8.0 - 5.76 - 0.03, abs=0.03), bottom
    area = math.pi * 1e-6 / 4
    weight = 9.81 * (0.5 + 1780.0 * area * length[t > 2.2])
    assert np.mean(tension[t > 2.2] / weight) == pytest.approx(1.0, abs=0.01)
    assert core.finite_outputs() and core.counts["winch_command.accepted"] == 30
    assert not [text for _, text in logs if "winch" in text and "clamp" not in text]


def test_bad_winch_commands_are_rejected_counted_logged_once_and_the_drum_goes_on():
    """NaN, ±inf and speeds beyond 20 m/s are rejected, counted by kind and logged once a
    kind; the drum keeps following the last command accepted and the simulation goes on.
    (A commander that stays silent this long would be held: not here.)"""
    core, messages, logs = _winch_core(**{"winch.command_timeout": 100.0})
    core.run_until(0.2)
    assert core.on_winch_command(-0.4) is None
    nan, inf = float("nan"), float("inf")
    for bad, reason in ((nan, "non_finite"), (inf, "non_finite"), (-inf, "non_finite"),
                        (25.0, "absurd"), (-20.5, "absurd"), (nan, "non_finite")):
        assert core.on_winch_command(bad) == reason, bad
        core.run_until(core.sim.t + 0.1)
    core.run_until(3.0)
    values = core.status_values()[0]
    assert values["input.winch_command.non_finite"] == "4"
    assert values["input.winch_command.absurd"] == "2"
    assert values["input.winch_command.accepted"] == "1"
    assert values["winch_command"] == "-0.4"
    rejected = [text for _, text in logs if "winch_command" in text and "rejected" in text]
    assert len(rejected) == 2 and "20 m/s" in rejected[1], rejected
    t, length, speed, _ = _winch_states(messages)
    assert speed[-1] == pytest.approx(-0.4, abs=1e-12)           # still reeling in
    assert length[-1] < 4.0 - 0.4 * 2.0
    assert core.finite_outputs() and core.sim.status == "ok" and core.sim.t == pytest.approx(3.0)


def test_a_silent_commander_holds_the_drum():
    """Commands of 0.8 m/s every 0.1 s until t = 1 s, then none: after winch.command_timeout
    (0.5 s) the command is 0 (warned once, counted), the drum brakes at max_acceleration and
    holds its length; a command again is taken ("input is back")."""
    core, messages, logs = _winch_core()
    for k in range(2, 11):
        core.run_until(0.1 * k)
        assert core.on_winch_command(0.8) is None
    core.run_until(4.0)
    t, length, speed, _ = _winch_states(messages)
    peak = t[np.argmax(speed)]
    assert 1.5 <= peak <= 1.5 + 0.02 + 1e-9, peak             # at the sample after 1.5 s
    v_peak = speed.max()
    assert v_peak == pytest.approx(0.5 * (peak - 0.2), abs=1e-9)
    braking = (t > peak) & (t < peak + v_peak / 0.5)
    assert np.allclose(speed[braking], v_peak - 0.5 * (t[braking] - peak), atol=1e-9)
    still = t >= peak + v_peak / 0.5
    assert still.sum() > 20 and np.all(speed[still] == 0.0)
    assert np.ptp(length[still]) < 1e-12
    warned = [text for level, text in logs if "holding the drum" in text]
    assert len(warned) == 1 and "0.5 s" in warned[0], logs
    assert core.status_values()[0]["input.winch_command.silent"] == "1"
    assert core.status_values()[0]["winch_command"] == "0"
    _command(core, -0.2, 5.0)
    assert [text for _, text in logs if "input is back" in text] == ["winch_command: input "
                                                                      "is back"]
    assert _winch_states(messages)[2][-1] == pytest.approx(-0.2, abs=1e-12)
    assert core.status_values()[0]["input.winch_command.silent"] == "1"


def test_the_drives_clamps_go_out_on_winch_events_once_each_in_time():
    """3 m/s against max_speed 1 m/s: a max_speed and a max_acceleration event, each
    "t kind text" once, logged at its own time and emitted before the first sample at or
    after it; reeling in at 1 m/s against min_length 3 m: the drum brakes to stop at exactly
    3 m (a min_length event); every clamp is counted in /diagnostics."""
    core, messages, logs = _winch_core(**{"winch.min_length": 3.0,
                                          "winch.command_timeout": 100.0})
    order = []
    emit = core.emit
    core.emit = lambda topic, type_name, data, t: (order.append((topic, t)),
                                                   emit(topic, type_name, data, t))
    core.run_until(0.2)
    assert core.on_winch_command(3.0) is None         # at 1 m/s from 2.2 s, 5.8 m out at 3 s
    core.run_until(3.0)
    assert core.on_winch_command(-1.0) is None        # back through 0 at 5 s; braking from
    core.run_until(12.0)                              # 4 m at 8.8 s, at rest on 3 m at 10.8 s
    events = _events(messages)
    kinds = [kind for _, (_, kind, _) in events]
    assert kinds.count("max_speed") >= 1 and kinds.count("min_length") == 1, events
    assert "max_acceleration" in kinds
    assert len(set(e for _, e in events)) == len(events)                 # each once
    for log_t, (t_event, kind, text) in events:
        assert log_t == t_event and text
        k = order.index(("/winch/events", log_t))
        nxt = next(t for topic, t in order[k:] if topic == "/winch/state")
        prev = [t for topic, t in order[:k] if topic == "/winch/state"]
        assert nxt >= t_event - 1e-9 and (not prev or prev[-1] < t_event + 1e-9)
    t, length, speed, _ = _winch_states(messages)
    assert np.abs(speed).max() == pytest.approx(1.0, abs=1e-12)
    assert length[-1] == pytest.approx(3.0, abs=1e-9) and speed[-1] == 0.0
    values = core.status_values()[0]
    assert int(values["winch.clamps.min_length"]) == 1
    assert int(values["winch.clamps.max_speed"]) == kinds.count("max_speed")
    assert len([text for _, text in logs if "clamp acts" in text]) == len(set(kinds))
