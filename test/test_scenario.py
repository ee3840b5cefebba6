"""Scenario parsing: shipped files, round trip, and one test per kind of bad input."""
import copy
import json
import pickle
from pathlib import Path

import numpy as np
import pytest
import yaml

from vbvfe_ros.scenario import (
    AirSpec, BottomSpec, InitialSpec, OutputSpec, ScenarioError, TopSpec, WaterSpec, WinchSpec,
    load_scenario, parse_scenario,
)

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "config" / "scenarios"
SHIPPED = sorted(SCENARIOS.glob("*.yaml"))

BASE = {
    "duration": 5.0,
    "tether": {"length": 10.0, "diameter": 0.001, "density": 1780.0, "youngs_modulus": 1.3e9},
    "initial": {"shape": "straight", "angle_deg": 30},
    "method": {"elements": [20, 20], "initial_length_a": 5.0, "alpha": 0.1, "dt": 1.0e-5},
}


DELETE = object()


def scenario_dict(**changes):
    """BASE with dotted-key changes; a value of DELETE removes the key."""
    d = copy.deepcopy(BASE)
    for dotted, value in changes.items():
        *parents, last = dotted.split("__")
        node = d
        for p in parents:
            node = node.setdefault(p, {})
        if value is DELETE:
            del node[last]
        else:
            node[last] = value
    return d


def error_of(mapping) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(mapping)
    return info.value


