"""The winch's drive (model.winch.WinchDrive): the drum's profile that a speed command gives,
against closed forms and quadrature; and what the scene makes of a scenario's winch
(scene.winch_drive, scene.tether_params).  Pure numpy: nothing here steps the model."""
import copy
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from vbvfe_ros import scene
from vbvfe_ros.model.winch import (
    KINDS, MAX_ACCELERATION, MAX_LENGTH_FACTOR, MAX_SPEED, MIN_LENGTH, WinchDrive, profile_at,
)
from vbvfe_ros.scenario import load_scenario, parse_scenario

SAMPLING_SCENE = (Path(__file__).resolve().parents[1] / "config" / "scenarios"
                  / "winch_sampling.yaml")

#: the sampling job's drum: 4 m out, 1 to 12 m, 1 m/s, 1 m/s²
DRUM = dict(length=4.0, min_length=1.0, max_length=12.0, max_speed=1.0, max_acceleration=1.0)
#: lower 6 m at 0.5 m/s from 12 s, hold 10 s, reel 6 m back in (ramps of 0.5 m/s²)
SAMPLING = [[0, 0.0], [12, 0.0], [13, 0.5], [24, 0.5], [25, 0.0], [35, 0.0], [36, -0.5],
            [47, -0.5], [48, 0.0]]


def drum(**changes):
    return WinchDrive(**{**DRUM, **changes})


def rough_command(seed, rows=12, span=40.0, speed=3.0):
    """A table that asks for everything: steps and steep ramps beyond the limits both ways."""
    rng = np.random.default_rng(seed)
    t = np.concatenate(([0.0], np.sort(rng.uniform(0.0, span, rows - 1))))
    v = rng.uniform(-speed, speed, rows)
    v[rng.random(rows) < 0.3] = 0.0
    return np.column_stack((t, v))


COMMANDS = {
    "constant": 0.7,
    "beyond max_speed": 3.0,
    "reeling in": -2.5,
    "the sampling job": SAMPLING,
    "steep ramps": [[0, 0.0], [1, 2.0], [2, -2.0], [4, 0.3]],
    **{f"rough {seed}": rough_command(seed) for seed in range(4)},
}


def dense(rows, extra=5.0, n=20001):
    """Times over the profile and past its end, with every row's time and its neighbours."""
    t = np.linspace(rows[0, 0], rows[-1, 0] + extra, n)
    near = np.concatenate([rows[:, 0] + d for d in (-1e-9, 0.0, 1e-9)])
    return np.sort(np.concatenate((t, near[near >= rows[0, 0]])))


# --------------------------------------------------------------------------- the integral

@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_the_length_is_the_exact_integral_of_the_speed(name):
    d = drum()
    rows, _ = d.plan(0.0, 4.0, 0.0, COMMANDS[name])
    t, v, L = rows.T
    # the rows as the contract writes them: L_{i+1} = L_i + (v_i + v_{i+1}) / 2 (t_{i+1} - t_i)
    assert np.all(np.diff(t) > 0.0)
    assert np.allclose(L[1:], L[:-1] + 0.5 * (v[1:] + v[:-1]) * np.diff(t), rtol=0, atol=1e-12)
    # and the evaluated profile: L(t) - L(t0) against quadrature of the evaluated speed
    def speed(s):
        return profile_at(rows, s)[1]
    for end in np.linspace(t[0], t[-1] + 3.0, 17)[1:]:
        inside = t[(t > t[0]) & (t < end)]
        area, err = quad(speed, t[0], end, points=inside if len(inside) else None, limit=500,
                         epsabs=1e-11, epsrel=1e-11)
        assert profile_at(rows, end)[0] - L[0] == pytest.approx(area, abs=1e-10), end


