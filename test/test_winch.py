"""The winch (issue 14): the top end of the line moves in the material at the payout speed,
the length out follows the drum's profile, and the element count follows the length.

Each check is against something the model does not compute: the static and the dynamic
closed forms of a vertical line paid out (its whole mass moves with the drum), the
variable-length pendulum's ODE (scipy), and the energy balance of the line against the work
done on it at the top (the drone's, the drum's, and the line's own energy carried across
the top, docs/winch.md)."""
import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from vbvfe_ros.model import Tether, TetherParams, axial_damping, solve_equilibrium, initial
from vbvfe_ros.model.topology import AirWaterTether
from vbvfe_ros.model.tracking import WaterLineTracker

G = 9.81
# fluorocarbon line, 1 mm (the scenes' line) and steel, 1 mm (a light, stiff line)
FLUORO = dict(diameter=1e-3, density=1780.0, youngs_modulus=2.0e9)
STEEL = dict(diameter=1e-3, density=7850.0, youngs_modulus=2.0e11)


def _area(line):
    return np.pi * line["diameter"] ** 2 / 4.0


def _profile_at(rows, t):
    """(L, L̇, L̈) of drum rows [t, v, L] (v linear between rows, held after the last)."""
    t = np.atleast_1d(t)
    j = np.clip(np.searchsorted(rows[:, 0], t, side="right") - 1, 0, len(rows) - 1)
    last = j == len(rows) - 1
    jn = np.minimum(j + 1, len(rows) - 1)
    span = np.where(last, 1.0, rows[jn, 0] - rows[j, 0])
    acc = np.where(last, 0.0, (rows[jn, 1] - rows[j, 1]) / span)
    tau = t - rows[j, 0]
    return rows[j, 2] + tau * (rows[j, 1] + 0.5 * acc * tau), rows[j, 1] + acc * tau, acc


def _ramps(t0, length0, moves):
    """Drum rows from (t0, length0) through moves [(ramp time, speed, hold time), ...]: each a
    linear ramp to `speed`, then held; lengths integrated exactly."""
    rows = [[t0, 0.0, length0]]
    for ramp, speed, hold in moves:
        t, v, length = rows[-1]
        rows.append([t + ramp, speed, length + 0.5 * (v + speed) * ramp])
        if hold > 0.0:
            t, v, length = rows[-1]
            rows.append([t + hold, v, length + v * hold])
    return np.array(rows)


def _hanging(line, length, elements, rows, payload, zeta=0.02, integrator="rk4", dim=2,
             dt=None, **extra):
    """A line hanging straight down from a drum at the origin with a payload, at its static
    equilibrium, the material at rest, dt auto (0.8 × the stability limit, followed) or the
    explicit integrator's fixed dt."""
    top = (0.0, 0.0) if dim == 2 else (0.0, 0.0, 0.0)
    ea = line["youngs_modulus"] * _area(line)
    rhoa = line["density"] * _area(line)
    p = TetherParams(length=length, elements=(elements,), dt=1e-5, top=top, dimension=dim,
                     bottom="payload", payload_mass=payload, winch=rows, step="courant",
                     integrator=integrator, auto_step=0.8 if integrator != "generalized-alpha"
                     else None, damping=axial_damping(zeta, ea, length, rhoa, payload),
                     **line, **extra)

    def made(params):
        t = Tether(params)
        initial.straight(t)
        solve_equilibrium(t)
        t.set_material_rest()
        return t

    tether = made(p)
    if dt is not None:
        tether = made(dataclasses.replace(p, dt=dt, auto_step=None))
    elif integrator != "generalized-alpha":
        tether = made(dataclasses.replace(p, dt=tether.stable_step(0.8)))
    else:
        tether = made(dataclasses.replace(p, dt=2e-3))
    return tether


def _top_pull(out):
    """The pull of the line on the drum, upward positive (N)."""
    return -out.top_force[:, -1]


@pytest.mark.parametrize("integrator,dim", [("rk4", 2), ("verlet", 2),
                                            ("generalized-alpha", 2), ("rk4", 3)])
