"""The scene's model dimension (scene.model_dimension), what it hands the model
(scene.tether_params: dimension, top, bottom_point, current, wind in model coordinates) and
the initial shapes in 2 and 3 model dimensions.  Pure: the spatial model is stood in for by
a recording stand-in of TetherParams and a numpy tether, so nothing here needs it."""
import copy
import dataclasses
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from vbvfe_ros import scene
from vbvfe_ros.model import TetherParams
from vbvfe_ros.model import initial
from vbvfe_ros.scenario import ScenarioError, first_off_plane, load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "config" / "scenarios").glob("*.yaml"))
#: the shipped scenes that leave the x–z plane, and the first key that does
SHIPPED_SPATIAL = {"winch_sampling.yaml": "top.trajectory[3][2]"}   # the drone drifts in y

BASE = {
    "duration": 1.0,
    "tether": {"length": 10.0, "diameter": 0.001, "density": 1780.0, "youngs_modulus": 1.3e9},
    "top": {"fixed": [0.0, 0.0, 12.0]},
    "initial": {"shape": "straight", "angle_deg": 30},
    "method": {"elements": [10, 10], "initial_length_a": 5.0, "dt": 1.0e-5},
}


def scenario(**sections):
    """BASE with whole sections replaced (None deletes one) and method keys as method__key."""
    d = copy.deepcopy(BASE)
    for key, value in sections.items():
        if key.startswith("method__"):
            d["method"][key[len("method__"):]] = value
        elif value is None:
            d.pop(key, None)
        else:
            d[key] = value
    return parse_scenario(d)


# --------------------------------------------------------------------------- model_dimension

@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_scenario_is_planar_but_the_spatial_ones(path):
    s = load_scenario(path)
    if path.name in SHIPPED_SPATIAL:
        assert first_off_plane(s)[0] == SHIPPED_SPATIAL[path.name]
        assert scene.model_dimension(s) == 3
        return
    assert first_off_plane(s) is None
    assert scene.model_dimension(s) == 2


PLANAR = {
    "the default": {},
    "azimuth 0": {"initial": {"angle_deg": 30, "azimuth_deg": 0}},
    "azimuth 180": {"initial": {"angle_deg": 30, "azimuth_deg": 180}},
    "azimuth -180": {"initial": {"angle_deg": 30, "azimuth_deg": -180}},
    "azimuth 360": {"initial": {"angle_deg": 30, "azimuth_deg": 360}},
    "hanging straight down at any azimuth": {"initial": {"angle_deg": 0, "azimuth_deg": 90}},
    "straight up at any azimuth": {"initial": {"angle_deg": 180, "azimuth_deg": 37}},
    "a trajectory in the plane": {"top": {"trajectory": [[0, 0, 0, 12], [1, 2, 0, 11]]}},
    "a pinned bottom in the plane": {"bottom": {"type": "pinned", "point": [3, 0, 4]},
                                     "initial": None},
    "a current along x and z": {"water": {"level": 0, "current": [0.5, 0, -0.1]}},
    "a depth table along x": {"water": {"level": 0, "current": [[-5, 0.2, 0], [0, 0.6, 0]]}},
    "wind along x and z": {"air": {"wind": [5, 0, 1]}},
    "-0.0 is 0": {"top": {"fixed": [0, -0.0, 12]}, "air": {"wind": [5, -0.0, 0]}},
}

SPATIAL = {
    "top.fixed": ({"top": {"fixed": [0, 0.25, 12]}}, "top.fixed[1]"),
    "a trajectory row": ({"top": {"trajectory": [[0, 0, 0, 12], [1, 0, 0, 12], [2, 1, 1e-9, 12]]}},
                         "top.trajectory[2][2]"),
    "bottom.point": ({"bottom": {"type": "pinned", "point": [3, -1, 4]}, "initial": None},
                     "bottom.point[1]"),
    "azimuth 90": ({"initial": {"angle_deg": 30, "azimuth_deg": 90}}, "initial.azimuth_deg"),
    "azimuth 179": ({"initial": {"angle_deg": 30, "azimuth_deg": 179}}, "initial.azimuth_deg"),
    "a current across": ({"water": {"level": 0, "current": [0.5, 0.1, 0]}}, "water.current[1]"),
    "a depth table across": ({"water": {"level": 0, "current": [[-5, 0.2, 0], [0, 0.6, 0.3]]}},
                             "water.current[1][2]"),
    "wind across": ({"air": {"wind": [5, 1, 0]}}, "air.wind[1]"),
}