def test_a_constant_command_from_rest_is_the_closed_form():
    """A step to c from rest: v = a t up to c (at t = c / a), L = L0 + a t² / 2 there, then
    L0 + c t − c² / (2 a); the drum brakes at a where c² = 2 a (12 m − L), at
    t_b = (12 m − L0) / c, so that L = 12 m − v² / (2 a) until it stops, c / a later."""
    d = drum(max_speed=2.0, max_acceleration=0.8)
    c, a, L0 = 1.5, 0.8, 4.0
    rows, _ = d.plan(0.0, L0, 0.0, c)
    t_b = (12.0 - L0) / c
    t = np.linspace(0.0, t_b + c / a + 2.0, 1001)
    L, v, acc = profile_at(rows, t)
    ramp, braking, stopped = t < c / a, (t >= t_b) & (t < t_b + c / a), t >= t_b + c / a
    expect_v = np.select([ramp, braking, stopped], [a * t, c - a * (t - t_b), 0.0], c)
    expect_L = np.select([ramp, braking, stopped],
                         [L0 + 0.5 * a * t ** 2, 12.0 - expect_v ** 2 / (2 * a), 12.0],
                         L0 + c * t - c ** 2 / (2 * a))
    assert np.allclose(v, expect_v, rtol=0, atol=1e-13)
    assert np.allclose(L, expect_L, rtol=0, atol=1e-12)
    assert np.all(acc[ramp] == a) and np.all(acc[braking] == -a)
    assert np.all(acc[~ramp & ~braking] == 0.0)
    np.testing.assert_allclose(rows, [[0.0, 0.0, L0], [c / a, c, L0 + c ** 2 / (2 * a)],
                                      [t_b, c, 12.0 - c ** 2 / (2 * a)],
                                      [t_b + c / a, 0.0, 12.0]], rtol=0, atol=1e-12)
    assert rows[-1, 1:].tolist() == [0.0, 12.0]


# --------------------------------------------------------------------------- the limits

@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_no_limit_is_ever_exceeded(name):
    d = drum()
    rows, _ = d.plan(0.0, 4.0, 0.0, COMMANDS[name])
    t = dense(rows)
    L, v, a = profile_at(rows, t)
    assert np.all(np.abs(v) <= d.max_speed * (1 + 1e-12))
    assert np.all(np.abs(a) <= d.max_acceleration * (1 + 1e-12))
    assert np.all((L >= d.min_length - 1e-12) & (L <= d.max_length + 1e-12))
    # no jump in speed at a row (a rate-limited drum), and the speed is dL/dt
    for ti in rows[1:, 0]:
        before, after = profile_at(rows, ti - 1e-7)[1], profile_at(rows, ti + 1e-7)[1]
        assert abs(after - before) <= 3e-7 * d.max_acceleration
    h = 1e-4
    mid = t[(t > t[0] + h) & (t < t[-1] - h)][::50]
    mid = mid[np.abs(mid[:, None] - rows[None, :, 0]).min(axis=1) > 2 * h]   # v has kinks there
    slope = (profile_at(rows, mid + h)[0] - profile_at(rows, mid - h)[0]) / (2 * h)
    assert np.allclose(slope, profile_at(rows, mid)[1], rtol=0, atol=1e-8)
    # it ends at rest for good: at 0 m/s, held there
    assert rows[-1, 1] == 0.0