def test_a_slow_payout_pulls_the_static_weight_of_the_length_out(integrator, dim):
    """Paid out at 0.1 m/s from 2 m to 9 m (the element count doubles twice on the way), the
    pull at the drum is the weight of the payload and the length out, (m_p + ρA L(t))
    (g − L̈) − ρA L̇² (docs/winch.md: the tension at the drum's exit less the momentum the
    line carries out of the drum each second), within 0.5 % at every sample of the whole run
    (the drum's ramps are slow: L̈ = 0.01 m/s²).  Every integrator, and the spatial model."""
    line = FLUORO
    rhoa = line["density"] * _area(line)
    rows = _ramps(0.0, 2.0, [(10.0, 0.1, 60.0), (10.0, 0.0, 0.0)])
    tether = _hanging(line, 2.0, 4, rows, 0.5, integrator=integrator, dim=dim)
    model = AirWaterTether(tether, None)
    out = model.advance(np.arange(1, 81) * 1.0)
    assert model.tether.status == "ok", model.tether.failure
    length, rate, acc = _profile_at(rows, out.t)
    np.testing.assert_allclose(out.boundary[:, 6], length, rtol=1e-12)
    expected = (0.5 + rhoa * length) * (G - acc) - rhoa * rate ** 2
    assert np.abs(_top_pull(out) / expected - 1.0).max() < 5e-3
    kinds = [e[1] for e in model.events]
    assert kinds == ["resize", "resize"] and model.tether.n_elements == 16
    assert np.abs(out.top_force[:, 0]).max() < 1e-9 * expected.max()


def test_the_line_s_mass_is_the_length_out_s_at_every_sample():
    """Mass exact: the line's inertia is ρA L(t) of the drum's closed-form profile at every
    sample of a payout from 2 m to 9 m at up to 0.5 m/s (two changes of the element count on
    the way).  At each sample the mesh is laid straight down with a uniform stretch and
    given a uniform material velocity V across it: node j moves at V + ṡ_j r'_j (it slides
    along the material at ṡ_j = −L̇ + j l̇), its slope at rest.  The model's kinetic energy
    (the material's, Tether.energy) is then ½ (ρA L(t) + m_p)|V|², to round-off."""
    import copy
    line = FLUORO
    rhoa = line["density"] * _area(line)
    rows = _ramps(0.0, 2.0, [(2.0, 0.5, 4.0), (2.0, 0.0, 1.0), (2.0, 0.5, 6.0), (2.0, 0.0, 0.0)])
    model = AirWaterTether(_hanging(line, 2.0, 4, rows, 0.5), None)
    speed, down = np.array([1.0, 0.0]), np.array([0.0, -1.0 - 1e-4])
    worst = 0.0
    for t_sample in np.arange(1, 41) * 0.5:
        model.advance(np.array([t_sample]))
        tether = copy.deepcopy(model.tether)
        assert tether.status == "ok", tether.failure
        length, rate, _ = _profile_at(rows, tether.t)
        n = tether.n_elements
        slide = -rate[0] * (1.0 - np.arange(n + 1) / n)          # ṡ_j, one body
        v = np.zeros_like(tether.q)
        v[0::2] = speed + slide[:, None] * down
        tether.set_shape(np.outer(tether.node_arclength(), down), np.tile(down, (n + 1, 1)), v)
        kinetic = tether.energy()[0]
        worst = max(worst, abs(kinetic / (0.5 * (rhoa * length[0] + 0.5)) - 1.0))
    assert [e[1] for e in model.events] == ["resize", "resize"], model.events
    assert worst < 1e-12, worst


def test_a_line_paid_out_faster_and_faster_pulls_less_by_its_whole_mass():
    """A light payload on a heavy line (the line 58 % of the mass) paid out at L̈ = 2 m/s²,
    then at 1 m/s: everything below the drum accelerates with the line that leaves it, so
    the tension at the drum's exit is (m_p + ρA L)(g − L̈) (the line's inertia is 15 % of it;
    a model that leaves out what the accelerating top end adds misses it), and the pull on
    the drum that less ρA L̇², the momentum the line carries out of the drum (0.6 % of it at
    1 m/s); means over the phases within 1 %, and the pull less the exit's tension is
    −ρA L̇² within 5 %.  Damped
    hard (ζ = 0.3) so that the axial ringing of each change of L̈ dies within them, at a
    fixed step of a tenth of the stability limit (at 0.8 of it the explicit step holds the
    dashpot to what it can take, and the ringing that is left moves the means by 0.5 %)."""
    line = FLUORO
    rhoa = line["density"] * _area(line)
    rows = _ramps(0.0, 10.0, [(0.5, 1.0, 1.5)])
    tether = _hanging(line, 10.0, 20, rows, 0.01, zeta=0.3, dt=2e-5)
    model = AirWaterTether(tether, None)
    out = model.advance(np.arange(1, 401) / 200.0)
    assert model.tether.status == "ok", model.tether.failure
    length, rate, acc = _profile_at(rows, out.t)
    pull = _top_pull(out)
    for lo, hi in ((0.25, 0.5), (1.0, 2.0)):
        m = (out.t > lo) & (out.t <= hi)
        expected = ((0.01 + rhoa * length[m]) * (G - acc[m]) - rhoa * rate[m] ** 2).mean()
        assert abs(pull[m].mean() / expected - 1.0) < 1e-2, (lo, hi, pull[m].mean(), expected)
    m = out.t > 1.0
    flux = (pull[m] - (0.01 + rhoa * length[m]) * G).mean()
    assert flux == pytest.approx(-rhoa * 1.0 ** 2, rel=5e-2)


