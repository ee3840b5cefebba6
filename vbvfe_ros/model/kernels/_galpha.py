"""Generalized-α: Newton's band matrix, its LDLᵀ, the step with its error control."""
import numpy as np
from numba import njit

from ._layout import (BENDING_CURVATURE, BOTTOM_PAYLOAD, BOTTOM_PINNED, I_BENDING, I_BOTTOM,
    I_NA, I_NB, I_SLACK, I_WATER, M_BAND, P_ACDN, P_AIR_RHO, P_DIAM, P_EA, P_EI, P_GA_ERR,
    P_GA_TOL, P_HW, P_L, P_MP, P_PAREA, P_PCD, P_PVOL, P_RHOA, P_RHOA_B, P_RHOINF, P_RHOW,
    P_WCDN, WATER_BODY_B, WATER_NONE, WATER_SPLIT, W_JA, W_LA, W_LB, W_TOP_R, W_TOP_V, _FAST,
    _M, row_wet)
from ._internal import _curvature_tangent
from ._media import submerged_fraction
from ._rhs import (_accel, _pin_bottom)

__all__ = ['GA_BW', 'W_GA_ITERS', 'W_GA_STEPS', 'W_GA_BP', 'W_GA_FACTORED', 'GA_REUSE',
           'GA_MAX_ITER', 'GA_MAX_HALVINGS', 'GA_CONTRACTION', 'GA_QDD', 'GA_A', 'GA_Q',
           'GA_V', 'GA_X', 'GA_G', 'GA_R', 'GA_BQ', 'GA_BV', '_KL', '_KT', 'ga_coefficients',
           '_split_mass_band', '_kl_row', '_ga_matrix', '_ga_prescribe', '_band_ldl',
           '_band_ldl_loops', '_band_solve', '_mass_product', '_ga_start', '_ga_step',
           '_ga_interval']


# --- generalized-α (implicit) ---------------------------------------------------------------
# Chung & Hulbert's generalized-α in the form of Arnold & Brüls (2007): with an algorithmic
# acceleration a,
#     q_n+1 = q_n + h v_n + h² (½ − β) a_n + h² β a_n+1,   v_n+1 = v_n + h (1 − γ) a_n + h γ a_n+1,
#     (1 − α_m) a_n+1 + α_m a_n = (1 − α_f) q̈_n+1 + α_f q̈_n,   q̈_n+1 = M⁻¹ f(t_n+1, q_n+1, v_n+1),
# second order, unconditionally stable, the highest frequencies damped to the spectral radius
# ρ∞.  The unknown is x = q̈_n+1: ∂q/∂x = β' = h² β (1 − α_f)/(1 − α_m), ∂v/∂x = γ' = h γ (1 − α_f)/(1 − α_m).
# The residual is g(x) = x − _accel(t_n+1, q(x), v(x)): the same right-hand side as the explicit
# steppers (every medium, the VFE and ALE terms, the junction, the prescribed rows).  Newton's
# matrix is J̃ = M̃⁻¹ (M̃ + β' K + γ' C), so a correction solves (M̃ + β' K + γ' C) Δ = M̃ g:
# M̃ the consistent mass (across the water line the split mass of the last right-hand side),
# K the analytic tangent of the axial (mean length) and bending forces (linear, or the exact
# Hessian of the curvature's energy, _curvature_tangent; without the negative geometric stiffness of a compressed element), C a lumped drag damping; the VFE/ALE terms (of
# order l̇/l) and the buoyancy that moves with the crossing are left out of J̃, which changes
# how fast Newton converges, not what it converges to.
# In interleaved unknowns d = 2 × row + direction the matrix is banded, half-bandwidth 7
# (an element couples the 8 unknowns of its two nodes), and factored as LDLᵀ in the band.
GA_BW = 7
# W slots: Newton iterations and generalized-α steps taken, in all (statistics)
W_GA_ITERS, W_GA_STEPS = 60, 61
# W slots: β' of Newton's matrix now factored (0: none; the next step reuses it when its own
# β' is within GA_REUSE of it and the state was not changed from outside), and the matrices
# factored, in all
W_GA_BP, W_GA_FACTORED = 62, 63
GA_REUSE = 0.2
GA_MAX_ITER = 15
GA_MAX_HALVINGS = 16
# a correction that is not this much smaller than the one before refreshes Newton's matrix
GA_CONTRACTION = 0.3
# ga (9, n, 2) rows: q̈_n, a_n, q_n, v_n, x, the residual, M̃ g / Δ, q and v at x = 0
GA_QDD, GA_A, GA_Q, GA_V, GA_X, GA_G, GA_R, GA_BQ, GA_BV = range(9)
_KL = np.array([[36.0, 3.0, -36.0, 3.0], [3.0, 4.0, -3.0, -1.0],
                [-36.0, -3.0, 36.0, -3.0], [3.0, -1.0, -3.0, 4.0]]) / 30.0