@pytest.mark.parametrize("case", sorted(PLANAR))
def test_a_scene_in_the_x_z_plane_runs_the_planar_model(case):
    s = scenario(**PLANAR[case])
    assert first_off_plane(s) is None
    assert scene.model_dimension(s) == 2
    assert scene.model_dimension(scenario(**PLANAR[case], method__dimension=3)) == 3
    assert scene.model_dimension(scenario(**PLANAR[case], method__dimension=2)) == 2


@pytest.mark.parametrize("case", sorted(SPATIAL))
def test_a_scene_off_the_plane_runs_the_spatial_model_and_dimension_2_refuses_it(case):
    sections, key = SPATIAL[case]
    s = scenario(**sections)
    assert first_off_plane(s)[0] == key
    assert scene.model_dimension(s) == 3
    assert scene.model_dimension(scenario(**sections, method__dimension=3)) == 3
    with pytest.raises(ScenarioError) as info:
        scenario(**sections, method__dimension=2)
    assert info.value.key == key and "\n" not in str(info.value)
    assert str(info.value).startswith(f"{key}: planar model (method.dimension: 2): ")


def test_model_dimension_needs_no_model_and_takes_a_scenario_without_the_key():
    s = scenario()
    old = dataclasses.replace(s, method=SimpleNamespace(**{
        f.name: getattr(s.method, f.name) for f in dataclasses.fields(s.method)
        if f.name != "dimension"}))
    assert scene.model_dimension(old) == 2


# --------------------------------------------------------------------------- the contract

SPATIAL_FIELDS = ("dimension", "current", "wind")


@pytest.fixture
def spatial_params(monkeypatch):
    """scene.tether_params against a model that has the spatial fields: TetherParams is a
    stand-in that returns its keywords."""
    monkeypatch.setattr(scene, "TetherParams", lambda **kw: kw)
    monkeypatch.setattr(scene, "_MODEL_FIELDS", scene._MODEL_FIELDS | set(SPATIAL_FIELDS))
    return scene.tether_params


def test_a_planar_scene_hands_the_model_what_it_did_before(spatial_params):
    """No dimension, current or wind keyword, so today's TetherParams takes it; an all-zero
    current or wind is still water and air."""
    for s in (scenario(), scenario(water={"level": 0, "current": [0, 0, 0]},
                                   air={"wind": [0.0, 0.0, 0.0]}),
              scenario(water={"level": 0, "current": [[-5, 0, 0], [0, 0, 0]]})):
        kw = spatial_params(s)
        assert not set(SPATIAL_FIELDS) & set(kw)
        assert kw["top"] == (0.0, 12.0)
    for path in SHIPPED:
        if path.name in SHIPPED_SPATIAL:
            continue
        s = load_scenario(path)
        assert not set(SPATIAL_FIELDS) & set(spatial_params(s)), path.name


def test_todays_model_takes_a_planar_scene_in_still_or_zero_current_and_wind():
    for s in (scenario(), scenario(water={"level": 0, "current": [0, 0, 0]},
                                   air={"wind": [0, 0, 0]}),
              scenario(initial={"angle_deg": 30, "azimuth_deg": 180})):
        params = scene.tether_params(s)
        assert isinstance(params, TetherParams) and params.top == (0.0, 12.0)


def test_the_spatial_scene_hands_the_model_world_coordinates(spatial_params):
    s = scenario(top={"trajectory": [[0, 0, 0, 12], [2, 1, -2, 11]]},
                 bottom={"type": "pinned", "point": [3, -1, 4]}, initial=None,
                 water={"level": 0, "current": [0.5, -0.25, 0.05]}, air={"wind": [4, 3, 0]})
    kw = spatial_params(s)
    assert kw["dimension"] == 3
    assert np.array_equal(kw["top"], [[0, 0, 0, 12], [2, 1, -2, 11]])       # rows [t, x, y, z]
    assert kw["bottom_point"] == (3.0, -1.0, 4.0)
    assert kw["current"] == (0.5, -0.25, 0.05) and kw["wind"] == (4.0, 3.0, 0.0)
    assert all(type(c) is float for c in kw["current"] + kw["wind"] + kw["bottom_point"])
    kw = spatial_params(scenario(top={"fixed": [1, 2, 12]}, method__dimension=3,
                                 water={"level": 0, "current": [[-10, 0.1, 0.0],
                                                                [0, 0.6, 0.3]]}))
    assert kw["dimension"] == 3 and kw["top"] == (1.0, 2.0, 12.0)
    assert kw["current"] == ((-10.0, 0.1, 0.0), (0.0, 0.6, 0.3))             # rows [z, u, v]


