"""The air–water scene in time: a water level that moves (a time table), bodies that vanish
and return (birth, absorption), elements that move between the bodies, and the state mapping
at every change of topology."""
import math

import numpy as np
import pytest

from vbvfe_ros.model._kernels import submerged_fraction
from vbvfe_ros.scenario import parse_scenario
from vbvfe_ros.simulation import Simulation

LINE = {"length": 10.0, "diameter": 0.001, "density": 1780.0, "youngs_modulus": 1.3e9}
PAYLOAD = {"type": "payload", "mass": 0.5, "volume": 2e-4, "drag_area": 0.005}


def test_water_level_table_moves_the_surface_and_the_pull_follows():
    """Conventional ANCF, payload hanging 10 m below a fixed top: the water rises from
    z = -1 to +1 over 20 s (water.level as a table), past the payload.  The pull on the top
    follows the static value of the level at each moment: weight − buoyancy of the wet line
    and of the payload (blended over its size); it drops by 40 % as the payload goes under."""
    sim = Simulation(parse_scenario({
        "duration": 30.0, "tether": LINE, "top": {"fixed": [0, 0, 10.0]}, "bottom": PAYLOAD,
        "initial": {"shape": "equilibrium"}, "water": {"level": [[0, -1.0], [20.0, 1.0]]},
        "method": {"formulation": "ancf", "elements": [20], "dt": "auto"}}))
    ts = np.arange(1, 301) * 0.1
    out = sim.advance(ts)
    assert sim.status == "ok" and sim.water_level == 1.0
    p = sim.tether.params
    level = np.interp(ts, [0.0, 20.0], [-1.0, 1.0])
    z_payload = out.positions[:, -1, 1]
    size = (6 * p.payload_volume / math.pi) ** (1 / 3)
    phi = np.array([submerged_fraction(h - z, size) for h, z in zip(level, z_payload)])
    wet = np.clip(level - z_payload, 0.0, None)             # the line hangs straight down
    rho_w, g = p.water_density, p.gravity
    static = ((p.mass_per_length * p.length + p.payload_mass) * g
              - rho_w * p.area * g * wet - rho_w * p.payload_volume * g * phi)
    pull = -out.top_force[:, 1]
    err = (pull - static) / static
    assert static[-1] < 0.62 * static[0]
    dry = ts < 9.0                                           # before the payload meets the water
    assert np.abs(err[dry]).max() < 1e-9
    # the payload bounces on the line after it goes under (little damping): ±0.7 %, but the
    # mean over every 5 s window is the static value of the moving level
    assert np.abs(err[ts > 11.0]).max() < 0.01, np.abs(err[ts > 11.0]).max()
    for a in (10.0, 15.0, 20.0, 25.0):
        window = (ts > a) & (ts <= a + 5.0)
        assert abs(err[window].mean()) < 1e-3, (a, err[window].mean())


# --------------------------------------------------------------------------- the mapping

def _tracking_scene(level, top_z=4.0, elements=(32, 8), duration=20.0, rate=100,
                    alpha_max=0.5):
    return parse_scenario({
        "duration": duration, "tether": LINE, "top": {"fixed": [0, 0, top_z]},
        "bottom": PAYLOAD, "initial": {"shape": "equilibrium"}, "water": {"level": level},
        "method": {"formulation": "vb-vfe", "elements": list(elements),
                   "initial_length_a": 5.0, "alpha": "track", "alpha_max": alpha_max,
                   "dt": "auto"},
        "output": {"rate": rate}})


def _compare(old, new):
    """Max |Δr| / L and |Δv| (material velocities) on a fine set of material points, and the
    relative change of the material's kinetic energy."""
    from vbvfe_ros.model.remesh import kinetic_energy, material_field, material_points
    length = old.params.length
    s = np.unique(np.r_[material_points(old, 8)[0], material_points(new, 8)[0],
                        np.linspace(0.0, length, 2001)])
    a, b = material_field(old, s), material_field(new, s)
    ke0, ke1 = kinetic_energy(old), kinetic_energy(new)
    return (np.abs(a[0] - b[0]).max() / length, np.abs(a[3] - b[3]).max(),
            np.abs(a[3]).max(), abs(ke1 - ke0) / ke0)