_KT = np.array([[12.0, 6.0, -12.0, 6.0], [6.0, 4.0, -6.0, 2.0],
                [-12.0, -6.0, 12.0, -6.0], [6.0, 2.0, -6.0, 4.0]])


@njit(cache=True, **_FAST, error_model="numpy")
def ga_coefficients(rho_inf):
    """(α_m, α_f, γ, β) of generalized-α for the spectral radius ρ∞ at infinite frequency."""
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gam = 0.5 - am + af
    bet = 0.25 * (1.0 - am + af) ** 2
    return am, af, gam, bet


@njit(cache=True, **_FAST, error_model="numpy")
def _split_mass_band(band, mass):
    """band += the mass matrix of the conventional reference across the water line, as the
    last right-hand side assembled it (_split_mass: mass[:, M_BAND:M_BAND + 4], the scalar
    lower band with the prescribed rows' couplings removed, payload included), per direction."""
    n = mass.shape[0]
    nd = band.shape[0] // n
    for i in range(n):
        for j in range(min(i, 3) + 1):
            for c in range(nd):
                band[nd * i + c, nd * j] += mass[i, M_BAND + j]


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy", inline="always")
def _kl_row(q, i0, l, a, c):
    """(K̄_l e)[a] of direction c of the element whose first row is i0 (e = D q)."""
    return (_KL[a, 0] * q[i0, c] + _KL[a, 1] * l * q[i0 + 1, c] + _KL[a, 2] * q[i0 + 2, c]
            + _KL[a, 3] * l * q[i0 + 3, c])


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _ga_matrix(q, v, P, I, W, work, mass, bp, gp, band):
    """band (d n, 4d) <- the lower band of M̃ + β' K + γ' C (see above) at (q, v), with
    identity rows and columns for the prescribed unknowns; unknown d × row + direction.
    W[W_LA:W_LDB + 1] the body lengths and rates; work and mass as the last right-hand side
    left them (the wet intervals, the split mass)."""
    nu = band.shape[0]
    nd = q.shape[1]
    bw = band.shape[1] - 1
    na = I[I_NA]
    ne = na + I[I_NB]
    for i in range(nu):
        for j in range(bw + 1):
            band[i, j] = 0.0
    ea = P[P_EA]
    ei = P[P_EI]
    curv = I[I_BENDING] == BENDING_CURVATURE and nd == 2
    water = I[I_WATER] == WATER_BODY_B
    split = I[I_WATER] == WATER_SPLIT
    rw = row_wet(nd)
    for k in range(ne):
        l = W[W_LA] if k < na else W[W_LB]
        m = 0.0 if split else (P[P_RHOA] if k < na else P[P_RHOA_B]) * l
        i0 = 2 * k
        # e = D q per direction, u = K̄_l e, s² = Σ eᵀ K̄_l e
        s2 = 0.0
        for c in range(nd):
            for a in range(4):
                da = l if (a & 1) else 1.0
                s2 += da * q[i0 + a, c] * _kl_row(q, i0, l, a, c)
        s = np.sqrt(s2)
        geo = max(ea / l - ea / s, 0.0)            # compressive geometric stiffness left out
        rank = ea / (s * s * s)                    # (EA/l)(l/s³)
        if I[I_SLACK] and s <= l:
            rank = 0.0                             # a slack element has no axial stiffness
        cb = 0.0 if curv else ei / (l * l * l)
        if curv:
            ex = (q[i0, 0], l * q[i0 + 1, 0], q[i0 + 2, 0], l * q[i0 + 3, 0])
            ez = (q[i0, 1], l * q[i0 + 1, 1], q[i0 + 2, 1], l * q[i0 + 3, 1])
            _curvature_tangent(band, k, l, ei, bp, ex, ez)
        # lumped drag damping: ρ C_dn D l |v| shared by the two nodes' positions
        wet = 1.0 if (water and k >= na) else 0.0
        if I[I_WATER] == WATER_SPLIT:
            wet = max(work[rw + 1, k] - work[rw, k], 0.0)
        cdn = wet * P[P_RHOW] * P[P_WCDN] + (1.0 - wet) * P[P_AIR_RHO] * P[P_ACDN]
        sp = 0.0
        for c in range(nd):
            sp += (0.5 * (v[2 * k, c] + v[2 * k + 2, c])) ** 2
        cdrag = 0.5 * cdn * P[P_DIAM] * l * np.sqrt(sp)
        # K = (EA/l)[(1 − l/s) K̄_l ⊗ I + (l/s³) (K̄_l e)(K̄_l e)ᵀ] + (EI/l³) K̄_t ⊗ I, and with
        # e = D q the blocks are D (·) D: per pair (a, b) of the element's rows a scalar part
        # S (mass, geometric, bending) on every direction and the rank-one part w wᵀ
        sr = np.sqrt(bp * rank)
        for a in range(4):
            da = l if (a & 1) else 1.0
            ix = nd * (i0 + a)
            for b in range(a + 1):
                db = l if (b & 1) else 1.0
                sab = da * db * (m * _M[a, b] + bp * (geo * _KL[a, b] + cb * _KT[a, b]))
                for c in range(nd):
                    wa = sr * da * _kl_row(q, i0, l, a, c)
                    for c2 in range(nd):
                        if a == b and c2 > c:
                            continue
                        wb = sr * db * _kl_row(q, i0, l, b, c2)
                        off = nd * (a - b) + c - c2
                        band[ix + c, off] += (sab if c == c2 else 0.0) + wa * wb
            if (a & 1) == 0:                                    # drag on the positions
                for c in range(nd):
                    band[ix + c, 0] += gp * cdrag
    if split:
        _split_mass_band(band, mass)
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        ib = nd * 2 * ne
        phi = 0.0
        if I[I_WATER] != WATER_NONE:
            vol = P[P_PVOL]
            size = (6.0 * vol / np.pi) ** (1.0 / 3.0)
            phi = submerged_fraction(P[P_HW] - q[2 * ne, nd - 1], size)
        rho = phi * P[P_RHOW] + (1.0 - phi) * P[P_AIR_RHO]
        sp = 0.0
        for c in range(nd):
            sp += v[2 * ne, c] ** 2
        cp = rho * P[P_PCD] * P[P_PAREA] * np.sqrt(sp)
        for c in range(nd):
            band[ib + c, 0] += (0.0 if split else P[P_MP]) + gp * cp
    for c in range(nd):
        _ga_prescribe(band, c, nu)
        if I[I_BOTTOM] == BOTTOM_PINNED:
            _ga_prescribe(band, nd * 2 * ne + c, nu)