def test_a_planar_scene_with_a_current_or_wind_hands_them_over_in_x_z(spatial_params):
    kw = spatial_params(scenario(water={"level": 0, "current": [0.5, 0, -0.1]},
                                 air={"wind": [5, 0, 1]}))
    assert "dimension" not in kw
    assert kw["current"] == (0.5, -0.1) and kw["wind"] == (5.0, 1.0)         # (u, w): x, z
    kw = spatial_params(scenario(water={"level": 0, "current": [[-5, 0.2, 0], [0, 0.6, 0]]}))
    assert kw["current"] == ((-5.0, 0.2), (0.0, 0.6))                        # rows [z, u]
    kw = spatial_params(scenario(top={"fixed": [1, 0, 12]}, method__dimension=3))
    assert kw["dimension"] == 3 and kw["top"] == (1.0, 0.0, 12.0)            # 3 asked for


@pytest.mark.parametrize("sections, key", [
    ({"top": {"fixed": [0, 0.25, 12]}}, "top.fixed[1]"),
    ({"initial": {"angle_deg": 30, "azimuth_deg": 90}}, "initial.azimuth_deg"),
    ({"method__dimension": 3}, "method.dimension"),
    ({"water": {"level": 0, "current": [0.5, 0, 0]}}, "water.current"),
    ({"air": {"wind": [5, 0, 0]}}, "air.wind"),
])
def test_a_model_without_the_spatial_fields_refuses_in_one_line_at_the_key(
        sections, key, monkeypatch):
    fields = {f.name for f in dataclasses.fields(TetherParams)}
    monkeypatch.setattr(scene, "_MODEL_FIELDS", frozenset(fields - set(SPATIAL_FIELDS)))
    with pytest.raises(ScenarioError) as info:
        scene.tether_params(scenario(**sections))
    assert info.value.key == key and "\n" not in str(info.value)


# --------------------------------------------------------------------------- initial shapes

class FakeTether:
    """What model.initial uses of a Tether, in numpy: q (2 n, d), the top, the arc lengths."""

    def __init__(self, d, top, n=21, length=10.0, bottom_point=None):
        self.q = np.zeros((2 * n, d))
        self.t = 0.0
        self._top = np.asarray(top, dtype=float)
        self._s = np.linspace(0.0, length, n)
        area = math.pi * 1e-6 / 4
        self.params = SimpleNamespace(length=length, bottom_point=bottom_point, gravity=9.81,
                                      mass_per_length=1780.0 * area,
                                      axial_stiffness=1.3e9 * area)

    def top_motion(self, t):
        return self._top.copy(), np.zeros_like(self._top), np.zeros_like(self._top)

    def node_arclength(self):
        return self._s.copy()

    def set_shape(self, r, dr):
        self.r, self.dr = np.asarray(r), np.asarray(dr)


