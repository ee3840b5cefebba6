"""What the time loop watches: finiteness, strain and speed, a first slack element, the energy
gained without work at the top; σ* and the line's energy."""
import numpy as np
from numba import njit

from ._layout import (AXIAL_MEAN_LENGTH, BENDING_CURVATURE, BOTTOM_PAYLOAD, ENERGY_GAIN_MAX,
    GUARD_ENERGY, GUARD_FINITE, GUARD_NONE, GUARD_SPEED, GUARD_STRAIN, I_AXIAL, I_BENDING,
    I_BOTTOM, I_NA, I_NB, I_SLACK, I_VFE, I_WATER, P_DIAM, P_EA, P_EI, P_G, P_HW, P_L, P_LA0,
    P_MP, P_PVOL, P_RHOA, P_RHOA_B, P_RHOW, P_SLACK_SEEN, P_SPEED_MAX, P_STRAIN_MAX, VFE_ALE,
    WATER_NONE, WATER_SPLIT, W_ALPHA, W_E_MAX, W_E_OUT, W_E_POWER, W_E_REF, W_E_SET, W_E_T0,
    W_E_WORK, W_FLUID, W_GUARD, W_LA, W_LB, W_LDA, W_LDB, W_LEN, W_LEN_A, W_LEN_B, W_PAY,
    W_TOP_V, _FAST, _G4W, _G4X)
from ._inputs import _body_lengths
from ._internal import _curvature_energy
from ._media import _crossing_xi, _dshape4, _height_above, _shape4, _submerged_interval

__all__ = ['_sigma_star', '_diverged', '_unphysical', '_slack_first_seen', '_energy_watched',
           '_top_power', '_input_power', '_energy_gained', '_energy', '_buoyancy_potential',
           '_level_work', '_set_level']


@njit(cache=True, **_FAST, error_model="numpy")
def _sigma_star(P, I, W):
    """Eq. (26), σ* = (α_s/√(L g))(α_s t/L_s), with α_s t written as L_s(t) - L_s(0) so that a
    time table of α is covered; s is the body that is shorter now, α_s its length's rate (A:
    α; B: L̇ − α, the winch paying out into it) and L the length out now."""
    if I[I_NB] == 0:
        return 0.0
    g = P[P_G]
    if g <= 0.0:
        return np.nan
    la, lb, alpha = W[W_LEN_A], W[W_LEN_B], W[W_ALPHA]
    if la <= lb:
        ls, ls0, als = la, P[P_LA0], alpha
    else:
        ls, ls0, als = lb, P[P_L] - P[P_LA0], W[W_PAY] - alpha
    return abs(als) * abs(ls - ls0) / (np.sqrt(W[W_LEN] * g) * ls)


@njit(cache=True, **_FAST, error_model="numpy")
def _diverged(q, limit):
    for i in range(q.shape[0]):
        for c in range(q.shape[1]):
            x = q[i, c]
            if not (abs(x) < limit):          # also catches NaN
                return True
    return False


@njit(cache=True, **_FAST, error_model="numpy")
def _unphysical(q, v, P, I, W, tension, limit):
    """The physics guard: GUARD_NONE, or the first check the state fails, with the element
    or node and the value in W[W_GUARD:W_GUARD+3]: a coordinate not finite or beyond limit
    (GUARD_FINITE), an element strain (its tension / EA, of the last right-hand side) above
    P_STRAIN_MAX (GUARD_STRAIN), the material at a node faster than P_SPEED_MAX
    (GUARD_SPEED)."""
    if _diverged(q, limit) or _diverged(v, limit * 1e3):
        W[W_GUARD] = GUARD_FINITE
        W[W_GUARD + 1] = -1.0
        W[W_GUARD + 2] = np.nan
        return GUARD_FINITE
    ne = I[I_NA] + I[I_NB]
    ea = P[P_EA]
    worst = 0.0
    at = 0
    for k in range(ne):
        e = tension[k] / ea
        if not (e <= worst):
            worst = e
            at = k
    if not (worst <= P[P_STRAIN_MAX]):
        W[W_GUARD] = GUARD_STRAIN
        W[W_GUARD + 1] = at
        W[W_GUARD + 2] = worst
        return GUARD_STRAIN
    nd = q.shape[1]
    na = I[I_NA]
    worst = 0.0
    for k in range(ne + 1):
        # the material's speed: a VFE node slides along it at ṡ = ṡ_0 + l̇ j (j from the
        # body's end j = 0, ṡ_0 its speed: −L̇ at the top (the winch), 0 at the bottom;
        # W[W_LDA], W[W_LDB] the bodies' l̇ of the last right-hand side)
        slide = W[W_LDA] * k - W[W_PAY] if k <= na else W[W_LDB] * (k - ne)
        sp = 0.0
        for c in range(nd):
            u = v[2 * k, c] - slide * q[2 * k + 1, c]
            sp += u * u
        if sp > worst:
            worst = sp
            at = k
    worst = np.sqrt(worst)
    if not (worst <= P[P_SPEED_MAX]):
        W[W_GUARD] = GUARD_SPEED
        W[W_GUARD + 1] = at
        W[W_GUARD + 2] = worst
        return GUARD_SPEED
    return GUARD_NONE