@njit(cache=True, **_FAST, error_model="numpy")
def _ga_prescribe(band, p, nd):
    """Identity row and column p in the lower band."""
    for j in range(1, band.shape[1]):
        band[p, j] = 0.0
        if p + j < nd:
            band[p + j, j] = 0.0
    band[p, 0] = 1.0


@njit(cache=True, **_FAST, fastmath={"contract", "reassoc"}, error_model="numpy")
def _band_ldl(band, fac):
    """LDLᵀ of the symmetric matrix of lower band `band` (nd, GA_BW + 1), no pivoting (the
    matrix is M̃ + β' K + γ' C with K ≥ 0).  fac (nd + 2 GA_BW, GA_BW + 1) is padded by
    GA_BW rows before and after (1/D = 1, L = 0) so that every loop has the constant trip
    count of the band: row p + i holds 1/D_i in column 0 and L[i, i − j] in column j.
    Written out for the half-bandwidth 7 (t_j = L[i, i−j] D_i−j in registers, one division
    a row): 9 µs with loops over the band, 2.4 µs written out, at N = 40.
    Returns False if a pivot is not positive (or not finite).  Another half-bandwidth (the
    spatial model's 4d − 1 = 11): _band_ldl_loops."""
    if band.shape[1] != GA_BW + 1:
        return _band_ldl_loops(band, fac)
    nd = band.shape[0]
    p = GA_BW
    for i in range(p):
        for j in range(p + 1):
            fac[i, j] = 0.0
            fac[nd + p + i, j] = 0.0
        fac[i, 0] = 1.0
        fac[nd + p + i, 0] = 1.0
    for i in range(nd):
        r = i + p
        t7 = band[i, 7]
        t6 = band[i, 6] - t7 * fac[r - 6, 1]
        t5 = band[i, 5] - t6 * fac[r - 5, 1] - t7 * fac[r - 5, 2]
        t4 = band[i, 4] - t5 * fac[r - 4, 1] - t6 * fac[r - 4, 2] - t7 * fac[r - 4, 3]
        t3 = (band[i, 3] - t4 * fac[r - 3, 1] - t5 * fac[r - 3, 2] - t6 * fac[r - 3, 3]
              - t7 * fac[r - 3, 4])
        t2 = (band[i, 2] - t3 * fac[r - 2, 1] - t4 * fac[r - 2, 2] - t5 * fac[r - 2, 3]
              - t6 * fac[r - 2, 4] - t7 * fac[r - 2, 5])
        t1 = (band[i, 1] - t2 * fac[r - 1, 1] - t3 * fac[r - 1, 2] - t4 * fac[r - 1, 3]
              - t5 * fac[r - 1, 4] - t6 * fac[r - 1, 5] - t7 * fac[r - 1, 6])
        l1 = t1 * fac[r - 1, 0]
        l2 = t2 * fac[r - 2, 0]
        l3 = t3 * fac[r - 3, 0]
        l4 = t4 * fac[r - 4, 0]
        l5 = t5 * fac[r - 5, 0]
        l6 = t6 * fac[r - 6, 0]
        l7 = t7 * fac[r - 7, 0]
        dsum = band[i, 0] - (l1 * t1 + l2 * t2 + l3 * t3 + l4 * t4 + l5 * t5 + l6 * t6
                             + l7 * t7)
        if not (dsum > 0.0):
            return False
        fac[r, 0] = 1.0 / dsum
        fac[r, 1] = l1
        fac[r, 2] = l2
        fac[r, 3] = l3
        fac[r, 4] = l4
        fac[r, 5] = l5
        fac[r, 6] = l6
        fac[r, 7] = l7
    return True


