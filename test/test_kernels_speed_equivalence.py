"""The fast kernels against the plain formulas they replace (round-off agreement).

- the ALE convective terms, written from the integer entries of the convective matrices and
  vectorised per body and direction, against the 4x4 products with element.CONV_A, CONV_B;
- the element forces, gathered per node, against the element-by-element scatter;
- the mass solve with its fused scalings and VFE terms against a dense solve of the assembled
  matrix.
"""
import numpy as np
import pytest

from vbvfe_ros.model import Tether, TetherParams, element
from vbvfe_ros.model import _kernels as K

LINE = dict(length=10.0, diameter=1e-3, density=1780.0, youngs_modulus=1.3e9, dt=1e-5,
            compression=True)          # the formulas of the elastic beam


def _tether(elements=(7, 5), **kw):
    if len(elements) == 2:
        kw = dict(dict(length_a=4.0, alpha=0.3, step="reanchored"), **kw)
    t = Tether(TetherParams(elements=elements, **LINE, **kw))
    rng = np.random.default_rng(1)
    n = t.q.shape[0]
    s = t.node_arclength()
    t.q[0::2, 0] = 0.3 * np.sin(s)
    t.q[0::2, 1] = -s
    t.q[1::2] = np.c_[0.3 * np.cos(s), -np.ones_like(s)] + 0.01 * rng.standard_normal((n // 2, 2))
    t.v[:] = rng.standard_normal((n, 2))
    return t


def _lens(t, time=0.7):
    w = np.zeros(K.NW)
    K._body_lengths(time, t.P, t.I, t.sch_t, t.sch_la, t.sch_alpha, w)
    return w


def _ale_reference(t, lens):
    """The element-by-element 4x4 products of the ALE terms (the formula of _ale_rows)."""
    ca0 = element.CONV_A[0] - element.CONV_A[0].T
    ca1 = element.CONV_A[1] - element.CONV_A[1].T
    cb0, cb1, cb2 = element.CONV_B
    q, v = t.q, t.v
    f = np.zeros_like(q)
    na, nb = t.n_a, t.n_b
    for body, nel in enumerate((na, nb)):
        l, ld = lens[body], lens[2 + body]
        r = ld / l
        m = (t.P[K.P_RHOA] if body == 0 else t.P[K.P_RHOA_B]) * l
        k0 = 0 if body == 0 else na
        for kl in range(nel):
            j = float(kl) if body == 0 else float(kl - nel)
            i0 = 2 * (k0 + kl)
            for c in range(2):
                e = np.array([q[i0, c], l * q[i0 + 1, c], q[i0 + 2, c], l * q[i0 + 3, c]])
                ed = np.array([v[i0, c], ld * q[i0 + 1, c] + l * v[i0 + 1, c], v[i0 + 2, c],
                               ld * q[i0 + 3, c] + l * v[i0 + 3, c]])
                g = r * (j * ca0 + ca1) @ ed + r * r * (j * j * cb0 + 2 * j * cb1 + cb2) @ e
                f[i0:i0 + 4, c] += m * g * np.array([1.0, l, 1.0, l])
    return f


def _ale_part(t, lens):
    """The ALE terms of the force pass: the forces with them less the forces without."""
    w = np.zeros_like(t.work)
    f, f0 = np.zeros_like(t.q), np.zeros_like(t.q)
    tension = np.zeros(t.n_elements)
    K._element_forces(t.q, t.v, t.P, t.I, lens, f, tension, w, True)
    K._element_forces(t.q, t.v, t.P, t.I, lens, f0, tension, w, False)
    return f, f0


@pytest.mark.parametrize("elements", [(7, 5), (20, 20), (1, 3)])
def test_ale_terms_match_the_convective_matrix_products(elements):
    t = _tether(elements)
    lens = _lens(t)
    f, f0 = _ale_part(t, lens)
    ref = _ale_reference(t, lens)
    assert np.abs(ref).max() > 0.0
    np.testing.assert_allclose(f - f0, ref, rtol=0, atol=1e-12 * np.abs(f0).max())


def test_ale_terms_vanish_without_boundary_motion():
    t = _tether((6, 6), alpha=0.0)
    f, f0 = _ale_part(t, _lens(t))
    np.testing.assert_allclose(f, f0, rtol=0, atol=1e-14 * np.abs(f0).max())


def _forces_reference(t, lens):
    """Gravity, axial (mean length) and bending forces element by element, scattered."""
    q = t.q
    f = np.zeros_like(q)
    ea, ei, rhoa, g = t.P[K.P_EA], t.P[K.P_EI], t.P[K.P_RHOA], t.P[K.P_G]
    for k in range(t.n_elements):
        body = 0 if k < t.n_a else 1
        l = lens[body]
        tt = np.array([1.0, l, 1.0, l])
        i0 = 2 * k
        e = q[i0:i0 + 4] * tt[:, None]
        s = np.sqrt(sum(e[:, c] @ element.K_AXIAL @ e[:, c] for c in range(2)))
        cax = ea / l * (s - l) / s
        fe = -(cax * element.K_AXIAL + ei / l ** 3 * element.K_BEND) @ e
        fe[:, 1] -= rhoa * l * g * element.LOAD
        f[i0:i0 + 4] += fe * tt[:, None]
    return f


@pytest.mark.parametrize("elements", [(40,), (7, 5)])
def test_gathered_element_forces_match_the_scatter(elements):
    t = _tether(elements)
    lens = _lens(t)
    f = np.full_like(t.q, np.nan)          # every row is written
    tension = np.zeros(t.n_elements)
    K._element_forces(t.q, t.v, t.P, t.I, lens, f, tension, np.zeros_like(t.work), False)
    ref = _forces_reference(t, lens)
    np.testing.assert_allclose(f, ref, rtol=0, atol=1e-11 * np.abs(ref).max())


def _dense_mass(t, lens):
    n = t.q.shape[0]
    m = np.zeros((n, n))
    for k in range(t.n_elements):
        body = 0 if k < t.n_a else 1
        l = lens[body]
        rho = t.P[K.P_RHOA] if body == 0 else t.P[K.P_RHOA_B]
        tt = np.diag([1.0, l, 1.0, l])
        m[2 * k:2 * k + 4, 2 * k:2 * k + 4] += rho * l * tt @ element.MASS @ tt
    if t.params.bottom == "payload":
        m[n - 2, n - 2] += t.P[K.P_MP]
    return m


@pytest.mark.parametrize("case", [dict(elements=(40,)), dict(elements=(7, 5)),
                                  dict(elements=(7, 5), bottom="payload", payload_mass=0.4),
                                  dict(elements=(9,), bottom="payload", payload_mass=0.4),
                                  dict(elements=(1, 3)), dict(elements=(3, 1)),
                                  dict(elements=(3, 1), bottom="payload", payload_mass=0.4),
                                  dict(elements=(4, 1), bottom="pinned", bottom_point=(0.0, -9.0)),
                                  dict(elements=(4, 3), bottom="pinned", bottom_point=(0.0, -9.0))])
def test_mass_solve_matches_a_dense_solve(case):
    t = _tether(**case)
    lens = _lens(t)
    m = _dense_mass(t, lens)
    n = m.shape[0]
    rng = np.random.default_rng(2)
    x = rng.standard_normal((n, 2))
    if t.params.bottom == "pinned":
        x[n - 2] = 0.0                     # the pinned node's prescribed acceleration
    b = m @ x
    # the kernel's convention: row 0 prescribed, holding the top acceleration, its
    # coupling moved to the right-hand side
    b[1:4] -= np.outer(m[1:4, 0], x[0])
    b[0] = x[0]
    if t.params.bottom == "pinned":
        b[n - 2] = 0.0                     # prescribed row: holds the acceleration (0)
    # and the VFE terms ȳ taken off in its passes: body i's r_i v on position rows,
    # 3 r_i v' + r_i² q' on gradient rows (A owns the junction node)
    ra, rb = (0.3, -0.2) if t.n_b else (0.0, 0.0)
    r = np.where(np.arange(n) // 2 <= t.n_a, ra, rb)[:, None]
    ybar = r * t.v
    ybar[1::2] = 3.0 * r[1::2] * t.v[1::2] + r[1::2] ** 2 * t.q[1::2]
    for ry, expected in (((0.0, 0.0), x), ((ra, rb), x - ybar)):
        a = b.copy()
        W = lens.copy()
        K._mass_solve(a, t.P, t.I, W, t.mass, t.q, t.v, *ry)
        np.testing.assert_allclose(a, expected, rtol=0, atol=1e-9 * np.abs(x).max())


def _fixed_case(d, **kw):
    """One body in air under a moving top, the state disturbed (bent, moving), in d = 2 or 3."""
    law = dict(LINE, compression=kw.pop("compression", True))
    top = [[0.0] + [0.0] * d, [1.0, 0.4] + [0.3] * (d - 2) + [0.2]]
    if "wind" in kw:
        kw["wind"] = kw["wind"][:d - 1] + kw["wind"][-1:]
    t = Tether(TetherParams(elements=(12,), top=top, dimension=d, **dict(law, **kw)))
    rng = np.random.default_rng(3)
    s = t.node_arclength()
    t.q[0::2, 0] = 0.3 * np.sin(s)
    t.q[0::2, -1] = -s
    t.q[1::2, 0] = 0.3 * np.cos(s)
    t.q[1::2, -1] = -1.0
    t.q += 0.01 * rng.standard_normal(t.q.shape)
    t.v[:] = rng.standard_normal(t.q.shape)
    return t


def _rhs(t, form, time=0.3):
    a = np.full_like(t.q, np.nan)
    q, v, W = t.q.copy(), t.v.copy(), t.W.copy()
    tension = np.zeros(t.n_elements)
    react = np.zeros(3)
    work = np.zeros_like(t.work)
    form(time, q, v, a, t.P, t.I, t.sch_t, t.sch_la, t.sch_alpha, t.tr_t, t.tr_c, W, t.mass,
         work, tension, react)
    return a, q, v, tension, react, W


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("case", [
    dict(),
    dict(bottom="payload", payload_mass=0.5, payload_volume=1e-4, payload_drag_area=0.005),
    dict(bottom="payload", payload_mass=0.5, compression=False, damping=3.0),
    dict(compression=False, air_density=1.225, wind=(3.0, 1.0, 0.5), air_drag_tangential=0.01),
], ids=["free end", "payload", "slack line, damped", "wind"])
def test_the_fixed_line_s_right_hand_side_gives_the_general_one_s_numbers(d, case):
    """The explicit steppers take _accel_fixed_line for a line that never changes length and
    holds only at its top (_accel_fixed): q̈, the prescribed rows, the tensions, the top's
    pull and the drag's power as counted must be _accel's, to round-off."""
    t = _fixed_case(d, **case)
    assert K._accel_fixed(t.P, t.I)
    t.W[K.W_COUNT] = 1.0                   # the drag's power counted (as the guard does)
    t.W[K.W_STEP] = 1e-5                   # an explicit step's damping (_damping_limit)
    t.W[K.W_DAMP] = t.P[K.P_DAMP]
    general = _rhs(t, K._accel)
    fixed = _rhs(t, K._accel_fixed_line)
    assert np.isfinite(general[0]).all()
    for g, f in zip(general, fixed):
        np.testing.assert_allclose(f, g, rtol=1e-13, atol=1e-13 * np.abs(g).max())


@pytest.mark.parametrize("case", [
    dict(elements=(7, 5), length_a=4.0),                          # two bodies
    dict(elements=(12,), bottom="pinned", bottom_point=(0.0, -9.0)),
    dict(elements=(12,), winch=[[0.0, 0.2, 10.0], [1.0, 0.2, 10.2]]),   # paying out
    dict(elements=(12,), water_level=-5.0),                       # the split mass
])
def test_a_line_of_changing_length_or_held_below_takes_the_general_right_hand_side(case):
    t = Tether(TetherParams(**dict(LINE, **case)))
    assert not K._accel_fixed(t.P, t.I)


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("fluid, rho, k0, k1, joff, s0, ld", [
    (K.FLUID_WATER, 1025.0, 4, 17, -17, 0.0, -0.03),      # body B of 13 in water, sliding
    (K.FLUID_AIR, 1.2, 0, 9, 0, -0.4, 0.05),              # body A under a winch paying out
    (K.FLUID_WATER, -1025.0, 3, 4, -17, 0.0, 0.02),       # a load taken off again (ρ < 0)
    (K.FLUID_AIR, 1.2, 0, 17, 0, 0.0, 0.0),               # one body at rest in the mesh
])
def test_the_vectorised_drag_of_whole_elements_gives_the_element_by_element_quadrature(
        d, fluid, rho, k0, k1, joff, s0, ld):
    """_drag's rows of a uniform fluid (every element in one vectorised loop, assembled per
    node afterwards) against _drag_segment on each element in turn: the forces and the
    power the energy guard counts, to round-off."""
    top = (0.0, 0.0, 0.0) if d == 3 else (0.0, 0.0)
    t = Tether(TetherParams(elements=(17,), **dict(LINE, dimension=d, top=top, current=(
        (0.4, -0.3, 0.05) if d == 3 else (0.4, 0.05)), air_density=1.2,
        wind=(2.0, 1.0, -0.5) if d == 3 else (2.0, -0.5))))
    rng = np.random.default_rng(7)
    n = t.q.shape[0]
    s = np.linspace(0.0, 10.0, n // 2)
    t.q[0::2, 0] = 0.8 * np.sin(0.7 * s)
    t.q[0::2, d - 1] = -s
    t.q[1::2, 0] = 0.56 * np.cos(0.7 * s)
    t.q[1::2, d - 1] = -1.0
    if d == 3:
        t.q[0::2, 1] = 0.5 * np.cos(0.4 * s)
        t.q[1::2, 1] = -0.2 * np.sin(0.4 * s)
    t.q[1::2] += 0.02 * rng.standard_normal((n // 2, d))
    t.v[:] = rng.standard_normal((n, d))
    l = 10.0 / 17
    w = np.full((K.NW_ROWS, t.work.shape[1]), np.nan)
    K._node_arrays(t.q, w, 0, n // 2, d)
    K._node_arrays(t.v, w, K.row_v(d), n // 2, d)
    f0 = rng.standard_normal((n, d))             # the forces the drag adds to
    f, ref = f0.copy(), f0.copy()
    cdn, cdt = (t.P[K.P_WCDN], t.P[K.P_WCDT]) if fluid == K.FLUID_WATER else (
        t.P[K.P_ACDN], 0.01)
    power = K._drag(t.q, t.v, t.P, w, k0, k1, l, ld, joff, s0, rho, cdn, cdt, fluid, f, True)
    p_ref = 0.0
    for k in range(k0, k1):
        p_ref += K._drag_segment(t.q, t.v, t.P, k, l, ld, joff, s0, 0.0, 1.0, rho, cdn, cdt,
                                 fluid, ref, True)
    drag = ref - f0
    assert np.abs(drag).max() > 1e-3 and p_ref != 0.0
    np.testing.assert_allclose(f, ref, rtol=0, atol=1e-13 * np.abs(ref).max())
    assert abs(power - p_ref) <= 1e-12 * abs(p_ref)
    assert np.all(drag[:2 * k0] == 0.0) and np.all(drag[2 * k1 + 2:] == 0.0)
    assert K._drag(t.q, t.v, t.P, w, k0, k1, l, ld, joff, s0, rho, cdn, cdt, fluid, f,
                   False) == 0.0