@njit(cache=True, **_FAST, error_model="numpy")
def _slack_first_seen(P, I, tension, ne):
    """True (and P[P_SLACK_SEEN] = 1) the first time an explicit run of a line that goes slack
    has an element without tension (of the last right-hand side): a snap is to come, and the
    caller takes its margin (Tether._slack_margin)."""
    if P[P_SLACK_SEEN] != 0.0 or I[I_SLACK] != 1:
        return False
    for k in range(ne):
        if tension[k] <= 0.0:
            P[P_SLACK_SEEN] = 1.0
            return True
    return False


@njit(cache=True, **_FAST, error_model="numpy")
def _energy_watched(I):
    """Whether the energy guard watches this line: with the mean-length axial force (the
    chord of Eq. (17) as printed has no energy of its own), and one body or the ALE form of
    the VFE terms (the paper's Eq. (16) does not keep the material's energy).  In water the
    line's energy holds the potential of the buoyancy by position (_buoyancy_potential) and
    the level's moves are counted as work (_set_level); the drag's work, with a wind or a
    current too, is counted (_input_power)."""
    return I[I_AXIAL] == AXIAL_MEAN_LENGTH and (I[I_NB] == 0 or I[I_VFE] == VFE_ALE)


@njit(cache=True, **_FAST, error_model="numpy")
def _submerged_depth_integral(d, size):
    """Φ(d) = ∫ φ over the depth up to d of the payload's submerged fraction φ
    (media.submerged_fraction: a C¹ step over one size): the payload's buoyancy
    ρ_w V g φ(h − z) is −∂/∂z of ρ_w V g Φ(h − z).  Φ = 0 above, d once wholly
    under."""
    if size <= 0.0:
        return max(d, 0.0)
    x = d / size + 0.5
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return d
    return size * x * x * x * (1.0 - 0.5 * x)


@njit(cache=True, **_FAST, error_model="numpy")
def _element_buoyancy(q, k, l, h, cb):
    """cb l ∫_wet (h − z) dξ of element k at the water level h (cb = ρ_w A g): the wet part
    as the loads take it (the ends' sides of h; the crossing by _crossing_xi), 4-point Gauss
    (exact for the cubic z)."""
    e0, e1, e2, e3 = _height_above(q, k, l, h)
    if e0 < 0.0 and e2 < 0.0:
        return -cb * l * (0.5 * e0 + e1 / 12.0 + 0.5 * e2 - e3 / 12.0)
    if e0 >= 0.0 and e2 >= 0.0:
        return 0.0
    a, b = _crossing_xi(q, k, l, h)
    s = 0.0
    for gp in range(4):
        sh = _shape4(a + (b - a) * _G4X[gp])
        s += _G4W[gp] * (sh[0] * e0 + sh[1] * e1 + sh[2] * e2 + sh[3] * e3)
    return -cb * l * (b - a) * s


@njit(cache=True, **_FAST, error_model="numpy")
def _payload_buoyancy(q, P, I, h):
    """ρ_w V g Φ(h − z_p) of the payload (_submerged_depth_integral; 0 without one)."""
    if I[I_BOTTOM] != BOTTOM_PAYLOAD or P[P_PVOL] <= 0.0:
        return 0.0
    vol = P[P_PVOL]
    size = np.cbrt(6.0 * vol / np.pi)
    zp = q[2 * (I[I_NA] + I[I_NB]), q.shape[1] - 1]
    return P[P_RHOW] * vol * P[P_G] * _submerged_depth_integral(h - zp, size)