def test_a_birth_is_an_exact_split_at_a_node():
    """One body, moving (the drone drifts at 0.3 m/s, the payload swings): the split at a
    node keeps every node, element length and velocity, so the state is the same field."""
    from vbvfe_ros.model.topology import split
    sim = Simulation(_tracking_scene(-100.0))        # all in air: one body
    sim.set_top([[0.0, 0.0, 4.0], [2.0, 0.6, 4.0], [4.0, 1.2, 4.0]])
    sim.advance(np.arange(1, 301) / 100)
    one = sim.tether
    assert one.n_b == 0
    two = split(one, 33)
    assert (two.n_a, two.n_b) == (33, 7) and two.body_lengths()[2] == 0.0
    dr, dv, vmax, dke = _compare(one, two)
    assert vmax > 0.1                                # a moving state
    assert dr < 1e-14 and dv < 1e-14 * vmax and dke < 1e-14


def test_changing_alpha_keeps_the_material_velocity():
    """The tracker changes α every control step: the nodes change their speed along the
    material, the material keeps its velocity (at the nodes exactly)."""
    from vbvfe_ros.model.remesh import material_field
    sim = Simulation(_tracking_scene(0.0))
    sim.advance(np.arange(1, 201) / 100)             # two bodies, α moving the junction
    t = sim.tether
    s = t.node_arclength()
    before = material_field(t, s)[3]
    t.set_alpha(t.body_lengths()[2] + 0.3)
    after = material_field(t, s)[3]
    assert np.abs(after - before).max() < 1e-12


@pytest.fixture(scope="module")
def scene_changes(drone_scene):
    """Every change of topology of the drone lowering scene, as (kind, old, new) states."""
    return drone_scene[3]


@pytest.mark.slow
def test_every_change_of_the_drone_scene_maps_the_state(scene_changes, capsys):
    """Birth, moves and absorption of the drone lowering scene, each on the state it met:
    material-point positions within 1e-6 L and the kinetic energy within 1e-4 (issue 3).
    The material velocities agree to 1e-6 of L (per second) at a birth only (an identity):
    elsewhere the old field's velocity, whose slope jumps at the old nodes while they slide
    (α ≠ 0), is not a field of the new mesh; measured 4e-4 to 1.8e-3 m/s, up to 0.4 % of the
    top speed (see the xfail test below for the issue's bar)."""
    kinds = [k for k, _, _ in scene_changes]
    assert kinds[0] == "birth" and kinds[-1] == "absorption" and "move" in kinds
    rows = []
    for kind, old, new in scene_changes:
        dr, dv, vmax, dke = _compare(old, new)
        rows.append((old.t, kind, dr, dv, vmax, dke))
    with capsys.disabled():
        print("\nt, change, |Δr|/L, |Δv| (m/s), max |v|, |ΔKE|/KE")
        for row in rows:
            print("  %.3f %-10s %.2e %.2e %.2f %.2e" % row)
    for t, kind, dr, dv, vmax, dke in rows:
        assert dr < 1e-6, (t, kind, dr)
        assert dke < 1e-4, (t, kind, dke)
        if kind == "birth":
            assert dv < 1e-6 * 10.0, (t, kind, dv)
        else:
            assert dv < 2e-2 * vmax, (t, kind, dv)


def _top_force(tether):
    return np.linalg.norm(tether.sample_now().top_force[0])


