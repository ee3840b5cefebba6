"""The mass solve: each body's banded LDLᵀ at unit length, the junction's Schur coupling, the
payload's Sherman–Morrison term, the VFE terms ȳ taken off in the sweeps."""
from numba import literally, njit

from ._layout import (BOTTOM_PAYLOAD, I_BOTTOM, I_JA, I_NA, I_NB, M_DINV, M_W, M_Z, P_GAMMA,
    P_MP, P_RHOA, P_RHOA_B, P_SA, P_SB, P_ZETA, W_JA, W_JB, W_LA, W_LB, W_XJ, _FAST, _M)

__all__ = ['_factor', '_solve', '_ybar', '_forward', '_backward', '_mass_solve_twisted',
           '_mass_solve']


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _factor(mband, band, r0, r1):
    """LDLᵀ of the banded SPD block rows [r0, r1) of a matrix given by its lower band
    (mband[i, j] = M[i, i-j], entries reaching before r0 ignored), into band:
    band[i, 0:3] = L[i+1, i], L[i+2, i], L[i+3, i] (read by the backward sweep),
    band[i, 3:6] = L[i, i-1], L[i, i-2], L[i, i-3] (forward sweep), band[i, 6] = 1 / D[i].
    Written out for the half-bandwidth 3 with one division a row."""
    e1 = e2 = e3 = 1.0       # 1/D[i-1], 1/D[i-2], 1/D[i-3]
    d1 = d2 = d3 = 1.0       # D[i-1], D[i-2], D[i-3]
    p11 = p12 = 0.0          # L[i-1, i-2], L[i-1, i-3]
    p21 = 0.0                # L[i-2, i-3]
    for i in range(r0, r1):
        m3 = mband[i, 3] if i >= r0 + 3 else 0.0
        m2 = mband[i, 2] if i >= r0 + 2 else 0.0
        m1 = mband[i, 1] if i >= r0 + 1 else 0.0
        l3 = m3 * e3
        l2 = (m2 - l3 * p21 * d3) * e2
        l1 = (m1 - l3 * p12 * d3 - l2 * p11 * d2) * e1
        d = mband[i, 0] - l3 * l3 * d3 - l2 * l2 * d2 - l1 * l1 * d1
        e = 1.0 / d
        band[i, 3] = l1
        band[i, 4] = l2
        band[i, 5] = l3
        band[i, 6] = e
        band[i, 0] = band[i, 1] = band[i, 2] = 0.0
        if i >= r0 + 1:
            band[i - 1, 0] = l1
        if i >= r0 + 2:
            band[i - 2, 1] = l2
        if i >= r0 + 3:
            band[i - 3, 2] = l3
        d3, d2, d1 = d2, d1, d
        e3, e2, e1 = e2, e1, e
        p21 = p11
        p11, p12 = l1, l2


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _solve(band, x, r0, r1, s_in, s_even, s_odd):
    """In place on the rows [r0, r1) (r0 even): x <- S_out M⁻¹ S_in x for every column of x
    (the directions), from the factors of that block in band (see _factor); S_in scales the
    odd (slope) rows by s_in, S_out the even rows by s_even and the odd by s_odd (1.0: no
    scaling, exactly), so the scaling passes of the mass solve ride in the sweeps.  The last
    three values ride in registers (unscaled) and the columns are interleaved (the third,
    y, under a test on the array's shape that the compiler takes out of the loop);
    contraction to FMA without reassociation keeps the recurrence at one FMA a term
    (generic loops 1.7 µs, with reassociating fastmath 0.9 µs, this 0.25 µs at N = 40)."""
    three = x.shape[1] == 3
    a1 = x[r0, 0]
    b1 = x[r0, 1]
    c1 = x[r0, 2] if three else 0.0
    a2 = b2 = a3 = b3 = c2 = c3 = 0.0
    x[r0, 0] = a1 * band[r0, 6]
    x[r0, 1] = b1 * band[r0, 6]
    if three:
        x[r0, 2] = c1 * band[r0, 6]
    for i in range(r0 + 1, r1):
        l1 = band[i, 3]
        l2 = band[i, 4]
        l3 = band[i, 5]
        sc = s_in if (i & 1) else 1.0
        dinv = band[i, 6]
        ya = x[i, 0] * sc - l3 * a3 - l2 * a2 - l1 * a1
        yb = x[i, 1] * sc - l3 * b3 - l2 * b2 - l1 * b1
        a3, a2, a1 = a2, a1, ya
        b3, b2, b1 = b2, b1, yb
        x[i, 0] = ya * dinv
        x[i, 1] = yb * dinv
        if three:
            yc = x[i, 2] * sc - l3 * c3 - l2 * c2 - l1 * c1
            c3, c2, c1 = c2, c1, yc
            x[i, 2] = yc * dinv
    a1 = x[r1 - 1, 0]
    b1 = x[r1 - 1, 1]
    c1 = x[r1 - 1, 2] if three else 0.0
    a2 = b2 = a3 = b3 = c2 = c3 = 0.0
    x[r1 - 1, 0] = a1 * s_odd
    x[r1 - 1, 1] = b1 * s_odd
    if three:
        x[r1 - 1, 2] = c1 * s_odd
    for i in range(r1 - 2, r0 - 1, -1):
        u1 = band[i, 0]
        u2 = band[i, 1]
        u3 = band[i, 2]
        so = s_odd if (i & 1) else s_even
        ya = x[i, 0] - u3 * a3 - u2 * a2 - u1 * a1
        yb = x[i, 1] - u3 * b3 - u2 * b2 - u1 * b1
        a3, a2, a1 = a2, a1, ya
        b3, b2, b1 = b2, b1, yb
        x[i, 0] = ya * so
        x[i, 1] = yb * so
        if three:
            yc = x[i, 2] - u3 * c3 - u2 * c2 - u1 * c1
            c3, c2, c1 = c2, c1, yc
            x[i, 2] = yc * so


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _ybar(q, v, i, c, r):
    """ȳ of row i, direction c, for a body of rate r = l̇/l (the VFE term of
    _vfe_velocity_terms): r v on a position row, 3 r v + r² q on a gradient row."""
    return 3.0 * r * v[i, c] + r * r * q[i, c] if (i & 1) else r * v[i, c]


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _forward(band, x, node0, count, step, s_in, d):
    """x <- D⁻¹ L⁻¹ S_in x on the rows of the nodes node0, node0 + step, … (count of them)
    of a block factored in that order (band as in _factor): a node's position row first
    going down the line (step 1), its gradient row first going up (step −1); S_in scales
    the gradient rows by s_in.  Every column (the third under a shape test, see _solve),
    the last three values of the chain in registers (see _solve), a node an iteration; step
    and the dimension d are compiled in (literals), so the row parities, the unscaled rows'
    factor 1 and the columns are fixed in the code."""
    step = literally(step)
    d = literally(d)
    three = d == 3
    o = 0 if step > 0 else 1                     # the first row's offset in its node
    s1 = 1.0 if step > 0 else s_in
    s2 = s_in if step > 0 else 1.0
    a1 = a2 = a3 = b1 = b2 = b3 = c1 = c2 = c3 = 0.0
    for k in range(count):
        i = 2 * (node0 + step * k) + o
        for i, sc in ((i, s1), (i + 1 - 2 * o, s2)):          # the node's two rows
            l1 = band[i, 3]
            l2 = band[i, 4]
            l3 = band[i, 5]
            d = band[i, 6]
            ya = x[i, 0] * sc - l3 * a3 - l2 * a2 - l1 * a1
            yb = x[i, 1] * sc - l3 * b3 - l2 * b2 - l1 * b1
            a3, a2, a1 = a2, a1, ya
            b3, b2, b1 = b2, b1, yb
            x[i, 0] = ya * d
            x[i, 1] = yb * d
            if three:
                yc = x[i, 2] * sc - l3 * c3 - l2 * c2 - l1 * c1
                c3, c2, c1 = c2, c1, yc
                x[i, 2] = yc * d


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _backward(band, x, node0, count, step, s_even, s_odd, r, q, v, d):
    """x <- S_out L⁻ᵀ x − ȳ on the same rows as _forward, run from its last node back
    (node0 here is _forward's last node, step the opposite); S_out scales the position
    rows by s_even, the gradient rows by s_odd, and ȳ = r v (position rows), 3 r v + r² q
    (gradient rows) is the VFE term of _vfe_velocity_terms (r = 0: none); step and d are
    compiled in (see _forward)."""
    step = literally(step)
    d = literally(d)
    three = d == 3
    up = step > 0                                # the first row of a node: its position row
    o = 0 if up else 1
    s1 = s_even if up else s_odd
    s2 = s_odd if up else s_even
    kv1 = r if up else 3.0 * r
    kv2 = 3.0 * r if up else r
    rr = r * r
    a1 = a2 = a3 = b1 = b2 = b3 = c1 = c2 = c3 = 0.0
    for k in range(count):
        i = 2 * (node0 + step * k) + o
        # the node's two rows: (row, S_out, ȳ's factor of v, whether ȳ has r² q)
        for i, so, kv, grad in ((i, s1, kv1, not up), (i + 1 - 2 * o, s2, kv2, up)):
            u1 = band[i, 0]
            u2 = band[i, 1]
            u3 = band[i, 2]
            ya = x[i, 0] - u3 * a3 - u2 * a2 - u1 * a1
            yb = x[i, 1] - u3 * b3 - u2 * b2 - u1 * b1
            a3, a2, a1 = a2, a1, ya
            b3, b2, b1 = b2, b1, yb
            x[i, 0] = ya * so - (kv * v[i, 0] + rr * q[i, 0] if grad else kv * v[i, 0])
            x[i, 1] = yb * so - (kv * v[i, 1] + rr * q[i, 1] if grad else kv * v[i, 1])
            if three:
                yc = x[i, 2] - u3 * c3 - u2 * c2 - u1 * c1
                c3, c2, c1 = c2, c1, yc
                x[i, 2] = yc * so - (kv * v[i, 2] + rr * q[i, 2] if grad else kv * v[i, 2])


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _mass_solve_twisted(a, P, I, W, mass, q, v, ra, rb):
    """_mass_solve of two bodies without a payload (row 0 already scaled), with one forward
    and one backward sweep a body and no pass over Z: body A's interior is factored
    top-down and body B's bottom-up, so both eliminations end next to the junction.
    With L D Lᵀ the unit-length interior block of a body in its order and X = L⁻¹ M̄_ij
    (nonzero on its last two rows, mass[:, M_Z:M_Z + 2]): u = D⁻¹ L⁻¹ D⁻¹ a_i (forward), the
    junction's right-hand side takes D_j Xᵀ u of each body, and the interior is
    x_i = (1/l_i) D⁻¹ L⁻ᵀ (u − l_i D⁻¹ X D_j x_J) (backward, ȳ taken off in it); the Schur
    complement of the junction is that of _mass_solve."""
    n = a.shape[0]
    nd = a.shape[1]
    ja = I[I_JA]
    la = W[W_LA]
    lb = W[W_LB]
    ila = 1.0 / la
    ilb = 1.0 / lb
    na = ja // 2
    nn = n // 2
    if nd == 2:
        _forward(mass, a, 0, na, 1, ila, 2)
        _forward(mass, a, nn - 1, nn - na - 1, -1, ilb, 2)
    else:
        _forward(mass, a, 0, na, 1, ila, 3)
        _forward(mass, a, nn - 1, nn - na - 1, -1, ilb, 3)
    s00 = la * P[P_SA] + lb * P[P_SB]                   # the Schur complement of _mass_solve
    s01 = la * la * P[P_SA + 1] + lb * lb * P[P_SB + 1]
    s11 = la * la * la * P[P_SA + 2] + lb * lb * lb * P[P_SB + 2]
    det = s00 * s11 - s01 * s01
    i0, i1, k0, k1 = ja - 2, ja - 1, ja + 2, ja + 3      # the rows next to the junction
    for c in range(nd):
        ta0 = mass[i0, M_Z] * a[i0, c] + mass[i1, M_Z] * a[i1, c]
        ta1 = mass[i0, M_Z + 1] * a[i0, c] + mass[i1, M_Z + 1] * a[i1, c]
        tb0 = mass[k0, M_Z] * a[k0, c] + mass[k1, M_Z] * a[k1, c]
        tb1 = mass[k0, M_Z + 1] * a[k0, c] + mass[k1, M_Z + 1] * a[k1, c]
        r0 = a[ja, c] - ta0 - tb0
        r1 = a[ja + 1, c] - la * ta1 - lb * tb1
        x0 = (s11 * r0 - s01 * r1) / det
        x1 = (s00 * r1 - s01 * r0) / det
        xa1 = la * x1
        xb1 = lb * x1
        a[i0, c] -= la * mass[i0, M_DINV] * (mass[i0, M_Z] * x0 + mass[i0, M_Z + 1] * xa1)
        a[i1, c] -= la * mass[i1, M_DINV] * (mass[i1, M_Z] * x0 + mass[i1, M_Z + 1] * xa1)
        a[k0, c] -= lb * mass[k0, M_DINV] * (mass[k0, M_Z] * x0 + mass[k0, M_Z + 1] * xb1)
        a[k1, c] -= lb * mass[k1, M_DINV] * (mass[k1, M_Z] * x0 + mass[k1, M_Z + 1] * xb1)
        a[ja, c] = x0 - _ybar(q, v, ja, c, ra)          # body A owns the junction
        a[ja + 1, c] = x1 - _ybar(q, v, ja + 1, c, ra)
    if nd == 2:
        _backward(mass, a, na - 1, na, -1, ila, ila * ila, ra, q, v, 2)
        _backward(mass, a, na + 1, nn - na - 1, 1, ilb, ilb * ilb, rb, q, v, 2)
    else:
        _backward(mass, a, na - 1, na, -1, ila, ila * ila, ra, q, v, 3)
        _backward(mass, a, na + 1, nn - na - 1, 1, ilb, ilb * ilb, rb, q, v, 3)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _mass_solve(a, P, I, W, mass, q, v, ra, rb):
    """a <- M(t)⁻¹ a − ȳ without refactorising (DESIGN §4: per body, the mass matrix is constant).
    Body i's block is l_i D M̄_i D with M̄_i the assembly of ρA M̄ at unit length and
    D = diag(1, l_i, …) on (position, gradient) rows; the payload adds m_p e eᵀ to the body
    that holds the bottom node (Sherman–Morrison: w = M̄⁻¹ e, e at the bottom position row).
    The two bodies meet at the junction rows [ja, ja+2) and are coupled through a 2x2 Schur
    complement: with Z = M̄_ii⁻¹ M̄_ij, S̄ = M̄_jj − M̄_ji Z (unit length, precomputed),
    S_i = l_i D_j S̄_i D_j, D_j = diag(1, l_i).  Prescribed rows carry identity rows in M̄
    and hold the prescribed acceleration on entry.  The D⁻¹ scalings ride in the sweeps of
    _solve and in the final per-body loops (one pass a body for both columns), and so does
    ȳ, the VFE terms of _vfe_velocity_terms (body i: r_i v on position rows, 3 r_i v' +
    r_i² q' on gradient rows, r_i = l̇_i / l_i; ra = rb = 0: none).  One body: ȳ of ra (its
    elements grow only with the winch).
    Two bodies without a payload: _mass_solve_twisted (no Z, no final per-body loops)."""
    n = a.shape[0]
    nd = a.shape[1]
    ja = I[I_JA]
    la = W[W_LA]
    lb = W[W_LB]
    pay = I[I_BOTTOM] == BOTTOM_PAYLOAD
    ib = 2 * (I[I_NA] + I[I_NB]) if pay else -1
    for c in range(nd):
        a[0, c] *= la                              # prescribed: u_p = l a_p (see docstring)
    if ja < 0:                                     # one body: x = D⁻¹ (M̄ + μ e eᵀ)⁻¹ D⁻¹ a / l
        mu = P[P_MP] / la if pay else 0.0
        mu = mu / (1.0 + mu * P[P_GAMMA])
        il = 1.0 / la
        if ib >= 0 and mu != 0.0:
            _solve(mass, a, 0, n, il, 1.0, 1.0)
            for c in range(nd):
                y = mu * a[ib, c]
                for i in range(n):
                    f = il * il if (i & 1) else il
                    a[i, c] = (a[i, c] - y * mass[i, M_W]) * f
        else:
            _solve(mass, a, 0, n, il, il, il * il)
        if ra != 0.0:
            for c in range(nd):
                for i in range(n):
                    a[i, c] -= _ybar(q, v, i, c, ra)
        return
    if not pay:
        _mass_solve_twisted(a, P, I, W, mass, q, v, ra, rb)
        return
    # two bodies and the payload at the bottom of B
    mu = P[P_MP] / lb
    mu = mu / (1.0 + mu * P[P_GAMMA])                    # μ / (1 + μ γ)
    ila = 1.0 / la
    ilb = 1.0 / lb
    # y_i = M̄_ii⁻¹ D⁻¹ a_i (body B without the payload term: applied below)
    _solve(mass, a, 0, ja, ila, 1.0, 1.0)
    _solve(mass, a, ja + 2, n, ilb, 1.0, 1.0)
    # the coupling of each interior right-hand side into the junction, from the solutions:
    # Zᵀ D⁻¹ a_i = M̄_ji y_i (M̄ symmetric), nonzero on the node next to the junction only
    # (element N_A − 1 of A, element N_A of B; none from a prescribed row), and
    # wᵀ D⁻¹ a_B = eᵀ y_B = y_B at the payload row
    ca = P[P_RHOA]
    cb = P[P_RHOA_B]
    fa = 1.0 if I[I_NA] > 1 else 0.0              # row ja − 2 is the prescribed top
    for c in range(nd):
        ya0 = fa * a[ja - 2, c]
        ya1 = a[ja - 1, c]
        yb0 = a[ja + 2, c]
        yb1 = a[ja + 3, c]
        W[W_JA + 3 * c] = ca * (_M[0, 2] * ya0 + _M[1, 2] * ya1)
        W[W_JA + 1 + 3 * c] = ca * (_M[0, 3] * ya0 + _M[1, 3] * ya1)
        W[W_JB + 3 * c] = cb * (_M[2, 0] * yb0 + _M[3, 0] * yb1)
        W[W_JB + 1 + 3 * c] = cb * (_M[2, 1] * yb0 + _M[3, 1] * yb1)
        W[W_JB + 2 + 3 * c] = a[ib, c]
    # Schur complement of the junction, S = S_A + S_B(t), S̄_B(t) = S̄_B + μ' ζᵀζ
    z0 = P[P_ZETA]
    z1 = P[P_ZETA + 1]
    sb00 = P[P_SB] + mu * z0 * z0
    sb01 = P[P_SB + 1] + mu * z0 * z1
    sb11 = P[P_SB + 2] + mu * z1 * z1
    s00 = la * P[P_SA] + lb * sb00
    s01 = la * la * P[P_SA + 1] + lb * lb * sb01
    s11 = la * la * la * P[P_SA + 2] + lb * lb * lb * sb11
    det = s00 * s11 - s01 * s01
    for c in range(nd):
        # r_J = b_J − D_jA Z_Aᵀ u_A − D_jB Z_B(t)ᵀ u_B,  Z_B(t)ᵀ u = Z_Bᵀ u − μ' ζᵀ (wᵀ u)
        oa = W_JA + 3 * c
        ob = W_JB + 3 * c
        r0 = a[ja, c] - W[oa] - (W[ob] - mu * z0 * W[ob + 2])
        r1 = a[ja + 1, c] - la * W[oa + 1] - lb * (W[ob + 1] - mu * z1 * W[ob + 2])
        x0 = (s11 * r0 - s01 * r1) / det
        x1 = (s00 * r1 - s01 * r0) / det
        W[W_XJ + 2 * c] = x0
        W[W_XJ + 1 + 2 * c] = x1
        a[ja, c] = x0 - _ybar(q, v, ja, c, ra)          # body A owns the junction
        a[ja + 1, c] = x1 - _ybar(q, v, ja + 1, c, ra)
    # interiors: x_i = D⁻¹ [ y'_i / l_i − Z_i(t) D_j x_J ] with y'_i = y_i − μ' w (wᵀ-row of
    # y at ib) the payload's Sherman–Morrison term and Z_B(t) v = Z_B v − μ' w (ζ·v); one
    # pass a body for both columns, the slope rows scaled by 1/l_i and ȳ taken off in it
    for c in range(nd):
        v0 = W[W_XJ + 2 * c]
        v1 = la * W[W_XJ + 1 + 2 * c]
        for i in range(0, ja):
            so = ila if (i & 1) else 1.0
            a[i, c] = ((a[i, c] * ila - mass[i, M_Z] * v0 - mass[i, M_Z + 1] * v1) * so
                       - _ybar(q, v, i, c, ra))
    # (μ' = 0, a payload of no mass: the same numbers as without the terms)
    for c in range(nd):
        v0 = W[W_XJ + 2 * c]
        v1 = lb * W[W_XJ + 1 + 2 * c]
        y = mu * a[ib, c]
        zv = mu * (z0 * v0 + z1 * v1)
        for i in range(ja + 2, n):
            so = ilb if (i & 1) else 1.0
            wi = mass[i, M_W]
            a[i, c] = (((a[i, c] - y * wi) * ilb - mass[i, M_Z] * v0 - mass[i, M_Z + 1] * v1
                        + zv * wi) * so - _ybar(q, v, i, c, rb))