@njit(cache=True, **_FAST, error_model="numpy")
def _buoyancy_potential(q, P, I, W, h):
    """The potential of the buoyancy by position at the water level h (body lengths in W):
    ρ_w A g Σ_k l_k ∫_wet (h − z) dξ over the wet part of each element (_element_buoyancy)
    and ρ_w V g Φ(h − z_p) of the payload (_payload_buoyancy); its −∂/∂q is the buoyancy
    the loads apply."""
    na = I[I_NA]
    cb = P[P_RHOW] * np.pi * P[P_DIAM] ** 2 / 4.0 * P[P_G]
    u = 0.0
    for k in range(na + I[I_NB]):
        u += _element_buoyancy(q, k, W[W_LA] if k < na else W[W_LB], h, cb)
    return u + _payload_buoyancy(q, P, I, h)


@njit(cache=True, **_FAST, error_model="numpy")
def _level_work(q, P, I, W, h0, h1):
    """_buoyancy_potential at h1 less at h0 (the work of the water level moving from h0 to
    h1 at the state), at a fraction of the cost of the two: an element wet at both levels
    changes by ρ_w A g l (h1 − h0), one dry at both not at all; only the elements at the water
    line and the payload are integrated."""
    na = I[I_NA]
    z = q.shape[1] - 1
    cb = P[P_RHOW] * np.pi * P[P_DIAM] ** 2 / 4.0 * P[P_G]
    lo = min(h0, h1)
    hi = max(h0, h1)
    wet = 0.0
    du = 0.0
    for k in range(na + I[I_NB]):
        l = W[W_LA] if k < na else W[W_LB]
        za = q[2 * k, z]
        zb = q[2 * k + 2, z]
        if za < lo and zb < lo:
            wet += l
        elif za < hi or zb < hi:
            du += _element_buoyancy(q, k, l, h1, cb) - _element_buoyancy(q, k, l, h0, cb)
    return du + cb * wet * (h1 - h0) + _payload_buoyancy(q, P, I, h1) - _payload_buoyancy(
        q, P, I, h0)


@njit(cache=True, **_FAST, error_model="numpy")
def _set_level(q, P, I, W, h):
    """P[P_HW] <- the water level h; while the energy guard counts (W[W_E_SET] ≠ 0: it is
    0 whenever the guard does not watch), the change of the buoyancy's potential the move
    makes at the state is the water's work (_level_work)."""
    if W[W_E_SET] != 0.0 and h != P[P_HW]:
        W[W_E_WORK] += _level_work(q, P, I, W, P[P_HW], h)
    P[P_HW] = h


@njit(cache=True, **_FAST, error_model="numpy")
def _top_power(q, P, react, tension, W, nd):
    """The power the top puts into the line, of the last right-hand side: −(the line's pull
    on the top) · the top's velocity; with the winch running (L̇ = W[W_PAY] ≠ 0) the line's
    force at the drum's exit is that pull and the momentum the line carries through the
    drum, F_x = F + ρA L̇² r'_0/|r'_0| (docs/winch.md), and the power at the exit is
    −F_x · v_0 (v_0 = ṙ_0 + L̇ r'_0, the material's velocity there: the drone's work and
    the drum's, which brakes the line it pays out and works reeling it in) + the energy of
    the line that crosses the exit, L̇ (½ ρA |v_0|² + ½ N_0²/EA + ρA g z_0) (the bending
    energy's density left out: the top carries no moment)."""
    pay = W[W_PAY]
    if pay == 0.0:
        pw = 0.0
        for c in range(nd):
            pw -= react[c] * W[W_TOP_V + c]
        return pw
    rhoa = P[P_RHOA]
    g2 = 0.0
    for c in range(nd):
        g2 += q[1, c] * q[1, c]
    flux = rhoa * pay * pay / np.sqrt(g2) if g2 > 0.0 else 0.0
    pw = 0.0
    v2 = 0.0
    for c in range(nd):
        vm = W[W_TOP_V + c] + pay * q[1, c]
        pw -= (react[c] + flux * q[1, c]) * vm
        v2 += vm * vm
    n0 = tension[0]
    return pw + pay * (0.5 * rhoa * v2 + 0.5 * n0 * n0 / P[P_EA] + rhoa * P[P_G] * q[0, nd - 1])