@pytest.mark.parametrize("start, command, limit", [
    ((0.0, 4.0, 0.0), 1.7, "max_length"),              # at max_speed, then brakes
    ((0.0, 4.0, 0.0), -0.35, "min_length"),
    ((2.0, 11.9, 0.0), 3.0, "max_length"),             # brakes during the ramp up (quadratic)
    ((0.0, 1.5, -0.9), -0.9, "min_length"),            # starts 0.5 m away at 0.9 m/s
    ((0.0, 4.0, 0.0), [[0, 0.0], [3, 1.0], [40, 0.2]], "max_length"),  # on a ramp of the command
])
def test_braking_stops_exactly_at_the_length_limit(start, command, limit):
    d = drum()
    rows, events = d.plan(*start, command)
    a = d.max_acceleration
    target = getattr(d, limit)
    assert abs(rows[-1, 2] - target) <= 1e-9 and rows[-1, 1] == 0.0
    # the braking row: it starts where v² = 2 a ΔL, and slows at exactly a to the limit
    t_b, v_b, L_b = rows[-2]
    assert v_b ** 2 == pytest.approx(2 * a * abs(target - L_b), abs=1e-9)
    assert (rows[-1, 0] - t_b) == pytest.approx(abs(v_b) / a, abs=1e-12)
    braking = [e for e in events if e[1] == limit]
    assert len(braking) == 1 and braking[0][0] == pytest.approx(t_b, abs=1e-12)
    t = np.linspace(t_b, rows[-1, 0] + 2.0, 2001)
    L, v, acc = profile_at(rows, t)
    assert np.all(np.abs(acc) <= a * (1 + 1e-12))
    assert np.all(np.abs(L - target) <= abs(target - L_b) + 1e-12)
    assert np.all(np.abs(L[t >= rows[-1, 0]] - target) <= 1e-9)


def test_the_brake_starts_inside_the_ramp_where_the_quadratic_says():
    """From rest 0.5 m below max_length, a step to max_speed: v = a t and the line left
    0.5 − a t²/2 meet v² = 2 a ΔL at t = √(0.5 / a), before the ramp ends."""
    d = drum(max_length=4.5, max_speed=2.0, max_acceleration=1.0)
    rows, events = d.plan(0.0, 4.0, 0.0, 2.0)
    t_b = math.sqrt(0.5)
    np.testing.assert_allclose(rows, [[0.0, 0.0, 4.0], [t_b, t_b, 4.25], [2 * t_b, 0.0, 4.5]],
                               rtol=0, atol=1e-12)
    assert [e[1] for e in events] == ["max_acceleration", "max_length"]
    assert events[1][0] == pytest.approx(t_b, abs=1e-12)


# --------------------------------------------------------------------------- the events

def test_each_clamp_gives_one_event_at_the_time_it_starts_to_act():
    d = drum()
    rows, events = d.plan(0.0, 4.0, 0.0, 3.0)
    # ramp at 1 m/s² from 0 s, at 1 m/s from 1 s (4.5 m), braking 0.5 m before 12 m: at 8 s
    assert [(e[0], e[1]) for e in events] == [(0.0, "max_acceleration"), (1.0, "max_speed"),
                                              (8.0, "max_length")]
    rows, events = d.plan(0.0, 4.0, 0.0, -3.0)
    # to -1 m/s at 1 s (3.5 m), braking at 1.5 m: 2 s later
    assert [(e[0], e[1]) for e in events] == [(0.0, "max_acceleration"), (1.0, "max_speed"),
                                              (3.0, "min_length")]
    kinds = set()
    for t, kind, text in events + d.plan(0.0, 4.0, 0.0, 3.0)[1]:
        assert kind in KINDS and isinstance(t, float)
        assert isinstance(text, str) and "\n" not in text and any(c.isdigit() for c in text)
        kinds.add(kind)
    assert kinds == set(KINDS)
    text = dict((k, x) for _, k, x in events)
    assert "max_speed 1 m/s (to -3 m/s)" in text["max_speed"]
    assert "min_length 1 m" in text["min_length"] and "t = 4 s" in text["min_length"]
    # a command ramp steeper than max_acceleration: the event where the drum starts to lag
    _, events = d.plan(0.0, 4.0, 0.0, [[0, 0.0], [2, 0.5], [2.25, -0.5]])
    assert events[0][:2] == (2.0, "max_acceleration") and "-4 m/s²" in events[0][2]
    assert [e[1] for e in events[1:]] == ["min_length"]     # -0.5 m/s held: down to 1 m


def test_holding_at_a_limit_is_an_event_when_the_plan_starts_there():
    _, events = drum().plan(5.0, 12.0, 0.0, 0.3)
    assert [(e[0], e[1]) for e in events] == [(5.0, "max_length")]
    assert drum().plan(5.0, 12.0, 0.0, 0.0)[1] == []        # at rest there: no clamp acts


