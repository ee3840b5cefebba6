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
    ("top.fixed", [0.0, 1.0, 12.0]), ("publish_rate", 0.0), ("water.level", "high"),
    ("tether.bending", "cubic"), ("method.newton_tol", 0.0),
])
def test_a_bad_parameter_is_refused_with_its_name(name, value):
    with pytest.raises(ParameterError) as err:
        configure({name: value})
    assert err.value.name == name, str(err.value)
    assert name in str(err.value)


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


def test_vbvfe_replay_hands_the_ros_arguments_after_its_own_to_rclpy():
    from vbvfe_ros.node.replay import split_ros_args
    assert split_ros_args(["bag", "--lockstep", "--ros-args", "-r", "__ns:=/uav1"]) == (
        ["bag", "--lockstep"], ["--ros-args", "-r", "__ns:=/uav1"])
    assert split_ros_args(["bag", "--rate", "2"]) == (["bag", "--rate", "2"], [])