@njit(cache=True, **_FAST, error_model="numpy")
def _input_power(q, P, react, tension, W, nd):
    """The power put into the line from outside, of the last right-hand side: the top's
    (_top_power) and the drag's (W[W_FLUID]: the wind's and the current's input f · u and
    the drag's losses f · (ṙ − u), a loss of the wrong sign left out)."""
    return _top_power(q, P, react, tension, W, nd) + W[W_FLUID]


@njit(cache=True, **_FAST, error_model="numpy")
def _energy_gained(t, q, v, P, I, sch_t, sch_la, sch_alpha, W, react, tension):
    """The energy guard: True (and the guard's slots set) when the line's energy has grown
    by more than ENERGY_GAIN_MAX × (its scale + |work put in|) beyond the work put in (at the
    top, by the level, by the drag: _input_power) since W[W_E_T0]; with
    W[W_E_SET] = 0 it starts counting from the state now.  The scale: the weight of line and
    payload × L, and the largest kinetic, strain and bending energy seen since then
    (W[W_E_MAX])."""
    _energy(t, q, v, P, I, sch_t, sch_la, sch_alpha, W, W[W_E_OUT:W_E_OUT + 4])
    enp = W[W_E_OUT] + W[W_E_OUT + 1] + W[W_E_OUT + 2]      # kinetic, strain, bending
    e = enp + W[W_E_OUT + 3]
    if W[W_E_SET] == 0.0:
        W[W_E_MAX] = enp
        W[W_E_REF] = e
        W[W_E_WORK] = 0.0
        W[W_E_POWER] = _input_power(q, P, react, tension, W, q.shape[1])
        W[W_E_T0] = t
        W[W_E_SET] = 1.0
        return False
    mp = P[P_MP] if I[I_BOTTOM] == BOTTOM_PAYLOAD else 0.0
    W[W_E_MAX] = max(W[W_E_MAX], enp)
    length = W[W_LEN]
    scale = (P[P_RHOA] * length + mp) * P[P_G] * length + W[W_E_MAX]
    gain = e - W[W_E_REF] - W[W_E_WORK]
    # and round-off: the energy's terms are summed from |E| down, and a line at rest without
    # weight has none to speak of (2e-23 J tripped one): the strain energy of a 1e-6 strain
    limit = (ENERGY_GAIN_MAX * (scale + abs(W[W_E_WORK])) + 1e-12 * abs(W[W_E_REF])
             + 0.5e-12 * P[P_EA] * length)
    if gain > limit:
        W[W_GUARD] = GUARD_ENERGY
        W[W_GUARD + 1] = W[W_E_T0]
        W[W_GUARD + 2] = gain
        return True
    return False


