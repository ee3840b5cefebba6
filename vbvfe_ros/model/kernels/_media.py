"""Gravity's companions in the media: buoyancy and Morison drag on the velocity relative to the
fluid, the crossing of the water line, the conventional reference's split element and mass, the
payload."""
import numpy as np
from numba import literally, njit

from ._layout import (BOTTOM_PAYLOAD, BOTTOM_PINNED, CUR_ROW, FLUID_AIR, FLUID_WATER, I_BOTTOM,
    I_NA, I_NB, I_WATER, M_BAND, P_ACDN, P_ACDT, P_AIR_RHO, P_CUR, P_CUR_N, P_CUR_TAB, P_DIAM,
    P_G, P_HW, P_MP, P_PAREA, P_PCD, P_PVOL, P_RHOA, P_RHOA_B, P_RHOW, P_WCDN, P_WCDT, P_WIND,
    WATER_NONE, W_LA, W_LB, W_LDA, W_LDB, W_PAY, W_TOP_ROW, _FAST, _G4W, _G4X, _GW, _GX, _M,
    row_ale, row_el, row_v, row_wet)
from ._internal import _row_sum
from ._mass import _factor

__all__ = ['_shape4', '_dshape4', '_fluid_at', '_element_rates', '_drag_segment',
           '_drag_segment_d', '_node_rates', '_drag_coefficients', '_dot4', '_drag_point',
           '_drag_rows', '_add_drag_rows', '_drag',
           '_height_above', '_submerged_interval', '_crossing_xi',
           '_buoyancy_segment', '_split_element_loads', '_medium_by_position', '_split_loads',
           '_split_mass', 'submerged_fraction', '_payload_forces']


@njit(cache=True, **_FAST, error_model="numpy")
def _shape4(x):
    return 1 - 3 * x * x + 2 * x**3, x - 2 * x * x + x**3, 3 * x * x - 2 * x**3, -x * x + x**3


@njit(cache=True, **_FAST, error_model="numpy")
def _dshape4(x):
    return -6 * x + 6 * x * x, 1 - 4 * x + 3 * x * x, 6 * x - 6 * x * x, -2 * x + 3 * x * x


@njit(cache=True, **_FAST, error_model="numpy")
def _fluid_at(P, fluid, z, c, nd):
    """Direction c of the velocity of the fluid (FLUID_AIR: the wind, FLUID_WATER: the
    current) at height z: uniform (P[P_WIND:], P[P_CUR:]), or from the current's depth table
    (rows (z, horizontal velocity), piecewise linear in z, held beyond its ends; no vertical
    part)."""
    if fluid == FLUID_AIR:
        return P[P_WIND + c]
    m = int(P[P_CUR_N])
    if m == 0:
        return P[P_CUR + c]
    if c == nd - 1:
        return 0.0
    t0 = P_CUR_TAB
    if m == 1 or z <= P[t0]:
        return P[t0 + 1 + c]
    last = t0 + CUR_ROW * (m - 1)
    if z >= P[last]:
        return P[last + 1 + c]
    j = t0
    while P[j + CUR_ROW] < z:
        j += CUR_ROW
    u = (z - P[j]) / (P[j + CUR_ROW] - P[j])
    return P[j + 1 + c] + u * (P[j + CUR_ROW + 1 + c] - P[j + 1 + c])


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy", inline="always")
def _element_rates(q, v, i0, l, ld, c):
    """(e, ė) of direction c of the element whose first row is i0: e = T q,
    ė = Ṫ q + T q̇."""
    e = (q[i0, c], l * q[i0 + 1, c], q[i0 + 2, c], l * q[i0 + 3, c])
    ed = (v[i0, c], ld * q[i0 + 1, c] + l * v[i0 + 1, c], v[i0 + 2, c],
          ld * q[i0 + 3, c] + l * v[i0 + 3, c])
    return e, ed


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy", inline="always")
def _node_rates(w, k, k1u, l, ld, rv, d, c):
    """_element_rates from the node arrays: (e, ė) of direction c of the element between
    nodes k and k1u, from those of q in w[0:2d] and of v in w[rv:rv + 2d]."""
    e = (w[c, k], l * w[d + c, k], w[c, k1u], l * w[d + c, k1u])
    ed = (w[rv + c, k], ld * w[d + c, k] + l * w[rv + d + c, k], w[rv + c, k1u],
          ld * w[d + c, k1u] + l * w[rv + d + c, k1u])
    return e, ed


