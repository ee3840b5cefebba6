"""Moving elements between the bodies (DESIGN §2.7, short bodies): a new tether with another
split (N_A, N_B) of the same N, in the state of the old one.

The new nodes sit at their own material points s; r, r' and their rates there are evaluated on
the old element fields (cubic Hermite, Eq. 1 and 5), so they are exact at the new nodes and the
mapping error elsewhere is the interpolation error of the new mesh.
"""
import dataclasses

import numpy as np

from . import _kernels as K
from . import element
from .tether import Tether


def _element_dofs(tether, s, k):
    """(ξ of s on element k, its length l and rate l̇ (n,), e and ė (n, 4, d)): the coordinates
    with the slopes scaled by l (Eq. 4), and their rates with l̇ (Tether.mesh_rates: the
    element grows at α/N_A in A and (L̇ − α)/N_B in B, at L̇/N in one body)."""
    la, lb, alpha = tether.body_lengths()
    lda, ldb, _ = tether.mesh_rates()
    nodes = tether.node_arclength()
    in_a = k < tether.n_a
    l = np.where(in_a, la / tether.n_a, lb / max(tether.n_b, 1))
    ld = np.where(in_a, lda, ldb)
    q, v = tether.q, tether.v
    i0 = 2 * k
    sl = l[:, None]
    e = np.stack([q[i0], sl * q[i0 + 1], q[i0 + 2], sl * q[i0 + 3]], axis=1)
    ed = np.stack([v[i0], ld[:, None] * q[i0 + 1] + sl * v[i0 + 1], v[i0 + 2],
                   ld[:, None] * q[i0 + 3] + sl * v[i0 + 3]], axis=1)
    return (s - nodes[k]) / l, l, ld, e, ed


def field_at(tether, s):
    """r, r', ṙ, ṙ' (each (len(s), d)) of the current state at the material points s."""
    s = np.asarray(s, dtype=float)
    nodes = tether.node_arclength()
    k = np.clip(np.searchsorted(nodes, s, side="right") - 1, 0, tether.n_elements - 1)
    xi, l, ld, e, ed = _element_dofs(tether, s, k)
    xi = np.clip(xi, 0.0, 1.0)
    sl = l[:, None]
    sh = element.shape(xi)[:, :, None]
    dsh = element.shape_d1(xi)[:, :, None]
    r = np.sum(sh * e, axis=1)
    dr = np.sum(dsh * e, axis=1) / sl
    rd = np.sum(sh * ed, axis=1)
    drd = np.sum(dsh * ed, axis=1) / sl - (ld / l)[:, None] * dr
    return r, dr, rd, drd


def remeshed(tether, elements_a):
    """A tether with N_A = elements_a (N_B = N − N_A), at the same time and boundary, with
    α carried on, in the mapped state."""
    n = tether.n_elements
    if tether.n_b == 0 or not 1 <= elements_a <= n - 1:
        raise ValueError(f"need two bodies and 1 <= N_A <= {n - 1}, got {elements_a}")
    la, lb, alpha = tether.body_lengths()
    dt = tether.params.dt
    if tether.params.step == "reanchored":
        # keep the step per shortest element (the Courant number) that the run started with
        lmin = min(la / elements_a, lb / (n - elements_a))
        dt = tether.courant_dt * lmin / tether.courant_length
    p = dataclasses.replace(tether.params, elements=(elements_a, n - elements_a), length_a=la,
                            alpha=alpha, dt=dt, length=la + lb, winch=tether.winch_rows)
    new = Tether(p)
    new.courant_length, new.courant_dt = tether.courant_length, tether.courant_dt
    new.P[K.P_LA0] = tether.P[K.P_LA0]            # σ* keeps the run's initial L_A
    new.P[K.P_SLACK_SEEN] = tether.P[K.P_SLACK_SEEN]
    new.P[K.P_WIND:K.NP_FLOAT] = tether.P[K.P_WIND:K.NP_FLOAT]   # the wind and the current
    new.t = tether.t
    new._load_winch()
    new.set_alpha(alpha, length_a=la)
    new.steps_taken = tether.steps_taken
    r, dr, rd, drd = field_at(tether, new.node_arclength())
    new.q[0::2], new.q[1::2] = r, dr
    new.v[0::2], new.v[1::2] = rd, drd
    return new


def rebalanced(tether, ratio=2.0):
    """The same tether, or a remeshed one when l_A / l_B leaves [1/ratio, ratio]: N_A then
    becomes round(N L_A / L) (at least 1 each), so both bodies keep comparable elements and
    the step, which follows the shortest element, stays bounded."""
    if tether.n_b == 0:
        return tether
    la, lb, _ = tether.body_lengths()
    na = balanced_elements(tether, ratio, la, lb)
    return tether if na is None else remeshed(tether, na)