def _swinging(line, length, elements, rows, payload, angle_deg, zeta):
    """The payload swung out to angle_deg on the straight line stretched by its weight's
    component along it, at rest."""
    ea = line["youngs_modulus"] * _area(line)
    rhoa = line["density"] * _area(line)
    th = np.radians(angle_deg)
    p = TetherParams(length=length, elements=(elements,), dt=1e-5, top=(0.0, 0.0),
                     bottom="payload", payload_mass=payload, winch=rows, step="courant",
                     auto_step=0.8, damping=axial_damping(zeta, ea, length, rhoa, payload),
                     **line)

    def made(params):
        t = Tether(params)
        s = t.node_arclength()
        u = np.array([np.sin(th), -np.cos(th)])
        eps = payload * G * np.cos(th) / ea
        t.set_shape(np.outer(s * (1.0 + eps), u), np.tile(u * (1.0 + eps), (len(s), 1)))
        t.set_material_rest()
        return t

    return made(dataclasses.replace(p, dt=made(p).stable_step(0.8)))


PENDULUM_ROWS = _ramps(0.0, 5.0, [(1.0, 0.5, 4.0), (1.0, 0.0, 2.0), (1.0, -0.5, 4.0),
                                  (1.0, 0.0, 0.0)])


def _payload_angle(out):
    pos = np.array([out.positions[i, out.n_nodes_of(i) - 1] for i in range(len(out))])
    return np.arctan2(pos[:, 0], -pos[:, -1])


def test_a_payload_swinging_while_paid_out_and_reeled_in_is_the_variable_length_pendulum():
    """20 kg on 5 m of 1 mm steel, swung out 10°, paid out to 7.5 m at 0.5 m/s and reeled in
    again while it swings: the payload's angle is the solution of θ̈ = −(2 L̇ θ̇ + g sin θ)/L
    (L(t) the length out stretched by the payload's weight, 1e-3), within 0.1° over the whole
    16 s.  The tolerance: the model is a line, not the ODE's massless rod: its mass (0.2 % of
    the payload's) lengthens the period by about 0.1 %, which over the 3.5 swings moves the
    phase by about 0.03° of the 10°; 0.1° leaves room for that and no more."""
    line = STEEL
    ea = line["youngs_modulus"] * _area(line)
    tether = _swinging(line, 5.0, 10, PENDULUM_ROWS, 20.0, 10.0, 0.02)
    model = AirWaterTether(tether, None)
    out = model.advance(np.arange(1, 1601) / 100.0)
    assert model.tether.status == "ok", model.tether.failure
    stretch = 1.0 + 20.0 * G / ea

    def rhs(t, y):
        length, rate, _ = _profile_at(PENDULUM_ROWS, t)
        return [y[1], -(2.0 * stretch * rate[0] * y[1] + G * np.sin(y[0]))
                / (stretch * length[0])]

    ref = solve_ivp(rhs, (0.0, 16.0), [np.radians(10.0), 0.0], t_eval=out.t, rtol=1e-10,
                    atol=1e-12, max_step=0.01).y[0]
    err = np.degrees(np.abs(_payload_angle(out) - ref))
    assert err.max() < 0.1, err.max()
    assert np.degrees(np.abs(ref)).max() > 9.9        # it swung the whole time


def _drum_power(tether, rhoa, ea):
    """The power put into the line at the top (docs/winch.md): the line's force at the
    drum's exit F_x = F + ρA L̇² r'_0/|r'_0| (the pull on the top support F and the momentum
    carried through the drum) times the material's velocity there, v_0 = v_top + L̇ r'_0 (the
    drone's work and the drum's), and the line's own energy carried across the exit,
    L̇ (½ ρA |v_0|² + ½ N_0²/EA + ρA g z_0)."""
    q = tether.q
    pay = tether.length_out()[1]
    _, v_top, _ = tether.top_motion(tether.t)
    force = tether.react + rhoa * pay ** 2 * q[1] / np.linalg.norm(q[1])
    v0 = v_top + pay * q[1]
    return -force @ v0 + pay * (0.5 * rhoa * v0 @ v0 + 0.5 * tether.tension[0] ** 2 / ea
                                + rhoa * G * q[0, -1])