@njit(cache=True, **_FAST, fastmath={"contract", "reassoc"}, error_model="numpy")
def _band_ldl_loops(band, fac):
    """_band_ldl for any half-bandwidth p = band.shape[1] − 1, in loops over the band (the
    t_j ride in row r of fac until the row's L is formed)."""
    nu = band.shape[0]
    p = band.shape[1] - 1
    for i in range(p):
        for j in range(p + 1):
            fac[i, j] = 0.0
            fac[nu + p + i, j] = 0.0
        fac[i, 0] = 1.0
        fac[nu + p + i, 0] = 1.0
    for i in range(nu):
        r = i + p
        for j in range(p, 0, -1):                 # t_j = L[i, i−j] D[i−j]
            t = band[i, j]
            for mm in range(j + 1, p + 1):
                t -= fac[r, mm] * fac[r - j, mm - j]
            fac[r, j] = t
        dsum = band[i, 0]
        for j in range(1, p + 1):
            lj = fac[r, j] * fac[r - j, 0]
            dsum -= lj * fac[r, j]
            fac[r, j] = lj
        if not (dsum > 0.0):
            return False
        fac[r, 0] = 1.0 / dsum
    return True


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _band_solve(fac, x):
    """x <- (L D Lᵀ)⁻¹ x in place (factors of _band_ldl), x the (n, 2) array read as the
    interleaved vector.  Written out for the half-bandwidth 7: the last seven values ride in
    registers and the newest enters last, so a row waits on one FMA, not on memory
    (3.4 µs -> 1 µs at N = 40).  Another half-bandwidth: in loops over the band."""
    p = fac.shape[1] - 1
    nd = fac.shape[0] - 2 * p
    xf = x.reshape(nd)
    if p != GA_BW:
        for i in range(nd):
            r = i + p
            s = xf[i]
            for j in range(1, min(i, p) + 1):
                s -= fac[r, j] * xf[i - j]
            xf[i] = s
        for i in range(nd):
            xf[i] *= fac[i + p, 0]
        for i in range(nd - 1, -1, -1):
            r = i + p
            s = xf[i]
            for j in range(1, min(nd - 1 - i, p) + 1):
                s -= fac[r + j, j] * xf[i + j]
            xf[i] = s
        return
    y1 = y2 = y3 = y4 = y5 = y6 = y7 = 0.0
    for i in range(nd):
        r = i + p
        s = (xf[i] - fac[r, 7] * y7 - fac[r, 6] * y6 - fac[r, 5] * y5 - fac[r, 4] * y4
             - fac[r, 3] * y3 - fac[r, 2] * y2)
        s -= fac[r, 1] * y1
        y7, y6, y5, y4, y3, y2, y1 = y6, y5, y4, y3, y2, y1, s
        xf[i] = s * fac[r, 0]
    y1 = y2 = y3 = y4 = y5 = y6 = y7 = 0.0
    for i in range(nd - 1, -1, -1):
        r = i + p
        s = (xf[i] - fac[r + 7, 7] * y7 - fac[r + 6, 6] * y6 - fac[r + 5, 5] * y5
             - fac[r + 4, 4] * y4 - fac[r + 3, 3] * y3 - fac[r + 2, 2] * y2)
        s -= fac[r + 1, 1] * y1
        y7, y6, y5, y4, y3, y2, y1 = y6, y5, y4, y3, y2, y1, s
        xf[i] = s


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _mass_product(P, I, W, mass, g, r):
    """r <- M̃ g (the consistent mass of _ga_matrix, payload included) per direction; g is
    zero on the prescribed rows."""
    na = I[I_NA]
    ne = na + I[I_NB]
    n = g.shape[0]
    nd = g.shape[1]
    for i in range(n):
        for c in range(nd):
            r[i, c] = 0.0
    if I[I_WATER] == WATER_SPLIT:             # the split band (payload in it)
        for i in range(n):
            for j in range(min(i, 3) + 1):
                mij = mass[i, M_BAND + j]
                for c in range(nd):
                    r[i, c] += mij * g[i - j, c]
                    if j > 0:
                        r[i - j, c] += mij * g[i, c]
        return
    for k in range(ne):
        l = W[W_LA] if k < na else W[W_LB]
        m = (P[P_RHOA] if k < na else P[P_RHOA_B]) * l
        i0 = 2 * k
        for a in range(4):
            da = l if (a & 1) else 1.0
            for b in range(4):
                db = l if (b & 1) else 1.0
                mc = m * da * db * _M[a, b]
                for c in range(nd):
                    r[i0 + a, c] += mc * g[i0 + b, c]
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        ib = 2 * ne
        for c in range(nd):
            r[ib, c] += P[P_MP] * g[ib, c]