# --------------------------------------------------------------------------- unchanged, left

def test_a_command_within_every_limit_comes_back_unchanged():
    d = drum()
    rows, events = d.plan(0.0, 4.0, 0.0, SAMPLING)
    assert events == []
    command = np.array(SAMPLING)
    # the same breakpoints (merged where the command is straight: none is), its speeds there
    assert np.array_equal(rows[:, 0], command[:, 0])
    assert np.array_equal(rows[:, 1], command[:, 1])
    np.testing.assert_allclose(rows[:, 2], [4, 4, 4.25, 9.75, 10, 10, 9.75, 4.25, 4], atol=1e-12)
    # a table with rows on one straight line comes back with those merged
    rows, _ = d.plan(0.0, 4.0, 0.0, [[0, 0.0], [1, 0.2], [2, 0.4], [3, 0.0]])
    assert rows[:, 0].tolist() == [0.0, 2.0, 3.0]
    assert rows[:, 1].tolist() == pytest.approx([0.0, 0.4, 0.0], abs=1e-15)


def test_a_command_reversal_at_a_limit_leaves_it():
    d = drum()
    # pushing into max_length until 30 s, then turning back over a 1 s ramp through 0 at 30.5 s
    rows, events = d.plan(0.0, 4.0, 0.0, [[0, 0.5], [30, 0.5], [31, -0.5], [35, -0.5],
                                          [36, 0.0]])
    t_stop = 16.5               # 0.5 m/s from 0.5 s, braking at 11.875 m from 16 s, at 12 m
    L, v, _ = profile_at(rows, np.linspace(t_stop, 30.5, 50))
    assert np.all(L == 12.0) and np.all(v == 0.0)                   # held while it pushes
    L, v, _ = profile_at(rows, [30.75, 31.0, 33.0])
    assert np.allclose(v, [-0.25, -0.5, -0.5], rtol=0, atol=1e-12)  # left as it turned back
    assert np.all(np.diff(L) < 0.0) and L[0] < 12.0
    assert rows[-1, 2] == pytest.approx(12.0 - 0.125 - 2.0 - 0.25, abs=1e-12)
    assert [e[1] for e in events] == ["max_acceleration", "max_length"]
    # held at min_length, a step back out (-1 to 0.8 m/s in 1 ms, through 0 at t_0 = 10 s +
    # 1/1800 s) leaves it as it crosses 0, at max_acceleration
    rows, events = d.plan(0.0, 1.0, 0.0, [[0, -1.0], [10, -1.0], [10.001, 0.8]])
    t_0 = 10.0 + 1.0 / 1800.0
    L, v, _ = profile_at(rows, [5.0, t_0, 10.5, 12.0])
    assert L[0] == L[1] == 1.0 and v[0] == v[1] == 0.0
    assert v[2] == pytest.approx(10.5 - t_0, abs=1e-12)
    assert v[3] == pytest.approx(0.8, abs=1e-12) and L[3] > 1.0
    assert [e[1] for e in events] == ["min_length", "max_acceleration", "max_length"]
    assert events[1][0] == pytest.approx(t_0, abs=1e-12)


def test_a_plan_from_a_state_of_another_plan_continues_it():
    """What a new command does: from (L, v) of the old profile at t1 the same command gives
    the same profile after t1 (the drive has no hidden state)."""
    d = drum()
    command = COMMANDS["rough 1"]
    rows, _ = d.plan(0.0, 4.0, 0.0, command)
    for t1 in (3.3, 11.0, 27.25):
        L1, v1, _ = profile_at(rows, t1)
        again, _ = d.plan(t1, L1, v1, command)
        t = np.linspace(t1, rows[-1, 0] + 2.0, 3001)
        assert np.allclose(profile_at(again, t)[0], profile_at(rows, t)[0], rtol=0, atol=1e-9)
        assert np.allclose(profile_at(again, t)[1], profile_at(rows, t)[1], rtol=0, atol=1e-9)