def test_the_energy_of_a_swinging_line_paid_out_and_reeled_in_is_what_the_top_put_in():
    """The pendulum above with no damping and no drag, paid out from 3 m to 9 m and reeled in
    to 2.5 m (the element count doubles on the way out and halves on the way in): the
    line's energy (kinetic of the material,
    strain, bending, gravity, the payload's) changes by the work put in at the top (the
    drone's, the drum's brake and motor, and the energy of the line crossing the top), to
    < 1 % of the energy exchanged (∫|P| dt) at every millisecond of the cycle."""
    line = STEEL
    ea = line["youngs_modulus"] * _area(line)
    rhoa = line["density"] * _area(line)
    rows = _ramps(0.0, 3.0, [(1.0, 1.0, 5.0), (1.0, 0.0, 1.0), (1.0, -1.0, 5.5),
                             (1.0, 0.0, 0.0)])
    tether = _swinging(line, 3.0, 6, rows, 20.0, 10.0, 0.0)
    model = AirWaterTether(tether, None)
    rate = 1000
    tether.accel()
    energy = [tether.energy().sum()]
    power = [_drum_power(tether, rhoa, ea)]
    for k in range(1, 16 * rate + 1):
        model.advance(np.array([k / rate]))
        assert model.tether.status == "ok", model.tether.failure
        energy.append(model.tether.energy().sum())
        power.append(_drum_power(model.tether, rhoa, ea))
    energy, power = np.array(energy), np.array(power)
    work = np.r_[0.0, np.cumsum(0.5 * (power[1:] + power[:-1]) / rate)]
    exchanged = np.sum(0.5 * (np.abs(power[1:]) + np.abs(power[:-1])) / rate)
    assert [e[1] for e in model.events] == ["resize", "resize"]
    assert exchanged > 1e3                      # the payload's 20 kg up and down 6 m
    residual = energy - energy[0] - work
    assert np.abs(residual).max() < 1e-2 * exchanged, (np.abs(residual).max(), exchanged)


def _reel(water_level=None):
    """1 kg on the fluorocarbon line: from 10 m out reeled in at 1 m/s to 0.5 m (1 s ramps),
    held 2 s, paid out again at 1 m/s to 10 m; dt auto, the default damping (ζ = 0.02)."""
    rows = _ramps(0.0, 10.0, [(1.0, -1.0, 8.5), (1.0, 0.0, 2.0), (1.0, 1.0, 8.5),
                              (1.0, 0.0, 1.0)])
    extra = {} if water_level is None else dict(water_level=water_level)
    tether = _hanging(FLUORO, 10.0, 20, rows, 1.0, **extra)
    tracker = None if water_level is None else WaterLineTracker(
        alpha_max=5.0, time_constant=0.3, slew=50.0, integral_time=1.2)
    return rows, AirWaterTether(tether, tracker)