def write(tmp_path, text, name="scenario.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


BASE_YAML = """\
duration: 5.0
tether: {length: 10.0, diameter: 0.001, density: 1780.0, youngs_modulus: 1.3e9}
method:
  elements: [20, 20]
  initial_length_a: 5.0
  dt: 1e-5
"""


# --------------------------------------------------------------------------- shipped files

def test_the_paper_cases_are_all_shipped():
    names = {p.name for p in SHIPPED}
    assert names == {
        "model0_ancf.yaml", "model0_vbvfe.yaml",
        "model1_ancf.yaml", "model1_vbvfe_alpha0.1.yaml", "model1_vbvfe_alpha0.2.yaml",
        "model2_ancf.yaml", "model2_vbvfe_alpha0.01.yaml", "model2_vbvfe_alpha0.02.yaml",
        "fig5_dimensional.yaml", "fig5_dimensionless.yaml", "hanging_payload_tracking.yaml",
        "drone_lowering.yaml", "winch_sampling.yaml",
    }


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_scenario_loads_and_says_where_it_comes_from(path):
    scenario = load_scenario(path)
    assert scenario.source == str(path)
    assert path.read_text().startswith(("# Paper ", "# Air–water scene"))


EXPECTED = {
    "drone_lowering.yaml": {"tether.length": 10.0, "tether.youngs_modulus": 1.3e9,
                            "bottom.mass": 0.5, "water.level": 0.0, "method.alpha": "track",
                            "method.dt": "auto", "initial.shape": "equilibrium",
                            "duration": 41.0},
    "winch_sampling.yaml": {"tether.length": 4.0, "bottom.mass": 0.5, "water.level": 0.0,
                            "air.density": 1.225, "air.wind": (2.0, 1.0, 0.0),
                            "method.alpha": "track", "method.dt": "auto",
                            "method.integrator": "rk4", "winch.max_length": 12.0,
                            "duration": 60.0},
    "hanging_payload_tracking.yaml": {"method.alpha": "track", "method.alpha_max": 0.5,
                                      "water.level": 0.0, "bottom.volume": 2.0e-4,
                                      "initial.shape": "equilibrium"},
    "model0_ancf.yaml": {"tether.length": 1.2, "tether.youngs_modulus": 0.7e6,
                         "initial.angle_deg": 90.0, "method.formulation": "ancf",
                         "method.elements": (40,), "method.initial_length_a": None,
                         "method.dimensionless": False, "method.dt": 1.0e-5, "duration": 1.0},
    "model0_vbvfe.yaml": {"tether.diameter": 0.05, "tether.density": 5540.0,
                          "method.elements": (20, 20), "method.initial_length_a": 0.6,
                          "method.alpha": 0.0, "method.dimensionless": False},
    "model1_ancf.yaml": {"tether.length": 10.0, "initial.angle_deg": 30.0,
                         "method.elements": (40,), "method.dimensionless": True,
                         "top.fixed": (0.0, 0.0, 0.0), "bottom.type": "free"},
    "model1_vbvfe_alpha0.1.yaml": {"method.alpha": 0.1, "method.initial_length_a": 5.0,
                                   "tether.youngs_modulus": 1.3e9, "output.rate": 1000.0,
                                   "duration": 5.0, "gravity": 9.81},
    "model1_vbvfe_alpha0.2.yaml": {"method.alpha": 0.2, "method.elements": (20, 20)},
    "model2_ancf.yaml": {"gravity": 0.0, "bottom.type": "pinned",
                         "bottom.point": (1.0, 0.0, 0.0), "initial.shape": "sine",
                         "initial.amplitude": 0.1, "method.dt": 1.0e-6},
    "model2_vbvfe_alpha0.01.yaml": {"method.alpha": 0.01, "method.initial_length_a": 0.5},
    "model2_vbvfe_alpha0.02.yaml": {"method.alpha": 0.02, "tether.length": 1.0},
    "fig5_dimensional.yaml": {"method.alpha": -0.02, "method.elements": (10, 10),
                              "method.dimensionless": False, "duration": 22.0,
                              "output.rate": 100.0, "tether.length": 1.0},
    "fig5_dimensionless.yaml": {"method.alpha": -0.02, "method.dimensionless": True,
                                "method.time_map": "reanchored", "method.initial_length_a": 0.5},
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_shipped_scenario_has_the_papers_values(name):
    scenario = load_scenario(SCENARIOS / name)
    for dotted, expected in EXPECTED[name].items():
        value = scenario
        for part in dotted.split("."):
            value = getattr(value, part)
        assert value == expected, dotted
        assert type(value) is type(expected), dotted


# --------------------------------------------------------------------------- values and defaults

def test_defaults_are_filled_in():
    s = parse_scenario(scenario_dict(initial=DELETE))
    assert s.gravity == 9.81
    assert s.top == TopSpec(fixed=(0.0, 0.0, 0.0), trajectory=None)
    assert s.bottom == BottomSpec(type="free", point=None, mass=None)
    assert s.initial == InitialSpec(shape="straight", angle_deg=0.0, amplitude=None)
    m = s.method
    assert (m.formulation, m.axial, m.dimensionless, m.time_map, m.integrator) == (
        "vb-vfe", "mean-length", True, "reanchored", "rk4")
    assert s.output == OutputSpec(rate=1000.0)
    assert s.water is None and s.air is None
    assert s.source == "<string>"


def test_water_air_and_payload_defaults_are_filled_in():
    s = parse_scenario(scenario_dict(water={"level": -2}, air={},
                                     bottom={"type": "payload", "mass": 1}))
    assert s.water == WaterSpec(level=-2.0, density=1025.0, drag_normal=1.2,
                                drag_tangential=0.008, added_mass=1.0)
    assert s.air == AirSpec(density=1.2, drag_normal=1.2, drag_tangential=0.0)
    assert s.bottom == BottomSpec(type="payload", point=None, mass=1.0, volume=0.0,
                                  drag_area=0.0, drag_coefficient=1.0)
    for spec in (s.water, s.air, s.bottom):
        for name in ("level", "density", "drag_normal", "drag_tangential", "added_mass",
                     "mass", "volume", "drag_area", "drag_coefficient"):
            if hasattr(spec, name):
                assert type(getattr(spec, name)) is float, name


def test_water_air_and_payload_keys_are_read():
    s = parse_scenario(scenario_dict(
        water={"level": 1.5, "density": 1000, "drag_normal": 1.0, "drag_tangential": 0.01,
               "added_mass": 0.8},
        air={"density": 1.225, "drag_normal": 1.1, "drag_tangential": 0.002},
        bottom={"type": "payload", "mass": 0.5, "volume": 2.0e-4, "drag_area": 0.005,
                "drag_coefficient": 0.9}))
    assert s.water == WaterSpec(1.5, 1000.0, 1.0, 0.01, 0.8)
    assert s.air == AirSpec(1.225, 1.1, 0.002)
    b = s.bottom
    assert (b.mass, b.volume, b.drag_area, b.drag_coefficient) == (0.5, 2.0e-4, 0.005, 0.9)


def test_the_winch_is_read_and_its_limits_left_out_are_none():
    s = parse_scenario(scenario_dict(winch={}))
    assert s.winch == WinchSpec(speed=0.0) and not s.winch.moves
    assert s.winch.to_dict() == {"speed": 0.0}
    assert parse_scenario(scenario_dict()).winch is None
    assert "winch" not in parse_scenario(scenario_dict()).to_dict()
    s = parse_scenario(scenario_dict(winch={"speed": [[0, 0], [1, 0.5]], "min_length": 2,
                                            "max_length": 10, "max_speed": 1,
                                            "max_acceleration": 0.5}))
    w = s.winch
    assert w.moves and w.speed.shape == (2, 2) and w.speed.dtype == np.float64
    assert not w.speed.flags.writeable
    assert (w.min_length, w.max_length, w.max_speed, w.max_acceleration) == (2.0, 10.0, 1.0, 0.5)
    assert all(type(x) is float for x in (w.min_length, w.max_length, w.max_speed,
                                          w.max_acceleration))
    assert parse_scenario(scenario_dict(winch={"speed": [[0, 0.0], [3, 0.0]]})).winch.moves is False
    assert parse_scenario(scenario_dict(winch={"speed": 1e-3})).winch.moves


def test_payload_keys_are_none_unless_the_bottom_is_a_payload():
    for bottom in ({"type": "free"}, {"type": "pinned", "point": [1, 0, -9]}):
        b = parse_scenario(scenario_dict(bottom=bottom, initial=DELETE)).bottom
        assert (b.mass, b.volume, b.drag_area, b.drag_coefficient) == (None, None, None, None)
    assert BottomSpec().volume is None
    # a payload built directly gets the same defaults as a parsed one
    assert BottomSpec(type="payload", mass=2.0) == parse_scenario(
        scenario_dict(bottom={"type": "payload", "mass": 2.0})).bottom


def test_water_is_allowed_with_vbvfe_and_air_with_ancf():
    s = parse_scenario(scenario_dict(water={"level": 0}))
    assert s.method.formulation == "vb-vfe" and s.water.level == 0.0
    s = parse_scenario(scenario_dict(method={"formulation": "ancf", "elements": [40],
                                             "dt": 1e-5}, air={"density": 0}))
    assert s.air == AirSpec(density=0.0) and s.water is None
    s = parse_scenario(scenario_dict(method={"formulation": "ancf", "elements": [40],
                                             "dt": 1e-5}, water={"level": 0.0}))
    assert s.water.level == 0.0                  # the conventional reference across the line


def test_ints_are_accepted_where_floats_are_expected():
    s = parse_scenario(scenario_dict(duration=5, tether__length=10, method__alpha=0))
    assert type(s.duration) is float and s.duration == 5.0
    assert type(s.tether.length) is float
    assert type(s.method.alpha) is float
    assert all(type(n) is int for n in s.method.elements)


def test_yaml_reads_exponents_without_a_dot_or_sign_as_numbers(tmp_path):
    # PyYAML's YAML 1.1 resolver alone would make 1e-5 and 1.3e9 strings.
    s = load_scenario(write(tmp_path, BASE_YAML))
    assert s.method.dt == 1e-5
    assert s.tether.youngs_modulus == 1.3e9


def test_trajectory_and_alpha_table_become_read_only_float_arrays():
    traj = [[0, 0, 0, 0], [1.0, 0.5, 0, -0.2], [2.5, 1.0, 0.0, 0.0]]
    alpha = [[0, 0.1], [2, -0.1]]
    s = parse_scenario(scenario_dict(top={"trajectory": traj}, method__alpha=alpha))
    assert s.top.fixed is None
    assert s.top.trajectory.dtype == np.float64 and s.top.trajectory.shape == (3, 4)
    np.testing.assert_array_equal(s.top.trajectory, np.array(traj, dtype=float))
    assert s.top.start == (0.0, 0.0, 0.0)
    assert s.method.alpha.shape == (2, 2)
    with pytest.raises(ValueError):
        s.top.trajectory[0, 1] = 3.0


def test_alpha_schedule_gives_the_length_of_body_a_at_each_breakpoint():
    s = parse_scenario(scenario_dict(method__alpha=[[0, 0.1], [2, -0.2], [3, 0.0]]))
    t, length_a, alpha = s.method.alpha_schedule()
    np.testing.assert_allclose(t, [0, 2, 3])
    np.testing.assert_allclose(length_a, [5.0, 5.2, 5.0])
    np.testing.assert_allclose(alpha, [0.1, -0.2, 0.0])


def test_payload_pinned_and_equilibrium():
    s = parse_scenario(scenario_dict(bottom={"type": "payload", "mass": 2},
                                     initial={"shape": "equilibrium"}))
    assert s.bottom == BottomSpec(type="payload", point=None, mass=2.0)
    assert s.initial == InitialSpec(shape="equilibrium", angle_deg=None, amplitude=None)
    s = parse_scenario(scenario_dict(gravity=0, bottom={"type": "pinned", "point": [8, 0, -3]},
                                     initial={"shape": "equilibrium"}))
    assert s.bottom.point == (8.0, 0.0, -3.0)


# --------------------------------------------------------------------------- round trip

ROUND_TRIP_CASES = [
    scenario_dict(),
    scenario_dict(top={"trajectory": [[0, 0, 0, 0], [1, 1, 0, 2]]},
                  method__alpha=[[0, 0.1], [1.5, -0.05]],
                  bottom={"type": "payload", "mass": 0.3}, output={"rate": 250}),
    scenario_dict(method={"formulation": "ancf", "elements": [40], "dt": 1e-5,
                          "dimensionless": False, "axial": "paper"}),
    scenario_dict(top={"fixed": [0, 0, 5]}, initial={"shape": "straight"},
                  bottom={"type": "payload", "mass": 0.5, "volume": 2.0e-4, "drag_area": 0.005,
                          "drag_coefficient": 0.9},
                  water={"level": 0.5, "density": 1000.0, "drag_normal": 1.1,
                         "drag_tangential": 0.01, "added_mass": 0.7},
                  air={"density": 1.225, "drag_normal": 1.0, "drag_tangential": 0.001}),
    scenario_dict(top={"fixed": [0, 0, 5]}, bottom={"type": "payload", "mass": 0.5},
                  water={"level": [[0, 0.0], [2.0, 0.5], [4.0, -0.25]]}),
    # the spatial keys: points off the x-z plane, an azimuth, a current, a depth table, wind
    scenario_dict(top={"trajectory": [[0, 0, 0, 5], [1, 1, -2, 5]]},
                  initial__azimuth_deg=-45, method__dimension=3,
                  water={"level": 0.0, "current": [0.5, -0.25, 0.0]},
                  air={"wind": [4, 3, 0]}),
    scenario_dict(top={"fixed": [0, 0.5, 5]}, bottom={"type": "payload", "mass": 0.5},
                  water={"level": 0.0, "current": [[-10, 0.1, 0.0], [-2, 0.4, 0.3], [0, 0.6, 0]]},
                  air={"density": 1.225, "wind": [0, 0, 0]}),
    scenario_dict(bottom={"type": "pinned", "point": [1, 2, -3]}, initial=DELETE,
                  method__dimension="auto"),
    # the winch: a constant command with the limits left to the drive, and a table with all
    scenario_dict(winch={"speed": -0.25}),
    scenario_dict(bottom={"type": "payload", "mass": 0.5},
                  winch={"speed": [[0, 0.0], [2, 0.5], [6.5, -0.5]], "min_length": 1.0,
                         "max_length": 20.0, "max_speed": 1.5, "max_acceleration": 0.5}),
]


@pytest.mark.parametrize("mapping", ROUND_TRIP_CASES + [p for p in SHIPPED],
                         ids=lambda m: getattr(m, "name", "dict"))
def test_to_dict_round_trips_through_json(mapping):
    s = load_scenario(mapping) if isinstance(mapping, Path) else parse_scenario(mapping)
    d = s.to_dict()
    again = parse_scenario(json.loads(json.dumps(d)))
    assert again == s
    assert again.to_dict() == d
    assert hash(again) == hash(s)


def test_water_level_table_is_piecewise_linear_and_held_beyond_its_ends(tmp_path):
    path = write(tmp_path, BASE_YAML + "water:\n  level:\n    - [0, 0.0]\n    - [2, 0.5]\n"
                                       "    - [4, -0.25]\n")
    water = load_scenario(path).water
    assert isinstance(water.level, np.ndarray) and not water.level.flags.writeable
    assert water.level.shape == (3, 2) and water.level.dtype == np.float64
    for t, z in ((0.0, 0.0), (1.0, 0.25), (2.0, 0.5), (3.0, 0.125), (4.0, -0.25), (9.0, -0.25)):
        assert water.level_at(t) == pytest.approx(z, abs=1e-15)
    assert parse_scenario(scenario_dict(water={"level": 1.5})).water.level_at(7.0) == 1.5
    again = load_scenario(write(tmp_path, yaml.safe_dump(load_scenario(path).to_dict()), "b.yaml"))
    assert again.water == water


def test_to_dict_round_trips_through_a_yaml_file(tmp_path):
    s = parse_scenario(ROUND_TRIP_CASES[1])
    path = write(tmp_path, yaml.safe_dump(s.to_dict(), sort_keys=False))
    assert load_scenario(path) == s


def test_to_dict_leaves_out_what_does_not_apply():
    d = parse_scenario(ROUND_TRIP_CASES[2]).to_dict()
    assert "initial_length_a" not in d["method"] and "alpha" not in d["method"]
    assert d["bottom"] == {"type": "free"}
    assert d["initial"] == {"shape": "straight", "angle_deg": 30.0, "azimuth_deg": 0.0}
    assert "water" not in d and "air" not in d


def test_to_dict_writes_water_air_and_payload_keys_in_full():
    d = parse_scenario(scenario_dict(water={"level": 0.0}, air={},
                                     bottom={"type": "payload", "mass": 1.0})).to_dict()
    assert d["water"] == {"level": 0.0, "density": 1025.0, "drag_normal": 1.2,
                          "drag_tangential": 0.008, "added_mass": 1.0}
    assert d["air"] == {"density": 1.2, "drag_normal": 1.2, "drag_tangential": 0.0}
    assert d["bottom"] == {"type": "payload", "mass": 1.0, "volume": 0.0, "drag_area": 0.0,
                           "drag_coefficient": 1.0}


def test_water_and_air_round_trip_through_a_yaml_file(tmp_path):
    s = parse_scenario(ROUND_TRIP_CASES[3])
    path = write(tmp_path, yaml.safe_dump(s.to_dict(), sort_keys=False))
    again = load_scenario(path)
    assert again == s
    assert again.water == WaterSpec(0.5, 1000.0, 1.1, 0.01, 0.7)
    assert again.air == AirSpec(1.225, 1.0, 0.001)
    assert again.bottom.volume == 2.0e-4


# --------------------------------------------------------------------------- bad input

@pytest.mark.parametrize("mapping, text", [
    (scenario_dict(tether__length=-1.0), "tether.length: must be > 0 (got -1.0)"),
    (scenario_dict(method__elements=[0, 20]),
     "method.elements[0]: must be an integer >= 1 (got 0)"),
], ids=["negative-length", "zero-elements"])
def test_messages_read_as_documented(mapping, text):
    err = error_of(mapping)
    assert str(err) == text
    assert isinstance(err, ValueError)


BAD = {
    "negative length": (scenario_dict(tether__length=-1.0), "tether.length", "> 0"),
    "zero elements": (scenario_dict(method__elements=[0]), "method.elements", "2 integers"),
    "zero elements for ancf": (scenario_dict(method={"formulation": "ancf", "elements": [0],
                                                     "dt": 1e-5}),
                               "method.elements[0]", "integer >= 1"),
    "zero element count": (scenario_dict(method__elements=[20, 0]), "method.elements[1]", ">= 1"),
    "float element count": (scenario_dict(method__elements=[20, 2.0]), "method.elements[1]",
                            "integer"),
    "elements as a string": (scenario_dict(method__elements="20 20"), "method.elements",
                             "list of 2 integers"),
    "unknown top-level key": (scenario_dict(gravty=9.81), "gravty", "did you mean 'gravity'"),
    "unknown nested key": (scenario_dict(top={"fixd": [0, 0, 0]}), "top.fixd",
                           "unknown key 'fixd'"),
    "missing duration": (scenario_dict(duration=DELETE), "duration", "required"),
    "missing tether": (scenario_dict(tether=DELETE), "tether", "required"),
    "missing youngs modulus": (scenario_dict(tether__youngs_modulus=DELETE),
                               "tether.youngs_modulus", "required"),
    "missing dt": (scenario_dict(method__dt=DELETE), "method.dt", "required"),
    "number as a string": (scenario_dict(tether__length="10"), "tether.length",
                           "without quotes"),
    "bool as a number": (scenario_dict(gravity=True), "gravity", "must be a number"),
    "nan": (scenario_dict(method__dt=float("nan")), "method.dt", "finite"),
    "inf": (scenario_dict(duration=float("inf")), "duration", "finite"),
    "negative gravity": (scenario_dict(gravity=-9.81), "gravity", ">= 0"),
    "dt longer than the run": (scenario_dict(method__dt=6.0), "method.dt", "<= duration"),
    "L_A0 equal to L": (scenario_dict(method__initial_length_a=10.0),
                        "method.initial_length_a", "< tether.length"),
    "L_A0 beyond L": (scenario_dict(method__initial_length_a=12.0),
                      "method.initial_length_a", "< tether.length"),
    "L_A0 missing for vb-vfe": (scenario_dict(method__initial_length_a=DELETE),
                                "method.initial_length_a", "required"),
    "L_A0 with ancf": (scenario_dict(method__formulation="ancf", method__elements=[40]),
                       "method.initial_length_a", "vb-vfe"),
    "alpha with ancf": (scenario_dict(method__formulation="ancf", method__elements=[40],
                                      method__initial_length_a=DELETE),
                        "method.alpha", "absent or 0"),
    "two element counts for ancf": (scenario_dict(method__formulation="ancf",
                                                  method__initial_length_a=DELETE,
                                                  method__alpha=DELETE),
                                    "method.elements", "[N]"),
    "alpha table not starting at 0": (scenario_dict(method__alpha=[[1.0, 0.1], [2.0, 0.2]]),
                                      "method.alpha[0][0]", "first time must be 0"),
    "alpha table times not increasing": (scenario_dict(method__alpha=[[0, 0.1], [0, 0.2]]),
                                         "method.alpha[1][0]", "strictly increasing"),
    "alpha table row too short": (scenario_dict(method__alpha=[[0, 0.1], [1.0]]),
                                  "method.alpha[1]", "2 numbers"),
    "unknown integrator": (scenario_dict(method__integrator="euler"), "method.integrator",
                           "one of: rk4"),
    "unknown formulation": (scenario_dict(method__formulation="fem"), "method.formulation",
                            "vb-vfe, ancf"),
    "dimensionless not a bool": (scenario_dict(method__dimensionless=1),
                                 "method.dimensionless", "true or false"),
    "payload without mass": (scenario_dict(bottom={"type": "payload"}), "bottom.mass",
                             "required"),
    "mass on a free end": (scenario_dict(bottom={"mass": 1.0}), "bottom.mass", "payload"),
    "pinned without point": (scenario_dict(bottom={"type": "pinned"}), "bottom.point",
                             "required"),
    "pinned at the top": (scenario_dict(bottom={"type": "pinned", "point": [0, 0, 0]}),
                          "bottom.point", "differ"),
    # the planar model (method.dimension: 2) refuses what leaves the x-z plane
    "nonzero y in top.fixed": (scenario_dict(top={"fixed": [0, 0.5, 0]}, method__dimension=2),
                               "top.fixed[1]", "planar model (method.dimension: 2): y must be 0"),
    "nonzero y in bottom.point": (scenario_dict(bottom={"type": "pinned", "point": [1, 2, 0]},
                                                initial=DELETE, method__dimension=2),
                                  "bottom.point[1]", "planar model (method.dimension: 2): y"),
    "nonzero y in trajectory": (scenario_dict(top={"trajectory": [[0, 0, 0, 0], [1, 0, 1, 0]]},
                                              method__dimension=2),
                                "top.trajectory[1][2]", "planar model (method.dimension: 2): y"),
    "azimuth off the plane": (scenario_dict(initial__azimuth_deg=90, method__dimension=2),
                              "initial.azimuth_deg", "must be 0 or ±180 (got 90.0): at "
                                                     "initial.angle_deg 30"),
    "current across the plane": (scenario_dict(water={"level": 0, "current": [0.5, 0.1, 0]},
                                               method__dimension=2),
                                 "water.current[1]", "the y component must be 0 (got 0.1)"),
    "current table across the plane": (
        scenario_dict(water={"level": 0, "current": [[-5, 0.2, 0], [0, 0.5, -0.1]]},
                      method__dimension=2),
        "water.current[1][2]", "the y component must be 0 (got -0.1)"),
    "wind across the plane": (scenario_dict(air={"wind": [3, -2, 0]}, method__dimension=2),
                              "air.wind[1]", "the y component must be 0 (got -2.0)"),
    # method.dimension
    "dimension 4": (scenario_dict(method__dimension=4), "method.dimension",
                    "must be one of: auto, 2, 3 (got 4)"),
    "dimension as a string": (scenario_dict(method__dimension="3"), "method.dimension",
                              "auto, 2, 3 (got '3')"),
    "dimension as a float": (scenario_dict(method__dimension=3.0), "method.dimension",
                             "auto, 2, 3 (got 3.0)"),
    "dimension as a bool": (scenario_dict(method__dimension=True), "method.dimension",
                            "auto, 2, 3 (got true)"),
    "dimension as a word": (scenario_dict(method__dimension="spatial"), "method.dimension",
                            "auto, 2, 3"),
    # initial.azimuth_deg
    "azimuth out of range": (scenario_dict(initial__azimuth_deg=400), "initial.azimuth_deg",
                             "<= 360"),
    "azimuth as a string": (scenario_dict(initial__azimuth_deg="90"), "initial.azimuth_deg",
                            "without quotes"),
    "azimuth with a pinned end": (scenario_dict(bottom={"type": "pinned", "point": [1, 0, -9]},
                                                initial={"azimuth_deg": 90}),
                                  "initial.azimuth_deg", "bottom.point"),
    "azimuth on the equilibrium": (scenario_dict(initial={"shape": "equilibrium",
                                                          "azimuth_deg": 90}),
                                   "initial.azimuth_deg", "not used by shape equilibrium"),
    # water.current
    "current of two numbers": (scenario_dict(water={"level": 0, "current": [1, 0]}),
                               "water.current", "3 numbers [u, v, w]"),
    "current as a number": (scenario_dict(water={"level": 0, "current": 0.5}),
                            "water.current", "[u, v, w] or a depth table [[z, u, v], ...]"),
    "empty current": (scenario_dict(water={"level": 0, "current": []}), "water.current",
                      "depth table"),
    "current with a string": (scenario_dict(water={"level": 0, "current": [1, "0", 0]}),
                              "water.current[1]", "without quotes"),
    "current with nan": (scenario_dict(water={"level": 0, "current": [1, 0, float("nan")]}),
                         "water.current[2]", "finite"),
    "current with a bool": (scenario_dict(water={"level": 0, "current": [True, 0, 0]}),
                            "water.current[0]", "must be a number"),
    "current too fast": (scenario_dict(water={"level": 0, "current": [12, 12, 0]}),
                         "water.current", "a speed of 16.97 m/s: at most 15 m/s"),
    "current table row too short": (
        scenario_dict(water={"level": 0, "current": [[-5, 0.2, 0], [0, 0.5]]}),
        "water.current[1]", "3 numbers [z, u, v]"),
    "current table with a number for a row": (
        scenario_dict(water={"level": 0, "current": [[-5, 0.2, 0], 0.5]}),
        "water.current[1]", "3 numbers [z, u, v]"),
    "current table depths not increasing": (
        scenario_dict(water={"level": 0, "current": [[-5, 0.2, 0], [-5, 0.5, 0]]}),
        "water.current[1][0]", "strictly increasing (got -5.0 after -5.0)"),
    "current table of 17 rows": (
        scenario_dict(water={"level": 0, "current": [[float(z), 0.1, 0.0] for z in range(17)]}),
        "water.current", "at most 16 rows (got 17)"),
    "current table depths decreasing": (
        scenario_dict(water={"level": 0, "current": [[0, 0.2, 0], [-5, 0.5, 0]]}),
        "water.current[1][0]", "strictly increasing"),
    "current table with inf": (
        scenario_dict(water={"level": 0, "current": [[-5, 0.2, 0], [float("inf"), 0.5, 0]]}),
        "water.current[1][0]", "finite"),
    "current table too fast": (scenario_dict(water={"level": 0, "current": [[0, 0, -20]]}),
                               "water.current[0]", "at most 15 m/s"),
    "current outside water": (scenario_dict(air={"current": [1, 0, 0]}), "air.current",
                              "unknown key"),
    # air.wind
    "wind of four numbers": (scenario_dict(air={"wind": [1, 0, 0, 0]}), "air.wind",
                             "3 numbers [u, v, w]"),
    "wind as a string": (scenario_dict(air={"wind": "5 m/s"}), "air.wind", "3 numbers"),
    "wind with a string": (scenario_dict(air={"wind": [5, 0, "0"]}), "air.wind[2]",
                           "without quotes"),
    "wind with nan": (scenario_dict(air={"wind": [float("nan"), 0, 0]}), "air.wind[0]",
                      "finite"),
    "wind too fast": (scenario_dict(air={"wind": [0, 0, 150]}), "air.wind",
                      "a speed of 150 m/s: at most 100 m/s"),
    "wind at the top level": (scenario_dict(wind=[5, 0, 0]), "wind", "unknown key"),
    "wind in the water": (scenario_dict(water={"level": 0, "wind": [5, 0, 0]}), "water.wind",
                          "unknown key"),
    "short point": (scenario_dict(top={"fixed": [0, 0]}), "top.fixed", "3 numbers"),
    "fixed and trajectory": (scenario_dict(top={"fixed": [0, 0, 0],
                                                "trajectory": [[0, 0, 0, 0], [1, 0, 0, 0]]}),
                             "top", "exactly one"),
    "one-row trajectory": (scenario_dict(top={"trajectory": [[0, 0, 0, 0]]}),
                           "top.trajectory", "at least 2 rows"),
    "trajectory not from 0": (scenario_dict(top={"trajectory": [[0.5, 0, 0, 0], [1, 0, 0, 0]]}),
                              "top.trajectory[0][0]", "first time must be 0"),
    "angle out of range": (scenario_dict(initial__angle_deg=181), "initial.angle_deg",
                           "<= 180"),
    "sine without a pinned end": (scenario_dict(initial={"shape": "sine"}), "initial.shape",
                                  "pinned"),
    "sine between ends at different heights": (
        scenario_dict(bottom={"type": "pinned", "point": [1, 0, -1]}, initial={"shape": "sine"}),
        "initial.shape", "same height"),
    "amplitude on a straight shape": (scenario_dict(initial__amplitude=0.1),
                                      "initial.amplitude", "sine"),
    "angle with a pinned end": (scenario_dict(bottom={"type": "pinned", "point": [1, 0, -9]}),
                                "initial.angle_deg", "bottom.point"),
    "equilibrium without gravity": (scenario_dict(gravity=0, initial={"shape": "equilibrium"}),
                                    "initial.shape", "gravity > 0"),
    "zero output rate": (scenario_dict(output={"rate": 0}), "output.rate", "> 0"),
    "section not a mapping": (scenario_dict(output=1000), "output", "mapping"),
    "not a mapping at all": ([1, 2], "<string>", "mapping"),
    # water, air and the payload's environment keys
    "water level as a string": (scenario_dict(water={"level": "0.0"}), "water.level",
                                "without quotes"),
    "water level table not from 0": (scenario_dict(water={"level": [[1.0, 0.0], [2.0, 0.5]]}),
                                     "water.level[0][0]", "first time must be 0"),
    "water level table times not increasing": (
        scenario_dict(water={"level": [[0, 0.0], [2.0, 0.5], [2.0, 0.6]]}),
        "water.level[2][0]", "strictly increasing"),
    "water level table row too short": (scenario_dict(water={"level": [[0, 0.0], [1.0]]}),
                                        "water.level[1]", "2 numbers [t, z]"),
    "water level table of numbers": (scenario_dict(water={"level": [0.0, 0.5]}),
                                     "water.level[0]", "2 numbers [t, z]"),
    "water level table with a string": (scenario_dict(water={"level": [[0, "0.0"]]}),
                                        "water.level[0][1]", "string"),
    "water level table with nan": (scenario_dict(water={"level": [[0, 0.0], [1, float("nan")]]}),
                                   "water.level[1][1]", "finite"),
    "empty water level table": (scenario_dict(water={"level": []}), "water.level",
                                "at least 1 rows [t, z]"),
    "water level as a word": (scenario_dict(water={"level": "high tide"}), "water.level",
                              "must be a number, not a string"),
    "water level as a bool": (scenario_dict(water={"level": False}), "water.level",
                              "must be a number"),
    "water level nan": (scenario_dict(water={"level": float("nan")}), "water.level", "finite"),
    "water level missing": (scenario_dict(water={"density": 1000.0}), "water.level",
                            "required"),
    "negative water density": (scenario_dict(water={"level": 0.0, "density": -1}),
                               "water.density", "> 0"),
    "zero water density": (scenario_dict(water={"level": 0.0, "density": 0}),
                           "water.density", "> 0"),
    "negative normal drag in water": (scenario_dict(water={"level": 0.0, "drag_normal": -0.1}),
                                      "water.drag_normal", ">= 0"),
    "negative tangential drag in water": (
        scenario_dict(water={"level": 0.0, "drag_tangential": -0.1}),
        "water.drag_tangential", ">= 0"),
    "negative added mass": (scenario_dict(water={"level": 0.0, "added_mass": -1}),
                            "water.added_mass", ">= 0"),
    "water density as a string": (scenario_dict(water={"level": 0.0, "density": "1025"}),
                                  "water.density", "string"),
    "unknown key under water": (scenario_dict(water={"level": 0.0, "densty": 1025.0}),
                                "water.densty", "did you mean 'density'"),
    "water not a mapping": (scenario_dict(water=0.0), "water", "mapping"),
    "negative air density": (scenario_dict(air={"density": -1.2}), "air.density", ">= 0"),
    "negative air drag": (scenario_dict(air={"drag_tangential": -1}), "air.drag_tangential",
                          ">= 0"),
    "air drag as a bool": (scenario_dict(air={"drag_normal": True}), "air.drag_normal",
                           "must be a number"),
    "unknown key under air": (scenario_dict(air={"level": 0.0}), "air.level", "unknown key"),
    "negative payload volume": (scenario_dict(bottom={"type": "payload", "mass": 1.0,
                                                      "volume": -1e-4}),
                                "bottom.volume", ">= 0"),
    "negative payload drag area": (scenario_dict(bottom={"type": "payload", "mass": 1.0,
                                                         "drag_area": -0.1}),
                                   "bottom.drag_area", ">= 0"),
    "payload drag coefficient nan": (scenario_dict(bottom={"type": "payload", "mass": 1.0,
                                                           "drag_coefficient": float("nan")}),
                                     "bottom.drag_coefficient", "finite"),
    "volume on a free end": (scenario_dict(bottom={"type": "free", "volume": 1e-4}),
                             "bottom.volume", "only allowed with bottom.type: payload"),
    "drag area on a pinned end": (scenario_dict(bottom={"type": "pinned", "point": [1, 0, -9],
                                                        "drag_area": 0.01}),
                                  "bottom.drag_area", "only allowed with bottom.type: payload"),
    # winch
    "winch not a mapping": (scenario_dict(winch=0.5), "winch", "must be a mapping"),
    "unknown key under winch": (scenario_dict(winch={"sped": 0.5}), "winch.sped",
                                "did you mean 'speed'"),
    "winch speed as a string": (scenario_dict(winch={"speed": "0.5"}), "winch.speed",
                                "without quotes"),
    "winch speed nan": (scenario_dict(winch={"speed": float("nan")}), "winch.speed", "finite"),
    "winch speed of 25 m/s": (scenario_dict(winch={"speed": 25}), "winch.speed",
                              "at most 20 m/s either way"),
    "winch speed row of -21 m/s": (scenario_dict(winch={"speed": [[0, 0], [1, 0.5], [2, -21]]}),
                                   "winch.speed[2][1]", "at most 20 m/s either way"),
    "empty winch speed table": (scenario_dict(winch={"speed": []}), "winch.speed",
                                "at least 1 rows [t, v]"),
    "winch speed table not starting at 0": (scenario_dict(winch={"speed": [[1, 0.5]]}),
                                            "winch.speed[0][0]", "first time must be 0"),
    "winch speed table times not increasing": (
        scenario_dict(winch={"speed": [[0, 0], [2, 0.5], [2, 0.0]]}), "winch.speed[2][0]",
        "strictly increasing"),
    "winch speed row too long": (scenario_dict(winch={"speed": [[0, 0, 1]]}), "winch.speed[0]",
                                 "2 numbers [t, v]"),
    "winch speed row with inf": (scenario_dict(winch={"speed": [[0, 0], [1, float("inf")]]}),
                                 "winch.speed[1][1]", "finite"),
    "zero min_length": (scenario_dict(winch={"min_length": 0}), "winch.min_length", "> 0"),
    "min_length beyond the line out": (scenario_dict(winch={"min_length": 10.5}),
                                       "winch.min_length", "<= tether.length (10.0)"),
    "max_length short of the line out": (scenario_dict(winch={"max_length": 9.5}),
                                         "winch.max_length", "at least the length out at t = 0"),
    "max_length of 1000 km": (scenario_dict(winch={"max_length": 1e6}), "winch.max_length",
                              "at most the longest tether"),
    "zero winch max_speed": (scenario_dict(winch={"max_speed": 0.0}), "winch.max_speed", "> 0"),
    "winch max_speed of 30 m/s": (scenario_dict(winch={"max_speed": 30}), "winch.max_speed",
                                  "must be <= 20 m/s"),
    "negative winch max_acceleration": (scenario_dict(winch={"max_acceleration": -1}),
                                        "winch.max_acceleration", "> 0"),
    "winch max_acceleration of 10 g": (scenario_dict(winch={"max_acceleration": 98.1}),
                                       "winch.max_acceleration", "must be <= 50 m/s^2"),
    "winch max_acceleration as a bool": (scenario_dict(winch={"max_acceleration": True}),
                                         "winch.max_acceleration", "must be a number"),
    "winch with a pinned bottom": (scenario_dict(bottom={"type": "pinned", "point": [1, 0, -9]},
                                                 initial=DELETE, winch={"speed": 0.5}),
                                   "winch", "not allowed with bottom.type: pinned"),
    "winch with the paper's vfe": (scenario_dict(method__vfe="paper", winch={"speed": 0.5}),
                                   "winch", "not allowed with method.vfe: paper"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_names_the_key(case):
    mapping, key, fragment = BAD[case]
    err = error_of(mapping)
    assert err.key == key
    assert str(err).startswith(f"{key}: ")
    assert fragment in err.message
    assert "\n" not in str(err)


@pytest.mark.parametrize("text, key, fragment", [
    (BASE_YAML.replace("length: 10.0", 'length: "10.0"'), "tether.length", "string"),
    (BASE_YAML.replace("dt: 1e-5", "dt: .nan"), "method.dt", "finite"),
    (BASE_YAML.replace("dt: 1e-5", "dt: .inf"), "method.dt", "finite"),
    (BASE_YAML.replace("duration: 5.0\n", ""), "duration", "required"),
    (BASE_YAML + "output: {rate: 1000, rat: 10}\n", "output.rat", "did you mean 'rate'"),
    (BASE_YAML + 'water: {level: "0.0"}\n', "water.level", "string"),
    (BASE_YAML + "water: {level: .nan}\n", "water.level", "finite"),
    (BASE_YAML + "water:\n  level:\n    - [0, 0.0]\n    - [0, 0.5]\n", "water.level[1][0]",
     "strictly increasing"),
    (BASE_YAML + "water: {level: [[0, 0.0], [1, 0.5m]]}\n", "water.level[1][1]", "string"),
    (BASE_YAML + "bottom: {type: payload, mass: 1, volume: -1e-4}\n", "bottom.volume", ">= 0"),
    (BASE_YAML + "water: {level: 0, current: [0.5, 0, 0m]}\n", "water.current[2]", "string"),
    (BASE_YAML + "water:\n  level: 0\n  current:\n    - [-5, 0.2, 0]\n    - [-5, .nan, 0]\n",
     "water.current[1][1]", "finite"),
    (BASE_YAML + "air: {wind: [3, 0, .inf]}\n", "air.wind[2]", "finite"),
    (BASE_YAML + "  dimension: three\n", "method.dimension", "auto, 2, 3"),
    (BASE_YAML + "winch:\n  speed:\n    - [0, 0.0]\n    - [1, 0.5 m/s]\n", "winch.speed[1][1]",
     "string"),
    (BASE_YAML + "winch: {speed: 0.5, max_length: .inf}\n", "winch.max_length", "finite"),
])
def test_bad_yaml_values_name_the_key(tmp_path, text, key, fragment):
    path = write(tmp_path, text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert info.value.key == key
    assert fragment in str(info.value)
    assert info.value.source == str(path)


def test_yaml_syntax_error_names_the_file_and_line(tmp_path):
    path = write(tmp_path, BASE_YAML.replace("  initial_length_a: 5.0", "  initial_length_a: [5.0"),
                 name="broken.yaml")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    text = str(info.value)
    assert text.startswith(f"{path}: invalid YAML at line ")
    assert "broken.yaml" in text


def test_yaml_syntax_error_reports_the_right_line(tmp_path):
    path = write(tmp_path, "duration: 5.0\ntether:\n  length: 10.0\n bad: indentation\n")
    with pytest.raises(ScenarioError, match=r"at line 4\b"):
        load_scenario(path)


def test_duplicate_yaml_key_is_an_error(tmp_path):
    path = write(tmp_path, BASE_YAML + "duration: 6.0\n")
    with pytest.raises(ScenarioError, match=r"line 7, column 1: found duplicate key 'duration'"):
        load_scenario(path)


def test_empty_file_is_an_error(tmp_path):
    path = write(tmp_path, "# nothing here\n")
    with pytest.raises(ScenarioError, match="must be a mapping"):
        load_scenario(path)


# --------------------------------------------------------------------------- physical limits

PAYLOAD_50KG = {"type": "payload", "mass": 50.0}
STEEL = {"length": 30.0, "diameter": 2e-3, "density": 7850.0, "youngs_modulus": 200e9}
DYNEEMA = {"length": 100.0, "diameter": 2e-3, "density": 975.0, "youngs_modulus": 110e9}

OUT_OF_RANGE = {
    "E far too stiff": (scenario_dict(tether__youngs_modulus=1e20), "tether.youngs_modulus",
                        "must be in [1e5, 1e12] Pa"),
    "E too soft": (scenario_dict(tether__youngs_modulus=5e4), "tether.youngs_modulus",
                   "must be in [1e5, 1e12] Pa"),
    "diameter of 1e-12 m": (scenario_dict(tether__diameter=1e-12), "tether.diameter",
                            "must be in [1e-5, 1] m"),
    "diameter of 2 m": (scenario_dict(tether__diameter=2.0), "tether.diameter",
                        "must be in [1e-5, 1] m"),
    "diameter a fifth of the length": (scenario_dict(tether__diameter=0.5, tether__length=2.5,
                                                     method__initial_length_a=1.0),
                                       "tether.diameter", "at most tether.length / 10 = 0.25 m"),
    "density of a gas": (scenario_dict(tether__density=1.2), "tether.density",
                         "must be in [100, 2.5e4] kg/m^3"),
    "density beyond osmium": (scenario_dict(tether__density=1e5), "tether.density",
                              "must be in [100, 2.5e4] kg/m^3"),
    "length of 1 cm": (scenario_dict(tether__length=0.01, method__initial_length_a=0.005,
                                     method__alpha=0.0), "tether.length",
                       "must be in [0.1, 1e5] m"),
    "length of 1000 km": (scenario_dict(tether__length=1e6), "tether.length",
                          "must be in [0.1, 1e5] m"),
    "line sagging under its own weight": (scenario_dict(tether__youngs_modulus=1e5),
                                          "tether.youngs_modulus", "own weight would stretch"),
    "200 000 elements": (scenario_dict(method__elements=[100000, 100000]), "method.elements",
                         "at most 2000 elements in all (got 200000)"),
    "2001 ancf elements": (scenario_dict(method={"formulation": "ancf", "elements": [2001],
                                                 "dt": 1e-5}),
                           "method.elements", "at most 2000 elements in all (got 2001)"),
    "payload that stretches the line twofold": (
        scenario_dict(bottom={"type": "payload", "mass": 150.0}), "bottom.mass",
        "its weight would stretch the tether by 144 %"),
    "payload of 1000 t": (scenario_dict(tether=STEEL, bottom={"type": "payload", "mass": 1e6}),
                          "bottom.mass", "must be <= 1e5 kg"),
    "gravity of 100 g": (scenario_dict(gravity=981.0), "gravity", "must be <= 100 m/s^2"),
}


@pytest.mark.parametrize("case", sorted(OUT_OF_RANGE))
def test_a_value_no_tether_has_is_refused_in_one_line_naming_the_key(case):
    mapping, key, fragment = OUT_OF_RANGE[case]
    err = error_of(mapping)
    assert err.key == key
    assert str(err).startswith(f"{key}: ")
    assert fragment in err.message
    assert "\n" not in str(err)


@pytest.mark.parametrize("changes", [
    dict(tether=STEEL, bottom=PAYLOAD_50KG),                  # a steel wire, 200 GPa
    dict(tether=DYNEEMA, bottom=PAYLOAD_50KG, method__initial_length_a=50.0),   # 100 m
    dict(bottom=PAYLOAD_50KG),                 # 50 kg on the 1 mm fluorocarbon line: 48 %
    dict(tether__length=0.5, method__initial_length_a=0.25, method__alpha=0.01),
    dict(tether__youngs_modulus=1e5, tether__length=1.2, tether__diameter=0.05,
         tether__density=5540.0, method__initial_length_a=0.6),           # softer than model 0
    dict(tether__youngs_modulus=1e12, tether__diameter=1e-5),             # the ends of the ranges
    dict(tether__length=0.1, tether__diameter=0.01, method__initial_length_a=0.05,
         method__alpha=0.0),                                              # L / D = 10
    dict(tether__density=100.0), dict(tether__density=25000.0),
    dict(method__elements=[1000, 1000]), dict(gravity=100.0),
], ids=["steel-50kg", "dyneema-100m", "fluorocarbon-50kg", "half-metre", "soft", "stiff-thin",
        "slenderness-10", "light", "dense", "2000-elements", "10g"])
def test_the_limits_admit_real_tethers(changes):
    parse_scenario(scenario_dict(**changes))


@pytest.mark.parametrize("alpha, duration, side, t_off", [
    (-1.0, 5.0, "below 0 (body A vanishes)", 5.0),          # L_A0 5 m: reaches 0 at the end
    (-2.0, 5.0, "below 0 (body A vanishes)", 2.5),
    (2.0, 5.0, "above tether.length (body B vanishes)", 2.5),
    ([[0, 0.1], [2, -3.0]], 5.0, "below 0 (body A vanishes)", 2.0 + 5.2 / 3.0),
    ([[0, 0.0], [1, 1.0], [6, 0.0]], 6.0, "above tether.length (body B vanishes)", 6.0),
    ([[0, 0.0], [3, 2.0], [6, -2.0]], 6.0, "above tether.length (body B vanishes)", 5.5),
], ids=["constant-to-0-at-the-end", "constant-down", "constant-up", "table-down",
        "table-up-at-the-end", "table-up-before-the-turn"])
def test_alpha_that_takes_the_boundary_off_the_tether_says_when(alpha, duration, side, t_off):
    """L_A0 = 5 m on a 10 m tether; the error names method.alpha and the time L_A leaves."""
    err = error_of(scenario_dict(method__alpha=alpha, duration=duration))
    assert err.key == "method.alpha"
    assert str(err).startswith("method.alpha: would take L_A " + side)
    assert f"at t = {t_off:.6g} s" in err.message
    assert "\n" not in str(err)


@pytest.mark.parametrize("alpha, duration", [
    (-0.999, 5.0),                              # L_A 0.005 m at the end: a short body, on it
    (0.999, 5.0),
    ([[0, 0.1], [4, -3.0]], 5.0),               # 5.4 m at 4 s, 2.4 m at the end
    ([[0, 0.0], [5.5, -100.0]], 5.0),           # the row that would take it off comes later
    ([[0, 1.0], [4.9, 0.0]], 5.0),              # 9.9 m from 4.9 s on
], ids=["down-to-5mm", "up-to-5mm", "table-turns", "row-after-the-end", "table-stops"])
def test_alpha_that_keeps_the_boundary_on_the_tether_is_accepted(alpha, duration):
    parse_scenario(scenario_dict(method__alpha=alpha, duration=duration))


def test_alpha_track_is_not_checked_against_the_tether():
    d = _tracking_base()
    d["duration"] = 1e9                         # as long as the live node runs
    assert parse_scenario(d).method.alpha == "track"


def test_scenario_error_survives_pickling():
    err = error_of(scenario_dict(tether__length=-1.0))
    again = pickle.loads(pickle.dumps(err))
    assert (again.key, again.message, str(again)) == (err.key, err.message, str(err))


# --------------------------------------------------------------------------- documentation

def _leaf_keys(d, path=""):
    for key, value in d.items():
        dotted = f"{path}.{key}" if path else key
        yield dotted
        if isinstance(value, dict):
            yield from _leaf_keys(value, dotted)


def test_every_key_is_documented():
    doc = (ROOT / "docs" / "scenario.md").read_text()
    keys = set()
    for mapping in ROUND_TRIP_CASES + [scenario_dict(bottom={"type": "pinned", "point": [1, 0, 0]},
                                                     initial={"shape": "sine"})]:
        keys.update(_leaf_keys(parse_scenario(mapping).to_dict()))
    missing = sorted(k for k in keys if f"`{k}`" not in doc)
    assert not missing, f"docs/scenario.md does not document {missing}"


def _tracking_base():
    return load_scenario(SCENARIOS / "hanging_payload_tracking.yaml").to_dict()


def test_alpha_track_needs_water_and_takes_its_own_keys():
    s = parse_scenario(_tracking_base())
    assert s.method.alpha == "track" and s.method.alpha_max == 0.5 and s.method.track_time == 0.3
    assert parse_scenario(s.to_dict()) == s
    d = _tracking_base()
    del d["water"]
    with pytest.raises(ScenarioError, match=r"^method\.alpha: .*water"):
        parse_scenario(d)
    d = _tracking_base()
    d["method"]["alpha"] = "follow"
    with pytest.raises(ScenarioError, match=r"^method\.alpha: "):
        parse_scenario(d)
    d = _tracking_base()
    d["method"]["alpha"] = 0.1
    with pytest.raises(ScenarioError, match=r"^method\.alpha_max: only allowed"):
        parse_scenario(d)
    d = _tracking_base()
    d["method"]["alpha_max"] = -1.0
    with pytest.raises(ScenarioError, match=r"^method\.alpha_max: "):
        parse_scenario(d)