def test_t_end_cuts_the_plan_and_the_rows_are_merged():
    d = drum()
    full, _ = d.plan(0.0, 4.0, 0.0, SAMPLING)
    cut, _ = d.plan(0.0, 4.0, 0.0, SAMPLING, t_end=30.0)
    assert cut[-1, 0] <= 30.0
    t = np.linspace(0.0, 30.0, 301)
    assert np.array_equal(profile_at(cut, t)[0], profile_at(full, t)[0])
    rows, _ = d.plan(0.0, 4.0, 0.0, 0.5, t_end=5.0)
    assert rows.tolist() == [[0.0, 0.0, 4.0], [0.5, 0.5, 4.125]]   # 0.5 m/s holds after it
    for rows in (d.plan(0.0, 4.0, 0.0, COMMANDS[n])[0] for n in sorted(COMMANDS)):
        slope = np.diff(rows[:, 1]) / np.diff(rows[:, 0])
        assert np.all(np.abs(np.diff(slope)) > 1e-9)       # no row inside a straight piece


# --------------------------------------------------------------------------- defaults, bad input

def test_the_defaults():
    d = WinchDrive(4.0)
    assert (d.min_length, d.max_length, d.max_speed, d.max_acceleration) == (
        MIN_LENGTH, MAX_LENGTH_FACTOR * 4.0, MAX_SPEED, MAX_ACCELERATION)
    assert (MIN_LENGTH, MAX_LENGTH_FACTOR, MAX_SPEED, MAX_ACCELERATION) == (0.5, 3.0, 2.0, 1.0)
    assert WinchDrive(0.3).min_length == 0.3              # a line shorter than the default
    rows, events = WinchDrive(4.0).plan(0.0, 4.0, 0.0, 0.0)
    assert rows.tolist() == [[0.0, 0.0, 4.0]] and events == []


@pytest.mark.parametrize("kwargs, name", [
    (dict(min_length=0.0), "min_length"), (dict(min_length=5.0), "min_length"),
    (dict(max_length=3.0), "max_length"), (dict(max_speed=0.0), "max_speed"),
    (dict(max_acceleration=-1.0), "max_acceleration"), (dict(length=float("nan")), "length"),
    (dict(max_speed=float("inf")), "max_speed"),
])
def test_a_drive_outside_its_own_limits_is_refused(kwargs, name):
    with pytest.raises(ValueError, match=rf"^{name}: "):
        drum(**kwargs)


@pytest.mark.parametrize("args, name", [
    ((0.0, 13.0, 0.0, 0.5), "length0"), ((0.0, 4.0, 1.5, 0.5), "speed0"),
    ((0.0, 11.9, 0.9, 0.5), "speed0"),           # 0.1 m left at 0.9 m/s: cannot stop
    ((0.0, 4.0, 0.0, [[0, 0.5], [0, 0.6]]), "command"),
    ((0.0, 4.0, 0.0, float("nan")), "command"), ((5.0, 4.0, 0.0, 0.5, 4.0), "t_end"),
])
def test_a_start_outside_the_limits_or_a_bad_command_is_refused(args, name):
    with pytest.raises(ValueError, match=rf"^{name}"):
        drum().plan(*args)


# --------------------------------------------------------------------------- the scene

SCENE = {"duration": 5.0,
         "tether": {"length": 10.0, "diameter": 0.001, "density": 1780.0,
                    "youngs_modulus": 1.3e9},
         "top": {"fixed": [0.0, 0.0, 12.0]},
         "bottom": {"type": "payload", "mass": 0.5},
         "method": {"elements": [10, 10], "initial_length_a": 5.0, "dt": 1.0e-5}}


def scene_with(winch=None, **method):
    d = copy.deepcopy(SCENE)
    d["method"].update(method)
    if winch is not None:
        d["winch"] = winch
    return parse_scenario(d)