@njit(cache=True, **_FAST, error_model="numpy")
def _ga_start(t, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
              react, ga):
    """The algorithmic state at a fresh start: a_0 = q̈_0.  (a_0 = q̈(t + (α_m − α_f) h) by a
    difference of the right-hand side, which Arnold & Brüls 2007 recommend, made the start of
    a tracked hover ring 2–20× more here: the steps that follow are not of one length.)"""
    _accel(t, q, v, ga[GA_QDD], P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
           tension, react)
    W[W_GA_BP] = 0.0
    for i in range(q.shape[0]):
        for c in range(q.shape[1]):
            ga[GA_A, i, c] = ga[GA_QDD, i, c]


@njit(cache=True, **_FAST, error_model="numpy")
def _ga_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
             react, ga, band, fac):
    """One generalized-α step of (q, v, q̈, a) from t to t + h (see above).  Returns the
    Newton iterations taken, −1 if Newton did not converge, −2 if the step's local error is
    above P[P_GA_ERR] (the state is then as on entry).  Converged when the last correction moves no point of the line by more than
    P[P_GA_TOL] × L (a position by that, a gradient by that / l)."""
    n = q.shape[0]
    nd = q.shape[1]
    am, af, gam, bet = ga_coefficients(P[P_RHOINF])
    bp = h * h * bet * (1.0 - af) / (1.0 - am)
    gp = h * gam * (1.0 - af) / (1.0 - am)
    # the largest correction allowed: a position moves by Δ, a gradient row moves the
    # points of its elements by l Δr'; rows below ja are body A's (the junction's included)
    tolx = P[P_GA_TOL] * P[P_L]
    ja = 2 * I[I_NA] + 2
    qdd = ga[GA_QDD]
    an = ga[GA_A]
    x = ga[GA_X]
    g = ga[GA_G]
    r = ga[GA_R]
    bq = ga[GA_BQ]
    bv = ga[GA_BV]
    for i in range(n):
        for c in range(nd):
            ga[GA_Q, i, c] = q[i, c]
            ga[GA_V, i, c] = v[i, c]
            # the part of a_n+1 that does not depend on x, into q and v
            a0 = (af * qdd[i, c] - am * an[i, c]) / (1.0 - am)
            bq[i, c] = q[i, c] + h * v[i, c] + h * h * ((0.5 - bet) * an[i, c] + bet * a0)
            bv[i, c] = v[i, c] + h * ((1.0 - gam) * an[i, c] + gam * a0)
            x[i, c] = qdd[i, c]                   # predictor: q̈_n+1 = q̈_n
    t1 = t + h
    ne = I[I_NA] + I[I_NB]
    pinned = I[I_BOTTOM] == BOTTOM_PINNED
    ib = 2 * ne
    iters = -1
    last = np.inf
    have = W[W_GA_BP] > 0.0 and abs(bp / W[W_GA_BP] - 1.0) < GA_REUSE
    for it in range(GA_MAX_ITER):
        for i in range(n):
            for c in range(nd):
                q[i, c] = bq[i, c] + bp * x[i, c]
                v[i, c] = bv[i, c] + gp * x[i, c]
        _accel(t1, q, v, g, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
               tension, react)
        if not have:                      # Newton's matrix anew at this iterate
            _ga_matrix(q, v, P, I, W, work, mass, bp, gp, band)
            W[W_GA_BP] = 0.0
            if not _band_ldl(band, fac):
                break
            W[W_GA_BP] = bp
            W[W_GA_FACTORED] += 1.0
            have = True
        for i in range(n):
            for c in range(nd):
                g[i, c] = x[i, c] - g[i, c]
        # prescribed rows: identity rows, so x takes the prescribed acceleration at once
        # (their residuals wait in the junction scratch of W, which only _mass_solve uses)
        for c in range(nd):
            W[W_JA + c] = g[0, c]
            g[0, c] = 0.0
            if pinned:
                W[W_JA + 3 + c] = g[ib, c]
                g[ib, c] = 0.0
        _mass_product(P, I, W, mass, g, r)
        for c in range(nd):
            r[0, c] = W[W_JA + c]
            if pinned:
                r[ib, c] = W[W_JA + 3 + c]
        _band_solve(fac, r)
        err = 0.0
        lim_a = tolx / W[W_LA]                    # the body lengths at t + h (_accel)
        lim_b = tolx / W[W_LB]
        for i in range(n):
            lim = (lim_a if i < ja else lim_b) if (i & 1) else tolx
            for c in range(nd):
                dx = r[i, c]
                x[i, c] -= dx
                e = abs(bp * dx) / lim
                if e > err:
                    err = e
                elif e != e:                      # NaN
                    err = np.inf
        if not (err < np.inf):
            break
        # converged: this correction, or the error it leaves, θ/(1 − θ) × it at the
        # contraction θ of the last two (Hairer & Wanner's stopping rule for Newton)
        theta = err / last
        if err <= 1.0 or (it > 0 and theta < 1.0 and theta * err <= 1.0 - theta):
            iters = it + 1
            break
        if err > GA_CONTRACTION * last:   # converging too slowly: a new matrix
            have = False
        last = err
    if iters >= 0 and P[P_GA_ERR] > 0.0:
        # the local error of the step, |β − 1/6| h² |q̈_n+1 − q̈_n| on the positions (the
        # Newmark family's leading term): a step that does not resolve what happens (a line
        # snapping taut) is rolled back and halved like one whose Newton fails
        est = 0.0
        for i in range(0, n, 2):
            for c in range(nd):
                est = max(est, abs(x[i, c] - qdd[i, c]))
        if not (abs(bet - 1.0 / 6.0) * h * h * est <= P[P_GA_ERR]):
            iters = -2
    if iters < 0:
        for i in range(n):
            for c in range(nd):
                q[i, c] = ga[GA_Q, i, c]
                v[i, c] = ga[GA_V, i, c]
        return iters
    for i in range(n):
        for c in range(nd):
            q[i, c] = bq[i, c] + bp * x[i, c]
            v[i, c] = bv[i, c] + gp * x[i, c]
            anew = ((1.0 - af) * x[i, c] + af * qdd[i, c] - am * an[i, c]) / (1.0 - am)
            an[i, c] = anew
            qdd[i, c] = x[i, c]
    for c in range(nd):                            # the prescribed rows exactly
        q[0, c] = W[W_TOP_R + c]
        v[0, c] = W[W_TOP_V + c]
    if pinned:
        _pin_bottom(q, v, P, ib)
    return iters


@njit(cache=True, **_FAST, error_model="numpy")
def _ga_interval(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
                 tension, react, ga, band, fac):
    """Cover [t, t + h] with generalized-α steps: h, or on a Newton failure or a local error
    above the tolerance halves of the failed step (the state rolled back), at most
    GA_MAX_HALVINGS deep; after a success the step grows back by doubling.  Returns (ok, steps, Newton iterations, time covered)."""
    done = 0.0
    hs = h
    steps = 0
    iters = 0
    depth = 0
    while h - done > 1e-12 * h:
        hs = min(hs, h - done)
        k = _ga_step(t + done, hs, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                     work, tension, react, ga, band, fac)
        if k < 0:
            depth += 1
            if depth > GA_MAX_HALVINGS:
                return False, steps, iters, done
            hs *= 0.5
            continue
        done += hs
        steps += 1
        iters += k
        if depth > 0:
            depth -= 1
            hs *= 2.0
    return True, steps, iters, h