@pytest.mark.parametrize("water_level", [None, -4.0])
def test_reeled_in_to_half_a_metre_and_out_again_the_pull_stays_the_weight(water_level):
    """Reeled in from 10 m to 0.5 m (down to two elements of 0.25 m) and paid out again, dt
    auto: the run is stable to the end, and the pull at the drum is continuous through every
    change of the element count: at each one it moves by less than 1 % of itself between the
    samples (1 ms) either side; where the drum runs at a constant speed, away from the
    ramps' axial ringing (2 s), it is the weight of what hangs, within 1 %.  With water at
    4 m below the drum, the payload crosses it both ways: body B is born on the way out and
    absorbed on the way in (and again), and the weight is taken less the buoyancy of the
    line and the payload below the water."""
    rows, model = _reel(water_level)
    rhoa = FLUORO["density"] * _area(FLUORO)
    times = np.arange(1, 23001) / 1000.0
    out = model.advance(times)
    assert model.tether.status == "ok", model.tether.failure
    assert len(out) == len(times) and np.all(np.isfinite(out.top_force))
    pull = _top_pull(out)
    kinds = [e[1] for e in model.events]
    assert kinds.count("resize") >= 6
    for t_event, kind, _, _ in model.events:
        i = int(np.searchsorted(out.t, t_event))
        lo, hi = max(i - 1, 0), min(i + 1, len(out) - 1)
        assert abs(pull[hi] - pull[lo]) < 1e-2 * pull[lo], (t_event, kind, pull[lo], pull[hi])
    length, rate, acc = _profile_at(rows, out.t)
    assert length.min() == pytest.approx(0.5) and np.abs(out.boundary[:, 6] - length).max() < 1e-12
    weight = (1.0 + rhoa * length) * G - rhoa * rate ** 2
    if water_level is not None:
        assert {"birth", "absorption"} <= set(kinds)
        bottom = np.array([out.positions[i, out.n_nodes_of(i) - 1, -1] for i in range(len(out))])
        area = _area(FLUORO)
        wet = np.clip(water_level - bottom, 0.0, None)          # the line's length under water
        weight = weight - 1025.0 * area * wet * G
    # the phases at a constant speed, from 2 s after their ramp
    phases = [(t0 + 2.0, t1) for (t0, v0, _), (t1, v1, _) in zip(rows[:-1], rows[1:])
              if abs(v0) == 1.0 and v1 == v0]
    assert len(phases) == 2
    for t0, t1 in phases:
        m = (out.t >= t0) & (out.t < t1)
        assert m.sum() > 4000
        assert abs(pull[m].mean() / weight[m].mean() - 1.0) < 5e-3, (t0, t1)


def test_a_slow_payout_into_the_water_pulls_the_weight_less_the_buoyancy():
    """A 0.5 kg sampler (0.2 l) lowered at 0.1 m/s from 2 m to 9 m out, into water 5 m below
    the drum, the junction tracking the water line (body B born when the payload is 0.75 m
    in): the pull at the drum is the weight of the payload and the line less the buoyancy
    of what is under water and the drag on what moves through it at L̇,
    (m_p + ρA L)(g − L̈) − ρA L̇² − ρ_w (V_p φ + A L_wet) g − φ ½ ρ_w C_d A_p L̇²
    − ½ ρ_w π D C_t L̇² L_wet, within 0.5 % at every sample of the run, φ the submerged part
    of a sphere of the payload's volume about its node (a spherical cap's volume), except
    while the sampler goes under and 5 s after: its buoyancy (40 % of its weight) arrives
    within 0.7 s, two periods of the payload's axial mode, and rings it (ζ = 0.02: 2.4 s an
    e-fold)."""
    line = FLUORO
    rhoa = line["density"] * _area(line)
    rows = _ramps(0.0, 2.0, [(10.0, 0.1, 60.0), (10.0, 0.0, 0.0)])
    tether = _hanging(line, 2.0, 4, rows, 0.5, water_level=-5.0, payload_volume=2e-4,
                      payload_drag_area=0.005)
    model = AirWaterTether(tether, WaterLineTracker(alpha_max=8.0, time_constant=0.3,
                                                    slew=50.0, integral_time=1.2))
    out = model.advance(np.arange(1, 801) * 0.1)
    assert model.tether.status == "ok", model.tether.failure
    kinds = [e[1] for e in model.events]
    assert "birth" in kinds and "resize" in kinds
    length, rate, acc = _profile_at(rows, out.t)
    bottom = np.array([out.positions[i, out.n_nodes_of(i) - 1, -1] for i in range(len(out))])
    wet = np.clip(-5.0 - bottom, 0.0, None)
    radius = (3.0 * 2e-4 / (4.0 * np.pi)) ** (1.0 / 3.0)
    h = np.clip(-5.0 - bottom + radius, 0.0, 2.0 * radius)      # the sphere's depth in water
    phi = h * h * (3.0 * radius - h) / (4.0 * radius ** 3)
    expected = ((0.5 + rhoa * length) * (G - acc) - rhoa * rate ** 2
                - 1025.0 * (2e-4 * phi + _area(line) * wet) * G
                - 0.5 * 1025.0 * rate ** 2 * (phi * 1.0 * 0.005
                                              + np.pi * line["diameter"] * 0.008 * wet))
    assert phi[-1] == pytest.approx(1.0) and bottom[-1] < -8.0
    going = out.t[(phi > 0.0) & (phi < 1.0)]
    m = (out.t < going[0]) | (out.t > going[-1] + 5.0)
    assert m.sum() > 650
    assert np.abs(_top_pull(out)[m] / expected[m] - 1.0).max() < 5e-3