def _rot_z(phi_deg):
    c, s = math.cos(math.radians(phi_deg)), math.sin(math.radians(phi_deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_straight_in_3d_runs_along_the_angle_and_azimuth():
    t = FakeTether(3, [1.0, 2.0, 12.0])
    initial.straight(t, 30.0, 90.0)
    direction = np.array([0.0, 0.5, -math.sqrt(3) / 2])
    assert np.allclose(t.dr, direction, rtol=0, atol=1e-15)
    assert np.allclose(t.r, [1.0, 2.0, 12.0] + t._s[:, None] * direction, rtol=0, atol=1e-13)
    assert t.dr[0, 0] == 0.0                                         # exact at 90°
    initial.straight(t, 30.0, 0.0)
    assert t.dr[0, 1] == 0.0                                         # in the plane, exactly
    for angle, azimuth in ((30.0, 0.0), (-45.0, 180.0), (90.0, 0.0), (12.0, -180.0)):
        t2 = FakeTether(2, [1.0, 12.0])
        initial.straight(t2, angle, azimuth)
        initial.straight(t, angle, azimuth)
        assert np.array_equal(t.dr[:, [0, 2]], t2.dr) and np.all(t.dr[:, 1] == 0.0)
        assert np.array_equal(t.r[:, [0, 2]], t2.r)


def test_straight_on_a_planar_tether_refuses_an_azimuth_off_the_plane():
    t = FakeTether(2, [0.0, 12.0])
    with pytest.raises(ValueError, match="azimuth"):
        initial.straight(t, 30.0, 90.0)
    initial.straight(t, 0.0, 90.0)                  # straight down: in the plane anyway
    assert np.array_equal(t.dr[0], [0.0, -1.0])
    initial.straight(t, 30.0, 180.0)
    assert np.allclose(t.dr[0], [-0.5, -math.sqrt(3) / 2], rtol=0, atol=1e-15)


def test_between_ends_and_the_catenary_in_3d_are_the_planar_ones_turned_about_z():
    top = np.array([1.0, 2.0, 12.0])
    for dx, dz in ((6.0, -4.0), (-6.0, -4.0), (5.0, 3.0)):
        planar = FakeTether(2, top[[0, 2]], bottom_point=(top[0] + dx, top[2] + dz))
        initial.catenary(planar)
        r2, dr2 = planar.r - top[[0, 2]], planar.dr
        for phi in (0.0, 30.0, 90.0, 215.0):
            span = _rot_z(phi) @ [abs(dx), 0.0, dz]
            t = FakeTether(3, top, bottom_point=tuple(top + span))
            initial.catenary(t)
            flip = -1.0 if dx < 0 else 1.0                     # the planar one runs toward −x
            turn = _rot_z(phi)
            expect_r = (np.column_stack((flip * r2[:, 0], 0 * r2[:, 0], r2[:, 1])) @ turn.T)
            expect_dr = (np.column_stack((flip * dr2[:, 0], 0 * dr2[:, 0], dr2[:, 1])) @ turn.T)
            assert np.allclose(t.r - top, expect_r, rtol=0, atol=1e-12), (dx, dz, phi)
            assert np.allclose(t.dr, expect_dr, rtol=0, atol=1e-12), (dx, dz, phi)
            assert np.allclose(t.r[-1], top + span, rtol=0, atol=1e-9)   # ends on the pin
            if phi == 0.0:
                assert np.all(t.r[:, 1] == top[1]) and np.all(t.dr[:, 1] == 0.0)
    # straight between the ends: a taut span, and one straight below the top
    for span in ((3.0, -4.0, 0.5), (0.0, 0.0, -9.0)):
        t = FakeTether(3, top, length=5.0, bottom_point=tuple(top + span))
        initial.catenary(t)
        u = t._s / 5.0
        assert np.allclose(t.r, top + np.outer(u, span), rtol=0, atol=1e-14)
        assert np.allclose(t.dr, np.array(span) / 5.0, rtol=0, atol=1e-15)


def test_the_sine_in_3d_deflects_in_the_vertical_plane_through_the_ends():
    top = np.array([0.0, 0.0, 0.0])
    for end, up in (((1.0, 0.0, 0.0), 1.0), ((-1.0, 0.0, 0.0), -1.0), ((0.0, 1.0, 0.0), 1.0),
                    ((0.6, -0.8, 0.0), 1.0), ((-0.6, 0.8, 0.0), -1.0)):
        t = FakeTether(3, top, length=1.0, bottom_point=end)
        initial.sine(t, 0.1)
        mid = len(t._s) // 2
        assert np.allclose(t.r[mid], 0.5 * np.array(end) + [0.0, 0.0, 0.1 * up], atol=1e-15)
        assert np.allclose(t.r[:, :2], np.outer(t._s, end[:2]), rtol=0, atol=1e-15)
        if end[1] == 0.0:                                  # in the plane: the planar numbers
            t2 = FakeTether(2, top[[0, 2]], length=1.0, bottom_point=(end[0], end[2]))
            initial.sine(t2, 0.1)
            assert np.array_equal(t.r[:, [0, 2]], t2.r) and np.array_equal(t.dr[:, [0, 2]],
                                                                            t2.dr)