def test_a_move_keeps_the_line_s_pull():
    """Two bodies hovering (the payload 6 m under water): moving an element between them
    re-meshes the line, it does not change it, so the pull at the top stays that of the same
    state within 1e-4 (the hover's bar against its closed form).  Mapped point by point, each
    new element's chord took up the old cubic between its nodes and the top node's slope
    error: 0.03–0.1 % of the pull a moved element, a jolt that rang through the line
    (remesh.restretch).  What is left, 4.8e-5 an element, is the end slopes' equilibrium, which
    depends on the element length (a consistent load's moment, w l²/12)."""
    from vbvfe_ros.model.topology import moved
    sim = Simulation(_tracking_scene(0.0))
    sim.advance(np.arange(1, 201) / 100)
    two = sim.tether
    assert two.n_b > 0
    f0 = _top_force(two)
    for na in (two.n_a - 1, two.n_a + 1):
        new = moved(two, na)
        assert abs(_top_force(new) / f0 - 1.0) < 1e-4, na
        dr, _, _, _ = _compare(two, new)
        assert dr < 2e-6, (na, dr)


@pytest.mark.slow
def test_every_move_and_absorption_of_the_drone_scene_keeps_the_pull(scene_changes):
    """The same on every change of topology the drone lowering scene met (descending,
    drifting, the payload in water): the top force of the new form is the old one's."""
    for kind, old, new in scene_changes:
        if kind == "birth":
            continue
        f0, f1 = _top_force(old), _top_force(new)
        moves = max(abs(new.n_a - old.n_a), 1)
        print(f"  {old.t:.3f} {kind} {moves} {abs(f1 / f0 - 1.0):.2e}")
        assert abs(f1 / f0 - 1.0) < 5e-5 * moves, (old.t, kind, f0, f1)


@pytest.mark.xfail(strict=True, reason="material velocities are mapped to ~1e-3 m/s, not "
                                       "1e-6 L/s, at a move or an absorption (see above)")
@pytest.mark.slow
def test_moves_and_absorption_map_material_velocities_to_the_issue_bar(scene_changes):
    worst = max(_compare(old, new)[1] for kind, old, new in scene_changes if kind != "birth")
    assert worst < 1e-6 * 10.0, worst


# --------------------------------------------------------------------------- vanish, return

def test_a_rising_and_falling_water_line_makes_the_bodies_vanish_and_return():
    """Payload hanging from a fixed top at z = 4 (it hangs at z ≈ -6), N = 16 + 4: the water
    stands below it, rises at 0.5 m/s until the whole tether is under (z = 5), falls back
    below the payload, and rises to half-way.  The bodies go: one dry -> two (B born) -> one
    wet (A absorbed) -> two (A born) -> one dry (B absorbed) -> two (B born again), without the
    run failing, L_A = 0 while it is all under water, and the junction on the water line while
    there are two bodies: within 0.1 % of L once caught up (5 s after a birth or a change of
    the water's speed: a birth leaves the junction up to half an element off), within 1 mm
    once the water holds still."""
    table = [[0, -7.0], [2, -7.0], [26, 5.0], [29, 5.0], [53, -7.0], [55, -7.0], [67, -1.0]]
    sim = Simulation(_tracking_scene(table, duration=80.0, alpha_max=1.0, elements=(16, 4)))
    assert sim.elements == (20, 0)
    out = sim.advance(np.arange(1, 8001) / 100)
    assert sim.status == "ok"
    kinds = [(e[1], e[3]) for e in sim.events if e[1] != "move"]
    assert [k for k, _ in kinds] == ["birth", "absorption", "birth", "absorption", "birth"]
    assert kinds[1][1] == (0, 20) and kinds[3][1] == (20, 0)          # wet, then dry
    wet = (out.bodies[:, 0] == 0)
    assert wet.any() and np.all(out.boundary[wet, 0] == 0.0)
    np.testing.assert_allclose(out.boundary[wet, 1], 10.0)
    two = (out.bodies[:, 0] > 0) & (out.bodies[:, 1] > 0)
    level = np.interp(out.t, *np.array(table).T)
    gap = np.abs(out.positions[np.arange(len(out)), out.bodies[:, 0], 1] - level)
    jumps = [e[0] for e in sim.events if e[1] == "birth"] + [row[0] for row in table]
    caught = two & ~np.any([(out.t >= j) & (out.t < j + 5.0) for j in jumps], axis=0)
    still = two & (out.t > 75.0)
    print(f"\nrising/falling water: junction gap max {1e3 * gap[caught].max():.2f} mm once "
          f"caught up, {1e3 * gap[still].max():.3f} mm with the water still; "
          f"{len(sim.events)} changes")
    assert gap[caught].max() < 1e-3 * 10.0, gap[caught].max()
    assert still.any() and gap[still].max() < 1e-3, gap[still].max()
    assert np.all(np.isfinite(out.top_force)) and np.abs(out.top_force).max() < 20.0