@njit(cache=True, **_FAST, error_model="numpy", inline="always")
def _drag_coefficients(rho, diameter, cdn, cdt):
    """(c_n, c_t, sign) of the Morison drag per unit length: ½ρD C_dn, ½ρπD C_dt, and the
    sign of rho (−1: a load taken off again)."""
    return (0.5 * rho * diameter * cdn, 0.5 * rho * np.pi * diameter * cdt,
            1.0 if rho >= 0.0 else -1.0)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy", inline="always")
def _dot4(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy", inline="always")
def _drag_point(ea, eda, eb, edb, ec, edc, sh, cm, ua, ub, uc, cn, ct, sg, three):
    """The drag per unit length (fa, fb, fc) at one Gauss point (shapes sh = (S, S_ξ)) and its
    power as _drag_segment_d counts it, per unit length: the law of both quadratures, the
    element-by-element one (_drag_segment_d) and the vectorised loop of _drag_rows (inlined
    in each; three a constant of the caller)."""
    s, sd = sh
    ta = _dot4(sd, ea)
    tb = _dot4(sd, eb)
    va = _dot4(s, eda) - cm * ta - ua
    vb = _dot4(s, edb) - cm * tb - ub
    tn2 = ta * ta + tb * tb
    tc = vc = 0.0
    if three:
        tc = _dot4(sd, ec)
        vc = _dot4(s, edc) - cm * tc - uc
        tn2 += tc * tc
    it = 1.0 / np.sqrt(tn2)
    ta *= it
    tb *= it
    vt = va * ta + vb * tb
    if three:
        tc *= it
        vt += vc * tc
    na = va - vt * ta
    nb = vb - vt * tb
    vn2 = na * na + nb * nb
    nc = 0.0
    if three:
        nc = vc - vt * tc
        vn2 += nc * nc
    tt = ct * abs(vt) * vt
    cv = cn * np.sqrt(vn2)
    fa = -cv * na - tt * ta
    fb = -cv * nb - tt * tb
    fc = -cv * nc - tt * tc
    loss = -(cv * vn2 + tt * vt)                  # f · (ṙ − u)
    pw = (fa * ua + fb * ub + (fc * uc if three else 0.0)) + sg * min(0.0, sg * loss)
    return fa, fb, fc, pw


@njit(cache=True, **_FAST, error_model="numpy")
def _drag_segment(q, v, P, k, l, ld, joff, s0, xa, xb, rho, cdn, cdt, fluid, f, count):
    """_drag_segment_d for the dimension of q (its return: the drag's power as counted)."""
    if q.shape[1] == 2:
        return _drag_segment_d(q, v, P, k, l, ld, joff, s0, xa, xb, rho, cdn, cdt, fluid, f,
                               count, 2)
    return _drag_segment_d(q, v, P, k, l, ld, joff, s0, xa, xb, rho, cdn, cdt, fluid, f,
                           count, 3)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _drag_segment_d(q, v, P, k, l, ld, joff, s0, xa, xb, rho, cdn, cdt, fluid, f, count, d):
    """Morison drag per unit length, −½ρD C_dn |u_n| u_n − ½ρπD C_dt |u_t| u_t, on the part
    ξ ∈ [xa, xb] of element k, u = the material's velocity relative to the fluid (the wind or
    the current, _fluid_at) split into its parts normal and tangential to the line, by
    3-point Gauss quadrature; the material's velocity is S ė − c(ξ) S_ξ e
    (ė = Ṫ q + T q̇; c = (s0 + l̇ (j + ξ))/l, j = k + joff the element's index from its body's
    end j = 0 and s0 that end's material speed (−L̇ at the top, the winch), as in
    _ale_rows): the nodes of a body whose length changes slide along the
    material, and a drag on the mesh point's velocity would pull on a line at rest (0.08 N,
    2.5 % of a hovering pull, under 0.5 m waves).  Every direction of q: the columns a, b, c
    are (x, z, −) in the planar model and (x, y, z) in the spatial one (the missing one
    zero); the fluid's velocity at the height of each Gauss point with a depth table, else
    once.  Returns the drag's power for the energy guard: ∫ f · u dx (the fluid's own motion
    puts it in) + ∫ f · (ṙ − u) dx (= −(c_n |u_n|³ + c_t |u_t|³), what the drag takes out),
    the latter counted only as a loss: a drag of the wrong sign, which would put energy in
    through the relative velocity, is not counted, so its energy shows as gained (with a
    negative rho, a load taken off again, the same count is taken off); 0 unless count (the
    right-hand sides whose power the guard takes: 15–20 % of a force pass with drag).  d (the
    dimension of q) is a literal: the planar model computes nothing of the third direction
    (zeros carried through cost it 35 % of the drag)."""
    d = literally(d)
    nd = d
    three = d == 3
    # (sg −1: taking off a load applied before)
    cn, ct, sg = _drag_coefficients(rho, P[P_DIAM], cdn, cdt)
    table = fluid == FLUID_WATER and P[P_CUR_N] > 0.0
    i0 = 2 * k
    ea, eda = _element_rates(q, v, i0, l, ld, 0)
    eb, edb = _element_rates(q, v, i0, l, ld, 1)
    # the uniform velocity (0 with a depth table: then at each Gauss point)
    base = P_WIND if fluid == FLUID_AIR else P_CUR
    ua = P[base]
    ub = P[base + 1]
    uc = P[base + 2] if three else 0.0
    zc = 2 if three else 1                       # the vertical's column (depth table)
    span = xb - xa
    power = 0.0
    if three:               # the third direction from q and v here: in the planar model
        ec, edc = _element_rates(q, v, i0, l, ld, 2)     # nothing more is live
    else:
        ec, edc = ea, eda   # not read (_drag_point computes nothing of it unless three)
    for gp in range(3):
        x = xa + span * _GX[gp]
        s = _shape4(x)
        sd = _dshape4(x)
        cm = (s0 + ld * (k + joff + x)) / l
        if table:
            zp = (s[0] * q[i0, zc] + s[1] * l * q[i0 + 1, zc] + s[2] * q[i0 + 2, zc]
                  + s[3] * l * q[i0 + 3, zc])
            ua = _fluid_at(P, fluid, zp, 0, nd)
            ub = _fluid_at(P, fluid, zp, 1, nd)
            uc = _fluid_at(P, fluid, zp, 2, nd) if three else 0.0
        fa, fb, fc, pw = _drag_point(ea, eda, eb, edb, ec, edc, (s, sd), cm, ua, ub, uc, cn,
                                     ct, sg, three)
        wl = _GW[gp] * span * l
        if count:
            power += wl * pw
        for r in range(4):
            sa = wl * s[r] * (l if (r & 1) else 1.0)          # Tᵀ: slope rows × l
            f[i0 + r, 0] += sa * fa
            f[i0 + r, 1] += sa * fb
            if three:
                f[i0 + r, 2] += sa * fc
    return power


def _gauss_shapes():
    """(S, S_ξ) of the element's cubic shape functions at each 3-point Gauss point of _GX, as
    tuples of floats (constants of the compiled drag)."""
    out = []
    for x in _GX:
        x = float(x)
        out.append(((1 - 3 * x * x + 2 * x**3, x - 2 * x * x + x**3, 3 * x * x - 2 * x**3,
                     -x * x + x**3),
                    (-6 * x + 6 * x * x, 1 - 4 * x + 3 * x * x, 6 * x - 6 * x * x,
                     -2 * x + 3 * x * x)))
    return tuple(out)


_GSH = _gauss_shapes()
_GX0, _GX1, _GX2 = (float(x) for x in _GX)
_GW0, _GW1, _GW2 = (float(x) for x in _GW)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _drag_rows(w, k0, k1, l, ld, joff, s0, cn, ct, sg, ua, ub, uc, gp, d):
    """The drag per unit length at Gauss point gp (_GX) of each element of [k0, k1) of one
    body (a fluid of uniform velocity (ua, ub, uc); the law of _drag_segment_d), from the
    node arrays of q in w[0:2d] and of v in w[row_v(d):+2d]: direction c into
    w[row_ale(d) + d gp + c] (free once _gather_rows_ale has read them), the counted power
    per unit length into w[row_el(d) + gp] (free once _gather_rows has).  Unit-stride and
    branch-free: the loop vectorises.  One Gauss point a loop: with the three in one, the
    compiler needed too many runtime alias checks and left it scalar (element by element,
    _drag_segment_d cost 55 ns an element, 1.3 µs a right-hand side for body B of 24
    elements in water, more than the rest of the force pass).  d is a literal."""
    d = literally(d)
    three = d == 3
    rv = row_v(d)
    ro = row_ale(d) + d * gp
    rp = row_el(d) + gp
    sh = _GSH[0] if gp == 0 else (_GSH[1] if gp == 1 else _GSH[2])
    x = _GX0 if gp == 0 else (_GX1 if gp == 1 else _GX2)
    for kk in range(k0, k1):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        ea, eda = _node_rates(w, k, k1u, l, ld, rv, d, 0)
        eb, edb = _node_rates(w, k, k1u, l, ld, rv, d, 1)
        ec = edc = (0.0, 0.0, 0.0, 0.0)
        if three:
            ec, edc = _node_rates(w, k, k1u, l, ld, rv, d, 2)
        cm = (s0 + ld * (float(kk + joff) + x)) / l
        fa, fb, fc, pw = _drag_point(ea, eda, eb, edb, ec, edc, sh, cm, ua, ub, uc, cn, ct,
                                     sg, three)
        w[ro, k] = fa
        w[ro + 1, k] = fb
        if three:
            w[ro + 2, k] = fc
        w[rp, k] = pw


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _add_drag_rows(f, w, k0, k1, l, d):
    """f += Tᵀ ∫ S f dx of the elements [k0, k1) (k1 > k0) from the Gauss points' drag of
    _drag_rows (weights _GW, × l on dx and on the slope rows), assembled per node: node i
    takes element i's rows 0, 1 and element i − 1's rows 2, 3.  d a literal."""
    d = literally(d)
    ro = row_ale(d)
    w0 = _GW0 * l
    w1 = _GW1 * l
    w2 = _GW2 * l
    # the weights of each row r: w_gp S_r(ξ_gp), slope rows × l
    a0 = (w0 * _GSH[0][0][0], w1 * _GSH[1][0][0], w2 * _GSH[2][0][0])
    a1 = (l * w0 * _GSH[0][0][1], l * w1 * _GSH[1][0][1], l * w2 * _GSH[2][0][1])
    a2 = (w0 * _GSH[0][0][2], w1 * _GSH[1][0][2], w2 * _GSH[2][0][2])
    a3 = (l * w0 * _GSH[0][0][3], l * w1 * _GSH[1][0][3], l * w2 * _GSH[2][0][3])
    for c in range(d):
        r0 = ro + c
        r1 = ro + d + c
        r2 = ro + 2 * d + c
        f[2 * k0, c] += a0[0] * w[r0, k0] + a0[1] * w[r1, k0] + a0[2] * w[r2, k0]
        f[2 * k0 + 1, c] += a1[0] * w[r0, k0] + a1[1] * w[r1, k0] + a1[2] * w[r2, k0]
        for ii in range(k0 + 1, k1):
            i = np.uint64(ii)
            p = i - np.uint64(1)
            f[2 * i, c] += ((a0[0] * w[r0, i] + a0[1] * w[r1, i] + a0[2] * w[r2, i])
                            + (a2[0] * w[r0, p] + a2[1] * w[r1, p] + a2[2] * w[r2, p]))
            f[2 * i + 1, c] += ((a1[0] * w[r0, i] + a1[1] * w[r1, i] + a1[2] * w[r2, i])
                                + (a3[0] * w[r0, p] + a3[1] * w[r1, p] + a3[2] * w[r2, p]))
        e = k1 - 1
        f[2 * k1, c] += a2[0] * w[r0, e] + a2[1] * w[r1, e] + a2[2] * w[r2, e]
        f[2 * k1 + 1, c] += a3[0] * w[r0, e] + a3[1] * w[r1, e] + a3[2] * w[r2, e]


@njit(cache=True, **_FAST, error_model="numpy")
def _drag(q, v, P, w, k0, k1, l, ld, joff, s0, rho, cdn, cdt, fluid, f, count):
    """Drag on the whole of the elements [k0, k1) (see _drag_segment_d); returns the drag's
    power as counted.  A uniform fluid through the vectorised rows of _drag_rows (w: the
    node arrays of q and v, _line_forces(vel)); a current given by a depth table element by
    element (its velocity at each Gauss point's height)."""
    if k1 <= k0:
        return 0.0
    d = q.shape[1]
    if fluid == FLUID_WATER and P[P_CUR_N] > 0.0:
        power = 0.0
        for k in range(k0, k1):
            power += _drag_segment(q, v, P, k, l, ld, joff, s0, 0.0, 1.0, rho, cdn, cdt,
                                   fluid, f, count)
        return power
    base = P_WIND if fluid == FLUID_AIR else P_CUR
    cn, ct, sg = _drag_coefficients(rho, P[P_DIAM], cdn, cdt)
    if d == 2:
        for gp in range(3):
            _drag_rows(w, k0, k1, l, ld, joff, s0, cn, ct, sg, P[base], P[base + 1], 0.0, gp,
                       2)
        _add_drag_rows(f, w, k0, k1, l, 2)
        rp = row_el(2)
    else:
        for gp in range(3):
            _drag_rows(w, k0, k1, l, ld, joff, s0, cn, ct, sg, P[base], P[base + 1],
                       P[base + 2], gp, 3)
        _add_drag_rows(f, w, k0, k1, l, 3)
        rp = row_el(3)
    if not count:
        return 0.0
    return l * (_GW0 * _row_sum(w, rp, k0, k1) + _GW1 * _row_sum(w, rp + 1, k0, k1)
                + _GW2 * _row_sum(w, rp + 2, k0, k1))


@njit(cache=True, **_FAST, error_model="numpy", inline="always")
def _height_above(q, k, l, level):
    """The element vector of element k's height above the level: (z_k − level, l z'_k,
    z_k+1 − level, l z'_k+1)."""
    i0 = 2 * k
    z = q.shape[1] - 1
    return q[i0, z] - level, l * q[i0 + 1, z], q[i0 + 2, z] - level, l * q[i0 + 3, z]


@njit(cache=True, **_FAST, error_model="numpy")
def _submerged_interval(q, k, l, level):
    """The part [a, b] ⊂ [0, 1] of element k below the water line (a = b: none), from the
    sign of z − level at its ends and a bisection of the cubic z(ξ) in between.  One crossing
    an element at most: an element dipping under the surface between two dry ends counts as
    dry."""
    e = _height_above(q, k, l, level)
    if e[0] < 0.0 and e[2] < 0.0:
        return 0.0, 1.0
    if e[0] >= 0.0 and e[2] >= 0.0:
        return 0.0, 0.0
    lo, hi = 0.0, 1.0
    wet_lo = e[0] < 0.0
    for _ in range(52):
        mid = 0.5 * (lo + hi)
        s = _shape4(mid)
        z = s[0] * e[0] + s[1] * e[1] + s[2] * e[2] + s[3] * e[3]
        if (z < 0.0) == wet_lo:
            lo = mid
        else:
            hi = mid
    xc = 0.5 * (lo + hi)
    return (0.0, xc) if wet_lo else (xc, 1.0)


@njit(cache=True, **_FAST, error_model="numpy")
def _crossing_xi(q, k, l, level):
    """(wet from, wet to) ⊂ [0, 1] of element k as _submerged_interval, by Newton on the cubic
    z(ξ) − level from the chord's root (4 iterations, kept in [0, 1]): a handful of
    operations where the bisection takes 52 steps, for the elements at the junction, which
    _medium_by_position looks at on every right-hand side."""
    e0, e1, e2, e3 = _height_above(q, k, l, level)
    if e0 < 0.0 and e2 < 0.0:
        return 0.0, 1.0
    if e0 >= 0.0 and e2 >= 0.0:
        return 0.0, 0.0
    x = e0 / (e0 - e2)
    for _ in range(4):
        s = _shape4(x)
        d = _dshape4(x)
        z = s[0] * e0 + s[1] * e1 + s[2] * e2 + s[3] * e3
        dz = d[0] * e0 + d[1] * e1 + d[2] * e2 + d[3] * e3
        if dz != 0.0:
            x = min(max(x - z / dz, 0.0), 1.0)
    return (0.0, x) if e0 < 0.0 else (x, 1.0)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _buoyancy_segment(q, k, l, xa, xb, c, f):
    """c ∫_xa^xb S dξ on the vertical rows of element k (c: the upward force over the whole
    element; 4-point Gauss, exact for the cubic shape functions)."""
    i0 = 2 * k
    z = q.shape[1] - 1
    span = xb - xa
    if span <= 0.0:
        return
    for gp in range(4):
        s = _shape4(xa + span * _G4X[gp])
        w = c * span * _G4W[gp]
        f[i0, z] += w * s[0]
        f[i0 + 1, z] += w * l * s[1]
        f[i0 + 2, z] += w * s[2]
        f[i0 + 3, z] += w * l * s[3]


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _split_element_loads(q, v, P, k, l, ld, joff, s0, a, b, f, count):
    """The loads of element k split at the water line (DESIGN §2.5): buoyancy and water drag
    on its wet part [a, b], air drag on the rest; returns the drag's power as counted
    (_drag_segment_d)."""
    power = 0.0
    if b > a:
        _buoyancy_segment(q, k, l, a, b, P[P_RHOW] * np.pi * P[P_DIAM] ** 2 / 4.0 * P[P_G] * l,
                          f)
        power += _drag_segment(q, v, P, k, l, ld, joff, s0, a, b, P[P_RHOW], P[P_WCDN],
                               P[P_WCDT], FLUID_WATER, f, count)
    if P[P_AIR_RHO] > 0.0:
        if a > 0.0:
            power += _drag_segment(q, v, P, k, l, ld, joff, s0, 0.0, a, P[P_AIR_RHO],
                                   P[P_ACDN], P[P_ACDT], FLUID_AIR, f, count)
        if b < 1.0:
            power += _drag_segment(q, v, P, k, l, ld, joff, s0, max(a, b), 1.0, P[P_AIR_RHO],
                                   P[P_ACDN], P[P_ACDT], FLUID_AIR, f, count)
    return power


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _medium_by_position(q, v, P, I, lens, f, count):
    """VB-VFE with body B in water (WATER_BODY_B): the bodies are a mesh device, the media
    follow the water line.  Where the junction is not on it (a crossing faster than the
    tracker, waves), an element of body B above the water, or of body A below it, gets the
    loads of the conventional split at the crossing (_split_element_loads) in place of its
    body's (taken off again by the same quadrature, so the two agree to round-off).  Walks
    from the junction outwards and stops at the first element wholly in its body's own
    medium, so on the line it looks at one element a body.  The added mass stays with body
    B (its mass matrix is constant: that is the method).  Returns the change it makes to the
    drag's power as counted (_drag_segment_d)."""
    na = I[I_NA]
    ne = na + I[I_NB]
    h = P[P_HW]
    rair = P[P_AIR_RHO]
    power = 0.0
    for k in range(na, ne):                     # body B, down from the junction
        l = lens[W_LB]
        a, b = _crossing_xi(q, k, l, h)
        if a == 0.0 and b == 1.0:
            break
        # off: the buoyancy folded into its weight and the water drag of _drag
        _buoyancy_segment(q, k, l, 0.0, 1.0, -P[P_RHOW] * np.pi * P[P_DIAM] ** 2 / 4.0
                          * P[P_G] * l, f)
        power += _drag_segment(q, v, P, k, l, lens[W_LDB], -ne, 0.0, 0.0, 1.0, -P[P_RHOW],
                               P[P_WCDN], P[P_WCDT], FLUID_WATER, f, count)
        power += _split_element_loads(q, v, P, k, l, lens[W_LDB], -ne, 0.0, a, b, f, count)
    for kk in range(na):                        # body A, up from the junction
        k = na - 1 - kk
        l = lens[W_LA]
        a, b = _crossing_xi(q, k, l, h)
        if b <= a:
            break
        if rair > 0.0:                          # off: the air drag of _drag
            power += _drag_segment(q, v, P, k, l, lens[W_LDA], 0, -lens[W_PAY], 0.0, 1.0,
                                   -rair, P[P_ACDN], P[P_ACDT], FLUID_AIR, f, count)
        power += _split_element_loads(q, v, P, k, l, lens[W_LDA], 0, -lens[W_PAY], a, b, f,
                                      count)
    return power


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _split_loads(q, v, P, I, lens, f, w, count):
    """Conventional reference (one body, fixed mesh; DESIGN §2.5): buoyancy and water drag on
    the part of each element below the water line, air drag on the rest, by quadrature split
    at the crossing.  The parts go to w[ROW_WET_FROM, k], w[ROW_WET_TO, k] for the added mass of
    _split_mass.  Returns the drag's power as counted (_drag_segment_d)."""
    ne = I[I_NA]
    l = lens[W_LA]
    h = P[P_HW]
    rw = row_wet(q.shape[1])
    power = 0.0
    for k in range(ne):
        a, b = _submerged_interval(q, k, l, h)
        w[rw, k] = a
        w[rw + 1, k] = b
        power += _split_element_loads(q, v, P, k, l, lens[W_LDA], 0, -lens[W_PAY], a, b, f,
                                      count)
    return power


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _split_mass(P, I, W, w, mass, nd):
    """Conventional reference: M(t) = Σ m Tᵀ (M̄ + C_a (ρ_w/ρ) ∫_a^b SᵀS dξ) T + payload, with
    the wet part [a, b] of each element from _split_loads; refactorised at every evaluation
    (the cost the VB-VFE split avoids).  Keeps the original top row in
    W[W_TOP_ROW:W_TOP_ROW + 4].  nd: the dimension (the layout of w)."""
    ne = I[I_NA]
    n = 2 * (ne + 1)
    l = W[W_LA]
    m = P[P_RHOA] * l
    ratio = (P[P_RHOA_B] - P[P_RHOA]) / P[P_RHOA]       # C_a ρ_w A / (ρ A)
    mb = mass[:, M_BAND:M_BAND + 4]
    for i in range(n):
        for j in range(4):
            mb[i, j] = 0.0
    rw = row_wet(nd)
    for k in range(ne):
        a = w[rw, k]
        b = w[rw + 1, k]
        i0 = 2 * k
        for r in range(4):
            tr = l if (r & 1) else 1.0
            for c in range(r + 1):
                tc = l if (c & 1) else 1.0
                mb[i0 + r, r - c] += m * tr * _M[r, c] * tc
        if b > a and ratio != 0.0:
            span = b - a
            for gp in range(4):
                s = _shape4(a + span * _G4X[gp])
                c0 = m * ratio * span * _G4W[gp]
                for r in range(4):
                    tr = l if (r & 1) else 1.0
                    for c in range(r + 1):
                        tc = l if (c & 1) else 1.0
                        mb[i0 + r, r - c] += c0 * tr * s[r] * s[c] * tc
    ib = 2 * ne
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        mb[ib, 0] += P[P_MP]
    for j in range(4):
        W[W_TOP_ROW + j] = mb[j, j]              # M[0, j] = M[j, 0]
    mb[0, 0] = 1.0
    for j in range(1, 4):
        mb[j, j] = 0.0
    if I[I_BOTTOM] == BOTTOM_PINNED:
        mb[ib, 0] = 1.0
        for j in range(1, 4):
            mb[ib, j] = 0.0
        mb[ib + 1, 1] = 0.0
    _factor(mb, mass, 0, n)


@njit(cache=True, **_FAST, error_model="numpy")
def submerged_fraction(depth, size):
    """Share of a payload of the given size under water when its centre is `depth` below
    the surface: a C¹ smooth step over one size (0 above, 1 below)."""
    if size <= 0.0:
        return 1.0 if depth > 0.0 else (0.5 if depth == 0.0 else 0.0)
    x = depth / size + 0.5
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * (3.0 - 2.0 * x)


@njit(cache=True, **_FAST, error_model="numpy")
def _payload_forces(q, v, P, I, f, count):
    """Buoyancy ρ_w V g φ and drag −½ ρ C_d A |v| v on the payload at the bottom node, with
    φ the submerged fraction (smooth over the payload's size, a sphere of volume V) and
    ρ = φ ρ_w + (1 − φ) ρ_air.  Returns the drag's power for the energy guard, F · u and
    the loss F · (v − u) ≤ 0 (not counted if it is a gain: _drag_segment_d)."""
    ib = 2 * (I[I_NA] + I[I_NB])
    nd = q.shape[1]
    z = nd - 1
    phi = 0.0
    if I[I_WATER] != WATER_NONE:
        vol = P[P_PVOL]
        size = (6.0 * vol / np.pi) ** (1.0 / 3.0)
        phi = submerged_fraction(P[P_HW] - q[ib, z], size)
        f[ib, z] += P[P_RHOW] * vol * P[P_G] * phi
    rho = phi * P[P_RHOW] + (1.0 - phi) * P[P_AIR_RHO]
    c = 0.5 * rho * P[P_PCD] * P[P_PAREA]
    if c != 0.0:
        # the velocity relative to the fluid around it: the current's and the wind's,
        # weighted by their densities' shares of ρ (what the two parts of the drag add to)
        wr = phi * P[P_RHOW] / rho if rho > 0.0 else 0.0
        zp = q[ib, z]
        w0 = wr * _fluid_at(P, FLUID_WATER, zp, 0, nd) + (1.0 - wr) * _fluid_at(
            P, FLUID_AIR, zp, 0, nd)
        w1 = wr * _fluid_at(P, FLUID_WATER, zp, 1, nd) + (1.0 - wr) * _fluid_at(
            P, FLUID_AIR, zp, 1, nd)
        w2 = 0.0
        if nd == 3:
            w2 = wr * _fluid_at(P, FLUID_WATER, zp, 2, nd) + (1.0 - wr) * _fluid_at(
                P, FLUID_AIR, zp, 2, nd)
        u0 = v[ib, 0] - w0
        u1 = v[ib, 1] - w1
        u2 = v[ib, 2] - w2 if nd == 3 else 0.0
        cs = c * np.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
        f[ib, 0] -= cs * u0
        f[ib, 1] -= cs * u1
        if nd == 3:
            f[ib, 2] -= cs * u2
        if count:
            return -cs * (u0 * w0 + u1 * w1 + u2 * w2) + min(0.0, -cs * (u0 * u0 + u1 * u1
                                                                          + u2 * u2))
    return 0.0