@pytest.fixture
def params_keywords(monkeypatch):
    """scene.tether_params against a stand-in TetherParams that returns its keywords (the
    model's field `winch` is the core's)."""
    monkeypatch.setattr(scene, "TetherParams", lambda **kw: kw)
    return scene.tether_params


def test_the_scene_drum_takes_the_winch_limits_and_the_defaults_for_the_rest():
    d = scene.winch_drive(scene_with())
    assert (d.length, d.min_length, d.max_length, d.max_speed, d.max_acceleration) == (
        10.0, MIN_LENGTH, 30.0, MAX_SPEED, MAX_ACCELERATION)
    d = scene.winch_drive(scene_with({"speed": 0.3, "max_length": 14.0, "max_speed": 0.8}))
    assert (d.min_length, d.max_length, d.max_speed, d.max_acceleration) == (
        MIN_LENGTH, 14.0, 0.8, MAX_ACCELERATION)
    d = scene.winch_drive(load_scenario(SAMPLING_SCENE))
    assert (d.length, d.min_length, d.max_length, d.max_speed, d.max_acceleration) == (
        4.0, 1.0, 12.0, 1.0, 1.0)


def test_the_scene_hands_the_model_the_plan_and_the_courant_step(params_keywords):
    sampling = load_scenario(SAMPLING_SCENE)
    kw = params_keywords(sampling)
    rows, events = scene.winch_plan(sampling)
    assert kw["step"] == "courant" and np.array_equal(kw["winch"], rows)
    # the sampling job: 4 m to 10 m and back at 0.5 m/s, no clamp acting, at rest at the end
    assert events == [] and rows[0].tolist() == [0.0, 0.0, 4.0]
    assert rows[:, 2].max() == pytest.approx(10.0, abs=1e-12)
    assert rows[-1, 1:] == pytest.approx([0.0, 4.0], abs=1e-12)
    assert rows[-1, 0] <= sampling.duration
    # a winch that pays out: its plan from t = 0, at rest with tether.length out
    kw = params_keywords(scene_with({"speed": [[0, 0.0], [1, 0.4]]}, dimensionless=False))
    assert kw["step"] == "courant"
    assert kw["winch"][0].tolist() == [0.0, 0.0, 10.0]
    assert profile_at(kw["winch"], 3.0)[1] == pytest.approx(0.4, abs=1e-15)
    # a winch at 0 throughout: the drum locked (no profile), the step still the winch's
    for still in ({}, {"speed": 0.0}, {"speed": [[0, 0.0], [2, 0.0]]}):
        kw = params_keywords(scene_with(still))
        assert "winch" not in kw and kw["step"] == "courant"
    # no winch: what the method says, as before
    assert "winch" not in params_keywords(scene_with()) and \
        params_keywords(scene_with())["step"] == "reanchored"
    assert params_keywords(scene_with(dimensionless=False))["step"] == "fixed"
    assert scene.winch_plan(scene_with()) == (None, [])


def test_todays_model_takes_a_scenario_whose_winch_stays_locked():
    params = scene.tether_params(scene_with({"speed": 0.0}))
    assert params.step == "courant" and params.length == 10.0


def test_the_shipped_winch_scene_builds_with_its_drum_profile():
    """The model holds the plan the scene made: the length out and the payout speed that
    Tether.length_out gives are the profile's, at t = 0 and along the lowering."""
    sampling = load_scenario(SAMPLING_SCENE)
    tether = scene.build_tether(sampling)
    rows, _ = scene.winch_plan(sampling)
    assert np.array_equal(tether.winch_rows, rows)
    assert tether.params.step == "courant" and tether.n_elements == 20
    assert tether.length_out() == (4.0, 0.0)
    for t in (12.5, 18.0, 24.6):
        L, v, _ = profile_at(rows, t)
        assert tether.length_out(t) == pytest.approx((L, v), abs=1e-12)
    assert tether.length_out(18.0) == pytest.approx((6.75, 0.5), abs=1e-12)