def balanced_elements(tether, ratio, la, lb):
    """N_A of a two-body tether of body lengths la, lb (now) whose element lengths l_A / l_B
    have left [1/ratio, ratio]: round(N L_A / L), at least 1 each; None while they are
    within, or when that is N_A."""
    rel = (la / tether.n_a) / (lb / tether.n_b)
    if 1.0 / ratio <= rel <= ratio:
        return None
    n = tether.n_elements
    na = int(min(max(round(n * la / (la + lb)), 1), n - 1))
    return None if na == tether.n_a else na


# --- the material field (ALE convention) and the state mapping at a change of topology -----

def mesh_speed(tether, s):
    """ṡ of the mesh point at material coordinate s (from the top): the nodes of a VFE body
    slide along the material as the body stretches (ṡ_0 + α s / L_A in A, α (L − s) / L_B
    in B, both ṡ_0 + α at the junction; ṡ_0 = −L̇ the top's, the winch); on a single body
    ṡ_0 (1 − s/L), 0 without a winch (the nodes are material points)."""
    s = np.asarray(s, dtype=float)
    la, lb, alpha = tether.body_lengths()
    lda, ldb, s0 = tether.mesh_rates()
    if tether.n_b == 0:
        return s0 + lda * s / (la / tether.n_a)
    length = la + lb
    return np.where(s <= la, s0 + lda * s / (la / tether.n_a),
                    ldb * (s - length) / (lb / tether.n_b))


def _element_eval(tether, s, k):
    """r, r_s, r_ss, v, v_s at the material points s on elements k, where v is the material
    velocity (the velocity of the material point, not of the mesh point: DESIGN §2.2 with the
    ALE kinetic energy, see _kernels._ale_terms) and v_s = ∂v/∂s."""
    xi, l, ld, e, ed = _element_dofs(tether, s, k)
    sl = l[:, None]
    sh = element.shape(xi)[:, :, None]
    d1 = element.shape_d1(xi)[:, :, None]
    d2 = element.shape_d2(xi)[:, :, None]
    r = np.sum(sh * e, axis=1)
    rs = np.sum(d1 * e, axis=1) / sl
    rss = np.sum(d2 * e, axis=1) / sl ** 2
    c = mesh_speed(tether, s)[:, None]
    vel = np.sum(sh * ed, axis=1) - c * rs
    vs = np.sum(d1 * ed, axis=1) / sl - (ld / l)[:, None] * rs - c * rss
    return r, rs, rss, vel, vs


def material_field(tether, s):
    """r, ∂r/∂s, ∂²r/∂s², the material velocity v and ∂v/∂s (each (len(s), d)) of the current
    state at the material points s.  Where s is an interior node, ∂²r/∂s² and ∂v/∂s (which
    jump there) are the means of the two elements' values."""
    s = np.asarray(s, dtype=float)
    nodes = tether.node_arclength()
    ne = tether.n_elements
    k = np.clip(np.searchsorted(nodes, s, side="right") - 1, 0, ne - 1)
    out = _element_eval(tether, s, k)
    tol = 1e-12 * tether.length_out()[0]
    at_node = (k > 0) & (np.abs(s - nodes[k]) <= tol)
    if at_node.any():
        left = _element_eval(tether, s[at_node], k[at_node] - 1)
        for i in (2, 4):
            out[i][at_node] = 0.5 * (out[i][at_node] + left[i])
    return out


def map_state(old, new, positions=True):
    """Set new's nodes (positions, gradients and their rates) from old's material field at
    new's material points, in new's velocity convention: the node of a VFE body moves along
    the material at ṡ (mesh_speed), so its velocity is v + ṡ r_s and its gradient's rate
    ∂v/∂s + ṡ r_ss.  Material velocities are mapped, not node velocities.  positions=False:
    new's positions and gradients are old's already (the same nodes): only the rates."""
    s = new.node_arclength()
    r, rs, rss, vel, vs = material_field(old, s)
    c = mesh_speed(new, s)[:, None]
    if positions:
        new.q[0::2], new.q[1::2] = r, rs
    new.v[0::2], new.v[1::2] = vel + c * rs, vs + c * rss
    if positions:
        restretch(old, new)