@njit(cache=True, **_FAST, error_model="numpy")
def _energy(t, q, v, P, I, sch_t, sch_la, sch_alpha, W, out):
    """out <- [kinetic, axial strain, bending, gravity potential] of the material in the
    domain at the state; in water the kinetic energy with the added mass where the model
    puts it (body B's, or the wet part of each element of the conventional split), and the
    potential of the buoyancy by position in the last (_buoyancy_potential).  The kinetic
    energy is the material's, ½ m ∫₀¹ |ṙ|² dξ with the material velocity
    ṙ = S ė − c(ξ) S_ξ e, c = u + (l̇/l)(j + ξ) (j the element's index from its body's end
    j = 0, u that end's speed −L̇/l on A, 0 on B, _ale_rows), not the mesh points' S ė: a VFE
    node slides along the material (4-point Gauss, exact for the degree-6 integrand).
    Bending: ½ (EI/l³) eᵀK̄_t e, or the curvature's energy (_curvature_energy)."""
    _body_lengths(t, P, I, sch_t, sch_la, sch_alpha, W)
    na = I[I_NA]
    ne = na + I[I_NB]
    nd = q.shape[1]
    ea, ei, rhoa, g = P[P_EA], P[P_EI], P[P_RHOA], P[P_G]
    curv = I[I_BENDING] == BENDING_CURVATURE and nd == 2     # planar only (Tether)
    ke = 0.0
    ua = 0.0
    ub = 0.0
    ug = 0.0
    split = I[I_WATER] == WATER_SPLIT
    madd = P[P_RHOA_B] - rhoa if split else 0.0       # the split's added mass, wet parts
    for k in range(ne):
        l = W[W_LA] if k < na else W[W_LB]
        ld = W[W_LDA] if k < na else W[W_LDB]
        m = rhoa * l if k < na else P[P_RHOA_B] * l         # inertia, with added mass in B
        mw = rhoa * l                                       # weight (buoyancy: below)
        j = float(k if k < na else k - ne)
        u = -W[W_PAY] / l if k < na else 0.0
        i0 = 2 * k
        s2 = 0.0
        wa = wb = 0.0
        if madd != 0.0:
            wa, wb = _submerged_interval(q, k, l, P[P_HW])
        for c in range(nd):
            e = (q[i0, c], l * q[i0 + 1, c], q[i0 + 2, c], l * q[i0 + 3, c])
            ed = (v[i0, c], ld * q[i0 + 1, c] + l * v[i0 + 1, c], v[i0 + 2, c],
                  ld * q[i0 + 3, c] + l * v[i0 + 3, c])
            for gp in range(4):
                x = _G4X[gp]
                s0, s1, s2_, s3 = 1 - 3 * x * x + 2 * x ** 3, x - 2 * x * x + x ** 3, \
                    3 * x * x - 2 * x ** 3, -x * x + x ** 3
                d0, d1, d2, d3 = -6 * x + 6 * x * x, 1 - 4 * x + 3 * x * x, 6 * x - 6 * x * x, \
                    -2 * x + 3 * x * x
                vm = (s0 * ed[0] + s1 * ed[1] + s2_ * ed[2] + s3 * ed[3]
                      - (u + (ld / l) * (j + x)) * (d0 * e[0] + d1 * e[1] + d2 * e[2] + d3 * e[3]))
                ke += 0.5 * m * _G4W[gp] * vm * vm
            if wb > wa:
                for gp in range(4):
                    x = wa + (wb - wa) * _G4X[gp]
                    sh = _shape4(x)
                    ds = _dshape4(x)
                    vm = (sh[0] * ed[0] + sh[1] * ed[1] + sh[2] * ed[2] + sh[3] * ed[3]
                          - (u + (ld / l) * (j + x)) * (ds[0] * e[0] + ds[1] * e[1]
                                                        + ds[2] * e[2] + ds[3] * e[3]))
                    ke += 0.5 * madd * l * (wb - wa) * _G4W[gp] * vm * vm
            dl = e[2] - e[0]
            s2 += (36.0 * dl * dl - 6.0 * dl * (e[1] + e[3]) + 4.0 * (e[1] * e[1] + e[3] * e[3])
                   - 2.0 * e[1] * e[3]) / 30.0
            if not curv:
                kt = (12.0 * dl * dl - 12.0 * dl * (e[1] + e[3])
                      + 4.0 * (e[1] * e[1] + e[3] * e[3]) + 4.0 * e[1] * e[3])
                ub += 0.5 * ei / (l * l * l) * kt
            if c == nd - 1:
                ug += mw * g * (0.5 * e[0] + e[1] / 12.0 + 0.5 * e[2] - e[3] / 12.0)
        if curv:
            ub += _curvature_energy(q[i0 + 2, 0] - q[i0, 0], q[i0 + 2, 1] - q[i0, 1],
                                    l * q[i0 + 1, 0], l * q[i0 + 1, 1], l * q[i0 + 3, 0],
                                    l * q[i0 + 3, 1], l, ei)
        stretch = np.sqrt(s2) - l
        if stretch > 0.0 or I[I_SLACK] == 0:             # a slack line stores nothing shortened
            ua += 0.5 * ea / l * stretch ** 2
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        ib = 2 * ne
        for c in range(nd):
            ke += 0.5 * P[P_MP] * v[ib, c] ** 2
        ug += P[P_MP] * g * q[ib, nd - 1]
    if I[I_WATER] != WATER_NONE:
        ug += _buoyancy_potential(q, P, I, W, P[P_HW])
    out[0] = ke
    out[1] = ua
    out[2] = ub
    out[3] = ug
