"""The scene's inputs in time: the α schedule and the body lengths, the top motion, the water
level."""
from numba import njit

from ._layout import (I_NA, I_NB, P_L, P_WINCH_N, P_WINCH_TAB, TOP_A, TOP_V, WINCH_ROW,
    W_ALPHA, W_LA, W_LB, W_LDA, W_LDB, W_LDDA, W_LDDB, W_LEN, W_LEN_A, W_LEN_B, W_PAY, W_PAYA,
    _FAST)

__all__ = ['_length_a', '_winch_at', '_top_motion', '_body_lengths', '_level_at']


@njit(cache=True, **_FAST, error_model="numpy")
def _length_a(t, sch_t, sch_la, sch_alpha):
    """L_A(t) and α(t) from a piecewise-constant α table (breakpoints sch_t, L_A there)."""
    j = 0
    for i in range(sch_t.shape[0]):
        if sch_t[i] <= t:
            j = i
    return sch_la[j] + sch_alpha[j] * (t - sch_t[j]), sch_alpha[j]


@njit(cache=True, **_FAST, error_model="numpy")
def _winch_at(t, P):
    """(L, L̇, L̈) of the length out at t: the winch's rows (P_WINCH_TAB: t, v, L; v linear
    between rows, its last value held after the last row and before the first), or the
    constant P[P_L] of a locked drum."""
    n = int(P[P_WINCH_N])
    if n == 0:
        return P[P_L], 0.0, 0.0
    j = 0
    for i in range(1, n):
        if P[P_WINCH_TAB + WINCH_ROW * i] <= t:
            j = i
    o = P_WINCH_TAB + WINCH_ROW * j
    tau = t - P[o]
    if j == n - 1 or tau < 0.0:
        return P[o + 2] + P[o + 1] * tau, P[o + 1], 0.0
    acc = (P[o + WINCH_ROW + 1] - P[o + 1]) / (P[o + WINCH_ROW] - P[o])
    return P[o + 2] + tau * (P[o + 1] + 0.5 * acc * tau), P[o + 1] + acc * tau, acc


@njit(cache=True, **_FAST, error_model="numpy")
def _top_motion(t, tr_t, tr_c, out, off):
    """Top position, velocity, acceleration (one entry a direction, d of them) into
    out[off:off+d], [off+TOP_V:off+TOP_V+d], [off+TOP_A:off+TOP_A+d], from cubic pieces
    c0 + c1 τ + c2 τ² + c3 τ³.  Beyond the last break the top holds its last position at rest."""
    m = tr_t.shape[0]
    j = 0
    for i in range(m - 1):
        if tr_t[i] <= t:
            j = i
    held = t >= tr_t[m - 1]
    tau = tr_t[m - 1] - tr_t[m - 2] if held else t - tr_t[j]
    if held:
        j = m - 2
    for c in range(tr_c.shape[2]):
        a0, a1, a2, a3 = tr_c[j, 0, c], tr_c[j, 1, c], tr_c[j, 2, c], tr_c[j, 3, c]
        out[off + c] = a0 + tau * (a1 + tau * (a2 + tau * a3))
        out[off + TOP_V + c] = 0.0 if held else a1 + tau * (2.0 * a2 + 3.0 * tau * a3)
        out[off + TOP_A + c] = 0.0 if held else 2.0 * a2 + 6.0 * tau * a3


@njit(cache=True, **_FAST, error_model="numpy")
def _body_lengths(t, P, I, sch_t, sch_la, sch_alpha, out):
    """out = [l_A, l_B, ldot_A, ldot_B, L_A, L_B, alpha] (slots W_LA … W_ALPHA), and the length
    out with its rates and the bodies' l̈ (W_LEN, W_PAY, W_PAYA, W_LDDA, W_LDDB).  One body is
    the whole length out (its elements grow at L̇/N); with two, L_A follows the α schedule
    and B takes the rest, so B's elements grow at (L̇ − α)/N_B."""
    na = I[I_NA]
    nb = I[I_NB]
    length, pay, acc = _winch_at(t, P)
    if nb > 0:
        la, alpha = _length_a(t, sch_t, sch_la, sch_alpha)
    else:
        la, alpha = length, 0.0
    lb = length - la
    out[W_LA] = la / na
    if nb > 0:
        out[W_LDA] = alpha / na
        out[W_LDDA] = 0.0
        out[W_LB] = lb / nb
        out[W_LDB] = (pay - alpha) / nb
        out[W_LDDB] = acc / nb
    else:
        out[W_LDA] = pay / na
        out[W_LDDA] = acc / na
        out[W_LB] = 0.0
        out[W_LDB] = 0.0
        out[W_LDDB] = 0.0
    out[W_LEN_A] = la
    out[W_LEN_B] = lb
    out[W_ALPHA] = alpha
    out[W_LEN] = length
    out[W_PAY] = pay
    out[W_PAYA] = acc


@njit(cache=True, **_FAST, error_model="numpy")
def _level_at(t, lv_t, lv_z):
    """The water level at t from a table (piecewise linear, held beyond its ends)."""
    m = lv_t.shape[0]
    if t <= lv_t[0]:
        return lv_z[0]
    if t >= lv_t[m - 1]:
        return lv_z[m - 1]
    j = 0
    for i in range(m - 1):
        if lv_t[i] <= t:
            j = i
    u = (t - lv_t[j]) / (lv_t[j + 1] - lv_t[j])
    return lv_z[j] + u * (lv_z[j + 1] - lv_z[j])