def element_stretch(tether):
    """(material mid-points, rest lengths l, mean lengths s) of the tether's elements (s as the
    axial force sees it: √(eᵀK̄_l e) summed over the directions, _kernels._axial_lengths)."""
    la, lb, _ = tether.body_lengths()
    l = np.r_[np.full(tether.n_a, la / tether.n_a),
              np.full(tether.n_b, lb / max(tether.n_b, 1))]
    q = tether.q
    d = q[2::2] - q[0:-2:2]
    a = l[:, None] * q[1:-2:2]
    b = l[:, None] * q[3::2]
    # the kernel's formula: K̄_l = (1/30)[[36,3,-36,3],[3,4,-3,-1],[-36,-3,36,-3],[3,-1,-3,4]]
    s2 = (36.0 * np.sum(d * d, axis=1) - 6.0 * np.sum(d * (a + b), axis=1)
          + 4.0 * np.sum(a * a + b * b, axis=1) - 2.0 * np.sum(a * b, axis=1)) / 30.0
    nodes = tether.node_arclength()
    return 0.5 * (nodes[1:] + nodes[:-1]), l, np.sqrt(s2)


def restretch(old, new):
    """Put each of new's elements at the strain of old's line there (after the mapping of
    map_state; positions only, the top node and the slopes stay).

    The axial force of an element sees its mean length, which the chord sets (s depends on
    the end slopes only at second order about a straight element).  Mapped point by point, a
    new element's chord takes up the old elements' cubic between their nodes, and with it
    their slopes' error at the ends (the top node's slope is 5e-4 off the line's strain under
    a hanging payload): the strain of the top element jumped by 1e-6 at a move of one element,
    0.04 % of the top force, and the jolt rang through the line (0.2 % peaks in
    drone_lowering).  The strain field of old's elements is smooth: each new element's chord
    is set, along its mapped direction, to the mean length that field gives at the element's
    mid-point (linear between old mid-points, linear beyond the end ones), node after node
    from the top.  The nodes move by the interpolation error (1e-5 m), and the top force goes
    on to 1e-5 of itself.  Not for a line with a slack element (its strain is not a field the
    chord can follow) or a pinned bottom (its node must stay)."""
    mo, lo, so = element_stretch(old)
    if np.any(so <= K.TAUT * lo) or new.params.bottom == "pinned":
        return
    eo = so / lo - 1.0
    mn, ln, _ = element_stretch(new)
    en = np.interp(mn, mo, eo)
    if len(mo) > 1:
        lo_end, hi_end = mn < mo[0], mn > mo[-1]
        en[lo_end] = eo[0] + (mn[lo_end] - mo[0]) * (eo[1] - eo[0]) / (mo[1] - mo[0])
        en[hi_end] = eo[-1] + (mn[hi_end] - mo[-1]) * (eo[-1] - eo[-2]) / (mo[-1] - mo[-2])
    target = (ln * (1.0 + en)) ** 2
    q = new.q
    chord = q[2::2] - q[0:-2:2]
    u = chord / np.linalg.norm(chord, axis=1)[:, None]
    a = ln[:, None] * q[1:-2:2]
    b = ln[:, None] * q[3::2]
    # 36 c² − 6 c u·(a + b) + 4 (|a|² + |b|²) − 2 a·b = 30 s²: the chord length c
    bb = -6.0 * np.sum(u * (a + b), 1)
    cc = 4.0 * np.sum(a * a + b * b, 1) - 2.0 * np.sum(a * b, 1) - 30.0 * target
    disc = bb * bb - 144.0 * cc
    if np.any(disc < 0.0):
        return
    c = (-bb + np.sqrt(disc)) / 72.0
    q[2::2] = q[0] + np.cumsum(c[:, None] * u, axis=0)


def material_points(tether, per_element=4):
    """Material points s (and Gauss weights w, Σw = L) for integrals over the line: 4-point
    Gauss on every element of the tether's mesh."""
    nodes = tether.node_arclength()
    x, w = np.polynomial.legendre.leggauss(per_element)
    a, b = nodes[:-1, None], nodes[1:, None]
    return (a + (b - a) * 0.5 * (x + 1)).ravel(), ((b - a) * 0.5 * w).ravel()


def kinetic_energy(tether, s=None, w=None):
    """Kinetic energy of the material (J): ½ ∫ ρA |v|² ds over the line (its own mass; added
    mass left out: it belongs to the medium, not the mapping) + ½ m_p |v_bottom|², by Gauss
    quadrature on the given points (default: 4 points on each of the tether's elements,
    exact for its cubic velocity field)."""
    if s is None:
        s, w = material_points(tether)
    vel = material_field(tether, s)[3]
    ke = 0.5 * tether.params.mass_per_length * np.sum(w * np.sum(vel ** 2, axis=1))
    if tether.params.bottom == "payload":
        ke += 0.5 * tether.params.payload_mass * np.sum(tether.v[-2] ** 2)
    return float(ke)