def test_the_top_input_and_the_water_level_survive_every_change():
    """The node streams the drone's motion as cubic pieces (set_top_pieces) and may set the
    water level at any time: both stay with the model through a birth and element moves."""
    sim = Simulation(_tracking_scene([[0, -7.0], [1, -7.0], [5, -3.0]], duration=6.0,
                                     alpha_max=1.0))
    breaks = np.array([0.0, 2.0, 6.0])
    coeffs = np.zeros((2, 4, 2))
    coeffs[0, 0] = [0.0, 4.0]
    coeffs[0, 2] = [0.05, 0.0]                  # x = 0.05 t² on [0, 2]
    coeffs[1, 0] = [0.2, 4.0]
    coeffs[1, 1] = [0.2, 0.0]                   # then 0.2 m/s
    sim.set_top_pieces(breaks, coeffs)
    out = sim.advance(np.arange(1, 401) / 100)
    assert sim.status == "ok" and [e[1] for e in sim.events][0] == "birth"
    assert len(sim.events) >= 2
    x_top = np.where(out.t < 2, 0.05 * out.t ** 2, 0.2 + 0.2 * (out.t - 2))
    np.testing.assert_allclose(out.positions[:, 0, 0], x_top, atol=1e-12)
    assert sim.top_motion(3.0)[1][0] == pytest.approx(0.2)
    sim.set_water_level(-2.5)                   # a constant level from now on
    out = sim.advance(4.0 + np.arange(1, 501) / 100)     # 5 s to catch up with the jump
    assert sim.status == "ok" and sim.water_level == -2.5
    junction = out.positions[-1, out.bodies[-1, 0], 1]
    assert abs(junction + 2.5) < 1e-2, junction


@pytest.mark.parametrize("integrator", ["rk4", "generalized-alpha"])
def test_a_body_that_vanishes_between_two_samples_is_reported(integrator):
    """Body A (one element of 1.25 m) shrinks at 1000 m/s: it vanishes 1.25 ms in, at a
    control point between two samples.  The advance returns no sample and the tether says
    why, rather than "ok" from a state that cannot be stepped."""
    from model_cases import FLUOROCARBON
    from vbvfe_ros.model import Tether, TetherParams, initial
    from vbvfe_ros.model.topology import AirWaterTether

    class Still:                                 # a tracker that leaves α alone
        min_length = 0.0

        def update(self, *args, **kwargs):
            pass

    t = Tether(TetherParams(length=10.0, elements=(1, 7), length_a=1.25, alpha=-1000.0,
                            dt=1e-5, top=(0.0, 4.0), integrator=integrator, **FLUOROCARBON))
    initial.straight(t, 20.0)
    t.set_material_rest()      # nodes at rest would be a material at 1000 m/s (the guard)
    model = AirWaterTether(t, Still(), control_period=0.005)
    model.control = lambda: None                 # the topology as it is
    out = model.advance(np.array([0.02]))
    assert len(out.t) == 0
    assert model.tether.status == "body vanished", model.tether.failure
    assert model.tether.t < 0.005
