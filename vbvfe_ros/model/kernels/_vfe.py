"""The VFE and ALE terms of a body of changing length."""
import numpy as np
from numba import literally, njit

from ._layout import (BOTTOM_PAYLOAD, I_BOTTOM, I_NA, I_NB, P_JB, P_MP, ROW_ALEC, W_LB, _FAST,
    row_ale, row_v)

__all__ = ['_vfe_velocity_terms', '_ale_coefficients', '_ale_rows', '_ale_accel_rows']


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _vfe_velocity_terms(q, v, P, I, lens, f, ra, rb):
    """The VFE inertia terms of Eq. (16) (ṁ M̄ ė, and 2 m M̄ Ṫ q̇ from ë = T q̈ + 2 Ṫ q̇) as a
    mass-matrix product: per element they are m Tᵀ M̄ T ŷ with ŷ = (r v, 3 r v' + r² q') on
    (position, gradient) rows and r = l̇/l of the element's body.  So M q̈ = F − Σ_i M_i ŷ_i,
    and with ȳ = ŷ of the body that owns each row (A owns the junction) q̈ = M⁻¹ F' − ȳ, where
    F' = F − M_B[:, J] (ŷ_B − ŷ_A)_J + m_p ȳ_bottom e (the payload is no element).
    f <- F' here; ȳ is taken off in the passes of _mass_solve.  No M̄ products per element:
    the terms cost O(1) here and O(n) scalar work there.  ra, rb: l̇/l of A and B."""
    na = I[I_NA]
    ne = na + I[I_NB]
    ja = 2 * na
    if ne > na and ra != rb:
        lb = lens[W_LB]
        for c in range(q.shape[1]):
            d0 = (rb - ra) * v[ja, c]
            d1 = 3.0 * (rb - ra) * v[ja + 1, c] + (rb * rb - ra * ra) * q[ja + 1, c]
            d1 *= lb                               # D_J of body B
            for r in range(4):
                dr = lb if (r & 1) else 1.0
                f[ja + r, c] -= lb * dr * (P[P_JB + 2 * r] * d0 + P[P_JB + 2 * r + 1] * d1)
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        ib = 2 * ne
        r = rb if ne > na else ra                  # the body that holds the bottom
        for c in range(q.shape[1]):
            f[ib, c] += P[P_MP] * (r * v[ib, c])


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _ale_coefficients(w, na, ne, la, lb, lda, ldb, ua, ma, mb):
    """The coefficients of the ALE rows (_ale_rows) of each element [0, ne) of the line, which
    do not depend on the direction, into w[ROW_ALEC:ROW_ALEC + 12] (the same rows in either
    dimension): those below na of body A (length la, rate lda, mass ma,
    j = k, u = ua), the others of body B (lb, ldb, mb, j = k − ne, u = 0), each element's
    body constants a select (see _axial_rows).  On each element c = p + r ξ with r = l̇/l and
    p = u + r j, and the matrices (p CA0 + r CA1) (antisymmetric: 6 entries, a01 a02 a03 a12
    a13 a23) and (p² CB0 + 2 p r CB1 + r² CB2) (b00 b01 b03 b11 b13 b33) are formed from their
    integer entries (420 × the matrices of element.CONV_A, CONV_B: the equivalence test
    checks them); rows 0 and 2 of the CB matrices are opposite, so their product depends on e
    through (e0 − e2, e1, e3) only.  Once a right-hand side, not once a direction: with them
    formed in each direction's loop the two planar directions cost 529 ns at 20+20, so
    364 ns (AVX2, side by side)."""
    rc = ROW_ALEC
    r_a = lda / la
    r_b = ldb / lb
    k420a = ma / 420.0                    # the matrices below are 420 × CA, 420 × CB
    k420b = mb / 420.0
    for kk in range(ne):
        k = np.uint64(kk)                 # unsigned: no wraparound select, the loop vectorises
        a = kk < na
        r = r_a if a else r_b
        k420 = k420a if a else k420b
        rr = r * r
        p = ua + r * float(kk) if a else r * float(kk - ne)
        pp = p * p
        pr = p * r
        w[rc, k] = k420 * (84.0 * p + 14.0 * r)                       # a01
        w[rc + 1, k] = k420 * (420.0 * p + 210.0 * r)                 # a02
        w[rc + 2, k] = k420 * (-84.0 * p - 35.0 * r)                  # a03
        w[rc + 3, k] = k420 * (84.0 * p + 49.0 * r)                   # a12
        w[rc + 4, k] = k420 * (-14.0 * p - 7.0 * r)                   # a13
        w[rc + 5, k] = k420 * (84.0 * p + 70.0 * r)                   # a23
        w[rc + 6, k] = k420 * (504.0 * pp + 504.0 * pr + 144.0 * rr)  # b00
        w[rc + 7, k] = k420 * (42.0 * pp + 84.0 * pr + 30.0 * rr)     # b01
        w[rc + 8, k] = k420 * (42.0 * pp - 12.0 * rr)                 # b03
        w[rc + 9, k] = k420 * (56.0 * pp + 28.0 * pr + 8.0 * rr)      # b11
        w[rc + 10, k] = k420 * (-14.0 * pp - 14.0 * pr - 6.0 * rr)    # b13
        w[rc + 11, k] = k420 * (56.0 * pp + 84.0 * pr + 36.0 * rr)    # b33


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _ale_rows(w, c, na, ne, la, lb, lda, ldb, d):
    """The terms that the material's kinetic energy adds to Eq. (16) when the nodes slide
    along the material (vfe: ale): the material velocity is v = S ė − c(ξ) S_ξ e with
    c = u + (l̇/l)(j + ξ) (element lengths a second), j the element's index counted from the
    body's end j = 0 (the top for A, the bottom for B, negative there) and u that end's own
    material speed ṡ_0/l (the winch's −L̇/l at the top of A; 0 at the bottom of B, a material
    point).  T = ½ m ∫|v|² dξ gives, on the right-hand side, m (C1 − C1ᵀ) ė + m C2 e with
    C1 = ∫ c Sᵀ S_ξ, C2 = ∫ c² S_ξᵀ S_ξ (the terms in ṁ and Ċ1 cancel while the ends move at
    constant speeds; _ale_accel_rows adds them otherwise).
    Here: the rows of direction c of the elements [0, ne) of the line into
    w[row_ale(d) + 4c:+4] (the slope rows already × l; gathered by _gather_rows_ale), from
    the node arrays of q in w[0:2d] and of v in w[row_v(d):+2d] (d a literal) and the
    matrices' coefficients of _ale_coefficients in w[ROW_ALEC:+12]: those below na of
    body A (length la, rate lda), the others of body B (lb, ldb), in one loop, the body's
    constants a select (see _axial_rows).
    Unit-stride, branch-free: the loop is vectorised over the elements (one direction a call:
    with both in one loop the compiler gives up on the many runtime alias checks; 0.49 µs ->
    0.15 µs for 20+20)."""
    d = literally(d)
    rv = row_v(d)
    ra = row_ale(d) + 4 * c
    rc = ROW_ALEC
    for kk in range(ne):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        a = kk < na
        l = la if a else lb
        ld = lda if a else ldb
        a01 = w[rc, k]
        a02 = w[rc + 1, k]
        a03 = w[rc + 2, k]
        a12 = w[rc + 3, k]
        a13 = w[rc + 4, k]
        a23 = w[rc + 5, k]
        b00 = w[rc + 6, k]
        b01 = w[rc + 7, k]
        b03 = w[rc + 8, k]
        b11 = w[rc + 9, k]
        b13 = w[rc + 10, k]
        b33 = w[rc + 11, k]
        # e = (r_k, l r'_k, r_k+1, l r'_k+1), ė = (v_k, l̇ r'_k + l v'_k, …) of direction c
        e1 = l * w[d + c, k]
        e3 = l * w[d + c, k1u]
        s = w[c, k] - w[c, k1u]
        d0 = w[rv + c, k]
        d1 = ld * w[d + c, k] + l * w[rv + d + c, k]
        d2 = w[rv + c, k1u]
        d3 = ld * w[d + c, k1u] + l * w[rv + d + c, k1u]
        g0 = a01 * d1 + a02 * d2 + a03 * d3 + (b00 * s + b01 * e1 + b03 * e3)
        g1 = -a01 * d0 + a12 * d2 + a13 * d3 + (b01 * s + b11 * e1 + b13 * e3)
        g2 = -a02 * d0 - a12 * d1 + a23 * d3 - (b00 * s + b01 * e1 + b03 * e3)
        g3 = -a03 * d0 - a13 * d1 - a23 * d2 + (b03 * s + b13 * e1 + b33 * e3)
        w[ra, k] = g0
        w[ra + 1, k] = l * g1
        w[ra + 2, k] = g2
        w[ra + 3, k] = l * g3


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _ale_accel_rows(w, c, k0, k1, j0, l, ldd, ua, m, d):
    """What _ale_rows leaves out while a body's ends accelerate in the material (a winch that
    speeds up or slows down; α is piecewise constant): + d(m C1)/dt e = m ∫ c̃ Sᵀ S_ξ dξ e with
    c̃ = d(l c)/dt / l = ũ + (l̈/l)(j + ξ) (ũ = s̈_0/l of the end j = 0), and − m M̄ T̈ q from
    ë = T q̈ + 2 Ṫ q̇ + T̈ q (T scales the slopes by l: T̈ q = (0, l̈ r'_k, 0, l̈ r'_k+1)), added
    to the ALE rows of _ale_rows (same rows, same scaling).  On each element c̃ = p + r ξ with
    r = l̈/l, p = ũ + r j; the integer matrices are 420 ∫ Sᵀ S_ξ and 420 ∫ ξ Sᵀ S_ξ less
    420 M̄ on the slope columns (columns 0 and 2 opposite: the product depends on e through
    (e0 − e2, e1, e3))."""
    d = literally(d)
    ra = row_ale(d) + 4 * c
    r = ldd / l
    k420 = m / 420.0
    for kk in range(k0, k1):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        p = ua + r * float(j0 + (kk - k0))
        e1 = l * w[d + c, k]
        e3 = l * w[d + c, k1u]
        s = w[c, k] - w[c, k1u]
        g0 = p * (-210.0 * s + 42.0 * e1 - 42.0 * e3) + r * (-78.0 * s - 26.0 * e1 + 2.0 * e3)
        g1 = p * (-42.0 * s - 7.0 * e3) + r * (-18.0 * s - 6.0 * e1 + e3)
        g2 = p * (-210.0 * s - 42.0 * e1 + 42.0 * e3) + r * (-132.0 * s - 44.0 * e1 + 68.0 * e3)
        g3 = p * (42.0 * s + 7.0 * e1) + r * (24.0 * s + 8.0 * e1 - 6.0 * e3)
        w[ra, k] += k420 * g0
        w[ra + 1, k] += k420 * l * g1
        w[ra + 2, k] += k420 * g2
        w[ra + 3, k] += k420 * l * g3
